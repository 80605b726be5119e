// Scenes in physical units (issue 7): [physical] parsed and mapped, [model]/[physical]
// exclusivity, uncertain physical inputs mapped per sample, check's views with units.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "tribomc/io/json.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

using namespace tribomc;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

namespace {

const char* kBronze = TRIBOMC_SOURCE_DIR "/ensembles/bronze-bush.toml";

// The bronze bush's mechanical keys only (heat, wear and initial state left to [model]).
const std::string kMechanics = R"(
[physical]
R1 = 0.02
R2 = 0.028
B2 = 6.285e-3
k2 = 1.0e7
Delta_phi = 2.0e-3
Omega = 40.0
F0 = 0.08
kappa = 2.5e-3
V_min = 2.4
E1 = 210.0e9
nu1 = 0.3
U0 = 0.2e-6
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
        (void)io::parse_scene(text, "<test>", sets);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("The bronze-bush scene maps its physical values to the hand-checked parameters", "[io][physical]") {
    const io::Scene s = io::load_scene(kBronze);
    REQUIRE(s.has_physical());
    const auto& q = s.problem.params;
    CHECK_THAT(q.omega1, WithinRel(2.52013, 1e-5));
    CHECK_THAT(q.eps, WithinRel(0.0101745, 1e-5));
    CHECK_THAT(q.omega0_sq, WithinRel(0.0198059, 1e-5));
    CHECK_THAT(q.eta0, WithinRel(-2.0, 1e-14));
    CHECK_THAT(q.Bi, WithinRel(10.0, 1e-14));
    CHECK_THAT(q.gamma1, WithinRel(1.3104e-4, 1e-12));
    CHECK_THAT(q.kw, WithinRel(4.2e-7 / 0.52, 1e-12));
    CHECK(q.x0 == -1.0);
    CHECK(q.k == 0.987);
    // Heat and wear are implied by the mapped gamma1, kw.
    CHECK(s.problem.effects.heat);
    CHECK(s.problem.effects.wear);
    // The uncertain inputs are physical keys, in key order.
    CHECK(s.input_names() == std::vector<std::string>{"Omega", "K_w"});
    const auto sc = io::nominal_scales(s);
    REQUIRE(sc);
    CHECK_THAT(sc->P_star, WithinRel(42000.0 / 0.0104, 1e-14));
}

TEST_CASE("A parameter from both [model] and [physical] is an error naming both keys", "[io][physical]") {
    CHECK(error_of("[model]\nomega1 = 2.5\n" + kMechanics) ==
          "model.omega1 = 2.5: given in both [model] and [physical] (physical.Omega) (allowed: model.omega1 or "
          "physical.Omega, not both (with [physical], omega1 follows from eq. 15))");
    CHECK_THAT(error_of(kMechanics, {"model.eps=0.01"}), Contains("model.eps = 0.01: given in both [model] and [physical] (physical.kappa)"));
    // With the heat keys, gamma1 is derived too; without them it may come from [model].
    const std::string heat = "alpha1 = 12e-6\nlambda1 = 45.0\na1 = 1.2e-5\nalpha_T = 22500.0\neta = 0.5\n";
    CHECK_THAT(error_of("[model]\ngamma1 = 0.2\n" + kMechanics + heat), Contains("model.gamma1 = 0.2: given in both"));
    CHECK(error_of("[model]\ngamma1 = 0.2\n" + kMechanics).empty());
    CHECK_THAT(error_of(kMechanics + "[uncertain.omega1]\ndistribution = \"uniform\"\nlower = 2.0\nupper = 3.0\n"),
               Contains("uncertain.omega1 = [uncertain.omega1]: model.omega1 is derived from [physical] (physical.Omega)"));
}

TEST_CASE("Switching heat or wear off in a [physical] scene says which physical keys to leave out", "[io][physical]") {
    const std::string heat = "alpha1 = 12e-6\nlambda1 = 45.0\na1 = 1.2e-5\nalpha_T = 22500.0\neta = 0.5\n";
    const std::string e = error_of(kMechanics + heat, {"effects.heat=false"});
    CHECK_THAT(e, Contains("effects.heat = false: contradicts gamma1 = "));
    CHECK_THAT(e, Contains("leave eta, alpha1, lambda1, a1 and alpha_T out of [physical]"));
    CHECK_THAT(error_of(kMechanics + "K_w = 1e-16\n", {"effects.wear=false"}), Contains("leave K_w out of [physical]"));
    CHECK(error_of(kMechanics, {"effects.heat=false"}).empty());  // no thermal keys: heat is off anyway
}

TEST_CASE("Physical values are checked with physical.KEY, value and range", "[io][physical]") {
    CHECK_THAT(error_of(kMechanics, {"physical.Omega=150.0"}),
               Contains("physical.Omega = 150: V0 = Omega*R1 = 3 m/s is above physical.V_min = 2.4 m/s"));
    CHECK_THAT(error_of(kMechanics, {"physical.nu1=0.5"}), Contains("physical.nu1 = 0.5: out of range (allowed: 0 <= nu1 < 0.5)"));
    CHECK_THAT(error_of(kMechanics, {"physical.Omegaa=1.0"}), Contains("physical.Omegaa"));
    CHECK_THAT(error_of(kMechanics, {"physical.Omegaa=1.0"}), Contains("did you mean physical.Omega?"));
    CHECK_THAT(error_of("[physical]\nR1 = 0.02\n"), Contains("physical.R2: missing (required in [physical])"));
    CHECK_THAT(error_of(kMechanics + "alpha1 = 12e-6\n"), Contains("physical.lambda1: missing (the heat keys"));
    CHECK_THAT(error_of("[uncertain.Omega]\ndistribution = \"uniform\"\nlower = 30.0\nupper = 50.0\n"),
               Contains("uncertain.Omega = [uncertain.Omega]: a physical input needs the scene in physical units"));
}

TEST_CASE("Uncertain physical inputs: support checked through the map, sampled in SI, mapped per sample", "[io][physical]") {
    // Omega up to 130 rad/s reaches V0 = 2.6 m/s > V_min: the upper bound is blamed.
    CHECK_THAT(error_of(kMechanics + "[uncertain.Omega]\ndistribution = \"uniform\"\nlower = 30.0\nupper = 130.0\n"),
               Contains("uncertain.Omega.upper = 130: "));
    // A normal nu1 leaves [0, 0.5): uq::check_support knows the physical ranges.
    CHECK_THAT(error_of(kMechanics + "[uncertain.nu1]\ndistribution = \"normal\"\nmean = 0.3\nstd = 0.01\n"),
               Contains("uncertain.nu1.distribution"));
    const io::Scene s = io::load_scene(kBronze);
    const std::vector<std::string> names = s.input_names();  // Omega, K_w
    model::Params q;
    const double row[] = {44.0, 3e-15};
    REQUIRE(io::sample_params(s, names, row, q).empty());
    // ω1 = Ω t*/Δφ with t* from f0 = 0.08 − 0.0025·44·0.02 = 0.0778; k^w linear in K_w.
    model::Physical ph = *s.physical;
    ph.Omega = 44.0;
    ph.K_w = 3e-15;
    const model::Params ref = model::to_dimensionless(ph, s.problem.params);
    CHECK(q.omega1 == ref.omega1);
    CHECK(q.eps == ref.eps);
    CHECK_THAT(q.kw, WithinRel(3.0 * 4.2e-7 / 0.52, 1e-12));
    CHECK_THAT(q.eta0, WithinRel((44.0 * 0.02 - 2.4) / (44.0 * 0.02), 1e-14));
    // A row outside the map's domain fails the sample with a reason (no throw).
    const double bad[] = {150.0, 1e-15};
    CHECK_THAT(io::sample_params(s, names, bad, q), Catch::Matchers::StartsWith("invalid_physical:Omega"));
    CHECK(io::param_varies(s, "omega1"));
    CHECK(io::param_varies(s, "kw"));
    CHECK_FALSE(io::param_varies(s, "Bi"));  // alpha_T, R1, lambda1 are fixed
    CHECK(io::dimensionless_input_names(s) ==
          std::vector<std::string>{"eps", "omega1", "omega0_sq", "eta0", "gamma1", "kw", "Bi", "omega_t", "x0", "v0"});
}

TEST_CASE("check's views: effective TOML with units parses again, JSON has params, physical, scales", "[io][physical]") {
    const io::Scene s = io::load_scene(kBronze);
    const std::string t = io::effective_toml(s);
    CHECK_THAT(t, Contains("[physical]"));
    CHECK_THAT(t, Contains("Omega = 40.0"));
    CHECK_THAT(t, Contains("# rad/s"));
    CHECK_THAT(t, Contains("omega1 = 2.52013 (varies),"));
    CHECK_THAT(t, Contains("t_star = 0.000126006 s,"));
    CHECK_THAT(t, Contains("P_star = 4.03846e+06 Pa"));
    // The derived keys are not in [model] (they would conflict), so the effective scene parses again.
    const io::Scene again = io::parse_scene(t, "<effective>");
    CHECK(again.problem.params.omega1 == s.problem.params.omega1);
    CHECK(again.problem.params.kw == s.problem.params.kw);
    CHECK(io::effective_toml(again, false) == io::effective_toml(s, false));  // comments say implied/explicit
    io::JsonWriter w;
    io::write_scene_json(w, s);
    const std::string j = w.str();
    CHECK_THAT(j, Contains("\"params\":{"));
    CHECK_THAT(j, Contains("\"physical\":{\"R1\":0.02"));
    CHECK_THAT(j, Contains("\"scales\":{\"t_star\":0.0001260"));
    CHECK_THAT(j, Contains("\"units\":{\"R1\":\"m\""));
    // A dimensionless scene has null physical, scales, units.
    io::JsonWriter w2;
    io::write_scene_json(w2, io::parse_scene("[model]\nk = 0.9\n", "<t>"));
    CHECK_THAT(w2.str(), Contains("\"physical\":null,\"scales\":null,\"units\":null"));
}
