// Distributions: quantile maps against GSL's CDFs, tails, sample moments, validation messages,
// support against the model parameters' ranges.
#include <catch2/catch.hpp>

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tribomc/model/errors.hpp"
#include "tribomc/model/ranges.hpp"
#include "tribomc/uq/distributions.hpp"
#include "tribomc/uq/rng.hpp"

using namespace tribomc;
using namespace tribomc::uq;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

DistributionSpec uniform(std::string name, double lo, double hi) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = DistKind::Uniform;
    s.lower = lo;
    s.upper = hi;
    return s;
}
DistributionSpec normal(std::string name, double m, double sd) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = DistKind::Normal;
    s.mean = m;
    s.std = sd;
    return s;
}
DistributionSpec truncnormal(std::string name, double m, double sd, double lo, double hi) {
    DistributionSpec s = normal(std::move(name), m, sd);
    s.kind = DistKind::TruncNormal;
    s.lower = lo;
    s.upper = hi;
    return s;
}
DistributionSpec lognormal(std::string name, double mu, double sigma) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = DistKind::LogNormal;
    s.mu = mu;
    s.sigma = sigma;
    return s;
}
DistributionSpec beta(std::string name, double a, double b, double lo, double hi) {
    DistributionSpec s = uniform(std::move(name), lo, hi);
    s.kind = DistKind::Beta;
    s.alpha = a;
    s.beta = b;
    return s;
}
DistributionSpec triangular(std::string name, double lo, double mode, double hi) {
    DistributionSpec s = uniform(std::move(name), lo, hi);
    s.kind = DistKind::Triangular;
    s.mode = mode;
    return s;
}
DistributionSpec values(std::string name, std::vector<double> v) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = DistKind::Values;
    s.values = std::move(v);
    return s;
}

// The CDF straight from GSL (or the closed form where GSL has none), independent of Distribution::cdf.
double gsl_cdf(const DistributionSpec& s, double x) {
    switch (s.kind) {
        case DistKind::Uniform: return gsl_cdf_flat_P(x, s.lower, s.upper);
        case DistKind::Normal: return gsl_cdf_gaussian_P(x - s.mean, s.std);
        case DistKind::TruncNormal: {
            const double pa = gsl_cdf_gaussian_P(s.lower - s.mean, s.std);
            const double pb = gsl_cdf_gaussian_P(s.upper - s.mean, s.std);
            return (gsl_cdf_gaussian_P(x - s.mean, s.std) - pa) / (pb - pa);
        }
        case DistKind::LogNormal: return gsl_cdf_lognormal_P(x, s.mu, s.sigma);
        case DistKind::Beta: return gsl_cdf_beta_P((x - s.lower) / (s.upper - s.lower), s.alpha, s.beta);
        case DistKind::Triangular: {
            const double w = s.upper - s.lower;
            return x <= s.mode ? (x - s.lower) * (x - s.lower) / (w * (s.mode - s.lower))
                               : 1.0 - (s.upper - x) * (s.upper - x) / (w * (s.upper - s.mode));
        }
        case DistKind::Values: break;
    }
    return std::nan("");
}

std::vector<DistributionSpec> continuous_specs() {
    return {uniform("u", -1.0, 3.0),         normal("n", 0.95, 0.02),         truncnormal("t", 0.98, 0.02, 0.9, 1.0),
            lognormal("l", std::log(0.01), 0.5), beta("b", 2.0, 5.0, 0.0, 0.2),  beta("b2", 0.5, 0.5, -1.0, 1.0),
            triangular("tr", 0.0, 0.3, 1.0), triangular("tl", 0.0, 0.0, 2.0)};
}

std::string key_of_error(const DistributionSpec& s) {
    try {
        Distribution d(s);
    } catch (const ConfigError& e) {
        // the message names the key (and starts with it)
        CHECK(std::string(e.what()).rfind(e.key(), 0) == 0);
        return e.key();
    }
    return "";
}

}  // namespace

TEST_CASE("Quantile maps invert GSL's CDFs across the unit interval", "[distributions]") {
    const std::vector<double> us = {1e-12, 1e-6, 1e-3, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 1 - 1e-6};
    for (const auto& spec : continuous_specs()) {
        const Distribution d(spec);
        double prev = -kInf;
        for (double u : us) {
            const double x = d.quantile(u);
            INFO(d.describe() << " u = " << u << " x = " << x);
            REQUIRE(std::isfinite(x));
            CHECK(x >= d.lower());
            CHECK(x <= d.upper());
            CHECK(x > prev);  // strictly increasing
            prev = x;
            // x is the quantile to within one ulp: GSL's CDF crosses u between its neighbours (where
            // x is well resolved that is |F(x) − u| ≲ 1e-15; near a bound of a scaled support, e.g.
            // beta on [−1, 1] at u = 1e-12, x = −1 + 5e-24 rounds to −1 and only the bracket holds)
            const double below = std::nextafter(x, -kInf), above = std::nextafter(x, kInf);
            CHECK(gsl_cdf(spec, below) <= u * (1 + 1e-9) + 1e-15);
            CHECK(gsl_cdf(spec, above) >= u * (1 - 1e-9) - 1e-15);
            if (std::fabs(x - d.lower()) > 1e-6 * (d.upper() - d.lower()) || !d.bounded())
                CHECK(gsl_cdf(spec, x) == Approx(u).epsilon(1e-9).margin(1e-14));
            CHECK(d.cdf(above) >= u * (1 - 1e-9) - 1e-15);
            CHECK(d.cdf(below) <= u * (1 + 1e-9) + 1e-15);
        }
        CHECK(d.quantile(0.0) == d.lower());
        CHECK(d.quantile(1.0) == d.upper());
    }
}

TEST_CASE("Normal and lognormal quantiles are accurate in both tails", "[distributions]") {
    const Distribution n(normal("x", 0.0, 1.0));
    for (double t : {1e-300, 1e-100, 1e-20, 0x1p-52, 0x1p-30}) {
        INFO("tail mass " << t);
        CHECK(gsl_cdf_ugaussian_P(n.quantile(t)) == Approx(t).epsilon(1e-10));
        // upper tail through Q (u = 1 − t is exact for t = 2^-k, k ≤ 53)
        if (t >= 0x1p-53) CHECK(gsl_cdf_ugaussian_Q(n.quantile(1.0 - t)) == Approx(t).epsilon(1e-10));
    }
    CHECK(n.quantile(0x1p-54) == Approx(-8.29236).margin(1e-4));  // the smallest u a design makes
    const Distribution l(lognormal("y", 1.0, 2.0));
    CHECK(l.quantile(0.5) == Approx(std::exp(1.0)).epsilon(1e-14));
    CHECK(gsl_cdf_lognormal_Q(l.quantile(1.0 - 1e-12), 1.0, 2.0) == Approx(1e-12).epsilon(1e-4));
}

TEST_CASE("Truncated normal quantiles stay accurate deep in a tail", "[distributions]") {
    // [5σ, 6σ]: Φ(a) rounds to 1 in double, so a P-based inversion would return garbage here.
    for (auto [lo, hi] : {std::pair{5.0, 6.0}, std::pair{-6.0, -5.0}, std::pair{20.0, 20.5}, std::pair{30.0, kInf}}) {
        const Distribution d(truncnormal("x", 0.0, 1.0, lo, hi));
        const double mass = lo >= 0 ? gsl_cdf_ugaussian_Q(lo) - gsl_cdf_ugaussian_Q(hi)
                                    : gsl_cdf_ugaussian_P(hi) - gsl_cdf_ugaussian_P(lo);
        double prev = -kInf;
        for (double u : {1e-9, 0.01, 0.3, 0.5, 0.7, 0.99, 1 - 1e-9}) {
            const double x = d.quantile(u);
            INFO("[" << lo << ", " << hi << "] u = " << u << " x = " << x);
            CHECK(x >= lo);
            CHECK(x <= hi);
            CHECK(x > prev);
            prev = x;
            const double F = lo >= 0 ? (gsl_cdf_ugaussian_Q(lo) - gsl_cdf_ugaussian_Q(x)) / mass
                                     : (gsl_cdf_ugaussian_P(x) - gsl_cdf_ugaussian_P(lo)) / mass;
            CHECK(F == Approx(u).epsilon(1e-8).margin(1e-12));
        }
    }
    // [30, inf): the median is close to 30 + ln 2 / 30 (the exponential tail approximation)
    CHECK(Distribution(truncnormal("x", 0.0, 1.0, 30.0, kInf)).quantile(0.5) == Approx(30.0 + std::log(2.0) / 30.0).epsilon(1e-4));
    // A truncation holding no representable mass is a configuration error, not NaNs
    CHECK(key_of_error(truncnormal("k", 0.0, 1.0, 40.0, 41.0)) == "uncertain.k.lower");
}

TEST_CASE("Beta quantiles converge for small shapes where gsl_cdf_beta_Pinv fails", "[distributions]") {
    // gsl_cdf_beta_Pinv(0.1, 0.05, 0.1) does not converge (GSL 2.7); ours must.
    for (auto [a, b] : {std::pair{0.05, 0.1}, std::pair{0.05, 5.0}, std::pair{0.3, 0.05}, std::pair{50.0, 0.3},
                        std::pair{1000.0, 1000.0}}) {
        const Distribution d(beta("x", a, b, 0.0, 1.0));
        for (double u : {1e-16, 1e-8, 0.1, 0.5, 0.7, 0.999999}) {
            const double x = d.quantile(u);
            INFO("beta(" << a << ", " << b << ") u = " << u << " x = " << x);
            REQUIRE(x >= 0.0);
            REQUIRE(x <= 1.0);
            // Exact to one ulp: the CDF crosses u between the doubles either side of x (for α ≪ 1 the
            // quantile of 1e-16 is a subnormal; for β ≪ 1 upper quantiles round to 1).
            const double below = std::nextafter(x, 0.0), above = std::nextafter(x, 1.0);
            if (u <= 0.5) {
                CHECK(gsl_cdf_beta_P(below, a, b) <= u * (1 + 1e-10));  // 1e-10: GSL's own accuracy
                CHECK(gsl_cdf_beta_P(above, a, b) >= u * (1 - 1e-10));  // at shapes ~1000
            } else {
                CHECK(gsl_cdf_beta_Q(below, a, b) >= (1.0 - u) * (1 - 1e-10));
                CHECK(gsl_cdf_beta_Q(above, a, b) <= (1.0 - u) * (1 + 1e-10));
            }
        }
    }
}

TEST_CASE("Values are equally likely and mapped in sorted order", "[distributions]") {
    const Distribution d(values("k", {0.99, 0.9, 0.95, 0.95}));
    CHECK(d.quantile(0.1) == 0.9);
    CHECK(d.quantile(0.3) == 0.95);
    CHECK(d.quantile(0.6) == 0.95);
    CHECK(d.quantile(0.8) == 0.99);
    CHECK(d.quantile(1.0 - 1e-16) == 0.99);
    CHECK(d.lower() == 0.9);
    CHECK(d.upper() == 0.99);
    CHECK(d.cdf(0.95) == 0.75);
    CHECK(d.mean() == Approx(0.9475));
    CHECK(d.median() == 0.95);
}

TEST_CASE("Sample means and variances of every distribution lie within their confidence intervals",
          "[distributions]") {
    auto specs = continuous_specs();
    specs.push_back(values("v", {1.0, 2.0, 2.0, 7.0}));
    specs.push_back(truncnormal("t2", 0.0, 1.0, -kInf, 0.5));
    const long n = 20000;
    const Philox rng(42, Stream::MC);
    int which = 0;
    for (const auto& spec : specs) {
        const Distribution d(spec);
        double s1 = 0;
        std::vector<double> xs(static_cast<std::size_t>(n));
        for (long i = 0; i < n; ++i) {
            xs[static_cast<std::size_t>(i)] = d.quantile(rng.uniform(static_cast<std::uint64_t>(i), 0, static_cast<std::uint64_t>(which)));
            s1 += xs[static_cast<std::size_t>(i)];
        }
        ++which;
        const double m = s1 / n;
        double m2 = 0, m4 = 0;
        for (double x : xs) {
            m2 += (x - m) * (x - m);
            m4 += std::pow(x - m, 4);
        }
        m2 /= n - 1;
        m4 /= n;
        const double se_mean = std::sqrt(d.variance() / n);
        const double se_var = std::sqrt((m4 - m2 * m2) / n);
        INFO(d.describe() << ": mean " << m << " vs " << d.mean() << ", var " << m2 << " vs " << d.variance());
        CHECK(std::fabs(m - d.mean()) < 4.0 * se_mean);
        CHECK(std::fabs(m2 - d.variance()) < 4.0 * se_var);
    }
}

TEST_CASE("Every distribution validation error names uncertain.<name>.<field>", "[distributions][validation]") {
    CHECK(key_of_error(normal("k", 0.9, 0.0)) == "uncertain.k.std");
    CHECK(key_of_error(normal("k", 0.9, -1.0)) == "uncertain.k.std");
    CHECK(key_of_error(normal("k", kInf, 1.0)) == "uncertain.k.mean");
    CHECK(key_of_error(normal("k", 0.9, std::nan(""))) == "uncertain.k.std");
    CHECK(key_of_error(truncnormal("eps", 0.01, 0.0, 0.0, 1.0)) == "uncertain.eps.std");
    CHECK(key_of_error(truncnormal("eps", 0.01, 0.01, 0.02, 0.0)) == "uncertain.eps.upper");
    CHECK(key_of_error(truncnormal("eps", 0.01, 0.01, std::nan(""), 0.0)) == "uncertain.eps.lower");
    CHECK(key_of_error(lognormal("kw", 0.0, 0.0)) == "uncertain.kw.sigma");
    CHECK(key_of_error(lognormal("kw", -kInf, 1.0)) == "uncertain.kw.mu");
    CHECK(key_of_error(uniform("k", 1.0, 0.5)) == "uncertain.k.upper");
    CHECK(key_of_error(uniform("k", 0.5, 0.5)) == "uncertain.k.upper");
    CHECK(key_of_error(uniform("k", 0.5, kInf)) == "uncertain.k.upper");
    CHECK(key_of_error(uniform("k", -kInf, 0.5)) == "uncertain.k.lower");
    CHECK(key_of_error(beta("k", 0.0, 1.0, 0.0, 1.0)) == "uncertain.k.alpha");
    CHECK(key_of_error(beta("k", 1.0, -2.0, 0.0, 1.0)) == "uncertain.k.beta");
    CHECK(key_of_error(beta("k", 1.0, 1.0, 1.0, 0.0)) == "uncertain.k.upper");
    CHECK(key_of_error(triangular("k", 0.0, 1.5, 1.0)) == "uncertain.k.mode");
    CHECK(key_of_error(triangular("k", 0.0, -0.1, 1.0)) == "uncertain.k.mode");
    CHECK(key_of_error(values("k", {})) == "uncertain.k.values");
    CHECK(key_of_error(values("k", {0.9, std::nan("")})) == "uncertain.k.values");
    // the message carries the value and the allowed range
    try {
        Distribution d(normal("k", 0.9, -0.5));
        FAIL("no error");
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()) == "uncertain.k.std = -0.5 (allowed: std > 0)");
    }
    CHECK_THROWS_AS(parse_dist_kind("gauss", "uncertain.k.distribution"), ConfigError);
    CHECK(parse_dist_kind("truncnormal", "x") == DistKind::TruncNormal);
}

TEST_CASE("A support that can leave a parameter's range is rejected naming the key", "[distributions][validation]") {
    auto support_key = [](const DistributionSpec& s) -> std::string {
        try {
            check_support(Distribution(s));
        } catch (const ConfigError& e) {
            return e.key();
        }
        return "";
    };
    CHECK(support_key(normal("k", 0.95, 0.01)) == "uncertain.k.distribution");  // a normal k can exceed 1
    CHECK(support_key(truncnormal("k", 0.95, 0.05, 0.0, 1.0)).empty());
    CHECK(support_key(truncnormal("k", 0.95, 0.05, 0.0, kInf)) == "uncertain.k.upper");
    CHECK(support_key(uniform("k", 0.9, 1.1)) == "uncertain.k.upper");
    CHECK(support_key(uniform("k", -0.1, 1.0)) == "uncertain.k.lower");
    CHECK(support_key(uniform("k", 0.0, 1.0)).empty());                   // closed range: bounds allowed
    CHECK(support_key(uniform("omega1", 0.0, 5.0)) == "uncertain.omega1.lower");  // omega1 > 0, 0 is attained
    CHECK(support_key(lognormal("omega1", 1.0, 0.3)).empty());           // (0, inf) never reaches 0
    CHECK(support_key(lognormal("k", -0.05, 0.01)) == "uncertain.k.distribution");
    CHECK(support_key(uniform("eta0", -3.0, 1.0)) == "uncertain.eta0.upper");  // eta0 < 1
    CHECK(support_key(uniform("eta0", -3.0, -1.0)).empty());
    CHECK(support_key(values("x0", {-1.0, 0.0, 1.5})) == "uncertain.x0.values");
    CHECK(support_key(beta("eps", 2.0, 2.0, -0.01, 0.05)) == "uncertain.eps.lower");
    CHECK(support_key(triangular("kw", 0.0, 0.01, 0.05)).empty());
    CHECK(support_key(normal("v0", 0.0, 1.0)).empty());  // v0: any finite value
    CHECK(support_key(normal("x1", 0.0, 1.0)).empty());  // not a model parameter: no range
    try {
        check_support(Distribution(normal("k", 0.95, 0.01)));
        FAIL("no error");
    } catch (const ConfigError& e) {
        const std::string m = e.what();
        CHECK(m.find("0 <= k <= 1") != std::string::npos);
        CHECK(m.find("truncnormal") != std::string::npos);
    }
    const model::ParamRange k = model::param_range("k");
    CHECK(k.known);
    CHECK(k.lo == 0.0);
    CHECK(k.hi == 1.0);
    CHECK_FALSE(k.lo_open);
    double lo, hi;
    bool lo_open, hi_open;
    CHECK(model::param_range("Bi", lo, hi, lo_open, hi_open));
    CHECK(lo == 0.0);
    CHECK(lo_open);
    CHECK(std::isinf(hi));
    CHECK_FALSE(model::param_range("x1", lo, hi, lo_open, hi_open));
    CHECK(model::in_range(k, 1.0));
    CHECK_FALSE(model::in_range(model::param_range("Bi"), 0.0));
}

TEST_CASE("Open-interval uniforms from Philox never hit 0 or 1", "[rng]") {
    CHECK(u01(0) == 0x1p-54);
    CHECK(u01(~std::uint64_t{0}) == 1.0 - 0x1p-53);
    CHECK(u01(std::uint64_t{1} << 11) == 0x1p-53);
    CHECK(u01(std::uint64_t{1} << 63) == 0.5);
}

TEST_CASE("Descriptions read like scene entries", "[distributions]") {
    CHECK(Distribution(truncnormal("k", 0.95, 0.02, 0.9, 1.0)).describe() ==
          "truncnormal(mean = 0.95, std = 0.02, lower = 0.9, upper = 1)");
    CHECK(Distribution(values("k", {1.0, 2.5})).describe() == "values([1, 2.5])");
}
