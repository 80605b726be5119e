// The paper's Figure 3 through solver::solve (issue 3 items 4, 7, 8): the qualitative results, the
// agreement of the two heat methods at default settings, values pinned against a tight reference,
// and "only the effects the scene calls for".
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "test_heat_cases.hpp"
#include "tribomc/solver/coupling.hpp"

using namespace tribomc;
using namespace heat_cases;

TEST_CASE("fig3: with heat p rises above h_U and the periodic motion of figure 2a is gone", "[heat][fig3]") {
    solver::Problem cold = fig3();
    cold.params.gamma1 = 0.0;
    cold.effects.heat = false;
    const auto rc = solver::solve(cold);
    const auto rh = solver::solve(fig3());
    REQUIRE(rc.ok());
    REQUIRE(rh.ok());
    CHECK(rc.work.modes == 0);
    for (std::size_t i = 0; i < rc.series.p.size(); ++i) CHECK(rc.series.p[i] == 1.0);
    // Heat: p > h_U = 1 for every τ > 0, and it roughly doubles (steady p = 1/(1 − γ1·ḡ/(ω̃·Bi))).
    for (std::size_t i = 1; i < rh.series.p.size(); ++i) REQUIRE(rh.series.p[i] > 1.0);
    CHECK(rh.scalars.p_max > 1.9);
    CHECK(rh.scalars.theta_max > 1.3);
    // Periodicity: without heat the inter-impact intervals settle (Figure 2a: one impact per
    // period at +1, intervals agreeing to < 1 %); with heat they keep shrinking as p grows.
    const auto ic = impact_times(rc), ih = impact_times(rh);
    REQUIRE(ic.size() >= 8);
    REQUIRE(ih.size() >= 8);
    std::vector<double> dc, dh;
    for (std::size_t i = 1; i < ic.size(); ++i) dc.push_back(ic[i] - ic[i - 1]);
    for (std::size_t i = 1; i < ih.size(); ++i) dh.push_back(ih[i] - ih[i - 1]);
    for (std::size_t i = 2; i < dc.size(); ++i) CHECK(std::fabs(dc[i] - dc[i - 1]) < 1e-2 * dc[i]);
    for (std::size_t i = 1; i < dh.size(); ++i) CHECK(dh[i] < dh[i - 1]);
    CHECK(dh.front() / dh.back() > 1.5);
    // The motion type stays one-impact motion (MODEL.md "Orbit classes — revised"); it has not
    // settled, and its cycle shortens (a negative drift).
    CHECK(rh.orbit.cls == solver::OrbitClass::P1_slip);
    CHECK(!rh.orbit.settled);
    CHECK(rh.orbit.cycle_drift < -1e-3);
}

TEST_CASE("fig3: wear lowers p and theta from the first impacts on", "[heat][fig3]") {
    const auto r0 = solver::solve(fig3(0.0));
    const auto r1 = solver::solve(fig3(0.01));
    REQUIRE(r0.ok());
    REQUIRE(r1.ok());
    CHECK(invariants(r1).empty());
    // p is lower at every τ > 0 (u^w > 0 from the start); θ(1,·) over each flight between impacts
    // (the k-th flight of each run: wear slows the motion, so the impacts drift apart in time):
    // its maximum and the mean pressure are lower with wear, from the first flight on.
    for (std::size_t i = 1; i < r0.series.p.size(); ++i) REQUIRE(r1.series.p[i] < r0.series.p[i]);
    auto a = impact_times(r0), b = impact_times(r1);
    a.insert(a.begin(), 0.0);
    b.insert(b.begin(), 0.0);
    a.push_back(40.0);
    b.push_back(40.0);
    const auto& t = r0.series.tau;
    auto cycle = [&](const solver::SampleResult& r, double t0, double t1, double& thmax, double& pmean) {
        thmax = 0.0;
        pmean = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < t.size(); ++i)
            if (t[i] >= t0 && t[i] < t1) {
                thmax = std::max(thmax, r.series.theta[i]);
                pmean += r.series.p[i];
                ++n;
            }
        pmean /= std::max(n, 1);
    };
    const std::size_t n = std::min(a.size(), b.size()) - 1;
    REQUIRE(n >= 10);
    for (std::size_t k = 0; k < n; ++k) {
        double th0, p0, th1, p1;
        cycle(r0, a[k], a[k + 1], th0, p0);
        cycle(r1, b[k], b[k + 1], th1, p1);
        INFO("flight " << k);
        CHECK(th1 < th0);
        CHECK(p1 < p0);
    }
    // u^w(40) ≈ 0.876: wear eats most of the unit interference, so p(40) ≈ 0.27.
    CHECK(r1.scalars.wear_final == Approx(0.8763908253).margin(1e-7));
    CHECK(r0.scalars.wear_final == 0.0);
}

TEST_CASE("fig3: modal and PDE methods agree to 1e-6 in p and theta(1,.) at default settings", "[heat][fig3]") {
    for (double kw : {0.0, 0.01}) {
        const auto m = solver::solve(fig3(kw, solver::HeatMethod::Modal));
        const auto p = solver::solve(fig3(kw, solver::HeatMethod::PDE));
        REQUIRE(m.ok());
        REQUIRE(p.ok());
        INFO("kw = " << kw << ": p " << norm(m.series.p, p.series.p) << ", theta " << norm(m.series.theta, p.series.theta)
                     << ", steps " << m.work.steps << " / " << p.work.steps);
        CHECK(norm(m.series.p, p.series.p) < 1e-6);
        CHECK(norm(m.series.theta, p.series.theta) < 1e-6);
        CHECK(norm(m.series.wear, p.series.wear) < 1e-6);
        REQUIRE(m.events.size() == p.events.size());
        for (std::size_t i = 0; i < m.events.size(); ++i) CHECK(m.events[i].tau == Approx(p.events[i].tau).margin(1e-7));
        CHECK(m.work.modes == 60);
        CHECK(p.work.modes == 48);
        // No cascade of rejected steps after each impact (was ~10 per impact: 213 for 19; now
        // the first step after an event starts from the last event's accepted size). The step
        // count itself is a cost, not a correctness property: bench/bench_heat.cpp reports it
        // (counter `steps` of BM_Fig3_Modal and BM_Fig3_Modal_Wear; issue 3's target was
        // hundreds, not the 4885 + 1024 rejected of then), where a slowdown is measured.
        CHECK(m.work.rejected_steps <= 3 * m.work.events);
    }
}

TEST_CASE("fig3: p, theta(1,.) and u^w at tau = 1, 5, 10, 20, 40 match a tight reference", "[heat][fig3]") {
    // Reference: modal method, 200 modes, memory tail, rtol 1e-13, steps <= 0.003 (confirmed by the
    // PDE method with 96 points at the same settings to 2e-8 in p and 6e-10 in theta).
    struct Row {
        double tau, p, theta, wear;
    };
    const Row no_wear[] = {{1, 1.2029745457, 0.3106966093, 0},
                           {5, 1.7164488134, 1.1712516081, 0},
                           {10, 1.9628418699, 1.3471082956, 0},
                           {20, 1.9191504536, 0.6407456474, 0},
                           {40, 1.9746359325, 0.7903385253, 0}};
    const Row wear[] = {{1, 1.1794330639, 0.3075115793, 0.0217297984},
                        {5, 1.4115906761, 0.9084487992, 0.1468997459},
                        {10, 1.3054839722, 0.4459357239, 0.3426105723},
                        {20, 0.7811191632, 0.2550281004, 0.6163023242},
                        {40, 0.2663803075, 0.1627731706, 0.8763908253}};
    for (auto method : {solver::HeatMethod::Modal, solver::HeatMethod::PDE})
        for (double kw : {0.0, 0.01}) {
            auto pr = fig3(kw, method);
            pr.outputs.grid_points = 0;
            pr.outputs.times = {1, 5, 10, 20, 40};
            const auto r = solver::solve(pr);
            REQUIRE(r.ok());
            const Row* rows = kw > 0 ? wear : no_wear;
            for (int i = 0; i < 5; ++i) {
                INFO("method " << (method == solver::HeatMethod::PDE ? "pde" : "modal") << ", kw = " << kw << ", tau = " << rows[i].tau);
                CHECK(r.series.p[static_cast<std::size_t>(i)] == Approx(rows[i].p).margin(1e-7));
                CHECK(r.series.theta[static_cast<std::size_t>(i)] == Approx(rows[i].theta).margin(1e-7));
                CHECK(r.series.wear[static_cast<std::size_t>(i)] == Approx(rows[i].wear).margin(1e-9));
            }
        }
}

TEST_CASE("fig3: only the effects the scene calls for (no roots or modal state with heat off, no wear state with wear off)", "[heat][fig3]") {
    model::Params p;
    model::Effects e;
    solver::SolverOptions o;
    CHECK(solver::make_coupling(p, e, o)->size() == 0);
    CHECK(solver::make_coupling(p, e, o)->modes() == 0);
    e.wear = true;
    CHECK(solver::make_coupling(p, e, o)->size() == 1);
    e.heat = true;
    const int with_wear = solver::make_coupling(p, e, o)->size();
    e.wear = false;
    CHECK(solver::make_coupling(p, e, o)->size() == with_wear - 1);
    CHECK(solver::make_coupling(p, e, o)->modes() == 60);
    // Heat off: a solved sample reports no modes.
    auto pr = fig3();
    pr.params.gamma1 = 0.0;
    pr.effects.heat = false;
    CHECK(solver::solve(pr).work.modes == 0);
}

TEST_CASE("fig3: heat on with gamma1 = 0 gives the events of the mechanics path", "[heat][fig3]") {
    // γ1 = 0 with heat on runs the thermal solver with zero heating. Its states only change the
    // RK's step-size selection (they enter the error norm), so events agree with the heat-off RK
    // path to the integration tolerance, and with the exact closed form to the same.
    auto on = fig3();
    on.params.gamma1 = 0.0;
    auto off = on;
    off.effects.heat = false;
    off.solver.path = solver::MechanicsPath::RK;
    auto cf = on;
    cf.effects.heat = false;
    const auto ron = solver::solve(on), roff = solver::solve(off), rcf = solver::solve(cf);
    REQUIRE(ron.ok());
    REQUIRE(roff.ok());
    REQUIRE(rcf.ok());
    CHECK(roff.work.modes == 0);
    CHECK(ron.work.modes == 60);
    REQUIRE(ron.events.size() == roff.events.size());
    REQUIRE(ron.events.size() == rcf.events.size());
    for (std::size_t i = 0; i < ron.events.size(); ++i) {
        CHECK(ron.events[i].kind == roff.events[i].kind);
        CHECK(ron.events[i].tau == Approx(roff.events[i].tau).margin(1e-9));
        CHECK(ron.events[i].tau == Approx(rcf.events[i].tau).margin(1e-9));
    }
    for (std::size_t i = 0; i < ron.series.p.size(); ++i) {
        CHECK(ron.series.p[i] == Approx(1.0).margin(1e-15));
        CHECK(ron.series.theta[i] == 0.0);
    }
}
