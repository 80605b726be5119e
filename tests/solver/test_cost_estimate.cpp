// The event-rate estimate of `check` (model/cost_estimate.hpp, issue 15) against the solver: with
// a tiny omega1 (the unit slip of a 0.2 m interference) the bush, carried to the stop by the shaft,
// bounces there every (1 + k)*omega1/h_U with three events per bounce, as the solver finds.
#include <catch2/catch.hpp>

#include <vector>

#include "tribomc/model/cost_estimate.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;

TEST_CASE("The estimated rebound cycle at a stop is the solver's, for a tiny omega1", "[cost]") {
    solver::Problem pr;
    pr.params.omega1 = 0.0025;  // ensembles/bronze-bush.toml with U0 = 0.2 m maps to omega1 = 0.00252, eps = 10.2
    pr.params.eps = 10.0;
    pr.params.omega0_sq = 2e-8;
    pr.params.x0 = 0.999;       // in stick, 1e-3 from the stop: it arrives at tau = 0.4
    pr.params.v0 = 0.0025;
    pr.solver.horizon = 2.0;
    const auto r = solver::solve(pr);
    REQUIRE(r.ok());
    std::vector<double> impacts;
    for (const auto& e : r.events)
        if (e.kind == solver::EventKind::Impact) impacts.push_back(e.tau);
    REQUIRE(impacts.size() > 100);
    const double measured = (impacts.back() - impacts.front()) / static_cast<double>(impacts.size() - 1);
    const model::EventRateEstimate est = model::estimate_event_rate(pr.params);
    CHECK(est.mechanism == "rebound at the stop");
    CHECK(est.cycle == Approx(measured).epsilon(0.01));
    const double rate = static_cast<double>(r.events.size()) / (pr.solver.horizon - impacts.front());
    CHECK(est.per_tau == Approx(rate).epsilon(0.02));
}

TEST_CASE("The estimate is an upper bound far below the warning for the paper's scenes", "[cost]") {
    model::Params fig2a;  // Figure 2a: about 0.55 events per unit tau measured (55 over tau = 100)
    const auto e = model::estimate_event_rate(fig2a);
    CHECK(e.per_tau >= 0.55);
    CHECK(e.per_tau * 100.0 < 1e3);
}
