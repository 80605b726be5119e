// The third heat method (issue 3 item 2): direct product integration of the Volterra form,
// paper eqs. 22–23,
//     p_th(τ) = (2γ1/ω̃)∫₀^τ Ġ_p(τ − ξ) Q(ξ) dξ,     θ(1,τ) = (γ1/ω̃)∫₀^τ Ġ_θ(1, τ − ξ) Q(ξ) dξ,
// with an O(N²) history sum over a uniform grid ξ_k = kΔ (Δ = solver.direct_step, its accuracy
// knob). It is the baseline of the accuracy–cost study (docs/work-precision.md), close to what the
// paper describes; the modal and PDE methods are the production ones.
//
// Product integration: Q is piecewise linear between grid nodes, so each interval contributes
// exactly  G(τ−a)Q_a − G(τ−b)Q_b + (Q_b − Q_a)/Δ·(H(τ−a) − H(τ−b))  with the step responses G of
// eq. 24 and their integrals H = ∫G: the weakly singular Ġ_θ ~ τ^(−1/2) is never evaluated, only G
// and H, which are continuous. Jumps of Q (impacts) are kept out of the piecewise-linear part:
// Q = Q_c + Σ_e J_e·1(ξ ≥ τ_e), and each jump contributes J_e·G(τ − τ_e) exactly.
// The kernels: for ω̃τ below a switch time the short-time series of eq. 26 carried to ~20 terms
// (the large-s expansion of the Laplace transform I0(k)/(s(k·I1(k) + Bi·I0(k))), k = √(s/ω̃),
// inverted term by term), above it the modal sums of eq. 24, anchored at the switch time so that
// no closed sum of the slowly converging series is needed. Ġ_p = ω̃(1 − Bi·G_θ) (heat balance of
// the cylinder) gives G_p and H_p from G_θ's integrals.
// Cost per grid cell: the far history (all but the last `near` intervals) is summed once per cell,
// at `interp` offsets inside the cell (tables of G, H at jΔ + offset), and interpolated in the
// offset; the near intervals, the current partial interval and the jumps are summed exactly at each
// evaluation. The current partial interval takes Q linear up to the current flux Q(τ), so the
// result is affine in Q(τ) and the coupled p = P0/(1 − T·g) is solved exactly (as in
// heat_coupling.cpp).
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "tribomc/model/effects.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/solver/coupling.hpp"
#include "tribomc/solver/heat.hpp"
#include "tribomc/solver/options.hpp"

namespace tribomc::solver::heat {

/// G_p, ∫₀^τ G_p, G_θ(1,·), ∫₀^τ G_θ(1,·) at one τ (eq. 24).
struct StepResponses {
    double Gp = 0.0, Hp = 0.0, Gt = 0.0, Ht = 0.0;
};

/// Step responses of eq. 24 and their integrals at any τ ≥ 0, to ~1e-14 relative for
/// Bi ≤ ~500 (above that the roots needed for the switch time are capped at 20 000 and the
/// short-time series is used beyond its best range; accuracy degrades gracefully).
class StepResponseFunctions {
public:
    explicit StepResponseFunctions(const HeatParams& hp);
    StepResponses operator()(double tau) const;
    /// The short-time series (valid for small ω̃τ) and the modal form (τ ≥ switch_time()).
    StepResponses series(double tau) const;
    StepResponses modal(double tau) const;
    double switch_time() const { return tsw_; }
    int roots() const { return static_cast<int>(mu_.size()); }
    /// Exponentials evaluated so far (work counter).
    long evaluations() const { return evals_; }

private:
    HeatParams hp_;
    std::vector<double> e_;  // series coefficients of E(u) = 1/D(u) (see the .cpp)
    std::vector<double> mu_, lam_, ct_, cp_;
    double tsw_ = 0.0;
    StepResponses at_sw_;
    double sh_t_ = 0.0, sh_p_ = 0.0;  // Σ c/λ·e^{−λ τsw} (θ and p)
    mutable long evals_ = 0;
};

struct DirectOptions {
    double step = 0.01;  // Δ, the history grid step (> 0)
    int near = 3;        // intervals summed exactly at every evaluation (≥ 1)
    int interp = 6;      // Chebyshev–Lobatto offsets per cell for the far history (≥ 2)
};

/// p_th and θ(1,·) at one time as affine functions of the current flux Q(τ).
struct Affine {
    double P = 0.0, Tp = 0.0;  // p_th = P + Tp·Q(τ)
    double Th = 0.0, Tt = 0.0; // θ(1,τ) = Th + Tt·Q(τ)
};

/// The history and its sums. Driven like the RK path drives a coupling: begin(t0, Q0) with the
/// flux at a step's start (right limit), eval(t) for t in the step (or in the step just accepted),
/// accept(t0, t1, Q) with the flux on the accepted step. Steps should not straddle grid nodes
/// (the coupling asks the RK path to stop at every kΔ); a node inside a step is still recorded.
class DirectHistory {
public:
    DirectHistory(const HeatParams& hp, const DirectOptions& o);
    Affine eval(double t) const;
    void begin(double t0, double Q0);
    void accept(double t0, double t1, const std::function<double(double)>& Q);
    /// Start of the step under way (end of the last accepted one).
    double step_start() const { return t_start_; }
    double step() const { return dt_; }
    int roots() const { return kf_.roots(); }
    /// History-sum terms and kernel evaluations so far (the O(N²) work).
    long work() const { return terms_ + kf_.evaluations(); }
    int nodes() const { return static_cast<int>(qc_.size()); }
    int jumps() const { return static_cast<int>(jt_.size()); }

private:
    struct Far {
        int cell = -1;
        std::vector<double> p, t;  // far sums at the interpolation offsets
    };
    void ensure_tables(int jmax);
    void far_sums(int c, Far& f) const;
    double jump_sum(double t) const;

    HeatParams hp_;
    DirectOptions o_;
    double dt_;
    StepResponseFunctions kf_;
    std::vector<double> sig_, bw_;                            // offsets (fractions of Δ), barycentric weights
    std::vector<std::vector<StepResponses>> tab_;             // tab_[i][j] = responses at jΔ + σ_iΔ
    std::vector<double> qc_;                                  // continuous part Q_c at the nodes
    std::vector<double> jt_, jv_;                             // jumps: times and sizes
    double t_start_ = 0.0, q_end_ = 0.0, q0_ = 0.0;
    bool pending_ = false;
    Far cur_, prev_;
    mutable long terms_ = 0;
};

/// The direct method with a prescribed flux (steps at the grid nodes and the flux breaks),
/// p_th and θ(1,·) at `times` (ascending); as kernel_solve() in heat.hpp.
HeatSeries direct_solve(const HeatParams& hp, const PrescribedFlux& f, const std::vector<double>& times,
                        const DirectOptions& o);

}  // namespace tribomc::solver::heat

namespace tribomc::solver {

/// The direct-method heat coupling (solver.heat = "direct", step o.direct_step). Throws
/// ConfigError for solver.direct_step out of range.
std::unique_ptr<Coupling> make_direct_coupling(const model::Params& p, const model::Effects& e,
                                               const SolverOptions& o);

}  // namespace tribomc::solver
