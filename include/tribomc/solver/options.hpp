// Solver, classification and output options: plain structs with in-class defaults
// (scene keys [solver], [classify], [outputs]; DESIGN.md). Each field says what it does.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace tribomc::solver {

enum class MechanicsPath {
    Auto,        // closed form where p is constant (step load, heat and wear off), else RK
    ClosedForm,  // force the closed-form path (an error when p is not constant)
    RK           // force the Runge–Kutta path (DOP853 with dense output)
};

enum class HeatMethod { Modal, PDE, Direct };
/// How the heat coupling is stepped with the mechanics: Gauss–Lobatto collocation of the coupled
/// system with exact kernel weights (every heat state outside the ODE), or DOP853 with the slow
/// modes as ODE states and an in-step flux model for the fast ones (heat_coupling.hpp).
enum class HeatStep { Collocation, RK };
enum class HeatTail { None, QuasiStatic, Memory };

struct SolverOptions {
    /// End of the time horizon τ_end (> 0).
    double horizon = 100.0;
    /// Which mechanics integrator to use (scene key solver.path = "auto" | "closed_form" | "rk").
    MechanicsPath path = MechanicsPath::Auto;
    /// Relative and absolute local error tolerances of the RK path (DOP853). Event times are then
    /// located on the dense output to round-off; the closed-form path ignores them.
    double rtol = 1e-10;
    double atol = 1e-12;
    /// Largest RK step.
    double h_max = 1.0;
    /// Fixed RK step size (0: adaptive). For convergence-order tests and work–precision studies:
    /// every step is accepted, events are still located on the dense output.
    double fixed_step = 0.0;
    /// Heat method and its accuracy knobs (issue 3): number of modes M, tail correction for modes
    /// beyond M, radial points of the PDE method.
    HeatMethod heat = HeatMethod::Modal;
    int modes = 60;
    HeatTail tail = HeatTail::Memory;
    int pde_points = 48;
    /// Secondary heat knobs (issue 3; heat_coupling.hpp explains each): kernel states with rate
    /// λ ≤ heat_ode_rate are RK states, faster ones are advanced exactly outside the ODE; the RK
    /// step is kept ≤ heat_stability/λ_max of the RK states; Chebyshev points per step for the
    /// flux polynomial of the exact update; probe moments of the in-step flux model of the fast
    /// states; memory-tail resolution (shortest time after a flux jump) and quadrature.
    /// The heat coupling's step (HeatStep) and the collocation step's knobs: Gauss–Lobatto nodes per
    /// step and its relative tolerance (absolute: 1e-2 of it). rtol/atol above are DOP853's.
    HeatStep heat_step = HeatStep::Collocation;
    int colloc_nodes = 8;
    /// The first collocation step after every event (and at τ = 0) is a polynomial in
    /// s = √(τ − τ_event): the flux jumps or kinks there and p, θ have terms (τ − τ_event)^{k+1/2}.
    bool colloc_sqrt_start = true;
    /// Its Gauss–Lobatto nodes (more than the other steps': in s it holds the τ-smooth part only to
    /// degree (n − 1)/2).
    int colloc_sqrt_nodes = 11;
    double colloc_rtol = 1e-6;  // Figure 3: p 1.4e-9, θ 3.2e-8, θ within 1e-3 after impacts ≤ 5.6e-7
    double heat_ode_rate = 3.0;
    double heat_stability = 3.0;
    int heat_flux_nodes = 8;
    int heat_predictor = 2;
    double tail_tmin = 1e-9;
    double tail_ratio = 2.0;
    int tail_nodes = 6;
    /// Direct method (solver.heat = "direct"): step of the uniform history grid of the O(N²)
    /// product integration of eqs. 22–23 (its accuracy knob; error ~ step², cost ~ (horizon/step)²).
    double direct_step = 0.01;
    /// Caps that end a sample as `failed` instead of hanging.
    long max_events = 2'000'000;     // events per sample
    double max_event_rate = 1e7;     // events per unit τ, averaged over windows of length 1
    long max_steps = 50'000'000;     // integrator steps per sample
    /// `tribomc run` only (issue 16 item 5, docs/result-file.md "/run/accuracy"): 0 off, else the
    /// first N design rows are solved again at this setting and at the tight reference to bound
    /// the run's own solver bias. Never read by the solver itself.
    long accuracy_pilot = 0;
    /// Rebound speed below which an impact sequence at a stop is treated as a geometric
    /// accumulation (chatter): the remaining infinitely many impacts are summed in closed form
    /// (to second order in the rebound speed) and the bush rests at the stop from the limit time.
    /// Results do not depend on it beyond round-off as long as it is small (≤ 1e-4).
    double chatter_speed = 1e-6;
    /// Thermal runaway (docs/runaway.md §4): a sample whose p passes this while rising ends there as
    /// `runaway` (status ok). NaN: 100·max h_U; inf: never. Only with heat on.
    double p_runaway = std::numeric_limits<double>::quiet_NaN();
};

struct ClassifyOptions {
    /// Length (in τ) of the settling window at the end of the horizon; 0 means 30 % of the horizon.
    double window = 0.0;
    /// Relative tolerance for successive periods (and impact velocities) to agree: `settled`.
    double rtol = 1e-3;
    /// K windows of equal width horizon/K that tile the horizon, each classified by the same
    /// rules: the motion type over time (Orbit::timeline, /samples/orbit_timeline).
    int timeline = 10;
};

/// One limit of outputs.exceed (docs/scenes.md "[outputs]"): a dimensionless number, or in a scene
/// with [physical] a quantity with a unit ("12 K", "6 MPa", "0.1 um"), which is compared with each
/// sample's value in SI (the sample's own scales).
struct ExceedLimit {
    double value = 0.0;  // dimensionless, or in the scalar's SI base unit (K, Pa, m, s) when `unit` is set
    std::string unit;    // "" for a dimensionless limit, else the unit as written ("MPa")
    std::string text;    // as written, normalised: "1.5", "12 K", "6 MPa" (the /summary/<scalar>/exceed/ group name)
    bool physical() const { return !unit.empty(); }
};

struct OutputOptions {
    /// Output grid for series: explicit times, or a uniform grid start..stop with `points` points.
    std::vector<double> times;
    double grid_start = 0.0, grid_stop = 0.0;
    int grid_points = 0;
    /// Series to record on the grid: any of "phi", "v", "p", "theta", "wear".
    std::vector<std::string> series;
    /// Store per-sample event logs in ensemble files.
    bool events = false;
    /// Exceedance limits per scalar (outputs.exceed = { theta_max = 1.5 } or { theta_max = "12 K" }).
    std::map<std::string, std::vector<ExceedLimit>> exceed;

    /// The output grid (times, or the uniform grid), sorted; empty when none is requested.
    std::vector<double> grid() const;
};

}  // namespace tribomc::solver
