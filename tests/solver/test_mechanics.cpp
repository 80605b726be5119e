// Mechanics solver (issue 2): closed-form and Runge–Kutta paths, events, stick, chatter, classes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tribomc/model/estimate.hpp"
#include "tribomc/model/friction.hpp"
#include "tribomc/solver/classify.hpp"
#include "tribomc/solver/closed_form.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;
using solver::EventKind;
using solver::MechanicsPath;
using solver::OrbitClass;

namespace {

solver::Problem fig2a(double horizon = 100.0) {
    solver::Problem pr;  // defaults are the paper's Figure 2a values
    pr.solver.horizon = horizon;
    return pr;
}

solver::Problem rk(solver::Problem pr, double rtol = 1e-12) {
    pr.solver.path = MechanicsPath::RK;
    pr.solver.rtol = rtol;
    pr.solver.atol = rtol * 1e-2;
    return pr;
}

std::vector<double> times_of(const solver::SampleResult& r, EventKind k, int stop = 0) {
    std::vector<double> t;
    for (const auto& e : r.events)
        if (e.kind == k && (stop == 0 || e.stop == stop)) t.push_back(e.tau);
    return t;
}

int count_of(const solver::SampleResult& r, EventKind k) {
    return static_cast<int>(std::count_if(r.events.begin(), r.events.end(), [&](const auto& e) { return e.kind == k; }));
}

// Invariants on every test trajectory: |φ| ≤ 1 within round-off, event times non-decreasing
// (an impact may coincide with the end of a stick phase), no NaN.
void check_invariants(const solver::SampleResult& r) {
    for (std::size_t i = 1; i < r.events.size(); ++i) REQUIRE(r.events[i].tau >= r.events[i - 1].tau);
    for (std::size_t i = 2; i < r.events.size(); ++i)  // never three events at one instant
        REQUIRE(r.events[i].tau > r.events[i - 2].tau);
    for (double phi : r.series.phi) {
        REQUIRE(std::isfinite(phi));
        REQUIRE(std::fabs(phi) <= 1.0 + 1e-12);
    }
    for (double v : r.series.v) REQUIRE(std::isfinite(v));
    for (int i = 0; i < solver::kScalarCount; ++i) {
        const std::string n = solver::scalar_names()[static_cast<std::size_t>(i)];
        // NaN by definition where there is no symbol period, too few cycles, or no such event
        if (n == "period" || n == "cycle_drift" || n.rfind("tau_", 0) == 0 || n == "runaway_rate") continue;
        REQUIRE(std::isfinite(solver::get_scalar(r.scalars, i)));
    }
}

solver::Problem with_grid(solver::Problem pr, int points) {
    pr.outputs.grid_start = 0.0;
    pr.outputs.grid_stop = pr.solver.horizon;
    pr.outputs.grid_points = points;
    pr.outputs.series = {"phi", "v", "p"};
    return pr;
}

}  // namespace

TEST_CASE("Estimate for x = -1 gives the paper's k and both period formulas", "[estimate]") {
    model::Params p;
    const auto e = model::estimate_one_impact(-1.0, p);
    CHECK(e.k == Approx(0.986667).margin(1e-6));
    CHECK(e.T_printed == Approx(3.986667).margin(1e-6));
    CHECK(e.T_first_order == Approx(3.973333).margin(1e-6));
    // MODEL.md's table of the exact ε = 0 period
    const double xs[] = {-1.0, -0.5, 0.0, 0.5};
    const double exact[] = {3.973649, 3.455499, 2.833163, 2.011771};
    const double first[] = {3.973333, 3.455441, 2.833141, 2.011667};
    const double printed[] = {3.986667, 3.455441, 2.823713, 1.998333};
    for (int i = 0; i < 4; ++i) {
        const auto ei = model::estimate_one_impact(xs[i], p);
        CHECK(ei.T_exact_eps0 == Approx(exact[i]).margin(1e-6));
        CHECK(ei.T_first_order == Approx(first[i]).margin(1e-6));
        CHECK(ei.T_printed == Approx(printed[i]).margin(1e-6));
    }
    CHECK_THROWS_WITH(model::estimate_one_impact(1.5, p), Catch::Contains("x = 1.5"));
    CHECK_THROWS_WITH(model::estimate_one_impact(1.0, p), Catch::Contains("x = 1"));  // τ20 = 0: no orbit
    const auto t2 = model::estimate_two_impacts(-2.0, p);
    CHECK(t2.tau10_printed == Approx(1.0));
    CHECK(t2.tau10_consistent == Approx(std::sqrt(2.0)));
    CHECK(t2.tau20 * t2.tau20 - t2.tau10_consistent * t2.tau10_consistent == Approx(4.0));
}

TEST_CASE("With eps = 0 and k = 1 the period matches its closed form to 1e-10", "[mechanics]") {
    for (double x : {-1.0, -0.5, 0.0, 0.5}) {
        auto pr = fig2a(30.0);
        pr.params.eps = 0.0;
        pr.params.k = 1.0;
        pr.params.x0 = x;
        const double T = model::estimate_one_impact(x, pr.params).T_exact_eps0;
        for (auto path : {MechanicsPath::ClosedForm, MechanicsPath::RK}) {
            auto q = path == MechanicsPath::RK ? rk(pr) : pr;
            const auto r = solver::solve(q);
            REQUIRE(r.ok());
            const auto tp = times_of(r, EventKind::Impact, +1);
            REQUIRE(tp.size() >= 3);
            INFO("x = " << x << (path == MechanicsPath::RK ? " RK" : " closed form"));
            for (std::size_t i = 1; i < tp.size(); ++i) CHECK(std::fabs((tp[i] - tp[i - 1]) - T) < 1e-10);
            check_invariants(r);
        }
    }
}

TEST_CASE("The measured type (i) period confirms the first-order formula, not eq. 28 as printed", "[mechanics][estimate]") {
    for (double x : {-1.0, 0.0, 0.5}) {
        auto pr = fig2a(12.0);
        pr.params.x0 = x;
        const auto e = model::estimate_one_impact(x, pr.params);
        pr.params.k = e.k;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        const auto tp = times_of(r, EventKind::Impact, +1);
        REQUIRE(tp.size() >= 2);
        const double T = tp[1] - tp[0];
        INFO("x = " << x << " measured T = " << T << " first-order " << e.T_first_order << " printed " << e.T_printed);
        CHECK(std::fabs(T - e.T_first_order) < 3e-4);  // residual O(ε², εω0², ω0⁴)
        CHECK(std::fabs(T - e.T_printed) > 9e-3);      // eq. 28 as printed is off by O(ω0²)
        // and the estimated k makes the first rebounds nearly periodic (unstable orbit: slow drift)
        const auto& ev = r.events;
        CHECK(std::fabs(ev[1].v_before - ev[0].v_before) < 1e-3 * std::fabs(ev[0].v_before));
    }
}

TEST_CASE("Chatter with omega0 = 0, eps = 0 rests at the geometric-series limit to 1e-12", "[mechanics][chatter]") {
    for (double k : {0.5, 0.9, 0.99}) {
        auto pr = fig2a(3000.0);
        pr.params.omega0_sq = 0.0;
        pr.params.eps = 0.0;
        pr.params.k = k;
        pr.params.x0 = 0.0;
        const double t1 = std::sqrt(2.0);  // φ = τ²/2 reaches 1 at √2 with v = √2
        const double limit = t1 + 2.0 * k * t1 / (1.0 - k);
        for (double cs : {1e-3, 1e-6, 1e-8}) {
            pr.solver.chatter_speed = cs;
            const auto r = solver::solve(pr);
            REQUIRE(r.ok());
            const auto rest = times_of(r, EventKind::RestBegin);
            REQUIRE(rest.size() == 1);
            INFO("k = " << k << " chatter_speed = " << cs);
            CHECK(std::fabs(rest[0] - limit) < 1e-12 * std::max(1.0, limit / 30.0));
            CHECK(r.orbit.cls == OrbitClass::rest_at_stop);
            CHECK(r.scalars.impact_energy == Approx(1.0).epsilon(1e-12));  // all of v²/2 = 1 dissipated
        }
    }
}

TEST_CASE("Chatter time does not depend on chatter_speed beyond round-off with friction slope and spring",
          "[mechanics][chatter]") {
    auto pr = fig2a(60.0);
    pr.params.omega1 = 1.0;
    pr.params.k = 0.9;  // sticks, hits the stop from stick, then chatters to rest
    std::vector<double> rest;
    for (double cs : {1e-4, 1e-5, 1e-6, 1e-7}) {
        pr.solver.chatter_speed = cs;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        const auto t = times_of(r, EventKind::RestBegin);
        REQUIRE(t.size() == 1);
        rest.push_back(t[0]);
    }
    for (double t : rest) CHECK(std::fabs(t - rest.back()) < 2e-13);
}

TEST_CASE("Stick-slip occurs where it must: omega1 = 1, k = 0.9", "[mechanics][stick]") {
    auto pr = fig2a(30.0);
    pr.params.omega1 = 1.0;
    pr.params.k = 0.9;
    const auto r = solver::solve(pr);
    REQUIRE(r.ok());
    REQUIRE(count_of(r, EventKind::StickBegin) >= 1);
    // the first stick starts when v reaches ω1 from the rest at −1: φ̈ = −ω0²φ + (1 + εv)
    const auto& e0 = r.events.front();
    CHECK(e0.kind == EventKind::StickBegin);
    // stick lasts until the stop: spring force ω0²φ ≤ 0.02 < (1 + εω1) everywhere in |φ| ≤ 1
    CHECK(r.events[1].kind == EventKind::StickEnd);
    CHECK(r.events[2].kind == EventKind::Impact);
    CHECK(r.events[2].v_before == Approx(1.0).epsilon(1e-15));
    CHECK(r.events[2].tau == r.events[1].tau);
    CHECK(r.scalars.stick_fraction > 0.0);
    check_invariants(r);
}

TEST_CASE("Stick is released when the spring wins, at |omega0^2 phi| = (1 + eps omega1) p", "[mechanics][stick]") {
    auto pr = fig2a(60.0);
    pr.params.omega0_sq = 1.5;
    pr.params.omega1 = 0.3;
    pr.params.k = 0.9;
    pr = with_grid(pr, 601);
    const auto r = solver::solve(pr);
    REQUIRE(r.ok());
    const auto ends = times_of(r, EventKind::StickEnd);
    REQUIRE(ends.size() >= 5);
    CHECK(count_of(r, EventKind::Impact) == 0);
    CHECK(r.orbit.cls == OrbitClass::P0_stick);
    CHECK(r.orbit.period > 0.0);
    // The release position in closed form (MODEL.md "Motion", stick): φ_rel = (1 + εω1)·p/ω0², p = 1.
    // During stick v = ω1, so φ rises linearly from a grid point inside the phase to the release.
    const auto begins = times_of(r, EventKind::StickBegin);
    REQUIRE(begins.size() >= ends.size());
    const double cap = 1.0 + pr.params.eps * pr.params.omega1;
    const double phi_release = cap / pr.params.omega0_sq;
    const auto grid = pr.outputs.grid();
    for (std::size_t i = 0; i < ends.size(); ++i) {
        INFO("stick phase " << i << ": [" << begins[i] << ", " << ends[i] << "]");
        REQUIRE(begins[i] < ends[i]);
        // a grid point inside the stick phase, away from its ends
        std::size_t j = 0;
        while (j < grid.size() && !(grid[j] > begins[i] + 1e-6 && grid[j] < ends[i] - 1e-6)) ++j;
        REQUIRE(j < grid.size());
        CHECK(r.series.v[j] == Approx(pr.params.omega1).epsilon(1e-12));
        // at release φ equals the closed-form position (the spring force equals the static capacity)
        const double phi_end = r.series.phi[j] + pr.params.omega1 * (ends[i] - grid[j]);
        CHECK(phi_end == Approx(phi_release).epsilon(1e-9));
    }
    const auto r2 = solver::solve(rk(pr));
    REQUIRE(r2.ok());
    const auto ends2 = times_of(r2, EventKind::StickEnd);
    REQUIRE(ends2.size() == ends.size());
    for (std::size_t i = 0; i < ends.size(); ++i) CHECK(std::fabs(ends[i] - ends2[i]) < 1e-9);
    check_invariants(r);
}

TEST_CASE("Closed-form and Runge-Kutta paths give the same event times to 1e-9", "[mechanics][rk]") {
    struct Case {
        const char* name;
        double omega0_sq, omega1, k, x0, v0, eps, horizon;
    } cases[] = {
        {"fig2a", 0.02, 2.5, 0.987, -1.0, 0.0, 0.01, 40.0},
        {"stick-slip", 0.02, 1.0, 0.9, -1.0, 0.0, 0.01, 30.0},
        {"release", 1.5, 0.3, 0.9, -1.0, 0.0, 0.01, 40.0},
        {"no spring", 0.0, 2.5, 0.95, 0.0, 0.0, 0.01, 30.0},
        {"stiff spring", 2.0, 2.5, 0.8, 0.0, 0.5, 0.02, 30.0},
        {"fast start", 0.02, 2.5, 0.7, 0.0, 8.0, 0.01, 30.0},
    };
    for (const auto& c : cases) {
        auto pr = fig2a(c.horizon);
        pr.params.omega0_sq = c.omega0_sq;
        pr.params.omega1 = c.omega1;
        pr.params.k = c.k;
        pr.params.x0 = c.x0;
        pr.params.v0 = c.v0;
        pr.params.eps = c.eps;
        const auto a = solver::solve(pr);
        const auto b = solver::solve(rk(pr, 1e-13));
        INFO(c.name);
        REQUIRE(a.ok());
        REQUIRE(b.ok());
        REQUIRE(a.events.size() == b.events.size());
        double worst = 0.0;
        for (std::size_t i = 0; i < a.events.size(); ++i) {
            REQUIRE(a.events[i].kind == b.events[i].kind);
            worst = std::max(worst, std::fabs(a.events[i].tau - b.events[i].tau));
        }
        INFO("worst event-time difference " << worst);
        CHECK(worst <= 1e-9);
        CHECK(a.orbit.cls == b.orbit.cls);
        check_invariants(a);
        check_invariants(b);
    }
}

TEST_CASE("The RK path converges with its designed order 8", "[mechanics][rk][convergence]") {
    // A stiff spring (ω0 = √2) and a steep friction slope, oscillating about 0.5 between ≈ 0.2 and
    // 0.8 without events up to τ = 4: fixed steps against the closed form.
    auto pr = fig2a(4.0);
    pr.params.omega0_sq = 2.0;
    pr.params.eps = 0.05;
    pr.params.x0 = 0.2;
    pr.outputs.times = {4.0};
    pr.outputs.series = {"phi", "v"};
    const auto exact = solver::solve(pr);
    REQUIRE(exact.ok());
    std::vector<double> err;
    const double hs[] = {0.4, 0.2, 0.1};
    for (double h : hs) {
        auto q = rk(pr);
        q.solver.fixed_step = h;
        const auto r = solver::solve(q);
        REQUIRE(r.ok());
        err.push_back(std::fabs(r.series.phi[0] - exact.series.phi[0]) + std::fabs(r.series.v[0] - exact.series.v[0]));
    }
    const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
    INFO("errors " << err[0] << " " << err[1] << " " << err[2] << " orders " << order1 << " " << order2);
    CHECK(order1 > 7.3);
    CHECK(order2 > 7.3);
    CHECK(order2 < 9.0);
}

TEST_CASE("Closed-form flow is exact for repeated roots and omega0 = 0", "[mechanics][closed_form]") {
    // ω0² = α² (critically damped, β = 2α): φ = e^{αt}(c1 + c2 t) + f/ω0²
    const double alpha = 0.05, w2 = alpha * alpha, f = 0.3, phi0 = 0.2, v0 = -0.4;
    const solver::LinearFlow L(w2, 2.0 * alpha, f, phi0, v0);
    const double pp = f / w2, c1 = phi0 - pp, c2 = v0 - alpha * c1;
    for (double t : {1e-9, 1e-3, 0.5, 3.0, 10.0}) {
        const double exact = std::exp(alpha * t) * (c1 + c2 * t) + pp;
        CHECK(phi0 + L.dphi(t) == Approx(exact).epsilon(1e-12));
    }
    // ω0 = 0, β = 0: constant acceleration, displacement exact even for tiny t
    const solver::LinearFlow C(0.0, 0.0, 1.0, 1.0, -1e-8);
    const double t = 2e-8;  // returns to the stop after 2u/F
    CHECK(C.dphi(t) == Approx(0.0).margin(1e-30));
    CHECK(C.dphi(1e-8) == Approx(-0.5e-16).epsilon(1e-12));
}

TEST_CASE("Hard cases stay numerically sound", "[mechanics][hard]") {
    SECTION("grazing at a stop: turning point exactly at phi = 1") {
        auto pr = fig2a(40.0);
        pr.params.omega0_sq = 2.0;  // equilibrium 0.5, oscillation 0 ↔ 1 with ε = 0
        pr.params.eps = 0.0;
        pr.params.x0 = 0.0;
        pr = with_grid(pr, 4001);
        // Closed form with ε = 0 (Ψ = 1, p = 1, v < ω1 throughout): φ = (1 − cos √2τ)/2, which
        // reaches φ = 1 with v = 0 at τ_n = (2n + 1)π/√2. Grazing: the bush touches the stop
        // there and goes on unchanged — no rebound, no rest, no missed or spurious contact.
        const double w = std::sqrt(2.0);
        std::vector<double> touches;
        for (double t = M_PI / w; t < pr.solver.horizon; t += 2.0 * M_PI / w) touches.push_back(t);
        REQUIRE(touches.size() == 9);
        pr.outputs.times = touches;
        for (const auto& run : {pr, rk(pr)}) {  // the closed-form path and DOP853
            INFO("path " << (run.solver.path == MechanicsPath::RK ? "rk" : "auto"));
            const auto r = solver::solve(run);
            REQUIRE(r.ok());
            check_invariants(r);
            const auto grid = pr.outputs.grid();
            REQUIRE(r.series.phi.size() == grid.size());
            double worst = 0.0;
            for (std::size_t i = 0; i < grid.size(); ++i) {
                worst = std::max(worst, std::fabs(r.series.phi[i] - 0.5 * (1.0 - std::cos(w * grid[i]))));
                worst = std::max(worst, std::fabs(r.series.v[i] - 0.5 * w * std::sin(w * grid[i])));
            }
            CHECK(worst < 1e-9);
            for (double t : touches) {  // φ(τ_n) = 1: the stop is reached, each time
                const auto it = std::find(grid.begin(), grid.end(), t);
                REQUIRE(it != grid.end());
                CHECK(r.series.phi[static_cast<std::size_t>(it - grid.begin())] == Approx(1.0).margin(1e-12));
            }
            CHECK(count_of(r, EventKind::RestBegin) == 0);
            for (const auto& e : r.events) {  // a recorded contact is a touch at some τ_n with v = 0
                if (e.kind != EventKind::Impact) continue;
                CHECK(std::fabs(e.v_before) < 1e-6);
                const double d = std::fmod(e.tau, 2.0 * M_PI / w) - M_PI / w;
                CHECK(std::fabs(d) < 1e-5);
            }
        }
    }
    SECTION("growing oscillation first touches the stop: the contact is not missed") {
        auto pr = fig2a(200.0);
        pr.params.omega0_sq = 2.0;
        pr.params.eps = 0.01;  // anti-damping εp grows the oscillation about 0.5
        pr.params.x0 = 0.1;
        pr = with_grid(pr, 20001);
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        check_invariants(r);
        REQUIRE(count_of(r, EventKind::Impact) >= 1);
        const auto rr = solver::solve(rk(pr));
        REQUIRE(rr.ok());
        check_invariants(rr);
        REQUIRE(times_of(rr, EventKind::Impact).front() == Approx(times_of(r, EventKind::Impact).front()).margin(1e-8));
    }
    SECTION("k = 0: the bush stays at the first stop it hits with friction pressing") {
        auto pr = fig2a(20.0);
        pr.params.k = 0.0;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        CHECK(r.orbit.cls == OrbitClass::rest_at_stop);
        CHECK(times_of(r, EventKind::RestBegin).front() == times_of(r, EventKind::Impact).front());
        check_invariants(r);
    }
    SECTION("k = 1 and omega0_sq = 0 and eta0 = -1 finish with invariants") {
        for (int c = 0; c < 3; ++c) {
            auto pr = with_grid(fig2a(100.0), 2001);
            if (c == 0) pr.params.k = 1.0;
            if (c == 1) pr.params.omega0_sq = 0.0;
            if (c == 2) pr.params.eta0 = -1.0;
            const auto r = solver::solve(pr);
            REQUIRE(r.ok());
            check_invariants(r);
            const auto b = solver::solve(rk(pr));
            REQUIRE(b.ok());
            REQUIRE(b.events.size() == r.events.size());
        }
    }
    SECTION("a velocity exactly at a friction kink") {
        for (double v0 : {2.5 * -2.0, 2.5 * 4.0}) {  // ω1η0 and ω1(2 − η0)
            auto pr = with_grid(fig2a(30.0), 301);
            pr.params.x0 = 0.0;
            pr.params.v0 = v0;
            const auto a = solver::solve(pr);
            const auto b = solver::solve(rk(pr));
            REQUIRE(a.ok());
            REQUIRE(b.ok());
            check_invariants(a);
            REQUIRE(a.events.size() == b.events.size());
            for (std::size_t i = 0; i < a.events.size(); ++i) CHECK(std::fabs(a.events[i].tau - b.events[i].tau) < 1e-9);
        }
    }
}

TEST_CASE("Each start rule of MODEL.md", "[mechanics][start]") {
    SECTION("at a stop moving into it: an impact at tau = 0") {
        for (int s : {+1, -1}) {
            auto pr = fig2a(5.0);
            pr.params.x0 = s;
            pr.params.v0 = 0.5 * s;
            const auto r = solver::solve(pr);
            REQUIRE(r.ok());
            REQUIRE(!r.events.empty());
            CHECK(r.events[0].kind == EventKind::Impact);
            CHECK(r.events[0].tau == 0.0);
            CHECK(r.events[0].stop == s);
            CHECK(r.events[0].v_after == Approx(-0.987 * 0.5 * s));
        }
    }
    SECTION("at +1 at rest with the force pressing into the stop: rest") {
        auto pr = fig2a(5.0);
        pr.params.x0 = 1.0;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        CHECK(r.events.at(0).kind == EventKind::RestBegin);
        CHECK(r.orbit.cls == OrbitClass::rest_at_stop);
        CHECK(r.scalars.rest_fraction == Approx(1.0));
    }
    SECTION("at +1 at rest with the spring pulling away: slip") {
        auto pr = fig2a(5.0);
        pr.params.x0 = 1.0;
        pr.params.omega0_sq = 2.0;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        CHECK(count_of(r, EventKind::RestBegin) == 0);
        CHECK(r.scalars.rest_fraction == 0.0);
    }
    SECTION("at v0 = omega1 with the stick condition: stick from tau = 0") {
        auto pr = fig2a(5.0);
        pr.params.x0 = 0.0;
        pr.params.v0 = 2.5;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        CHECK(r.events.at(0).kind == EventKind::StickBegin);
        CHECK(r.events.at(0).tau == 0.0);
        // φ = 2.5τ reaches the stop at τ = 0.4
        CHECK(r.events.at(2).kind == EventKind::Impact);
        CHECK(r.events.at(2).tau == Approx(0.4).epsilon(1e-15));
    }
    SECTION("at -1 at rest: slip away from the stop") {
        const auto r = solver::solve(fig2a(1.0));
        REQUIRE(r.ok());
        CHECK(r.events.empty());
    }
}

TEST_CASE("Long horizon: cost is linear and the two paths agree all the way", "[mechanics][long]") {
    auto pr = fig2a(1e3);
    const auto a3 = solver::solve(pr);
    pr.solver.horizon = 1e4;
    const auto a4 = solver::solve(pr);
    REQUIRE(a3.ok());
    REQUIRE(a4.ok());
    INFO("cost 1e3 " << a3.scalars.cost << " cost 1e4 " << a4.scalars.cost);
    CHECK(a4.scalars.cost <= 1.2 * 10.0 * a3.scalars.cost);
    const auto b4 = solver::solve(rk(pr, 1e-14));  // the phase error of any integrator grows ∝ τ
    REQUIRE(b4.ok());
    REQUIRE(b4.events.size() == a4.events.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a4.events.size(); ++i) worst = std::max(worst, std::fabs(a4.events[i].tau - b4.events[i].tau));
    INFO("worst event-time difference over tau = 1e4: " << worst);
    CHECK(worst <= 1e-8);
    CHECK(a4.orbit.cls == OrbitClass::P2_slip);
}

TEST_CASE("Orbit classes the mechanics can reach", "[mechanics][classify]") {
    SECTION("P2_slip: the Figure 2a scene settles into two-impact motion") {
        const auto r = solver::solve(fig2a(2000.0));
        REQUIRE(r.ok());
        CHECK(r.orbit.cls == OrbitClass::P2_slip);
        CHECK(r.orbit.pattern.size() == 2);
        CHECK(std::isfinite(r.scalars.period));
    }
    SECTION("P0_slip: eps = 0, a stiff spring keeps the bush off the stops") {
        auto pr = fig2a(100.0);
        pr.params.eps = 0.0;
        pr.params.omega0_sq = 4.0;
        pr.params.x0 = 0.0;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        CHECK(r.orbit.cls == OrbitClass::P0_slip);
        CHECK(r.scalars.period == Approx(M_PI).epsilon(1e-9));  // 2π/ω0
    }
    SECTION("P1_slip: eps = 0, k = 1 from a turning point inside") {
        auto pr = fig2a(60.0);
        pr.params.eps = 0.0;
        pr.params.k = 1.0;
        pr.params.x0 = 0.0;
        const auto r = solver::solve(pr);
        REQUIRE(r.ok());
        CHECK(r.orbit.cls == OrbitClass::P1_slip);
        CHECK(r.orbit.pattern == "+");
    }
    SECTION("P0_stick and rest_at_stop") {
        auto pr = fig2a(60.0);
        pr.params.omega0_sq = 1.5;
        pr.params.omega1 = 0.3;
        pr.params.k = 0.9;
        CHECK(solver::solve(pr).orbit.cls == OrbitClass::P0_stick);
        auto q = fig2a(60.0);
        q.params.omega1 = 1.0;
        q.params.k = 0.9;
        CHECK(solver::solve(q).orbit.cls == OrbitClass::rest_at_stop);
    }
    SECTION("sparse: a window too short for two and a half cycles") {
        auto pr = fig2a(100.0);
        pr.classify.window = 3.0;
        CHECK(solver::solve(pr).orbit.cls == OrbitClass::sparse);
    }
    SECTION("failed: an invalid sampled friction law is recorded, not thrown") {
        auto pr = fig2a(10.0);
        pr.params.eps = 0.5;  // 1 + εω1η0 < 0
        const auto r = solver::solve(pr);
        CHECK(!r.ok());
        CHECK(r.orbit.cls == OrbitClass::failed);
        CHECK(r.reason.rfind("invalid_friction_law", 0) == 0);
    }
    SECTION("failed: the event cap ends a sample instead of hanging") {
        auto pr = fig2a(1000.0);
        pr.solver.max_events = 50;
        const auto r = solver::solve(pr);
        CHECK(!r.ok());
        CHECK(r.reason.rfind("event_cap", 0) == 0);
        CHECK(r.orbit.cls == OrbitClass::failed);
    }
}

TEST_CASE("Two-impact estimates: the consistent tau10 gives a near-periodic orbit, eq. 29 as printed does not",
          "[mechanics][estimate]") {
    for (double x : {-2.0, -1.5}) {
        auto pr = fig2a(20.0);
        const auto e = model::estimate_two_impacts(x, pr.params);
        auto drift = [&](double k, double v0) {
            auto q = pr;
            q.params.k = k;
            q.params.x0 = -1.0;
            q.params.v0 = v0;
            const auto r = solver::solve(q);
            REQUIRE(r.ok());
            std::vector<double> vm;  // speeds arriving at −1
            for (const auto& ev : r.events)
                if (ev.kind == EventKind::Impact && ev.stop == -1) vm.push_back(std::fabs(ev.v_before));
            REQUIRE(vm.size() >= 3);
            return std::fabs(vm[2] - vm[1]) / vm[1];  // relative change per cycle
        };
        const double d_consistent = drift(e.k_consistent, e.v0_consistent);
        const double d_printed = drift(e.k_printed, e.v0_printed);
        INFO("x = " << x << " relative drift per cycle: consistent " << d_consistent << ", printed " << d_printed);
        CHECK(d_consistent < 1.5e-3);
        CHECK(d_printed > 1e-2);
    }
}

TEST_CASE("Stick classes: P1_stick and P2_stick, with canonical patterns", "[mechanics][classify]") {
    auto pr = fig2a(300.0);
    pr.params.omega1 = 1.5;
    pr.params.k = 0.99;  // stick carries the bush to +1; the rebound never reaches −1
    auto r = solver::solve(pr);
    REQUIRE(r.ok());
    CHECK(r.orbit.cls == OrbitClass::P1_stick);
    CHECK(r.orbit.pattern == "+s");
    // The period in closed form: from the impact at +1 in stick (v⁻ = ω1, v⁺ = −kω1) the slip obeys
    // φ̈ − εφ̇ + ω0²φ = 1 (Ψ = 1 + εv for ω1η0 < v < ω1), φ = 1/ω0² + e^{aτ}(A cos bτ + B sin bτ),
    // a = ε/2, b = √(ω0² − a²), until v = ω1 at τ_s (found by bisection); then stick carries the
    // bush to +1 in (1 − φ(τ_s))/ω1. scipy's DOP853 at rtol 1e-13 gives the same, 3.0001050018769.
    {
        const double e = pr.params.eps, w1 = pr.params.omega1, w0s = pr.params.omega0_sq;
        const double a = 0.5 * e, b = std::sqrt(w0s - a * a), A = 1.0 - 1.0 / w0s, B = (-pr.params.k * w1 - a * A) / b;
        const auto phi = [&](double t) { return 1.0 / w0s + std::exp(a * t) * (A * std::cos(b * t) + B * std::sin(b * t)); };
        const auto vel = [&](double t) {
            return std::exp(a * t) * ((a * A + b * B) * std::cos(b * t) + (a * B - b * A) * std::sin(b * t));
        };
        double lo = 0.0, hi = 0.0;
        while (vel(hi) < w1) lo = hi, hi += 0.01;  // the first crossing of v = ω1
        for (int i = 0; i < 200; ++i) (vel(0.5 * (lo + hi)) < w1 ? lo : hi) = 0.5 * (lo + hi);
        const double period = hi + (1.0 - phi(hi)) / w1;
        CHECK(period == Approx(3.0001050018769).epsilon(1e-12));
        CHECK(r.scalars.period == Approx(period).epsilon(1e-9));
    }
    pr.params.omega0_sq = 0.0;
    pr.params.omega1 = 2.5;
    pr.params.k = 1.0;  // fast shaft: the rebound reaches −1, then stick carries it back to +1
    r = solver::solve(pr);
    REQUIRE(r.ok());
    CHECK(r.orbit.cls == OrbitClass::P2_stick);
    CHECK(r.orbit.pattern == "+-s");
    check_invariants(r);
}

// The classifier's rules on synthetic marks: tests/solver/test_classify.cpp.

TEST_CASE("A load table that unloads opens the contact: contact_lost", "[mechanics][contact]") {
    auto pr = fig2a(12.0);
    pr.params.h_U.kind = model::LoadHistory::Kind::Table;
    pr.params.h_U.times = {0.0, 5.0, 6.0, 8.0, 9.0, 10.0, 11.0};
    pr.params.h_U.values = {1.0, 1.0, -0.5, -0.5, 1.0, 1.0, -1.0};
    pr = with_grid(pr, 1201);
    const auto r = solver::solve(pr);
    REQUIRE(r.ok());
    const auto lost = times_of(r, EventKind::ContactLost), back = times_of(r, EventKind::ContactRegained);
    REQUIRE(lost.size() == 2);
    REQUIRE(back.size() == 1);
    CHECK(lost[0] == Approx(5.0 + 2.0 / 3.0).epsilon(1e-12));  // h_U crosses 0 at 5 + 1/1.5
    CHECK(back[0] == Approx(8.0 + 1.0 / 3.0).epsilon(1e-12));
    CHECK(lost[1] == Approx(10.5).epsilon(1e-12));
    CHECK(r.orbit.cls == OrbitClass::contact_lost);
    for (double p : r.series.p) CHECK(p >= 0.0);
    check_invariants(r);
}
