// The direct heat method's cost bound is a scene-level check (issue 6): horizon/direct_step <= 2e6
// and direct_step <= 1, enforced by io's validator (check_solver) with heat on and
// solver.heat = "direct", so `tribomc check` rejects what every sample would (heat_direct.cpp).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

using namespace tribomc;
using Catch::Matchers::Contains;

namespace {
const std::string kDirect = "[model]\ngamma1 = 0.5\n[solver]\nheat = \"direct\"\nhorizon = 100.0\n";

std::string error_of(const std::vector<std::string>& sets, std::string* key = nullptr) {
    try {
        io::parse_scene(kDirect, "direct.toml", sets);
    } catch (const ConfigError& e) {
        if (key) *key = e.key();
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("solver.direct_step is bounded by horizon/2e6 at the scene level", "[io][scene][errors]") {
    // horizon 100: the smallest step is 5e-5 (exactly 2e6 steps), accepted.
    CHECK(error_of({"solver.direct_step=5e-5"}).empty());
    CHECK(error_of({}).empty());  // the default 0.01: 1e4 steps
    std::string key;
    const std::string m = error_of({"solver.direct_step=4e-5"}, &key);
    CHECK(key == "solver.direct_step");
    CHECK(m == "solver.direct_step = 4e-05: 2500000 steps over the horizon, more than 2e6 (allowed: 5e-05 <= "
               "direct_step <= 1: horizon/direct_step <= 2e6 for solver.horizon = 100, as the direct heat method's "
               "cost grows with (horizon/step)^2)");
    // The bound follows the horizon.
    CHECK(error_of({"solver.direct_step=4e-5", "solver.horizon=80"}).empty());
    CHECK_THAT(error_of({"solver.direct_step=4e-5", "solver.horizon=81"}), Contains("4.05e-05 <= direct_step <= 1"));
}

TEST_CASE("solver.direct_step above 1 and a horizon past 2e6 are rejected with the direct heat method", "[io][scene][errors]") {
    CHECK_THAT(error_of({"solver.direct_step=2"}), Contains("solver.direct_step = 2: larger than 1"));
    CHECK_THAT(error_of({"solver.horizon=4e6"}),
               Contains("(allowed: none with solver.horizon = 4000000 > 2e6: use solver.heat = \"modal\" or \"pde\")"));
}

TEST_CASE("solver.direct_step is not checked when it is not used", "[io][scene][errors]") {
    // Heat off: the direct method never runs, its step does not matter.
    CHECK(error_of({"model.gamma1=0", "solver.direct_step=1e-6"}).empty());
    // Another heat method.
    CHECK(error_of({"solver.heat=\"modal\"", "solver.direct_step=1e-6"}).empty());
}
