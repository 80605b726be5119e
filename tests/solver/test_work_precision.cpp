// The accuracy–cost study (work_precision.hpp): a tiny sweep on a short Figure 3 scene.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tribomc/solver/work_precision.hpp"

using namespace tribomc;
using namespace tribomc::solver;

namespace {

Problem short_fig3() {
    Problem p;
    p.params.gamma1 = 0.2;
    p.effects.heat = true;
    p.solver.horizon = 3.0;
    p.outputs.grid_start = 0.0;
    p.outputs.grid_stop = 3.0;
    p.outputs.grid_points = 31;
    return p;
}

std::vector<std::string> split(const std::string& s, char c) {
    std::vector<std::string> out;
    std::string item;
    std::stringstream ss(s);
    while (std::getline(ss, item, c)) out.push_back(item);
    if (!s.empty() && s.back() == c) out.emplace_back();
    return out;
}

}  // namespace

TEST_CASE("compare: MODEL.md's norm per series and matched event times", "[work_precision]") {
    SampleResult a, b;
    b.series.p = {1.0, 2.0, 0.0};
    a.series.p = {1.1, 2.0, 1e-4};
    b.series.theta = {0.5, 0.5, 0.5};
    a.series.theta = {0.5, 0.5, 0.5};
    b.events = {{1.0, EventKind::Impact, 1}, {2.0, EventKind::StickBegin, 0}};
    a.events = {{1.001, EventKind::Impact, 1}, {2.0, EventKind::StickEnd, 0}};
    const ErrorNorm e = compare(a, b);
    CHECK(e.p == Approx(0.1));       // |1.1 − 1|/1, and 1e-4/max(0, 1e-3) = 0.1 as well
    CHECK(e.theta == 0.0);
    CHECK(std::isnan(e.wear));       // not recorded
    CHECK(e.events == Approx(1e-3));  // the second pair differs in kind: not matched
    CHECK(e.unmatched == 2);
    CHECK(std::isinf(e.headline()));
}

TEST_CASE("work-precision: a tiny sweep writes the CSV columns and the error falls as each knob tightens",
          "[work_precision]") {
    StudyOptions o;
    o.sweeps = {{"rk", {1e-2, 1e-6}}, {"modal-quasistatic", {5, 40}}, {"pde", {6, 16}}, {"direct", {0.1, 0.025}}};
    o.repeats = 1;
    o.ref_method = "modal-memory";
    o.ref_value = 200;
    o.confirm_method = "pde";
    o.confirm_value = 120;
    const Study st = run_study(short_fig3(), o);
    REQUIRE(st.reference.ok());
    REQUIRE(st.rows.size() == 3 + 8);
    CHECK(st.rows[0].method == "reference");
    CHECK(st.rows[1].method == "confirm");
    CHECK(st.rows[2].method == "default");
    // The two reference methods agree far below the errors being measured.
    CHECK(st.rows[1].err.p < 3e-8);
    CHECK(st.rows[1].err.theta < 3e-8);
    CHECK(st.rows[1].err.unmatched == 0);
    // Default settings reach the 1e-6 target on p (issue 3 item 8).
    CHECK(st.rows[2].err.p < 1e-6);
    for (std::size_t i = 3; i < st.rows.size(); i += 2) {
        const StudyRow &loose = st.rows[i], &tight = st.rows[i + 1];
        INFO(loose.method << ": " << loose.err.headline() << " -> " << tight.err.headline());
        REQUIRE(loose.method == tight.method);
        CHECK(loose.ok);
        CHECK(tight.ok);
        CHECK(tight.err.headline() < loose.err.headline() / 5.0);
        // The cost axis: each knob buys its accuracy with deterministic work the rows record —
        // the modal and PDE rows run with the modes or points asked for, the tolerance and step
        // rows take more steps when tightened.
        if (loose.method == "modal-quasistatic" || loose.method == "pde") {
            CHECK(loose.work.modes == static_cast<int>(loose.value));
            CHECK(tight.work.modes == static_cast<int>(tight.value));
        } else {
            CHECK(tight.work.steps > loose.work.steps);
        }
        // The solving thread's CPU time cannot exceed the wall time it ran in (clock units agree).
        CHECK(tight.cpu_median <= 1.01 * tight.wall_median + 1e-3);
    }
    std::ostringstream csv;
    write_csv(st, csv);
    const auto lines = split(csv.str(), '\n');
    REQUIRE(lines.size() >= st.rows.size() + 1);
    const auto head = split(lines[0], ',');
    CHECK(lines[0] == csv_header());
    CHECK(head.size() == 19);
    CHECK(head[10] == "cpu_median_s");
    CHECK(head[3] == "err_p");
    CHECK(head[4] == "err_theta");
    CHECK(head[8] == "wall_median_s");
    for (std::size_t i = 1; i <= st.rows.size(); ++i) CHECK(split(lines[i], ',').size() == head.size());
    CHECK(lines[4].rfind("rk,rtol,0.01,", 0) == 0);
}

TEST_CASE("work-precision: an unknown method is rejected by name", "[work_precision]") {
    CHECK_THROWS_WITH(knob_of("spectral"), Catch::Contains("spectral"));
    CHECK(knob_of("direct") == "direct_step");
}

TEST_CASE("post-impact theta errors: one row per impact, small for the reference against itself refined",
          "[work_precision]") {
    Problem base = short_fig3();
    base.solver.horizon = 5.0;
    base.outputs.grid_stop = 5.0;
    base.outputs.grid_points = 51;
    const Problem ref = with_setting(base, "modal-memory", 200, 1e-12);
    const auto good = post_impact_errors(with_setting(base, "modal-memory", 120, 1e-12), ref);
    const auto bad = post_impact_errors(with_setting(base, "modal-quasistatic", 20, 1e-10), ref);
    REQUIRE(good.size() == 2);  // impacts at τ ≈ 1.85 and 4.69
    REQUIRE(bad.size() == good.size());
    CHECK(good[0].tau == Approx(1.8509).margin(1e-3));
    for (std::size_t i = 0; i < good.size(); ++i) {
        CHECK(good[i].err_theta < 5e-8);  // measured 7e-9, 5e-9
        // MODEL.md: the quasi-static tail misses θ right after a flux jump (~1e-2 with few modes)
        CHECK(bad[i].err_theta > 1e-3);
        CHECK(good[i].theta_ref > 0.0);
    }
}
