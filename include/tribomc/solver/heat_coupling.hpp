// The heat couplings' secondary knobs (issue 3). The primary ones are SolverOptions' heat, modes,
// tail and pde_points; these have defaults that reach the 1e-6 accuracy target (MODEL.md norm)
// and exist for the accuracy–cost study. Scene keys, once wired: solver.<name below>.
#pragma once

#include <memory>

#include "tribomc/solver/coupling.hpp"

namespace tribomc::solver {

struct HeatCouplingKnobs {
    /// Kernel states with rate λ ≤ ode_rate are RK (DOP853) states; faster ones are advanced
    /// exactly outside the ODE. Larger: more RK states and a smaller max_step (= stability/ode_rate
    /// at most), fewer fast states approximated within a step. The in-step error of the fast
    /// states is ≈ w·Q''/λ³ ≲ 1e-8 in p at the default (solver.heat_ode_rate).
    double ode_rate = 100.0;
    /// λ·h bound for the RK states: max_step() = stability/λ_max(slow). DOP853's real stability
    /// interval reaches ≈ −6; 3 leaves the error control in charge (solver.heat_stability).
    double stability = 3.0;
    /// Chebyshev points per step for the flux polynomial of the exact update (solver.heat_flux_nodes).
    int flux_nodes = 12;
    /// Memory tail (solver.tail = "memory"): shortest resolved time after a flux jump, and the
    /// Gauss–Legendre panels in μ (heat::ModalOptions) (solver.tail_tmin, tail_ratio, tail_nodes).
    double tail_tmin = 1e-9;
    double tail_ratio = 2.0;
    int tail_nodes = 6;
};

/// Throws ConfigError naming the key for a knob out of range.
void validate(const HeatCouplingKnobs& kn);

/// make_heat_coupling (coupling.hpp) with explicit knobs.
std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o,
                                             const HeatCouplingKnobs& kn);

}  // namespace tribomc::solver
