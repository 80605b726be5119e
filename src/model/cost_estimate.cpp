// Events per unit tau from the parameters (cost_estimate.hpp; docs/scenes.md "Cost estimate").
#include "tribomc/model/cost_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tribomc::model {

EventRateEstimate estimate_event_rate(const Params& p) {
    constexpr int kEventsPerCycle = 3;  // impact, stick begin, stick end
    const double a = std::max(p.h_U.max_value(), 1e-300);  // friction force Psi(0)*p with Psi(0) = 1, p ~ h_U
    EventRateEstimate e;
    e.cycle = (1.0 + p.k) * p.omega1 / a;
    e.mechanism = "rebound at the stop";
    if (p.omega0_sq > 0.0) {
        const double spring = 2.0 * std::numbers::pi / std::sqrt(p.omega0_sq);
        if (spring < e.cycle) {
            e.cycle = spring;
            e.mechanism = "spring stick-slip";
        }
    }
    e.per_tau = e.cycle > 0.0 ? kEventsPerCycle / e.cycle : INFINITY;
    return e;
}

}  // namespace tribomc::model
