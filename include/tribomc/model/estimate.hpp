// The paper's closed-form estimates of periodic orbits (section 5, eqs. 27–30), as printed and as
// corrected (MODEL.md "Periodic orbits and the paper's estimates"). Valid for ε ≪ 1, ω0² ≪ 1,
// η0 ≤ −1, with heat and wear off (p = 1); residuals are O(ε², εω0², ω0⁴).
#pragma once

#include "tribomc/model/params.hpp"

namespace tribomc::model {

/// Type (i): one impact per period at φ = +1, turning point x ∈ [−1, 1).
struct OneImpactEstimate {
    double x, tau20;          // τ20 = √(2(1 − x)), time from the turning point to the stop
    double k;                 // eq. 27: k = 1 − (2τ20/3)·ε
    double T_printed;         // eq. 28 as printed: 2τ20 − τ20³ω0²/12
    double T_first_order;     // first-order expansion of the slip motion: 2τ20 + ω0²τ20(5x + 1)/6
    double T_exact_eps0;      // ε = 0, k = 1, closed form: 2·acos((1 − 1/ω0²)/(x − 1/ω0²))/ω0 (x − 1/ω0² ≠ 0)
};

/// Two impacts per period (one at each stop), virtual turning point x < −1.
struct TwoImpactEstimate {
    double x, tau20;
    double tau10_printed;     // eq. 29 as printed: √(−(1 + x))
    double tau10_consistent;  // from the virtual orbit φ = x + τ²/2: √(−2(1 + x))
    double k_printed, k_consistent;    // eq. 29 with each τ10
    double v0_printed, v0_consistent;  // eq. 30: φ(0) = −1, φ̇(0) = τ10 + (τ10/24)(8τ10ε + (12 + 3τ10²)ω0²)
};

/// Throws ConfigError("x") when x is outside [−1, 1) (one impact) or not < −1 (two impacts).
OneImpactEstimate estimate_one_impact(double x, const Params& p);
TwoImpactEstimate estimate_two_impacts(double x, const Params& p);

}  // namespace tribomc::model
