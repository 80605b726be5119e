// The heat couplings' secondary knobs (issue 3). The primary ones are SolverOptions' heat, modes,
// tail and pde_points; these have defaults that reach the 1e-6 accuracy target (MODEL.md norm)
// and exist for the accuracy–cost study. Scene keys: solver.<name in parentheses>; the defaults
// live in SolverOptions (options.hpp), knobs(o) copies them.
#pragma once

#include <memory>

#include "tribomc/solver/coupling.hpp"

namespace tribomc::solver {

struct HeatCouplingKnobs {
    /// Kernel states with rate λ ≤ ode_rate are RK (DOP853) states; faster ones are advanced
    /// exactly outside the ODE (solver.heat_ode_rate). Each RK state caps the RK step at
    /// stability/λ, so a small ode_rate lets the mechanics take its own steps; the fast states'
    /// in-step values then come from the flux predictor below.
    double ode_rate = 3.0;
    /// λ·h bound for the RK states: max_step() = stability/λ_max(slow). DOP853's real stability
    /// interval reaches ≈ −6; 3 leaves the error control in charge (solver.heat_stability).
    double stability = 3.0;
    /// Chebyshev points per step for the flux polynomial of the exact update (solver.heat_flux_nodes).
    /// The flux's p is the derivative of the dense output of ∫p (a polynomial of degree 6 in τ);
    /// on the Figure 3 scene 6, 8 and 12 points give the same errors, 4 about 2.5× larger.
    int flux_nodes = 8;
    /// In-step flux model of the fast states: the number K of probe moments (extra RK states
    /// y' = −ρ·y + Q, ρ = 0.5, 1, …) that, with Q at the step start and at the current time, fix
    /// a polynomial of degree K + 1 for the flux on the step (0: linear interpolation). 2 is the
    /// measured optimum; 3 and 4 are ill-conditioned at small steps (solver.heat_predictor).
    int predictor = 2;
    /// Memory tail (solver.tail = "memory"): shortest resolved time after a flux jump, and the
    /// Gauss–Legendre panels in μ (heat::ModalOptions) (solver.tail_tmin, tail_ratio, tail_nodes).
    double tail_tmin = 1e-9;
    double tail_ratio = 2.0;
    int tail_nodes = 6;
};

/// The knobs a SolverOptions carries (its heat_* and tail_* fields).
HeatCouplingKnobs knobs(const SolverOptions& o);

/// Throws ConfigError naming the key for a knob out of range.
void validate(const HeatCouplingKnobs& kn);

/// make_heat_coupling (coupling.hpp) with explicit knobs (those in `o` are ignored).
std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o,
                                             const HeatCouplingKnobs& kn);

}  // namespace tribomc::solver
