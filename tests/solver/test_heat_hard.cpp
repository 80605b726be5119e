// Hard cases of the heated solver through solver::solve (issue 3 item 6). Each: status ok, finite
// series, p ≥ 0, θ ≥ 0 (Q ≥ 0), u^w non-decreasing, and the modal and PDE methods agreeing to
// ≤ 1e-6 (MODEL.md's norm) in p and θ(1,·) on the output grid at default settings, and the
// collocation step (the default) agreeing with the DOP853 step to the same.
// The 10^4 horizon is tagged [long].
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "test_heat_cases.hpp"

using namespace tribomc;
using namespace heat_cases;

namespace {

struct Pair {
    solver::SampleResult modal, pde, modal_rk;
};

// The kinds of the events other than chatter's micro-impacts, in order.
std::vector<int> macro_events(const solver::SampleResult& r) {
    std::vector<int> k;
    for (const auto& e : r.events)
        if (!(e.kind == solver::EventKind::Impact && std::fabs(e.v_before) < 1e-3)) k.push_back(static_cast<int>(e.kind));
    return k;
}

// Modal and PDE at the default (collocation) step, and modal on the DOP853 step: the two heat
// methods and the two integrators must agree.
Pair both(solver::Problem pr, int pde_points = 48, double tol = 1e-6) {
    pr.solver.heat = solver::HeatMethod::Modal;
    Pair r{solver::solve(pr), {}, {}};
    auto rk = pr;
    rk.solver.heat_step = solver::HeatStep::RK;
    r.modal_rk = solver::solve(rk);
    pr.solver.heat = solver::HeatMethod::PDE;
    pr.solver.pde_points = pde_points;
    r.pde = solver::solve(pr);
    INFO("modal: " << r.modal.reason << "; pde: " << r.pde.reason << "; modal (DOP853 step): " << r.modal_rk.reason);
    REQUIRE(r.modal.ok());
    REQUIRE(r.pde.ok());
    REQUIRE(r.modal_rk.ok());
    CHECK(invariants(r.modal) == "");
    CHECK(invariants(r.pde) == "");
    CHECK(invariants(r.modal_rk) == "");
    const double ep = norm(r.modal.series.p, r.pde.series.p), et = norm(r.modal.series.theta, r.pde.series.theta);
    const double sp = norm(r.modal.series.p, r.modal_rk.series.p), st = norm(r.modal.series.theta, r.modal_rk.series.theta);
    INFO("modal-PDE: p " << ep << ", theta " << et << "; collocation-DOP853: p " << sp << ", theta " << st << "; steps "
                         << r.modal.work.steps << " / " << r.pde.work.steps << " / " << r.modal_rk.work.steps << ", events "
                         << r.modal.events.size() << " / " << r.pde.events.size() << " / " << r.modal_rk.events.size());
    CHECK(ep <= tol);
    CHECK(et <= tol);
    CHECK(sp <= tol);
    CHECK(st <= tol);
    CHECK(r.modal.events.size() == r.pde.events.size());
    // The two integrators: the same events, except for how many micro-impacts a chatter sequence
    // (rebounds below 1e-3) has before the rest at the stop: its flights shrink by k² each, and
    // where one first counts as a touch (an apex within the graze tolerance of the stop) or its
    // rebound falls below the accumulation threshold depends on the last digits (τ = 1e4: the
    // collocation step counts 822 events, DOP853 1138; the rest begins 1e-4 apart at τ = 172.89).
    const auto ma = macro_events(r.modal), mb = macro_events(r.modal_rk);
    CHECK(ma == mb);
    return r;
}

// An upper bound on p from the Volterra form (MODEL.md eq. 22): p − h_U = (2γ1/ω̃)∫Ġ_p(τ − ξ)Q(ξ)dξ
// with Ġ_p ≥ 0 and decreasing from Ġ_p(0) = ω̃ (eq. 26) to G_p(∞) = 0.5/Bi, so
// G_p(τ) ≤ min(ω̃τ, 0.5/Bi); and Q = Ψ(v)|ω1 − v|p ≤ (1 + εω1)·max|ω1 − v|·p_max (Ψ ≤ Ψ(ω1)).
// Hence p_max ≤ 1/(1 − (2γ1/ω̃)·min(ω̃τ, 0.5/Bi)·g_max) (h_U = 1, no wear). max|ω1 − v| is taken
// over the grid and the impact speeds, plus what v can change between grid points,
// |φ̈|·Δτ/2 with |φ̈| ≤ ω0² + (1 + εω1)·p_max. Infinite when the bound says nothing.
double p_max_bound(const solver::Problem& pr, const solver::SampleResult& r) {
    const auto& m = pr.params;
    const double psi_max = 1.0 + m.eps * m.omega1;
    const double dt = (pr.outputs.grid_stop - pr.outputs.grid_start) / (pr.outputs.grid_points - 1);
    double slip = 0.0;
    for (double v : r.series.v) slip = std::max(slip, std::fabs(m.omega1 - v));
    for (const auto& e : r.events)
        for (double v : {e.v_before, e.v_after})
            if (std::isfinite(v)) slip = std::max(slip, std::fabs(m.omega1 - v));
    slip += 0.5 * dt * (m.omega0_sq + psi_max * r.scalars.p_max);
    const double gain = 2.0 * m.gamma1 / m.omega_t * std::min(m.omega_t * pr.solver.horizon, 0.5 / m.Bi) * psi_max * slip;
    return gain < 1.0 ? 1.0 / (1.0 - gain) : std::numeric_limits<double>::infinity();
}

solver::Problem short_fig3(double horizon) {
    auto pr = fig3();
    pr.solver.horizon = horizon;
    pr.outputs.grid_stop = horizon;
    pr.outputs.grid_points = 401;
    return pr;
}

}  // namespace

TEST_CASE("heat hard: Biot numbers 1e-3 and 1e3", "[heat][hard]") {
    auto lo = short_fig3(10.0);
    lo.params.Bi = 1e-3;
    lo.params.gamma1 = 0.02;  // an almost insulated shaft: heat accumulates (p grows ~e^{2γ1·ḡ·τ})
    const auto a = both(lo);
    CHECK(a.modal.scalars.p_final > 1.3);
    auto hi = short_fig3(10.0);
    hi.params.Bi = 1e3;  // the surface stays near the ambient: θ small, p close to h_U
    const auto b = both(hi);
    CHECK(b.modal.scalars.theta_max < 0.05);
    INFO("p_max " << b.modal.scalars.p_max << ", bound " << p_max_bound(hi, b.modal));
    CHECK(b.modal.scalars.p_max < p_max_bound(hi, b.modal));  // 0.5/Bi: p stays within ~1 % of h_U
    CHECK(p_max_bound(hi, b.modal) < 1.02);
}

TEST_CASE("heat hard: thermal time scales omega_t = 1e-3 and 10", "[heat][hard]") {
    auto slow = short_fig3(10.0);
    slow.params.omega_t = 1e-3;
    slow.params.gamma1 = 0.2e-2;  // same steady ratio γ1/(ω̃·Bi) as Figure 3 would need τ ~ 10^4
    // The thermal layer is thin (√(ω̃τ) ≲ 0.1): the PDE method's default 48 points leave θ off by
    // 4e-5 (measured against 200 modes at rtol 1e-12), 96 points by 6e-9; the modal default by 1.5e-7.
    const auto a = both(slow, 96);
    INFO("p_max " << a.modal.scalars.p_max << ", bound " << p_max_bound(slow, a.modal));
    CHECK(a.modal.scalars.p_max < p_max_bound(slow, a.modal));  // ω̃τ = 0.01: the heat has barely begun to act
    CHECK(p_max_bound(slow, a.modal) < 1.5);
    auto fast = short_fig3(10.0);
    fast.params.omega_t = 10.0;  // no mode is slow enough to be an RK state: all exact, quasi-static
    fast.params.gamma1 = 2.0;    // steady p ≈ 1/(1 − γ1·g/(ω̃·Bi)) ≈ 1.05–1.1
    const auto b = both(fast);
    CHECK(b.modal.scalars.p_max > 1.05);
}

TEST_CASE("heat hard: heat during a long stick phase and the rest at the stop that follows", "[heat][hard]") {
    auto pr = short_fig3(30.0);
    pr.params.omega1 = 1.0;
    pr.params.k = 0.9;
    const auto r = both(pr);
    CHECK(has_event(r.modal, solver::EventKind::StickBegin));
    CHECK(r.modal.scalars.stick_fraction > 0.05);
    // During stick g = 0 (MODEL.md: no sliding, no heating): the shaft only loses heat through
    // the Robin surface, so the mean temperature, hence p = h_U + 2∫θ r dr, falls at every grid
    // step inside a stick phase, and so does the surface temperature θ(1, ·).
    for (const auto* run : {&r.modal, &r.pde}) {
        const auto grid = pr.outputs.grid();
        std::vector<std::pair<double, double>> sticks;
        for (const auto& e : run->events) {
            if (e.kind == solver::EventKind::StickBegin) sticks.push_back({e.tau, pr.solver.horizon});
            if (e.kind == solver::EventKind::StickEnd && !sticks.empty()) sticks.back().second = e.tau;
        }
        int pairs = 0;
        for (std::size_t j = 0; j + 1 < grid.size(); ++j)
            for (const auto& [b, e] : sticks)
                if (grid[j] > b && grid[j + 1] < e) {
                    INFO("tau " << grid[j] << " in stick [" << b << ", " << e << "]");
                    CHECK(run->series.p[j + 1] < run->series.p[j]);
                    CHECK(run->series.theta[j + 1] < run->series.theta[j]);
                    CHECK(run->series.p[j + 1] > 1.0);  // relaxes towards h_U, never below it
                    ++pairs;
                }
        CHECK(pairs >= 10);  // measured: 19 grid steps inside the stick phases (401 points over tau = 30)
    }
}

TEST_CASE("heat hard: heat during chatter and rest at the stop (impacts while the flux jumps)", "[heat][hard]") {
    auto pr = short_fig3(30.0);
    pr.params.k = 0.3;  // rebounds die out: chatter at +1, then rest with sliding speed omega1
    const auto r = both(pr);
    CHECK(has_event(r.modal, solver::EventKind::RestBegin));
    CHECK(r.modal.scalars.rest_fraction > 0.5);
    // At rest Q = Ψ(0)·ω1·p with constant g = 2.5: p → 1/(1 − γ1·g/(ω̃·Bi)) = 2.
    CHECK(r.modal.scalars.p_final > 1.8);
    CHECK(r.modal.scalars.p_final < 2.0);
}

TEST_CASE("heat hard: contact loss and regain under a load table that unloads and reloads", "[heat][hard]") {
    auto pr = short_fig3(16.0);
    pr.params.h_U.kind = model::LoadHistory::Kind::Table;
    pr.params.h_U.times = {0.0, 5.0, 6.0, 10.0, 11.0};
    pr.params.h_U.values = {1.0, 1.0, -1.5, -1.5, 1.0};
    const auto r = both(pr);
    CHECK(has_event(r.modal, solver::EventKind::ContactLost));
    CHECK(has_event(r.modal, solver::EventKind::ContactRegained));
    CHECK(has_event(r.pde, solver::EventKind::ContactLost));
    CHECK(has_event(r.pde, solver::EventKind::ContactRegained));
    // While open p = 0 exactly.
    bool zero_seen = false;
    for (double p : r.modal.series.p) zero_seen = zero_seen || p == 0.0;
    CHECK(zero_seen);
}

TEST_CASE("heat hard: gamma1 large enough that p doubles", "[heat][hard]") {
    auto pr = short_fig3(20.0);
    pr.params.gamma1 = 0.25;
    const auto r = both(pr);
    CHECK(r.modal.scalars.p_max > 2.0);
}

TEST_CASE("heat hard: horizon tau = 1e4", "[heat][hard][long]") {
    auto pr = fig3();
    pr.solver.horizon = 1e4;
    pr.outputs.grid_stop = 1e4;
    pr.outputs.grid_points = 1001;
    const auto r = both(pr);
    // The bush rests at +1 from τ ≈ 173 (slip speed ω1, Ψ(0) = 1): Q = ω1·p is constant and by
    // τ = 1e4 the modes have decayed (λ1 = μ1²ω̃ ≈ 0.47), so the steady Volterra form holds:
    // p = 1 + (2γ1/ω̃)(0.5/Bi)·ω1·p = 1 + 0.5p → p = 2, and θ(1) = (γ1/ω̃)(1/Bi)·ω1·p = 1.
    CHECK(r.modal.scalars.p_final == Approx(2.0).epsilon(1e-8));
    CHECK(r.pde.scalars.p_final == Approx(2.0).epsilon(1e-6));
    CHECK(r.modal.scalars.theta_final == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("heat hard: a sample's result does not depend on the samples solved before it", "[heat][hard]") {
    // The samples of an ensemble with the same heat parameters share the kernel and its caches
    // (heat_coupling.cpp KernelShared): a sample solved first, after others, and again must agree
    // bit for bit — with wear too, where the event search evaluates the contact expression
    // between the nodes. (Figure 3 with wear: when a cached kernel sum decided how an offset
    // between nodes was evaluated, the repeat's p differed in its last bits.)
    auto a = fig3(0.01);
    auto other = a;
    other.params.k = 0.9;  // the same heat parameters: the same shared kernel
    other.params.kw = 0.003;
    const auto r1 = solver::solve(a);
    const auto ro = solver::solve(other);
    const auto r2 = solver::solve(a);
    REQUIRE(r1.ok());
    REQUIRE(ro.ok());
    REQUIRE(r2.ok());
    auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
    };
    CHECK(same(r1.series.p, r2.series.p));
    CHECK(same(r1.series.theta, r2.series.theta));
    CHECK(same(r1.series.wear, r2.series.wear));
    CHECK(same(r1.series.v, r2.series.v));
    REQUIRE(r1.events.size() == r2.events.size());
    for (std::size_t i = 0; i < r1.events.size(); ++i) CHECK(std::memcmp(&r1.events[i].tau, &r2.events[i].tau, sizeof(double)) == 0);
    CHECK(std::memcmp(&r1.scalars.theta_max, &r2.scalars.theta_max, sizeof(double)) == 0);
}
