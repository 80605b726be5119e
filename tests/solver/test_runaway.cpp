// Thermal runaway (issue 15; docs/runaway.md): the steady-state gain g of the thermal loop against
// the solver. A bush resting against the stop (x0 = +1, v0 = 0) has the sliding factor Ψ(0)·ω1
// exactly, so the closed forms of docs/runaway.md apply to it without averaging:
//  - g < 1: p settles at (h_U − u^w)/(1 − g) (eq. R5);
//  - g > 1: p grows like e^{στ}, σ the root of the characteristic equation (R6), and the sample
//    ends as `runaway` where p rises through solver.p_runaway;
//  - with wear the threshold moves above g = 1 (eq. R8).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "tribomc/model/thermal_gain.hpp"
#include "tribomc/solver/heat.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;
using solver::OrbitClass;

namespace {

// The Figure 3 parameters (γ1 = 0.2, Bi = 10, ω̃ = 0.1, ω1 = 2.5) resting against the stop, with
// γ1 chosen for the gain g: g = γ1·Ψ(0)·ω1/(ω̃·Bi) = 2.5·γ1.
solver::Problem resting(double g, double kw = 0.0, double horizon = 400.0) {
    solver::Problem pr;
    pr.params.gamma1 = g * pr.params.omega_t * pr.params.Bi / pr.params.omega1;
    pr.params.kw = kw;
    pr.params.x0 = 1.0;
    pr.params.v0 = 0.0;
    pr.effects.heat = true;
    pr.effects.wear = kw > 0.0;
    pr.solver.horizon = horizon;
    return pr;
}

// σ > 0 with s·Σ b_m/(σ + λ_m) − k^w·s/σ = 1 (docs/runaway.md eqs. R6, R8), the largest root, by
// bisection on a log grid; the closed sum Σ 4Bi/(μ²(Bi² + μ²)) = 1/Bi supplies the modes beyond M.
double growth_rate(const model::Params& p, double kw) {
    const std::vector<double> mu = solver::heat::robin_roots(p.Bi, 2000);
    const double s = p.omega1;  // Ψ(0)·ω1 at rest
    auto F = [&](double sigma) {
        double sum = 0.0, tail = 1.0 / p.Bi;
        for (double m : mu) {
            const double b = 4.0 * p.gamma1 * p.Bi / (p.Bi * p.Bi + m * m), lam = m * m * p.omega_t;
            sum += b / (sigma + lam);
            tail -= 4.0 * p.Bi / (m * m * (p.Bi * p.Bi + m * m));
        }
        sum += p.gamma1 * tail / p.omega_t;  // the modes beyond M, quasi-static (σ ≪ λ_M)
        return s * sum - (kw > 0.0 ? kw * s / sigma : 0.0) - 1.0;
    };
    double hi = 1e3, lo = hi;
    while (lo > 1e-9 && F(lo) < 0.0) lo *= 0.5;  // F decreases for large σ: the first sign change from above
    if (!(F(lo) >= 0.0)) return NAN;
    hi = 2.0 * lo;
    while (F(hi) > 0.0) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (lo + hi);
        (F(m) > 0.0 ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("The Figure 3 scene's thermal gain at rest is 0.5, in closed form and from the solver", "[runaway]") {
    solver::Problem fig3;  // the paper's values; Figure 3: gamma1 = 0.2
    fig3.params.gamma1 = 0.2;
    fig3.effects.heat = true;
    fig3.solver.horizon = 40.0;
    CHECK(model::thermal_gain_rest(fig3.params) == 0.5);
    const auto r = solver::solve(fig3);
    REQUIRE(r.ok());
    CHECK(r.scalars.thermal_gain_rest == 0.5);
    CHECK(r.orbit.cls != OrbitClass::runaway);
    CHECK(std::isnan(r.scalars.tau_runaway));
}

TEST_CASE("The gain of a motion closes the mean pressure: <p> = 1/(1 - thermal_gain)", "[runaway]") {
    // Averaged over many cycles, the heat equation is linear with a flux <s·p>: the mean thermal part
    // is gamma1<s·p>/(omega_t·Bi) (docs/runaway.md §3, eq. R7), so without wear <p> = 1/(1 − g).
    solver::Problem fig3;
    fig3.params.gamma1 = 0.2;
    fig3.effects.heat = true;
    fig3.solver.horizon = 400.0;
    fig3.outputs.grid_start = 0.0;
    fig3.outputs.grid_stop = 400.0;
    fig3.outputs.grid_points = 40001;
    fig3.outputs.series = {"p"};
    fig3.effects.series = true;
    const auto r = solver::solve(fig3);
    REQUIRE(r.ok());
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < r.series.tau.size(); ++i)
        if (r.series.tau[i] >= 400.0 - 0.3 * 400.0) sum += r.series.p[i], ++n;  // the classification window
    const double g = r.scalars.thermal_gain;
    CHECK(g != r.scalars.thermal_gain_rest);  // in flight the sliding factor is not Ψ(0)·ω1
    CHECK(sum / n == Approx(1.0 / (1.0 - g)).epsilon(2e-3));
}

TEST_CASE("A heated bush at rest against the stop settles at p = (h_U - u^w)/(1 - g)", "[runaway]") {
    for (double g : {0.5, 0.9}) {
        INFO("g = " << g);
        const auto r = solver::solve(resting(g, 0.0, g == 0.9 ? 3000.0 : 400.0));
        REQUIRE(r.ok());
        CHECK(r.orbit.cls == OrbitClass::rest_at_stop);
        CHECK(r.scalars.p_final == Approx(1.0 / (1.0 - g)).epsilon(1e-6));
        CHECK(r.scalars.thermal_gain == Approx(g).epsilon(1e-12));  // at rest: exactly the closed form
        CHECK(r.scalars.thermal_gain_rest == Approx(g).epsilon(1e-15));
    }
    // With slow wear p follows h_U − u^w quasi-statically (its lag ~ 1/(1 − g)λ1 is a few tau).
    const auto w = solver::solve(resting(0.5, 1e-4, 400.0));
    REQUIRE(w.ok());
    CHECK(w.scalars.wear_final > 0.1);
    CHECK(w.scalars.p_final == Approx((1.0 - w.scalars.wear_final) / (1.0 - 0.5)).epsilon(5e-3));
}

TEST_CASE("Without wear, g = 0.9 settles and g = 1.1 runs away", "[runaway]") {
    const auto settles = solver::solve(resting(0.9, 0.0, 2000.0));
    REQUIRE(settles.ok());
    CHECK(settles.orbit.cls == OrbitClass::rest_at_stop);
    CHECK(std::isnan(settles.scalars.tau_runaway));
    const auto runs = solver::solve(resting(1.1, 0.0, 2000.0));
    REQUIRE(runs.ok());  // runaway is an outcome, not a failure
    CHECK(runs.orbit.cls == OrbitClass::runaway);
    CHECK(runs.scalars.tau_runaway > 0.0);
    CHECK(runs.scalars.tau_runaway < 2000.0);
    CHECK(runs.scalars.p_final == Approx(100.0).epsilon(1e-9));  // scalars at tau_runaway: p = p_runaway
    CHECK(runs.scalars.p_max == Approx(100.0).epsilon(1e-9));
    REQUIRE_FALSE(runs.events.empty());
    CHECK(runs.events.back().kind == solver::EventKind::Runaway);
    CHECK(runs.events.back().tau == runs.scalars.tau_runaway);
    for (auto c : runs.orbit.timeline) CHECK((c == OrbitClass::rest_at_stop || c == OrbitClass::runaway));
    CHECK(runs.orbit.timeline.back() == OrbitClass::runaway);
}

TEST_CASE("The runaway rate is the growth rate of the characteristic equation", "[runaway]") {
    for (double g : {1.5, 2.0, 4.0}) {
        INFO("g = " << g);
        auto pr = resting(g);
        const double sigma = growth_rate(pr.params, 0.0);
        pr.solver.p_runaway = 1e4;  // far above the steady part 1/(1 − g): pure exponential growth
        const auto r = solver::solve(pr);
        REQUIRE(r.orbit.cls == OrbitClass::runaway);
        CHECK(r.scalars.runaway_rate == Approx(sigma).epsilon(0.02));
    }
}

TEST_CASE("tau_runaway(10 P) - tau_runaway(P) = ln 10 / runaway_rate", "[runaway]") {
    auto pr = resting(2.0);
    pr.solver.p_runaway = 100.0;
    const auto a = solver::solve(pr);
    pr.solver.p_runaway = 1000.0;
    const auto b = solver::solve(pr);
    REQUIRE(a.orbit.cls == OrbitClass::runaway);
    REQUIRE(b.orbit.cls == OrbitClass::runaway);
    CHECK(b.scalars.tau_runaway - a.scalars.tau_runaway == Approx(std::log(10.0) / b.scalars.runaway_rate).epsilon(0.05));
    CHECK(b.scalars.tau_runaway - a.scalars.tau_runaway == Approx(std::log(10.0) / a.scalars.runaway_rate).epsilon(0.05));
}

TEST_CASE("With wear the runaway threshold moves above g = 1", "[runaway]") {
    // kw = 0.01 (Figure 3's): eq. R8 puts the threshold at g = 1.45 for the resting bush.
    const model::Params p = resting(1.3, 0.01).params;
    CHECK(std::isnan(growth_rate(p, 0.01)));       // no growing solution at g = 1.3 with this wear ...
    CHECK(growth_rate(p, 0.0) > 0.0);              // ... while without wear there is one
    const auto worn = solver::solve(resting(1.3, 0.01, 2000.0));
    REQUIRE(worn.ok());
    CHECK(worn.orbit.cls != OrbitClass::runaway);
    CHECK(solver::solve(resting(1.3, 0.0, 2000.0)).orbit.cls == OrbitClass::runaway);
    CHECK(solver::solve(resting(1.7, 0.01, 2000.0)).orbit.cls == OrbitClass::runaway);
}

TEST_CASE("solver.p_runaway = inf switches the detection off, and heat off never runs away", "[runaway]") {
    auto pr = resting(1.5, 0.0, 40.0);
    pr.solver.p_runaway = INFINITY;
    const auto r = solver::solve(pr);
    REQUIRE(r.ok());
    CHECK(r.orbit.cls == OrbitClass::rest_at_stop);
    CHECK(std::isnan(r.scalars.tau_runaway));
    solver::Problem cold;  // Figure 2a: heat off
    cold.solver.horizon = 40.0;
    const auto c = solver::solve(cold);
    CHECK(c.scalars.thermal_gain_rest == 0.0);
    CHECK(c.scalars.thermal_gain == 0.0);
}
