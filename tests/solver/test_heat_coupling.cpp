// The heat couplings driven by a prescribed sliding history (no mechanics): a small fixed-step
// Runge–Kutta (GSL's rk8pd, 8th order) integrates the coupling's ODE states the way the RK path
// does — steps aligned to the jumps of the sliding factor g, contact() solving p, accept_step()
// fed with the step's flux as a function of τ (dense output emulated by re-stepping from t0).
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "tribomc/model/effects.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/solver/coupling.hpp"
#include "tribomc/solver/heat_coupling.hpp"

using namespace tribomc;
using namespace tribomc::solver;

namespace {

// g on segments [breaks[i], breaks[i+1]); each segment's formula is smooth (extended past its end).
struct Sliding {
    std::vector<double> breaks;                     // first = 0
    std::vector<std::function<double(double)>> g;   // one per segment
    int seg(double t) const {
        int k = 0;
        while (k + 1 < static_cast<int>(breaks.size()) && breaks[static_cast<std::size_t>(k + 1)] <= t) ++k;
        return k;
    }
};

struct Trace {
    std::vector<double> tau, p, theta, wear;
    long steps = 0;
};

struct OdeCtx {
    Coupling* c;
    const std::function<double(double)>* g;
};

int ode_f(double t, const double y[], double dy[], void* params) {
    auto* ctx = static_cast<OdeCtx*>(params);
    const double g = (*ctx->g)(t);
    const double p = std::max(0.0, ctx->c->contact(t, y, g));
    ctx->c->rhs(t, y, g, p, g, dy);  // sliding speed s = g (Ψ ≡ 1 here): only wear uses it
    return GSL_SUCCESS;
}

// theta_after_accept: evaluate outputs after accept_step (exact θ) or before (as the RK path does now).
Trace drive(Coupling& c, const Sliding& sl, const std::vector<double>& out, double T, double hmax,
            bool theta_after_accept) {
    const int n = c.size();
    std::vector<double> y(static_cast<std::size_t>(std::max(n, 1)), 0.0), y1 = y, yt = y, err = y;
    c.initial(y.data());
    Trace tr;
    const double h_lim = std::min(hmax, c.max_step());
    std::size_t io = 0;
    auto output = [&](double t, const std::vector<double>& yy, const std::function<double(double)>& g) {
        const double gg = g(t);
        const double p = std::max(0.0, c.contact(t, yy.data(), gg));
        tr.tau.push_back(t);
        tr.p.push_back(p);
        tr.theta.push_back(c.theta(t, yy.data(), gg, p));
        tr.wear.push_back(c.wear(yy.data()));
    };
    gsl_odeiv2_step* st = n > 0 ? gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, static_cast<std::size_t>(n)) : nullptr;
    double t = 0.0;
    while (t < T) {
        const int k = sl.seg(t);
        const std::function<double(double)>& g = sl.g[static_cast<std::size_t>(k)];
        OdeCtx ctx{&c, &g};
        gsl_odeiv2_system sys{&ode_f, nullptr, static_cast<std::size_t>(n), &ctx};
        const double tseg = k + 1 < static_cast<int>(sl.breaks.size()) ? sl.breaks[static_cast<std::size_t>(k + 1)] : T;
        const double tend = std::min(tseg, T);
        // Step start: the RK evaluates f at (t, y) with this segment's g (post-event flux).
        if (n > 0) {
            std::vector<double> d(static_cast<std::size_t>(n));
            ode_f(t, y.data(), d.data(), &ctx);
        } else {
            c.contact(t, y.data(), g(t));
        }
        const long m = std::max(1L, static_cast<long>(std::ceil((tend - t) / h_lim - 1e-9)));
        const double h = (tend - t) / static_cast<double>(m);
        for (long s = 0; s < m; ++s) {
            const double t0 = t + s * h, t1 = (s + 1 == m) ? tend : t0 + h;
            auto state_at = [&](double tau, std::vector<double>& out_y) {
                out_y = y;
                if (n > 0 && tau > t0) {
                    gsl_odeiv2_step_reset(st);
                    gsl_odeiv2_step_apply(st, t0, tau - t0, out_y.data(), err.data(), nullptr, nullptr, &sys);
                }
            };
            state_at(t1, y1);
            auto Q = [&](double tau) {
                state_at(tau, yt);
                const double gg = g(tau);
                return gg * std::max(0.0, c.contact(tau, yt.data(), gg));
            };
            if (!theta_after_accept)
                while (io < out.size() && out[io] <= t1) {
                    state_at(out[io], yt);
                    output(out[io], yt, g);
                    ++io;
                }
            c.accept_step(t0, t1, Q, y1.data());
            if (theta_after_accept)
                while (io < out.size() && out[io] <= t1) {
                    state_at(out[io], yt);
                    output(out[io], yt, g);
                    ++io;
                }
            y = y1;
            ++tr.steps;
        }
        t = tend;
    }
    if (st) gsl_odeiv2_step_free(st);
    return tr;
}

// A Figure 3-like flux history: rest (v = 0, g = Ψ(0)·ω1), smooth slip, stick (g = 0), slip again.
Sliding fig3_like() {
    Sliding s;
    s.breaks = {0.0, 1.0, 1.7, 2.2};
    s.g = {[](double) { return 2.5; }, [](double t) { return 2.5 * (1.0 + 0.3 * std::sin(5.0 * t)); },
           [](double) { return 0.0; }, [](double t) { return 1.5 + 0.5 * std::cos(3.0 * t); }};
    return s;
}

model::Params heat_params() {
    model::Params p;
    p.gamma1 = 0.2;
    p.Bi = 10.0;
    p.omega_t = 0.1;
    return p;
}

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-3); }

std::vector<double> out_times() {
    std::vector<double> o;
    for (int i = 1; i <= 20; ++i) o.push_back(0.25 * i);
    o.push_back(1.0 + 1e-3);
    o.push_back(2.2 + 1e-3);
    std::sort(o.begin(), o.end());
    return o;
}

}  // namespace

TEST_CASE("heat coupling: modal and PDE agree to 1e-6 under a jumping flux", "[heat]") {
    const auto p = heat_params();
    model::Effects e;
    e.heat = true;
    SolverOptions o;
    o.heat_step = HeatStep::RK;  // this file drives the RK step's coupling (the collocation step: test_colloc.cpp)
    const auto sl = fig3_like();
    const auto times = out_times();
    auto modal = make_heat_coupling(p, e, o);
    o.heat = HeatMethod::PDE;
    auto pde = make_heat_coupling(p, e, o);
    const Trace a = drive(*modal, sl, times, 5.0, 0.05, false);
    const Trace b = drive(*pde, sl, times, 5.0, 0.05, false);
    double ep = 0, et = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
        ep = std::max(ep, rel(a.p[i], b.p[i]));
        et = std::max(et, rel(a.theta[i], b.theta[i]));
        CHECK(a.p[i] > 1.0);  // heat raises p above h_U
        CHECK(a.theta[i] >= 0.0);
    }
    INFO("p error " << ep << ", theta error " << et);
    CHECK(ep < 1e-6);
    CHECK(et < 1e-6);
    CHECK(modal->modes() == 60);
    CHECK(pde->modes() == 48);
}

TEST_CASE("heat coupling: the in-step treatment of fast modes matches an all-ODE reference", "[heat]") {
    const auto p = heat_params();
    model::Effects e;
    e.heat = true;
    SolverOptions o;
    o.heat_step = HeatStep::RK;  // this file drives the RK step's coupling (the collocation step: test_colloc.cpp)
    const auto sl = fig3_like();
    const auto times = out_times();
    HeatCouplingKnobs ref_k;
    ref_k.ode_rate = 1e5;     // every Bessel mode an RK state: no fast states at all
    ref_k.stability = 0.4;    // λh ≤ 0.4: the explicit RK8 resolves even the stiffest transient
    o.tail = HeatTail::QuasiStatic;  // same tail in both, so only the fast-mode treatment differs
    auto ref = make_heat_coupling(p, e, o, ref_k);
    const Trace r = drive(*ref, sl, times, 3.0, 0.01, true);
    // Outputs after accept_step use the step's flux polynomial (exact); before it, the in-step
    // linear-flux approximation, good for p but only to ~1e-5 for θ (θ weighs the fast modes ~2γ1).
    for (bool after : {false, true}) {
        auto def = make_heat_coupling(p, e, o);  // a coupling holds one sample's state: fresh per run
        const Trace a = drive(*def, sl, times, 3.0, 0.01, after);
        double ep = 0, et = 0;
        for (std::size_t i = 0; i < r.tau.size(); ++i) {
            ep = std::max(ep, rel(a.p[i], r.p[i]));
            et = std::max(et, rel(a.theta[i], r.theta[i]));
        }
        INFO("outputs after accept_step: " << after << "; p error " << ep << ", theta error " << et
                                          << ", steps " << a.steps << " vs " << r.steps);
        CHECK(ep < (after ? 5e-9 : 1e-7));
        CHECK(et < (after ? 3e-8 : 2e-5));
        CHECK(a.steps * 20 < r.steps);
    }
}

TEST_CASE("heat coupling: steady flux gives the exact steady pressure p = h_U/(1 - g*gamma1/(omega_t*Bi))", "[heat]") {
    // Constant g: p_th → γ1·g·p/(ω̃Bi) (steady state of the kernel), so p = 1/(1 − γ1·g/(ω̃·Bi)).
    auto p = heat_params();
    p.omega_t = 1.0;  // faster thermal time scale: steady by τ ≈ 30
    model::Effects e;
    e.heat = true;
    SolverOptions o;
    o.heat_step = HeatStep::RK;  // this file drives the RK step's coupling (the collocation step: test_colloc.cpp)
    Sliding sl;
    sl.breaks = {0.0};
    sl.g = {[](double) { return 2.5; }};
    auto c = make_heat_coupling(p, e, o);
    const Trace a = drive(*c, sl, {40.0}, 40.0, 0.2, true);
    const double ps = 1.0 / (1.0 - 0.2 * 2.5 / (1.0 * 10.0));
    CHECK(a.p[0] == Approx(ps).epsilon(1e-9));
    CHECK(a.theta[0] == Approx(0.2 * 2.5 * ps / 10.0).epsilon(1e-9));
}

TEST_CASE("heat coupling: wear lowers p and theta and is non-decreasing", "[heat]") {
    auto p = heat_params();
    model::Effects e;
    e.heat = true;
    SolverOptions o;
    o.heat_step = HeatStep::RK;  // this file drives the RK step's coupling (the collocation step: test_colloc.cpp)
    const auto sl = fig3_like();
    const auto times = out_times();
    auto c0 = make_heat_coupling(p, e, o);
    p.kw = 0.01;
    e.wear = true;
    auto c1 = make_heat_coupling(p, e, o);
    CHECK(c1->size() == c0->size() + 1);
    const Trace a = drive(*c0, sl, times, 5.0, 0.05, false);
    const Trace b = drive(*c1, sl, times, 5.0, 0.05, false);
    for (std::size_t i = 0; i < times.size(); ++i) {
        CHECK(b.p[i] < a.p[i]);
        CHECK(b.theta[i] < a.theta[i]);
        if (i) CHECK(b.wear[i] >= b.wear[i - 1]);
        CHECK(a.wear[i] == 0.0);
    }
    // u^w(τ) = ∫ kw·s·p: with p ≈ 1 + O(0.1) on [0, 1] and s = 2.5, u^w(1) ≈ 0.025·(1 + small).
    CHECK(b.wear[3] > 0.025);
    CHECK(b.wear[3] < 0.03);
}

TEST_CASE("heat coupling: options out of range are ConfigErrors naming the key", "[heat]") {
    const auto p = heat_params();
    model::Effects e;
    e.heat = true;
    SolverOptions o;
    o.heat_step = HeatStep::RK;  // this file drives the RK step's coupling (the collocation step: test_colloc.cpp)
    o.modes = 0;
    CHECK_THROWS_WITH(make_heat_coupling(p, e, o), Catch::Contains("solver.modes"));
    o = SolverOptions{};
    o.heat = HeatMethod::PDE;
    o.pde_points = 2;
    CHECK_THROWS_WITH(make_heat_coupling(p, e, o), Catch::Contains("solver.pde_points"));
    o = SolverOptions{};
    HeatCouplingKnobs k;
    k.flux_nodes = 1;
    CHECK_THROWS_WITH(make_heat_coupling(p, e, o, k), Catch::Contains("solver.heat_flux_nodes"));
    k = HeatCouplingKnobs{};
    k.predictor = 5;
    CHECK_THROWS_WITH(make_heat_coupling(p, e, o, k), Catch::Contains("solver.heat_predictor"));
    k = HeatCouplingKnobs{};
    k.stability = 7.0;
    CHECK_THROWS_WITH(make_heat_coupling(p, e, o, k), Catch::Contains("solver.heat_stability"));
    // The scene's knobs reach the coupling: SolverOptions carries them.
    o.heat_predictor = -1;
    CHECK_THROWS_WITH(make_heat_coupling(p, e, o), Catch::Contains("solver.heat_predictor"));
}
