// Distributions of uncertain inputs ([uncertain.NAME], DESIGN.md), each used through its
// quantile (inverse CDF) map u ∈ (0,1) → x, so one design code serves MC, LHS, Sobol, Saltelli,
// Morris and grids: a design produces u, the distribution turns it into a physical value.
//
// Kinds and parameters (DistributionSpec's fields):
//   uniform     lower < upper                         support [lower, upper]
//   normal      mean, std > 0                         support (−inf, inf)
//   truncnormal mean, std > 0, lower < upper          support [lower, upper]; lower may be −inf
//               (normal truncated to the interval)      or upper +inf (one-sided truncation)
//   lognormal   mu, sigma > 0 (of ln X)               support (0, inf)
//   beta        alpha > 0, beta > 0, lower < upper     support [lower, upper] (scaled Beta(α, β))
//   triangular  lower ≤ mode ≤ upper, lower < upper    support [lower, upper]
//   values      values = [..], at least one, finite   equally likely; duplicates weigh more
// Every parameter must be finite (except the truncnormal bounds as noted). A violation throws
// tribomc::ConfigError naming "uncertain.<name>.<field>" with the value and the allowed range.
#pragma once

#include <string>
#include <vector>

#include "tribomc/model/ranges.hpp"
#include "tribomc/uq/spec.hpp"

namespace tribomc::uq {

/// "uniform", "normal", "truncnormal", "lognormal", "beta", "triangular", "values".
const char* dist_kind_name(DistKind kind);
/// The inverse of dist_kind_name; throws ConfigError(key) listing the kinds when unknown.
DistKind parse_dist_kind(const std::string& text, const std::string& key);

/// Check a spec's own parameters (see the table above). Throws ConfigError naming
/// "uncertain.<name>.<field>".
void validate(const DistributionSpec& spec);

/// A validated distribution. Cheap to copy; all methods are pure and thread-safe.
class Distribution {
public:
    /// Validates the spec (throws ConfigError as validate()).
    explicit Distribution(DistributionSpec spec);

    const DistributionSpec& spec() const { return spec_; }
    const std::string& name() const { return spec_.name; }
    DistKind kind() const { return spec_.kind; }

    /// The quantile x(u), the smallest x with F(x) ≥ u. For u in (0,1) the result is finite and
    /// inside the support; u = 0 and u = 1 give the support's bounds (±inf where unbounded).
    /// Tails are computed on the side where they are accurate: the normal family through
    /// gsl_cdf_ugaussian_Pinv/Qinv of the smaller tail mass, so a truncation deep in a tail
    /// (e.g. [5σ, 6σ]) stays accurate.
    double quantile(double u) const;
    /// The CDF F(x) = P(X ≤ x).
    double cdf(double x) const;
    /// Support bounds, ±inf where unbounded; lower_open() says the bound itself is never
    /// attained (normal ±inf, lognormal 0); bounded kinds' support is closed (quantile(0) and
    /// quantile(1) give the bounds, which grid and Morris designs use).
    double lower() const;
    double upper() const;
    bool lower_open() const;
    bool upper_open() const;
    bool bounded() const;  // both bounds finite
    /// quantile(0.5) (for `values` with an even count: the upper of the two middle values).
    double median() const { return quantile(0.5); }
    double mean() const;
    double variance() const;
    /// One line as in a scene: "normal(mean = 0.95, std = 0.01)".
    std::string describe() const;

private:
    DistributionSpec spec_;
    std::vector<double> sorted_;  // values, sorted
    // truncnormal: standardised bounds and the probability mass between them, computed once
    double a_ = 0, b_ = 0, Pa_ = 0, Qb_ = 0, mass_ = 0;
    bool tail_exp_ = false;  // the truncation lies so deep in a tail that its mass underflows
};

/// Check that every value the distribution can produce (its support, closed where attained)
/// lies in the model parameter's allowed range (model::param_range(spec.name)): e.g. a normal k
/// is rejected (truncate it), a uniform k on [0.9, 1.1] is rejected naming uncertain.k.upper.
/// Names without a range pass. Throws ConfigError naming "uncertain.<name>.<field>" (the bound
/// that leaves the range, or ".distribution" when the kind itself is unbounded there).
void check_support(const Distribution& dist);
void check_support(const Distribution& dist, const model::ParamRange& range);

}  // namespace tribomc::uq
