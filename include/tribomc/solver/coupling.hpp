// Pressure, heat and wear coupled to the mechanics on the Runge–Kutta path (MODEL.md
// "Contact pressure, wear and temperature"). The mechanics integrator knows nothing of Bessel
// modes: it integrates (Δφ, v) plus the coupling's extra states z and asks the coupling for p.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tribomc/model/effects.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/solver/options.hpp"

namespace tribomc::solver {

/// One coupling per sample; not shared between threads.
class Coupling {
public:
    virtual ~Coupling() = default;

    /// Number of extra ODE states integrated by the RK path beside (Δφ, v).
    virtual int size() const = 0;
    /// Initial extra states (length size()).
    virtual void initial(double* z) const = 0;

    /// The contact expression e = h_U(τ) − u^w + 2∫θ r dr at time t, given the extra states and the
    /// sliding factor g = Ψ(v)·|ω1 − v| (heat flux per unit pressure; 0 in stick). The contact
    /// pressure is p = max(e, 0). A coupling whose thermal part depends on the current flux
    /// Q = g·p (a quasi-static tail) solves that algebraic relation exactly and returns the e
    /// that is consistent with it (so that p = e whenever e > 0).
    virtual double contact(double t, const double* z, double g) const = 0;

    /// dz/dt at time t, with the pressure p (already clamped), the sliding factor g and the sliding
    /// speed s = |ω1 − v| (Archard: du^w/dτ = k^w·s·p).
    virtual void rhs(double t, const double* z, double g, double p, double s, double* dz) const = 0;

    /// Surface temperature θ(1,t) (0 with heat off).
    virtual double theta(double t, const double* z, double g, double p) const = 0;
    /// Wear u^w (0 with wear off).
    virtual double wear(const double* z) const = 0;

    /// Called once per accepted step [t0, t1] (steps end at every event) with the heat flux
    /// on the step as a function of τ from the dense output. A coupling may keep state outside
    /// the ODE (e.g. fast modes advanced by exact exponential integration) and update it here;
    /// contact() and theta() may then use it. Default: nothing.
    virtual void accept_step(double /*t0*/, double /*t1*/, const std::function<double(double)>& /*Q*/,
                             const double* /*z1*/) {}
    /// Collocation path (solver.heat_step = "collocation", heat coupling only): every heat state
    /// lives outside the ODE and the driver collocates the coupled system on each step.
    virtual bool collocation() const { return false; }
    /// The thermal part of the contact expression at Δ after the start of the current step
    /// (0 < Δ ≤ hs) as an affine function of a flux polynomial Q̂(u) = Σ_{m≤deg} c_m·(u/hs)^{α_m}
    /// on (0, Δ), α_m = m (half = false) or m/2 (half = true: a polynomial in s = √(u/hs), the
    /// collocation's first step after an event, where p and θ have terms (τ − τ_s)^{k+1/2}):
    /// returns the part without flux (the states' free decay) and writes coef[m] with
    /// thermal = free + Σ_m coef[m]·c_m (coef may be null: the free part only; coef depends on Δ,
    /// hs and the basis alone, the free part on the state). The full contact expression is
    /// h_U(τ) − u^w + thermal.
    virtual double thermal_affine(double /*delta*/, double /*hs*/, int deg, double* coef, bool /*half*/ = false) const {
        if (coef)
            for (int m = 0; m <= deg; ++m) coef[m] = 0.0;
        return 0.0;
    }
    /// The collocation path's flux on the step from the current step start: Q̂(u) = Σ_{m≤deg}
    /// c_m·(u/h)^{α_m} (α_m as in thermal_affine). contact() and theta() within (t0, t0 + h] then
    /// answer for it, and the next accept_step(t0, t0 + h, …) advances the heat states with it.
    /// nodes (n offsets from t0): the step's collocation nodes, where contact() and theta() come from
    /// the same kernel sums as thermal_affine (the collocation's own values); elsewhere they are
    /// summed over the modes directly. Default: nothing.
    virtual void set_step_flux(double /*h*/, int /*deg*/, const double* /*c*/, bool /*half*/ = false,
                               const double* /*nodes*/ = nullptr, int /*n*/ = 0) {}
    /// Largest stable/accurate step the coupling allows (e.g. 3/λ of the fastest ODE mode), or +inf.
    virtual double max_step() const;
    /// Step-size ladder: if n > 0 the RK path rounds its proposed step down to a power 2^(k/n)
    /// (a coupling that caches work per stage offset, like the heat coupling's kernel sums, then
    /// meets the same offsets again). 0: steps as the error control proposes them.
    virtual double step_ladder() const { return 0.0; }
    /// Kinks of the coupling's inputs in time (load-table breakpoints): the RK path stops there.
    virtual std::vector<double> breakpoints() const { return {}; }
    /// Heat modes in use (for work counters).
    virtual int modes() const { return 0; }
    /// Extra work done by the coupling (e.g. exponential mode updates), added to rhs_evals.
    virtual long work() const { return 0; }
};

/// The coupling the effects call for: load history only (no extra state), + wear (u^w),
/// + heat (modal, PDE or direct, options.heat). Throws ConfigError for invalid heat options;
/// never for a sample.
std::unique_ptr<Coupling> make_coupling(const model::Params& p, const model::Effects& e,
                                        const SolverOptions& o);

/// The heat-aware coupling (heat on, wear on or off); implemented by the heat module.
std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e,
                                             const SolverOptions& o);

}  // namespace tribomc::solver
