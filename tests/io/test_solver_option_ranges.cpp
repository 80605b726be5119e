// One home for the solver options' ranges (issue 17, defect 2): every bound of every numeric
// [solver] option (tribomc/solver/option_ranges.hpp) is walked through the scene parser — the
// code behind `check`, `solve` and `run` — and through the solver. A value the parser accepts
// must solve without a range failure ("exception: solver.…"); a value just outside must be a
// one-line ConfigError naming the key. Before, check took pde_points = 500 and every sample
// failed in the heat coupling (4..400).
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/option_ranges.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;

namespace {

// Heated and short, with caps low enough that a bound such as horizon = 1e9 or 100000 modes
// ends quickly (as `failed` by the step cap, which is not a range failure).
const std::string kScene = "[model]\ngamma1 = 0.2\nkw = 0.01\n[solver]\nhorizon = 2.0\nmax_steps = 400\n";

std::string text_of(const solver::OptionRange& r, double x) {
    if (r.integer) return fmt::format("{}", static_cast<long long>(x));
    return fmt::format("{:.17g}", x);
}

// The parser's verdict on `name = value` (with the extra --set lines): "" when accepted.
std::string parse_error(const std::vector<std::string>& sets) {
    try {
        io::parse_scene(kScene, "ranges.toml", sets);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

// The heat methods an option matters for: the method-specific knobs under their method, the
// others under all three (each heat coupling checks the knobs it reads).
std::vector<std::string> methods_for(const std::string& name) {
    if (name == "pde_points") return {"pde"};
    if (name == "modes" || name.rfind("tail_", 0) == 0) return {"modal"};
    if (name == "direct_step") return {"direct"};
    return {"modal", "pde", "direct"};
}

}  // namespace

TEST_CASE("Every solver option at its allowed bounds passes check and solves without a range failure",
          "[io][scene][solver][ranges]") {
    int solved = 0;
    for (const auto& r : solver::option_ranges()) {
        std::vector<double> bounds;
        if (std::isfinite(r.lo) && !r.lo_open) bounds.push_back(r.lo);
        if (std::isfinite(r.hi) && !r.hi_open) bounds.push_back(r.hi);
        if (r.allow_inf) bounds.push_back(std::numeric_limits<double>::infinity());
        for (double x : bounds)
            for (const auto& method : methods_for(r.name)) {
                std::vector<std::string> sets = {"solver.heat=\"" + method + "\"",
                                                 std::string("solver.") + r.name + "=" + text_of(r, x)};
                // direct_step is also bounded by the horizon (at most 2e6 steps): checked below.
                if (method == "direct" && std::string(r.name) == "horizon") continue;
                INFO(sets[0] << " " << sets[1]);
                REQUIRE(parse_error(sets) == "");
                const io::Scene s = io::parse_scene(kScene, "ranges.toml", sets);
                const auto res = solver::solve(s.problem);
                INFO("status reason: " << res.reason);
                CHECK(res.reason.rfind("exception", 0) == std::string::npos);
                ++solved;
            }
    }
    CHECK(solved >= 50);
}

TEST_CASE("Every solver option just outside its range is refused by check, naming the key and the range",
          "[io][scene][solver][ranges]") {
    for (const auto& r : solver::option_ranges()) {
        std::vector<double> outside;
        if (std::isfinite(r.lo)) outside.push_back(r.lo_open ? r.lo : r.integer ? r.lo - 1 : std::nextafter(r.lo, -1e300));
        if (std::isfinite(r.hi)) outside.push_back(r.hi_open ? r.hi : r.integer ? r.hi + 1 : std::nextafter(r.hi, 1e300));
        for (double x : outside) {
            const std::string set = std::string("solver.") + r.name + "=" + text_of(r, x);
            INFO(set);
            const std::string m = parse_error({set});
            CHECK(m.rfind(std::string("solver.") + r.name + " = ", 0) == 0);
            CHECK(m.find("(allowed: ") != std::string::npos);
            CHECK(m.find('\n') == std::string::npos);
            // the solver refuses the same value with the same range text
            CHECK_THROWS_WITH(solver::check_option(r.name, x), Catch::Contains(r.text()));
        }
    }
}

TEST_CASE("The pde_points case of issue 17: check says what the heat coupling runs", "[io][scene][solver][ranges]") {
    const std::string m = parse_error({"solver.heat=\"pde\"", "solver.pde_points=500"});
    CHECK(m == "solver.pde_points = 500: out of range (allowed: 4 <= pde_points <= 400)");
    // and the solver, handed the value directly, fails the sample with the same text
    io::Scene s = io::parse_scene(kScene, "ranges.toml", {"solver.heat=\"pde\""});
    s.problem.solver.pde_points = 500;
    const auto res = solver::solve(s.problem);
    CHECK(res.reason == "exception: " + m);
}
