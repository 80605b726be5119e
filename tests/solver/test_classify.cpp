// The motion-type classifier (docs/classes.md; MODEL.md "Orbit classes — revised"): one synthetic
// mark sequence per class, settled and unsettled runs of one pattern, the precedence of the end
// states, the timeline, and the Figure 2a trajectory short and long.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tribomc/solver/classify.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;
using solver::Mark;
using solver::OrbitClass;

namespace {

// Marks from a repeated symbol cycle: cycle c (0, 1, ...) starts at t0 + Σ durations, its symbols
// equally spaced inside it; impact values are ±(1 + 0·c) unless `grow` makes them drift.
std::vector<Mark> cycles(const std::string& cycle, int n, double t0, double T, double dT = 0.0, double grow = 0.0) {
    std::vector<Mark> m;
    double t = t0;
    for (int c = 0; c < n; ++c) {
        const double Tc = T + dT * c;
        for (std::size_t i = 0; i < cycle.size(); ++i) {
            const char s = cycle[i];
            const double v = s == '-' ? -(0.5 + grow * c) : s == 'r' ? 1.0 : 2.0 + grow * c;
            m.push_back({t + Tc * static_cast<double>(i) / static_cast<double>(cycle.size()), s, v});
        }
        t += Tc;
    }
    return m;
}

solver::WindowMotion motion(const std::vector<Mark>& m, double rtol = 1e-3) { return solver::classify_marks(m, rtol); }

// The Thue–Morse word on {+, -}: overlap-free (Thue 1912), so no factor of length 2q + 1 has
// period q: any window of it has no symbol period at all.
std::string thue_morse(int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += (__builtin_popcount(static_cast<unsigned>(i)) % 2) ? '-' : '+';
    return s;
}

solver::Trace trace_of(std::vector<Mark> m) {
    solver::Trace t;
    t.marks = std::move(m);
    return t;
}

}  // namespace

TEST_CASE("classify: one synthetic mark sequence per motion type", "[classify]") {
    SECTION("P1_slip and P1_stick: one impact per cycle, without and with stick") {
        auto w = motion(cycles("+", 6, 0.0, 4.0));
        CHECK(w.cls == OrbitClass::P1_slip);
        CHECK(w.pattern == "+");
        CHECK(w.settled);
        CHECK(w.period == Approx(4.0));
        CHECK(w.cycle_drift == Approx(0.0).margin(1e-15));
        w = motion(cycles("s+", 4, 0.0, 3.0));  // starts mid-cycle: the pattern is rotated to its impact
        CHECK(w.cls == OrbitClass::P1_stick);
        CHECK(w.pattern == "+s");
    }
    SECTION("P2_slip and P2_stick: one impact at each stop") {
        CHECK(motion(cycles("+-", 4, 0.0, 3.3)).cls == OrbitClass::P2_slip);
        const auto w = motion(cycles("-s+", 3, 0.0, 3.0));
        CHECK(w.cls == OrbitClass::P2_stick);
        CHECK(w.pattern == "+-s");
    }
    SECTION("P0_stick: stick-slip without impacts") {
        const auto w = motion(cycles("s", 5, 0.0, 2.0));
        CHECK(w.cls == OrbitClass::P0_stick);
        CHECK(w.period == Approx(2.0));
    }
    SECTION("P0_slip and steady_slip: no impact, stick or rest; three maxima or fewer") {
        auto w = motion(cycles("m", 5, 0.0, M_PI));
        CHECK(w.cls == OrbitClass::P0_slip);
        CHECK(w.pattern == "m");
        CHECK(w.settled);
        CHECK(w.period == Approx(M_PI));
        CHECK(motion(cycles("m", 3, 0.0, M_PI)).cls == OrbitClass::P0_slip);
        CHECK(motion(cycles("m", 2, 0.0, M_PI)).cls == OrbitClass::steady_slip);
        CHECK(motion({}).cls == OrbitClass::steady_slip);
        // turning points do not count beside impacts: "+m" cycles are one-impact motion
        CHECK(motion(cycles("+m", 4, 0.0, 4.0)).cls == OrbitClass::P1_slip);
    }
    SECTION("periodic_other: any other repeating pattern, and any cycle with a rest") {
        const auto w = motion(cycles("++-", 4, 0.0, 6.0));
        CHECK(w.cls == OrbitClass::periodic_other);
        CHECK(w.pattern == "++-");
        CHECK(motion(cycles("+r", 4, 0.0, 5.0)).cls == OrbitClass::periodic_other);
        CHECK(motion(cycles("sr", 4, 0.0, 5.0)).cls == OrbitClass::periodic_other);
    }
    SECTION("sparse: no period and fewer than five symbols") {
        CHECK(motion(cycles("+-", 2, 0.0, 4.0)).cls == OrbitClass::sparse);  // "+-+-": q = 2 needs 5 symbols
        CHECK(motion(cycles("+", 2, 0.0, 4.0)).cls == OrbitClass::sparse);   // q = 1 needs 3
        const auto w = motion(cycles("+", 1, 0.0, 4.0));
        CHECK(w.cls == OrbitClass::sparse);
        CHECK(std::isnan(w.period));
        CHECK(!w.settled);
        CHECK(motion(cycles("+", 3, 0.0, 4.0)).cls == OrbitClass::P1_slip);  // three are enough for q = 1
    }
    SECTION("irregular: no period up to 32 and at least five symbols") {
        for (int n : {5, 9, 40, 200}) {
            std::vector<Mark> m;
            const std::string tm = thue_morse(n);
            for (int i = 0; i < n; ++i) m.push_back({1.0 * i, tm[static_cast<std::size_t>(i)], 1.0});
            const auto w = motion(m);
            INFO("Thue-Morse word of length " << n << ": " << tm);
            CHECK(w.cls == OrbitClass::irregular);
            CHECK(std::isnan(w.period));
            CHECK(w.pattern.size() == std::min<std::size_t>(8, tm.size()));  // the last symbols as they came
        }
    }
}

TEST_CASE("classify: a settled and an unsettled run of the same pattern", "[classify]") {
    // Two-impact motion whose cycle grows by d per cycle: the same type, not settled, and the drift
    // is d over the mean of the last 8 cycles (least-squares slope of a linear sequence: exactly d).
    const double T = 3.3, d = 3.3e-3;
    const auto settled = motion(cycles("+-", 12, 0.0, T));
    const auto drifting = motion(cycles("+-", 12, 0.0, T, d));
    CHECK(settled.cls == OrbitClass::P2_slip);
    CHECK(drifting.cls == OrbitClass::P2_slip);
    CHECK(settled.settled);
    CHECK(!drifting.settled);
    CHECK(settled.pattern == drifting.pattern);
    // The last 8 cycle durations, measured between the last mark and the marks q = 2 before it.
    const auto m = cycles("+-", 12, 0.0, T, d);
    double mean = 0.0;
    for (std::size_t j = 0; j < 8; ++j) mean += (m[23 - 2 * j].tau - m[21 - 2 * j].tau) / 8.0;
    CHECK(drifting.cycle_drift == Approx(d / mean).epsilon(1e-9));
    // the period: the mean of the last two cycles, (t[n−1] − t[n−1−2q])/2
    CHECK(drifting.period == Approx(0.5 * (m[23].tau - m[19].tau)).epsilon(1e-12));
    // values that drift while the times repeat: not settled either
    CHECK(!motion(cycles("+-", 12, 0.0, T, 0.0, 0.01)).settled);
    // a rtol looser than the change across the window accepts the drifting run
    CHECK(motion(cycles("+-", 12, 0.0, T, d), 0.05).settled);
    // fewer than three cycles: no drift
    CHECK(std::isnan(motion(cycles("+-", 2, 0.0, T)).cycle_drift));
    CHECK(std::isnan(motion(cycles("+", 3, 0.0, T)).cycle_drift));
    CHECK(std::isfinite(motion(cycles("+", 4, 0.0, T)).cycle_drift));
}

TEST_CASE("classify: end states take precedence, failed > runaway > contact_lost > rest_at_stop", "[classify]") {
    solver::ClassifyOptions opt;
    opt.window = 30.0;
    solver::Trace t = trace_of(cycles("+-", 40, 0.0, 3.0));
    CHECK(solver::classify(t, 100.0, opt).cls == OrbitClass::P2_slip);
    auto with = [&](bool failed, bool runaway, bool open, bool rest) {
        solver::Trace u = t;
        u.end = {failed, runaway, open, rest};
        return solver::classify(u, 100.0, opt);
    };
    CHECK(with(true, true, true, true).cls == OrbitClass::failed);
    CHECK(with(false, true, true, true).cls == OrbitClass::runaway);
    CHECK(with(false, false, true, true).cls == OrbitClass::contact_lost);
    CHECK(with(false, false, false, true).cls == OrbitClass::rest_at_stop);
    const auto r = with(false, false, false, true);
    CHECK(!r.settled);  // an end state is no motion: no settledness, no period; the pattern stays
    CHECK(std::isnan(r.period));
    CHECK(r.pattern == "+-");
    CHECK(solver::is_end_state(OrbitClass::runaway));
    CHECK(!solver::is_end_state(OrbitClass::sparse));
}

TEST_CASE("classify: the timeline windows tile the horizon, each with its own marks and end state", "[classify]") {
    solver::ClassifyOptions opt;
    opt.timeline = 10;
    // [0, 50): two-impact motion (period 3), [50, 100]: one-impact motion (period 2.5)
    std::vector<Mark> m = cycles("+-", 16, 1.0, 3.0);
    const auto p1 = cycles("+", 20, 50.5, 2.5);
    m.insert(m.end(), p1.begin(), p1.end());
    solver::Trace t = trace_of(m);
    using C = solver::StateChange::Kind;
    t.changes = {{58.0, C::ContactOpen}, {60.0, C::ContactClose},  // open at the end of [50, 60] only
                 {75.0, C::RestBegin}, {80.0, C::RestEnd}};        // a rest that ends at the edge: not at rest
    auto o = solver::classify(t, 100.0, opt);
    REQUIRE(o.timeline.size() == 10);
    for (int k = 0; k < 5; ++k) CHECK(o.timeline[static_cast<std::size_t>(k)] == OrbitClass::P2_slip);
    CHECK(o.timeline[5] == OrbitClass::P1_slip);  // [50, 60]: closed again at 60 (a change at the edge counts)
    CHECK(o.timeline[6] == OrbitClass::P1_slip);
    CHECK(o.timeline[7] == OrbitClass::P1_slip);  // [70, 80]: the rest ended at 80
    t.changes[3].tau = 81.0;
    o = solver::classify(t, 100.0, opt);
    CHECK(o.timeline[7] == OrbitClass::rest_at_stop);
    CHECK(o.timeline[8] == OrbitClass::P1_slip);
    t.changes[1].tau = 61.0;
    CHECK(solver::classify(t, 100.0, opt).timeline[5] == OrbitClass::contact_lost);
    // failed (and runaway) apply to the window where they happen and every later one
    t.fail_tau = 65.0;
    t.end.failed = true;
    o = solver::classify(t, 100.0, opt);
    CHECK(o.cls == OrbitClass::failed);
    CHECK(o.timeline[5] == OrbitClass::contact_lost);
    for (int k = 6; k < 10; ++k) CHECK(o.timeline[static_cast<std::size_t>(k)] == OrbitClass::failed);
    solver::Trace r = trace_of(m);
    r.runaway_tau = 30.0;  // exactly at an edge: the window that ends there and all after
    r.end.runaway = true;
    o = solver::classify(r, 100.0, opt);
    CHECK(o.timeline[1] == OrbitClass::P2_slip);
    for (int k = 2; k < 10; ++k) CHECK(o.timeline[static_cast<std::size_t>(k)] == OrbitClass::runaway);
}

TEST_CASE("classify: a mark at a window edge belongs to both windows, and marks out of order are sorted", "[classify]") {
    solver::ClassifyOptions opt;
    opt.timeline = 2;
    // impacts at 0, 2.5, 5, 7.5, 10: [0, 5] and [5, 10] each hold three of them
    std::vector<Mark> m;
    for (int i = 0; i <= 4; ++i) m.push_back({2.5 * i, '+', 2.0});
    auto o = solver::classify(trace_of(m), 10.0, opt);
    CHECK(o.timeline == std::vector<OrbitClass>{OrbitClass::P1_slip, OrbitClass::P1_slip});
    std::reverse(m.begin(), m.end());
    const auto r = solver::classify(trace_of(m), 10.0, opt);
    CHECK(r.timeline == o.timeline);
    CHECK(r.cls == o.cls);
    CHECK(solver::timeline_edges(100.0, 3) == std::vector<double>{0.0, 100.0 / 3, 200.0 / 3, 100.0});
}

namespace {
solver::Problem fig2a(double horizon) {
    solver::Problem pr;  // the defaults are the paper's Figure 2a values
    pr.solver.horizon = horizon;
    pr.classify.window = 30.0;
    return pr;
}

// The relative change per cycle of the durations between successive impacts at +1 in the window
// [from, to]: (last − first)/(cycles − 1)/mean, from the event list (not the classifier's fit).
double drift_from_events(const solver::SampleResult& r, double from) {
    std::vector<double> t, d;
    for (const auto& e : r.events)
        if (e.kind == solver::EventKind::Impact && e.stop == +1 && e.tau >= from) t.push_back(e.tau);
    for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
    double mean = 0.0;
    for (double x : d) mean += x / static_cast<double>(d.size());
    return (d.back() - d.front()) / static_cast<double>(d.size() - 1) / mean;
}
}  // namespace

TEST_CASE("classify: Figure 2a is unsettled P2_slip with its drift to tau = 100 and settles on a long horizon",
          "[classify][fig2a]") {
    const auto r = solver::solve(fig2a(100.0));
    REQUIRE(r.ok());
    CHECK(r.orbit.cls == OrbitClass::P2_slip);
    CHECK(r.orbit.pattern == "+-");
    CHECK(!r.orbit.settled);
    // The arrival speed at −1 grows and the cycle shortens: a drift of about −2e-3 per cycle, the
    // same as the plain first-to-last estimate from the impacts at +1 within 15 %.
    INFO("cycle drift " << r.orbit.cycle_drift << ", from the events " << drift_from_events(r, 70.0));
    CHECK(r.orbit.cycle_drift < -1e-3);
    CHECK(r.orbit.cycle_drift == Approx(drift_from_events(r, 70.0)).epsilon(0.15));
    CHECK(r.scalars.cycle_drift == r.orbit.cycle_drift);
    // Every window of width 10 already shows the two-impact motion.
    CHECK(std::all_of(r.orbit.timeline.begin(), r.orbit.timeline.end(), [](OrbitClass c) { return c == OrbitClass::P2_slip; }));
    // Over tau = 1000 the same motion has settled; its drift is below 1e-5 per cycle, and the
    // period is the one between the last two impacts at +1.
    const auto l = solver::solve(fig2a(1000.0));
    REQUIRE(l.ok());
    CHECK(l.orbit.cls == OrbitClass::P2_slip);
    CHECK(l.orbit.settled);
    CHECK(std::fabs(l.orbit.cycle_drift) < 1e-5);
    std::vector<double> plus;
    for (const auto& e : l.events)
        if (e.kind == solver::EventKind::Impact && e.stop == +1) plus.push_back(e.tau);
    CHECK(l.orbit.period == Approx(plus.back() - plus[plus.size() - 2]).epsilon(1e-4));
    // and by tau = 400 it has not (MODEL.md: the intervals still change in the fourth digit)
    CHECK(!solver::solve(fig2a(400.0)).orbit.settled);
}

TEST_CASE("classify: first-passage times from the solver's events", "[classify]") {
    auto pr = fig2a(60.0);
    pr.params.omega1 = 1.0;  // the bush comes to rest at +1 (as in the rest_at_stop case of test_mechanics)
    pr.params.k = 0.9;
    const auto r = solver::solve(pr);
    REQUIRE(r.ok());
    CHECK(r.orbit.cls == OrbitClass::rest_at_stop);
    double first_rest = NAN;
    for (const auto& e : r.events)
        if (e.kind == solver::EventKind::RestBegin && std::isnan(first_rest)) first_rest = e.tau;
    CHECK(r.scalars.tau_rest == first_rest);
    CHECK(std::isnan(r.scalars.tau_contact_lost));
    CHECK(std::isnan(solver::solve(fig2a(50.0)).scalars.tau_first_stick));
    // a start in stick is a first stick at tau = 0
    auto s = fig2a(10.0);
    s.params.omega0_sq = 1.5;
    s.params.omega1 = 0.3;
    s.params.x0 = 0.0;
    s.params.v0 = 0.3;
    const auto rs = solver::solve(s);
    REQUIRE(rs.ok());
    CHECK(rs.scalars.tau_first_stick == 0.0);
}
