// The thermal loop's steady-state gain (thermal_gain.hpp; docs/runaway.md §1–§3).
#include "tribomc/model/thermal_gain.hpp"

#include "tribomc/model/friction.hpp"

namespace tribomc::model {

double thermal_gain(const Params& p, double sliding_factor) {
    return p.gamma1 * sliding_factor / (p.omega_t * p.Bi);  // docs/runaway.md §1, eq. (R4)
}

double thermal_gain_rest(const Params& p) {
    return thermal_gain(p, Friction(p).Psi(0.0) * p.omega1);  // v = 0: |ω1 − v| = ω1
}

}  // namespace tribomc::model
