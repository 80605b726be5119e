#include "tribomc/model/estimate.hpp"

#include <cmath>

#include "tribomc/model/errors.hpp"

namespace tribomc::model {

OneImpactEstimate estimate_one_impact(double x, const Params& p) {
    if (!(x > -1.0 - 1e-15 && x < 1.0) || !std::isfinite(x))  // x = 1 is no orbit: τ20 = 0
        throw ConfigError("x", format_number(x), "-1 <= x < 1 for one impact per period, x < -1 for two");
    OneImpactEstimate e{};
    e.x = x;
    const double t20 = std::sqrt(2.0 * (1.0 - x));
    const double w2 = p.omega0_sq;
    e.tau20 = t20;
    e.k = 1.0 - (2.0 * t20 / 3.0) * p.eps;                          // eq. 27
    e.T_printed = 2.0 * t20 - t20 * t20 * t20 * w2 / 12.0;          // eq. 28 as printed
    e.T_first_order = 2.0 * t20 + w2 * t20 * (5.0 * x + 1.0) / 6.0;  // MODEL.md's expansion
    if (w2 > 0.0) {
        // ε = 0: φ − 1/ω0² = (x − 1/ω0²)cos(ω0τ) from rest at x; the stop is reached when
        // cos(ω0τ) = (1 − 1/ω0²)/(x − 1/ω0²); with k = 1 the orbit is symmetric, T = 2τ1.
        const double pe = 1.0 / w2, w = std::sqrt(w2);
        const double c = (1.0 - pe) / (x - pe);
        e.T_exact_eps0 = (c >= -1.0 && c <= 1.0) ? 2.0 * std::acos(c) / w : NAN;
    } else {
        e.T_exact_eps0 = 2.0 * t20;  // constant acceleration
    }
    return e;
}

TwoImpactEstimate estimate_two_impacts(double x, const Params& p) {
    if (!(x < -1.0) || !std::isfinite(x))
        throw ConfigError("x", format_number(x), "x < -1 for two impacts per period, -1 <= x < 1 for one");
    TwoImpactEstimate e{};
    e.x = x;
    e.tau20 = std::sqrt(2.0 * (1.0 - x));
    e.tau10_printed = std::sqrt(-(1.0 + x));
    e.tau10_consistent = std::sqrt(-2.0 * (1.0 + x));
    auto k_of = [&](double t10) {  // eq. 29
        return 1.0 - (e.tau20 * e.tau20 * e.tau20 - t10 * t10 * t10) / (3.0 * (2.0 + t10 * t10)) * p.eps;
    };
    auto v_of = [&](double t10) {  // eq. 30
        return t10 + (t10 / 24.0) * (8.0 * t10 * p.eps + (12.0 + 3.0 * t10 * t10) * p.omega0_sq);
    };
    e.k_printed = k_of(e.tau10_printed);
    e.k_consistent = k_of(e.tau10_consistent);
    e.v0_printed = v_of(e.tau10_printed);
    e.v0_consistent = v_of(e.tau10_consistent);
    return e;
}

}  // namespace tribomc::model
