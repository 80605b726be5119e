// Scene files that load: defaults, types, --set precedence, implied effects, canonical text and
// round trips, uncertain-input order, design defaults, the JSON view, the Figure 2a scene.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

using namespace tribomc;
using io::parse_scene;
using io::Scene;

namespace {

Scene parse(const std::string& text, const std::vector<std::string>& sets = {}) { return parse_scene(text, "test.toml", sets); }

// A scene using every section, for round trips.
const std::string kRich = R"(
[model]
eps = 0.012
omega1 = 2
k = 0.95
gamma1 = 0.2
h_U = { times = [0, 5, 10], values = [0.0, 1.0, 0.5] }

[solver]
horizon = 50
rtol = 1e-9
modes = 40
tail = "quasistatic"

[classify]
window = 10

[outputs]
times = [1, 2.5]
grid = { start = 10, stop = 50, points = 5 }
series = ["p", "theta"]
events = true
exceed = { theta_max = 1.5, p_max = [1.1, 1.2] }

[uncertain.k]
distribution = "uniform"
lower = 0.9
upper = 1.0

[uncertain.gamma1]
distribution = "triangular"
lower = 0.1
mode = 0.2
upper = 0.4

[uncertain.omega0_sq]
distribution = "truncnormal"
mean = 0.02
std = 0.01
lower = 0
upper = inf

[correlation]
inputs = ["k", "gamma1"]
rank = [[1.0, 0.3], [0.3, 1.0]]

[design]
kind = "sobol"
samples = 256
seed = 42

[design.target]
output = "theta_max"
ci_halfwidth = 0.01

[sensitivity]
bootstrap = 50
level = 0.9
outputs = ["theta_max", "orbit:P1_slip"]

[regime]
inputs = ["k", "gamma1"]
bins = 8
)";

}  // namespace

TEST_CASE("An all-default scene has the struct defaults", "[io][scene]") {
    const Scene s = parse("[model]\n");
    const model::Params p;
    const solver::SolverOptions o;
    CHECK(s.problem.params.kind == model::ModelKind::Bush);
    for (const auto& name : model::scalar_param_names())
        CHECK(model::get_param(s.problem.params, name) == model::get_param(p, name));
    CHECK(s.problem.params.h_U.kind == model::LoadHistory::Kind::Step);
    CHECK(s.problem.solver.horizon == o.horizon);
    CHECK(s.problem.solver.rtol == o.rtol);
    CHECK(s.problem.solver.modes == o.modes);
    CHECK(s.problem.solver.max_events == o.max_events);
    CHECK(s.problem.solver.chatter_speed == o.chatter_speed);
    CHECK(s.problem.classify.window == 0.0);
    CHECK(s.problem.outputs.grid().empty());
    CHECK(s.problem.effects.impacts);
    CHECK(s.problem.effects.stick);
    CHECK_FALSE(s.problem.effects.heat);
    CHECK_FALSE(s.problem.effects.wear);
    CHECK_FALSE(s.problem.effects.events);
    CHECK_FALSE(s.problem.effects.series);
    CHECK(s.uncertain.empty());
    CHECK_FALSE(s.correlation);
    CHECK_FALSE(s.regime);
    CHECK_FALSE(s.target.enabled);
    CHECK(s.design.kind == uq::DesignKind::MC);
    CHECK(s.design.samples == 1024);
    CHECK(s.design.seed == 1u);
    CHECK(io::planned_runs(s) == 1024);
    CHECK(s.text == "[model]\n");
}

TEST_CASE("Integers are accepted for floats and integral floats for integers", "[io][scene]") {
    const Scene s = parse("[model]\nk = 1\nomega1 = 3\n[design]\nsamples = 4096.0\n[solver]\nmodes = 2e1\n");
    CHECK(s.problem.params.k == 1.0);
    CHECK(s.problem.params.omega1 == 3.0);
    CHECK(s.design.samples == 4096);
    CHECK(s.problem.solver.modes == 20);
}

TEST_CASE("Load histories: unit step, constant, ramp and table", "[io][scene]") {
    using K = model::LoadHistory::Kind;
    CHECK(parse("[model]\nh_U = 1.0\n").problem.params.h_U.kind == K::Step);
    CHECK(parse("[model]\nh_U = 1\n").problem.params.h_U.kind == K::Step);
    const auto c = parse("[model]\nh_U = 0.5\n").problem.params.h_U;
    CHECK(c.kind == K::Table);
    CHECK(c(0.0) == 0.5);
    CHECK(c(7.0) == 0.5);
    const auto r = parse("[model]\nh_U = { ramp = 2.0 }\n").problem.params.h_U;
    CHECK(r.kind == K::Ramp);
    CHECK(r(1.0) == Approx(0.5).epsilon(1e-15));
    const auto t = parse("[model]\nh_U = { times = [0, 4], values = [0, 2] }\n").problem.params.h_U;
    CHECK(t.kind == K::Table);
    CHECK(t(1.0) == Approx(0.5).epsilon(1e-15));
    CHECK(t(9.0) == 2.0);
}

TEST_CASE("A --set overrides the file, a later --set wins, and its value is TOML or a bare string", "[io][scene][set]") {
    const std::string file = "[model]\nk = 0.9\n[design]\nkind = \"mc\"\n";
    CHECK(parse(file).problem.params.k == 0.9);
    CHECK(parse(file, {"model.k=0.95"}).problem.params.k == 0.95);
    CHECK(parse(file, {"model.k=0.95", "model.k = 0.97"}).problem.params.k == 0.97);
    const Scene s = parse(file, {"design.kind=lhs", "design.samples=4096", "solver.rtol=1e-8",
                                 "outputs.series=[\"p\",\"theta\"]", "model.h_U={ramp=2.0}",
                                 "uncertain.k.distribution=uniform", "uncertain.k.lower=0.9", "uncertain.k.upper=1"});
    CHECK(s.design.kind == uq::DesignKind::LHS);
    CHECK(s.design.samples == 4096);
    CHECK(s.problem.solver.rtol == 1e-8);
    CHECK(s.problem.outputs.series == std::vector<std::string>{"p", "theta"});
    CHECK(s.problem.effects.series);
    CHECK(s.problem.params.h_U.kind == model::LoadHistory::Kind::Ramp);
    CHECK(s.problem.params.h_U.ramp == 2.0);
    REQUIRE(s.uncertain.size() == 1);
    CHECK(s.uncertain[0].name == "k");
    CHECK(s.uncertain[0].lower == 0.9);
    CHECK(s.uncertain[0].upper == 1.0);
    // The scene as run contains the --set values.
    CHECK(s.text.find("samples = 4096") != std::string::npos);
    CHECK(s.text.find("kind = \"lhs\"") != std::string::npos);
    CHECK(s.text.find("[uncertain.k]") != std::string::npos);
}

TEST_CASE("A --set value with a newline cannot smuggle in other keys", "[io][scene][set]") {
    // "lhs\nsamples = 3" is not one TOML value: it is taken as a bare string, which is not a
    // design kind, so the error names design.kind and design.samples is never set.
    try {
        (void)parse("[design]\n", {"design.kind=\"lhs\"\nsamples = 3"});
        FAIL("no exception");
    } catch (const ConfigError& e) {
        CHECK(e.key() == "design.kind");
        CHECK(std::string(e.what()).find("samples = 3") != std::string::npos);
    }
}

TEST_CASE("Implied effects follow gamma1 and kw, and explicit switches are recorded", "[io][scene][effects]") {
    {
        const Scene s = parse("[model]\ngamma1 = 0.2\n");
        CHECK(s.problem.effects.heat);
        CHECK_FALSE(s.problem.effects.wear);
        CHECK_FALSE(s.effects_explicit.heat);
    }
    {
        const Scene s = parse("[model]\nkw = 0.01\n");
        CHECK(s.problem.effects.wear);
        CHECK_FALSE(s.problem.effects.heat);
    }
    {
        const Scene s = parse("[uncertain.gamma1]\ndistribution = \"uniform\"\nlower = 0\nupper = 0.3\n");
        CHECK(s.problem.params.gamma1 == 0.0);  // nominal stays 0
        CHECK(s.problem.effects.heat);          // but heat is on: gamma1 is uncertain
    }
    {
        const Scene s = parse("[uncertain.kw]\ndistribution = \"values\"\nvalues = [0, 0.01]\n");
        CHECK(s.problem.effects.wear);
    }
    {
        // heat = true with gamma1 = 0: allowed, the thermal solver runs with zero heating.
        const Scene s = parse("[effects]\nheat = true\nwear = true\n");
        CHECK(s.problem.effects.heat);
        CHECK(s.problem.effects.wear);
        CHECK(s.effects_explicit.heat);
        CHECK(s.effects_explicit.wear);
        CHECK_FALSE(s.effects_explicit.impacts);
    }
    {
        const Scene s = parse("[effects]\nimpacts = false\nstick = false\n");
        CHECK_FALSE(s.problem.effects.impacts);
        CHECK_FALSE(s.problem.effects.stick);
        CHECK(s.effects_explicit.impacts);
        CHECK(s.effects_explicit.stick);
    }
    {
        const Scene s = parse("[model]\ngamma1 = 0.2\n[effects]\nheat = true\n");  // consistent: fine
        CHECK(s.problem.effects.heat);
    }
    {
        const Scene s = parse("[outputs]\nevents = true\n");
        CHECK(s.problem.effects.events);
    }
}

TEST_CASE("Uncertain inputs are in canonical order, not file order", "[io][scene][uncertain]") {
    const Scene s = parse(
        "[uncertain.x0]\ndistribution = \"uniform\"\nlower = -1\nupper = 0\n"
        "[uncertain.k]\ndistribution = \"values\"\nvalues = [0.9, 0.95, 1.0]\n"
        "[uncertain.eps]\ndistribution = \"lognormal\"\nmu = -5\nsigma = 0.2\n"
        "[uncertain.omega1]\ndistribution = \"beta\"\nalpha = 2\nbeta = 3\nlower = 2\nupper = 3\n");
    CHECK(s.input_names() == std::vector<std::string>{"eps", "omega1", "k", "x0"});
    REQUIRE(s.find_uncertain("eps"));
    CHECK(s.find_uncertain("eps")->kind == uq::DistKind::LogNormal);
    CHECK(s.find_uncertain("eps")->sigma == 0.2);
    CHECK(s.find_uncertain("omega1")->alpha == 2.0);
    CHECK(s.find_uncertain("k")->values == std::vector<double>{0.9, 0.95, 1.0});
    CHECK_FALSE(s.is_uncertain("Bi"));
}

TEST_CASE("Test models take x1..xd inputs and default coefficients", "[io][scene][uncertain]") {
    const Scene g = parse("[model]\nkind = \"gfunction\"\n[uncertain.x8]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n"
                          "[uncertain.x2]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n");
    CHECK(g.problem.params.a_vec == std::vector<double>{0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0});
    CHECK(g.input_names() == std::vector<std::string>{"x2", "x8"});
    const Scene i = parse("[model]\nkind = \"ishigami\"\na = 5\nb = 0.2\n[design.target]\nci_halfwidth = 0.1\n");
    CHECK(i.problem.params.a == 5.0);
    CHECK(i.problem.params.b == 0.2);
    CHECK(i.target.output == "y");
    CHECK(io::output_names(model::ModelKind::Ishigami) == std::vector<std::string>{"y"});
}

TEST_CASE("Design defaults: grid points, target budget, regime and correlation", "[io][scene][design]") {
    const std::string two = "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\nupper = 1\n"
                            "[uncertain.eps]\ndistribution = \"uniform\"\nlower = 0.005\nupper = 0.02\n";
    {
        const Scene s = parse(two + "[design]\nkind = \"grid\"\n");
        CHECK(s.design.points == std::vector<int>{10, 10});
        CHECK(s.design.inputs == std::vector<std::string>{"eps", "k"});
        CHECK(io::planned_runs(s) == 100);
    }
    {
        const Scene s = parse(two + "[design]\nkind = \"grid\"\npoints = [5, 7]\n");
        CHECK(io::planned_runs(s) == 35);
    }
    {
        const Scene s = parse(two + "[design]\nkind = \"saltelli\"\nsamples = 128\nreplicates = 2\n");
        CHECK(io::planned_runs(s) == 128 * 4 * 2);
    }
    {
        // A grid sweeps one or two inputs (the others stay at their medians).
        const Scene s = parse(two + "[uncertain.x0]\ndistribution = \"uniform\"\nlower = -1\nupper = 0\n"
                                    "[design]\nkind = \"grid\"\npoints = 4\n");
        CHECK(s.design.points == std::vector<int>{4});
        CHECK(s.design.inputs == std::vector<std::string>{"eps"});
        CHECK(io::planned_runs(s) == 4);
        const Scene t = parse(two + "[design]\nkind = \"grid\"\ninputs = [\"k\"]\n");
        CHECK(t.design.points == std::vector<int>{10});
        CHECK(io::planned_runs(t) == 10);
    }
    {
        const Scene s = parse(two + "[design]\nkind = \"morris\"\ntrajectories = 12\n");
        CHECK(io::planned_runs(s) == 36);
    }
    {
        const Scene s = parse(two + "[design]\nsamples = 500\n[design.target]\nci_halfwidth = 0.002\n");
        CHECK(s.target.enabled);
        CHECK(s.target.output == "p_max");
        CHECK(s.target.budget == 8000);
    }
    {
        const Scene s = parse(two + "[regime]\n");
        REQUIRE(s.regime);
        CHECK(s.regime->inputs == std::vector<std::string>{"eps", "k"});
        CHECK(s.regime->bins == std::vector<int>{20, 20});
        CHECK(parse(two + "[regime]\nbins = 7\n").regime->bins == std::vector<int>{7, 7});
    }
    {
        const Scene s = parse(two + "[correlation]\n");
        REQUIRE(s.correlation);
        CHECK(s.correlation->inputs == std::vector<std::string>{"eps", "k"});
        CHECK(s.correlation->rank == std::vector<std::vector<double>>{{1.0, 0.0}, {0.0, 1.0}});
    }
}

TEST_CASE("Truncnormal admits infinite bounds", "[io][scene][uncertain]") {
    const Scene s = parse("[uncertain.Bi]\ndistribution = \"truncnormal\"\nmean = 10\nstd = 2\nlower = 1\nupper = inf\n");
    REQUIRE(s.uncertain.size() == 1);
    CHECK(std::isinf(s.uncertain[0].upper));
}

TEST_CASE("The scene text is canonical: comments, order and spacing do not change it", "[io][scene][text]") {
    const Scene a = parse("# comment\n[solver]\nrtol = 1e-8   # tight\nhorizon = 50\n\n[model]\nomega1 = 2.5\nk = 0.95\n");
    const Scene b = parse("[model]\nk=0.95\nomega1=2.5\n[solver]\nhorizon=50\nrtol=0.00000001\n");
    CHECK(a.text == b.text);
    CHECK(a.text == "[model]\nk = 0.95\nomega1 = 2.5\n\n[solver]\nhorizon = 50\nrtol = 1e-08\n");
    // Deterministic: the same input gives byte-identical text.
    CHECK(parse(kRich).text == parse(kRich).text);
}

TEST_CASE("Round trip: the scene text and the effective TOML parse back to the same scene", "[io][scene][text]") {
    const std::vector<std::string> scenes = {
        kRich,
        "[model]\n",
        "[model]\nkind = \"gfunction\"\na = [0, 1, 9]\n[uncertain.x1]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n"
        "[uncertain.x3]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n[design]\nkind = \"saltelli\"\nsamples = 64\n"
        "[design.target]\nst_width = 0.05\n",
        "[model]\nkind = \"ishigami\"\n[uncertain.x1]\ndistribution = \"uniform\"\nlower = -3.14159\nupper = 3.14159\n"
        "[design]\nkind = \"grid\"\npoints = 5\n",
        "[model]\nh_U = { ramp = 0.1 }\nx0 = 0.3\nv0 = -0.7\n[effects]\nstick = false\n[solver]\nheat = \"pde\"\n",
    };
    for (const auto& text : scenes) {
        INFO(text);
        const Scene s = parse(text);
        const Scene t = parse_scene(s.text, "text", {});
        CHECK(t.text == s.text);
        // Comments say "implied"/"explicit", which re-parsing the explicit text changes; compare without.
        const std::string eff = io::effective_toml(s, false);
        const Scene e = parse_scene(io::effective_toml(s), "effective", {});
        CHECK(io::effective_toml(e, false) == eff);  // a fixed point
        CHECK(io::effective_toml(t, false) == eff);
        CHECK(e.input_names() == s.input_names());
        CHECK(io::planned_runs(e) == io::planned_runs(s));
    }
}

TEST_CASE("The effective TOML lists every canonical parameter and marks implied effects", "[io][scene][text]") {
    const Scene s = parse("[model]\ngamma1 = 0.2\n[effects]\nwear = false\n");
    const std::string eff = io::effective_toml(s);
    for (const auto& name : model::scalar_param_names())
        if (name != "a" && name != "b") CHECK(eff.find("\n" + name + " = ") != std::string::npos);
    CHECK(eff.find("heat = true  # implied by model.gamma1") != std::string::npos);
    CHECK(eff.find("wear = false  # explicit") != std::string::npos);
    CHECK(eff.find("horizon = 100.0") != std::string::npos);
    CHECK(io::effective_toml(s, false).find('#') == std::string::npos);
}

TEST_CASE("The check JSON has params, effects, solver, design and uncertain", "[io][scene][json]") {
    const Scene s = parse(kRich);
    io::JsonWriter w;
    io::write_scene_json(w, s);
    REQUIRE(w.complete());
    const std::string j = w.str();
    CHECK(j.find("\"params\":{\"eps\":0.012,\"omega1\":2,\"omega0_sq\":0.02,\"eta0\":-2,\"k\":0.95,") != std::string::npos);
    CHECK(j.find("\"h_U\":{\"times\":[0,5,10],\"values\":[0,1,0.5]}") != std::string::npos);
    CHECK(j.find("\"effects\":{\"impacts\":true,\"stick\":true,\"heat\":true,\"wear\":false}") != std::string::npos);
    CHECK(j.find("\"solver\":{\"horizon\":50,\"path\":\"auto\",\"rtol\":1e-09,") != std::string::npos);
    CHECK(j.find("\"uncertain\":[{\"name\":\"omega0_sq\",\"distribution\":\"truncnormal\",\"lower\":0,\"upper\":null,"
                 "\"mean\":0.02,\"std\":0.01},{\"name\":\"k\",") != std::string::npos);
    CHECK(j.find("\"design\":{\"kind\":\"sobol\",\"samples\":256,\"seed\":42,\"replicates\":1,") != std::string::npos);
    CHECK(j.find("\"n_inputs\":3,\"runs\":256,\"target\":{\"output\":\"theta_max\",\"ci_halfwidth\":0.01,\"st_width\":0,"
                 "\"budget\":4096}") != std::string::npos);
    CHECK(j.find("\"regime\":{\"inputs\":[\"k\",\"gamma1\"],\"bins\":[8,8]}") != std::string::npos);
}

TEST_CASE("Key suggestions use edit distance", "[io][scene]") {
    CHECK(io::edit_distance("horizon", "horizon") == 0);
    CHECK(io::edit_distance("horzion", "horizon") == 1);  // a swap is one edit
    CHECK(io::edit_distance("kk", "k") == 1);
    CHECK(io::edit_distance("bi", "Bi") == 0);
    CHECK(io::edit_distance("omega0sq", "omega0_sq") == 1);
    CHECK(io::nearest_name("kk", {"kind", "k", "kw"}) == "k");
    CHECK(io::nearest_name("zzzzzz", {"kind", "k", "kw"}).empty());
}

TEST_CASE("The Figure 2a scene has the paper's values", "[io][scene][fig2a]") {
    const Scene s = io::load_scene(TRIBOMC_SOURCE_DIR "/ensembles/paper-fig2a.toml");
    const auto& p = s.problem.params;
    CHECK(p.eps == 0.01);
    CHECK(p.omega1 == 2.5);
    CHECK(p.omega0_sq == 0.02);
    CHECK(p.eta0 == -2.0);
    CHECK(p.k == 0.987);
    CHECK(p.x0 == -1.0);
    CHECK(p.v0 == 0.0);
    CHECK(p.h_U.kind == model::LoadHistory::Kind::Step);
    CHECK_FALSE(s.problem.effects.heat);
    CHECK_FALSE(s.problem.effects.wear);
    CHECK(s.problem.effects.impacts);
    CHECK(s.problem.effects.stick);
    CHECK(s.problem.solver.horizon == 100.0);
    const auto grid = s.problem.outputs.grid();
    REQUIRE(grid.size() == 2001);
    CHECK(grid.front() == 0.0);
    CHECK(grid.back() == 100.0);
    CHECK(grid[1] == Approx(0.05).epsilon(1e-14));
    // The contradiction the scene's comment promises.
    CHECK_THROWS_AS(io::load_scene(TRIBOMC_SOURCE_DIR "/ensembles/paper-fig2a.toml", {"model.gamma1=0.2"}), ConfigError);
    CHECK(io::load_scene(TRIBOMC_SOURCE_DIR "/ensembles/paper-fig2a.toml", {"model.gamma1=0.2", "effects.heat=true"})
              .problem.effects.heat);
}
