#include "tribomc/uq/distributions.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "tribomc/model/errors.hpp"

namespace tribomc::uq {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string key_of(const DistributionSpec& s, const char* field) { return "uncertain." + s.name + "." + field; }

[[noreturn]] void fail(const DistributionSpec& s, const char* field, double value, const std::string& allowed,
                       const std::string& detail = "") {
    throw ConfigError(key_of(s, field), format_number(value), allowed, detail);
}

void need_finite(const DistributionSpec& s, const char* field, double x) {
    if (!std::isfinite(x)) fail(s, field, x, "a finite number");
}

double phi(double z) { return std::isfinite(z) ? std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi) : 0.0; }

// Quantile of Beta(a, b) on [0, 1]. Hand-written because gsl_cdf_beta_Pinv fails to converge
// (and calls the GSL error handler, which aborts by default) for small shapes, e.g. α = 0.05 at
// u = 0.1. Safeguarded Newton (as "rtsafe") on the regularised incomplete beta
// (gsl_cdf_beta_P/Q, which are reliable), solving in the smaller tail so that u close to 1 keeps
// its accuracy. When a Newton step leaves the bracket or converges too slowly, bisect: in the
// ordering of the doubles' bit patterns while the bracket spans more than a factor 2 (so quantiles
// near 1e-300, from α ≪ 1, are reached in ~64 steps), arithmetically otherwise.
double beta_quantile01(double u, double a, double b) {
    if (!(u > 0.0)) return 0.0;
    if (!(u < 1.0)) return 1.0;
    const bool lower_tail = u <= 0.5;
    const double target = lower_tail ? u : 1.0 - u;  // exact for u in [0.5, 1)
    // g(x) increasing in x, zero at the quantile
    auto g = [&](double x) {
        return lower_tail ? gsl_cdf_beta_P(x, a, b) - target : target - gsl_cdf_beta_Q(x, a, b);
    };
    auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
    auto from_bits = [](std::uint64_t k) { return std::bit_cast<double>(k); };
    double lo = 0.0, hi = 1.0;
    double x = a / (a + b);  // the mean: a start inside (0, 1)
    double dx = 1.0, dx_old = 1.0;
    for (int iter = 0; iter < 300; ++iter) {
        const double gx = g(x);
        // at the root to the CDF's rounding (relative to the tail mass, so tails keep their digits)
        if (std::fabs(gx) <= 2.0 * std::numeric_limits<double>::epsilon() * target) return x;
        if (gx < 0.0) lo = x; else hi = x;
        if (bits(hi) - bits(lo) <= 1) break;
        const double pdf = gsl_ran_beta_pdf(x, a, b);
        double next = (pdf > 0.0 && std::isfinite(pdf)) ? x - gx / pdf : lo;
        if (!(next > lo && next < hi) || std::fabs(2.0 * gx) > std::fabs(dx_old * pdf))
            next = (lo > 0.0 && hi <= 2.0 * lo) ? lo + 0.5 * (hi - lo) : from_bits(bits(lo) + (bits(hi) - bits(lo)) / 2);
        dx_old = dx;
        dx = next - x;
        if (next == x) return x;  // the Newton step is below one ulp (no relative test: near 1 the scale is 1 − x)
        x = next;
    }
    // the bracket [lo, hi] is one ulp wide: return the side nearer the root
    return std::fabs(g(lo)) <= std::fabs(g(hi)) ? lo : hi;
}

}  // namespace

const char* dist_kind_name(DistKind kind) {
    switch (kind) {
        case DistKind::Uniform: return "uniform";
        case DistKind::Normal: return "normal";
        case DistKind::TruncNormal: return "truncnormal";
        case DistKind::LogNormal: return "lognormal";
        case DistKind::Beta: return "beta";
        case DistKind::Triangular: return "triangular";
        case DistKind::Values: return "values";
    }
    return "?";
}

DistKind parse_dist_kind(const std::string& text, const std::string& key) {
    for (DistKind k : {DistKind::Uniform, DistKind::Normal, DistKind::TruncNormal, DistKind::LogNormal,
                       DistKind::Beta, DistKind::Triangular, DistKind::Values})
        if (text == dist_kind_name(k)) return k;
    throw ConfigError(key, "\"" + text + "\"", "uniform, normal, truncnormal, lognormal, beta, triangular, values",
                      "unknown distribution");
}

void validate(const DistributionSpec& s) {
    auto bounds = [&](bool allow_inf) {
        if (std::isnan(s.lower) || (!allow_inf && !std::isfinite(s.lower)))
            fail(s, "lower", s.lower, allow_inf ? "a number (-inf allowed)" : "a finite number");
        if (std::isnan(s.upper) || (!allow_inf && !std::isfinite(s.upper)))
            fail(s, "upper", s.upper, allow_inf ? "a number (inf allowed)" : "a finite number");
        if (!(s.upper > s.lower))
            fail(s, "upper", s.upper, "upper > lower = " + format_number(s.lower), "empty or inverted interval");
    };
    switch (s.kind) {
        case DistKind::Uniform: bounds(false); break;
        case DistKind::Normal:
            need_finite(s, "mean", s.mean);
            need_finite(s, "std", s.std);
            if (!(s.std > 0.0)) fail(s, "std", s.std, "std > 0");
            break;
        case DistKind::TruncNormal: {
            need_finite(s, "mean", s.mean);
            need_finite(s, "std", s.std);
            if (!(s.std > 0.0)) fail(s, "std", s.std, "std > 0");
            bounds(true);
            break;
        }
        case DistKind::LogNormal:
            need_finite(s, "mu", s.mu);
            need_finite(s, "sigma", s.sigma);
            if (!(s.sigma > 0.0)) fail(s, "sigma", s.sigma, "sigma > 0 (the std of ln X)");
            break;
        case DistKind::Beta:
            need_finite(s, "alpha", s.alpha);
            need_finite(s, "beta", s.beta);
            if (!(s.alpha > 0.0)) fail(s, "alpha", s.alpha, "alpha > 0");
            if (!(s.beta > 0.0)) fail(s, "beta", s.beta, "beta > 0");
            bounds(false);
            break;
        case DistKind::Triangular:
            bounds(false);
            need_finite(s, "mode", s.mode);
            if (!(s.mode >= s.lower && s.mode <= s.upper))
                fail(s, "mode", s.mode, format_number(s.lower) + " <= mode <= " + format_number(s.upper),
                     "mode outside [lower, upper]");
            break;
        case DistKind::Values:
            if (s.values.empty())
                throw ConfigError(key_of(s, "values"), "[]", "a list of at least one finite number", "empty list");
            for (double v : s.values) need_finite(s, "values", v);
            break;
    }
}

Distribution::Distribution(DistributionSpec spec) : spec_(std::move(spec)) {
    validate(spec_);
    if (spec_.kind == DistKind::Values) {
        sorted_ = spec_.values;
        std::sort(sorted_.begin(), sorted_.end());
    }
    if (spec_.kind == DistKind::TruncNormal) {
        a_ = (spec_.lower - spec_.mean) / spec_.std;
        b_ = (spec_.upper - spec_.mean) / spec_.std;
        Pa_ = gsl_cdf_ugaussian_P(a_);
        Qb_ = gsl_cdf_ugaussian_Q(b_);
        // The mass Φ(b) − Φ(a), from the tail where it does not cancel.
        if (a_ >= 0.0)
            mass_ = gsl_cdf_ugaussian_Q(a_) - Qb_;
        else if (b_ <= 0.0)
            mass_ = gsl_cdf_ugaussian_P(b_) - Pa_;
        else
            mass_ = 1.0 - Pa_ - Qb_;
        if (!(mass_ >= 1e-300))
            throw ConfigError(key_of(spec_, "lower"), format_number(spec_.lower),
                              "an interval [lower, upper] with normal probability >= 1e-300",
                              "the truncation interval lies beyond 37 std from the mean");
    }
}

double Distribution::quantile(double u) const {
    const DistributionSpec& s = spec_;
    if (std::isnan(u)) return u;
    switch (s.kind) {
        case DistKind::Uniform:
            if (u <= 0.0) return s.lower;
            if (u >= 1.0) return s.upper;
            return gsl_cdf_flat_Pinv(u, s.lower, s.upper);
        case DistKind::Normal:
            if (u <= 0.0) return -kInf;
            if (u >= 1.0) return kInf;
            // the smaller tail: 1 − u is exact for u ≥ 0.5
            return s.mean + s.std * (u <= 0.5 ? gsl_cdf_ugaussian_Pinv(u) : gsl_cdf_ugaussian_Qinv(1.0 - u));
        case DistKind::TruncNormal: {
            if (u <= 0.0) return s.lower;
            if (u >= 1.0) return s.upper;
            // Target Φ(z) = Φ(a) + u·mass. Below 1/2 invert the lower tail directly; above, invert the
            // upper tail Q(z) = Q(b) + (1 − u)·mass, which stays accurate deep in the right tail.
            const double p = Pa_ + u * mass_;
            double z;
            if (p <= 0.5)
                z = gsl_cdf_ugaussian_Pinv(p);
            else
                z = gsl_cdf_ugaussian_Qinv(Qb_ + (1.0 - u) * mass_);
            const double x = s.mean + s.std * z;
            return std::clamp(x, s.lower, s.upper);
        }
        case DistKind::LogNormal:
            if (u <= 0.0) return 0.0;
            if (u >= 1.0) return kInf;
            return std::exp(s.mu + s.sigma * (u <= 0.5 ? gsl_cdf_ugaussian_Pinv(u) : gsl_cdf_ugaussian_Qinv(1.0 - u)));
        case DistKind::Beta: {
            const double y = beta_quantile01(u, s.alpha, s.beta);
            return std::clamp(s.lower + (s.upper - s.lower) * y, s.lower, s.upper);
        }
        case DistKind::Triangular: {
            // Closed form (GSL has no triangular distribution).
            if (u <= 0.0) return s.lower;
            if (u >= 1.0) return s.upper;
            const double w = s.upper - s.lower;
            const double fc = (s.mode - s.lower) / w;
            const double x = u < fc ? s.lower + std::sqrt(u * w * (s.mode - s.lower))
                                    : s.upper - std::sqrt((1.0 - u) * w * (s.upper - s.mode));
            return std::clamp(x, s.lower, s.upper);
        }
        case DistKind::Values: {
            const auto m = sorted_.size();
            if (u <= 0.0) return sorted_.front();
            auto j = static_cast<std::size_t>(std::floor(u * static_cast<double>(m)));
            return sorted_[std::min(j, m - 1)];
        }
    }
    return std::nan("");
}

double Distribution::cdf(double x) const {
    const DistributionSpec& s = spec_;
    if (std::isnan(x)) return x;
    switch (s.kind) {
        case DistKind::Uniform:
            if (x <= s.lower) return 0.0;
            if (x >= s.upper) return 1.0;
            return gsl_cdf_flat_P(x, s.lower, s.upper);
        case DistKind::Normal: return gsl_cdf_gaussian_P(x - s.mean, s.std);
        case DistKind::TruncNormal: {
            if (x <= s.lower) return 0.0;
            if (x >= s.upper) return 1.0;
            const double z = (x - s.mean) / s.std;
            if (a_ >= 0.0) return (gsl_cdf_ugaussian_Q(a_) - gsl_cdf_ugaussian_Q(z)) / mass_;
            if (z <= 0.0) return (gsl_cdf_ugaussian_P(z) - Pa_) / mass_;
            return 1.0 - (gsl_cdf_ugaussian_Q(z) - Qb_) / mass_;
        }
        case DistKind::LogNormal: return x <= 0.0 ? 0.0 : gsl_cdf_lognormal_P(x, s.mu, s.sigma);
        case DistKind::Beta:
            if (x <= s.lower) return 0.0;
            if (x >= s.upper) return 1.0;
            return gsl_cdf_beta_P((x - s.lower) / (s.upper - s.lower), s.alpha, s.beta);
        case DistKind::Triangular: {
            if (x <= s.lower) return 0.0;
            if (x >= s.upper) return 1.0;
            const double w = s.upper - s.lower;
            if (x <= s.mode) return (x - s.lower) * (x - s.lower) / (w * (s.mode - s.lower));
            return 1.0 - (s.upper - x) * (s.upper - x) / (w * (s.upper - s.mode));
        }
        case DistKind::Values: {
            const auto n = std::upper_bound(sorted_.begin(), sorted_.end(), x) - sorted_.begin();
            return static_cast<double>(n) / static_cast<double>(sorted_.size());
        }
    }
    return std::nan("");
}

double Distribution::lower() const {
    switch (spec_.kind) {
        case DistKind::Normal: return -kInf;
        case DistKind::LogNormal: return 0.0;
        case DistKind::Values: return sorted_.front();
        default: return spec_.lower;
    }
}

double Distribution::upper() const {
    switch (spec_.kind) {
        case DistKind::Normal:
        case DistKind::LogNormal: return kInf;
        case DistKind::Values: return sorted_.back();
        default: return spec_.upper;
    }
}

bool Distribution::lower_open() const {
    return spec_.kind == DistKind::Normal || spec_.kind == DistKind::LogNormal || !std::isfinite(lower());
}
bool Distribution::upper_open() const { return !std::isfinite(upper()); }
bool Distribution::bounded() const { return std::isfinite(lower()) && std::isfinite(upper()); }

double Distribution::mean() const {
    const DistributionSpec& s = spec_;
    switch (s.kind) {
        case DistKind::Uniform: return 0.5 * (s.lower + s.upper);
        case DistKind::Normal: return s.mean;
        case DistKind::TruncNormal: return s.mean + s.std * (phi(a_) - phi(b_)) / mass_;
        case DistKind::LogNormal: return std::exp(s.mu + 0.5 * s.sigma * s.sigma);
        case DistKind::Beta: return s.lower + (s.upper - s.lower) * s.alpha / (s.alpha + s.beta);
        case DistKind::Triangular: return (s.lower + s.mode + s.upper) / 3.0;
        case DistKind::Values: {
            double m = 0;
            for (double v : sorted_) m += v;
            return m / static_cast<double>(sorted_.size());
        }
    }
    return std::nan("");
}

double Distribution::variance() const {
    const DistributionSpec& s = spec_;
    switch (s.kind) {
        case DistKind::Uniform: return (s.upper - s.lower) * (s.upper - s.lower) / 12.0;
        case DistKind::Normal: return s.std * s.std;
        case DistKind::TruncNormal: {
            const double aphi = std::isfinite(a_) ? a_ * phi(a_) : 0.0;
            const double bphi = std::isfinite(b_) ? b_ * phi(b_) : 0.0;
            const double r = (phi(a_) - phi(b_)) / mass_;
            return s.std * s.std * (1.0 + (aphi - bphi) / mass_ - r * r);
        }
        case DistKind::LogNormal: {
            const double s2 = s.sigma * s.sigma;
            return std::expm1(s2) * std::exp(2.0 * s.mu + s2);
        }
        case DistKind::Beta: {
            const double ab = s.alpha + s.beta, w = s.upper - s.lower;
            return w * w * s.alpha * s.beta / (ab * ab * (ab + 1.0));
        }
        case DistKind::Triangular: {
            const double a = s.lower, b = s.upper, c = s.mode;
            return (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0;
        }
        case DistKind::Values: {
            const double m = mean();
            double v = 0;
            for (double x : sorted_) v += (x - m) * (x - m);
            return v / static_cast<double>(sorted_.size());
        }
    }
    return std::nan("");
}

std::string Distribution::describe() const {
    const DistributionSpec& s = spec_;
    auto f = [](double x) { return format_number(x); };
    std::string r = dist_kind_name(s.kind);
    switch (s.kind) {
        case DistKind::Uniform: return r + "(lower = " + f(s.lower) + ", upper = " + f(s.upper) + ")";
        case DistKind::Normal: return r + "(mean = " + f(s.mean) + ", std = " + f(s.std) + ")";
        case DistKind::TruncNormal:
            return r + "(mean = " + f(s.mean) + ", std = " + f(s.std) + ", lower = " + f(s.lower) + ", upper = " +
                   f(s.upper) + ")";
        case DistKind::LogNormal: return r + "(mu = " + f(s.mu) + ", sigma = " + f(s.sigma) + ")";
        case DistKind::Beta:
            return r + "(alpha = " + f(s.alpha) + ", beta = " + f(s.beta) + ", lower = " + f(s.lower) +
                   ", upper = " + f(s.upper) + ")";
        case DistKind::Triangular:
            return r + "(lower = " + f(s.lower) + ", mode = " + f(s.mode) + ", upper = " + f(s.upper) + ")";
        case DistKind::Values: {
            r += "([";
            for (std::size_t i = 0; i < s.values.size(); ++i) r += (i ? ", " : "") + f(s.values[i]);
            return r + "])";
        }
    }
    return r;
}

// ---- support against the parameter's range ------------------------------------------------------

void check_support(const Distribution& dist) { check_support(dist, model::param_range(dist.name())); }

void check_support(const Distribution& dist, const model::ParamRange& range) {
    const DistributionSpec& s = dist.spec();
    const double L = dist.lower(), U = dist.upper();
    // A bound is fine when strictly inside, or equal to a closed end of the range, or equal to an
    // open end that the distribution never attains (lognormal's 0 for "omega1 > 0").
    const bool lower_ok = !std::isfinite(range.lo) ? true
                          : L > range.lo          ? true
                          : L == range.lo         ? (!range.lo_open || dist.lower_open())
                                                  : false;
    const bool upper_ok = !std::isfinite(range.hi) ? true
                          : U < range.hi          ? true
                          : U == range.hi         ? (!range.hi_open || dist.upper_open())
                                                  : false;
    if (lower_ok && upper_ok) return;
    const bool is_lower = !lower_ok;
    const char* field;
    switch (s.kind) {
        case DistKind::Normal:
        case DistKind::LogNormal: field = "distribution"; break;
        case DistKind::Values: field = "values"; break;
        default: field = is_lower ? "lower" : "upper";
    }
    std::string value = std::string(field) == "distribution" ? dist.describe() : format_number(is_lower ? L : U);
    std::string hint = s.kind == DistKind::Normal || s.kind == DistKind::LogNormal
                           ? "; truncate it (truncnormal with lower/upper inside the range)"
                           : "";
    throw ConfigError("uncertain." + s.name + "." + field, value, range.allowed,
                      "the distribution's support [" + format_number(L) + ", " + format_number(U) +
                          "] leaves the range of " + s.name + hint);
}

}  // namespace tribomc::uq
