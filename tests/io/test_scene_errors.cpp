// The bad-input corpus (issue 2 item 3, issue 6 item 1): every case is a scene text plus --set
// assignments that must be rejected with a ConfigError whose key is the dotted key path and
// whose one-line message contains the offending value and what is allowed.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

using tribomc::ConfigError;
using tribomc::io::parse_scene;

namespace {

struct BadCase {
    const char* name;
    std::string text;
    std::vector<std::string> sets;
    std::string key;                    // exact ConfigError::key()
    std::vector<std::string> contains;  // substrings of what(): the value, the allowed range, hints
};

const std::string kBase = "[model]\nk = 0.987\n";
const std::string kTwoInputs =
    "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\nupper = 1.0\n"
    "[uncertain.eps]\ndistribution = \"uniform\"\nlower = 0.005\nupper = 0.02\n";
const std::string kThreeInputs = kTwoInputs + "[uncertain.x0]\ndistribution = \"uniform\"\nlower = -1\nupper = 0\n";

std::vector<BadCase> corpus() {
    using S = std::vector<std::string>;
    return {
        // ---- not a scene at all --------------------------------------------------------------
        {"not TOML", "[model\nk = 1\n", {}, "bad.toml:1:7", {"not valid TOML", "TOML 1.0"}},
        {"empty file", "", {}, "bad.toml", {"empty scene", "at least one section"}},
        {"comments only", "# a scene\n\n# nothing else\n", {}, "bad.toml", {"empty scene"}},
        {"binary (NUL bytes)", std::string("[model]\nk = 1\0\x01\x02", 17), {}, "bad.toml", {"binary", "NUL", "UTF-8 TOML"}},
        {"invalid UTF-8", "[model]\nkind = \"bu\xffsh\"\n", {}, "bad.toml:2:10", {"not valid TOML", "utf-8"}},
        {"float literal overflows", "[solver]\nhorizon = 1e400\n", {}, "bad.toml:2:16", {"not valid TOML", "1e400"}},
        {"duplicate key", "[model]\nk = 0.9\nk = 0.95\n", {}, "bad.toml:3:5", {"not valid TOML", "redefine"}},
        // ---- unknown keys, with suggestions ---------------------------------------------------
        {"unknown model key", kBase + "kk = 0.95\n", {}, "model.kk", {"0.95", "did you mean model.k?", "keys of [model]"}},
        {"unknown model key, case", kBase + "bi = 5\n", {}, "model.bi", {"did you mean model.Bi?"}},
        {"unknown solver key", "[solver]\nhorzion = 50\n", {}, "solver.horzion", {"50", "did you mean solver.horizon?"}},
        {"unknown section", "[modle]\nk = 0.9\n", {}, "modle", {"did you mean model?", "sections [model]"}},
        {"section key at top level", "horizon = 3\n", {}, "horizon", {"3", "did you mean solver.horizon?"}},
        {"unknown h_U key", kBase + "h_U = { rmp = 2 }\n", {}, "model.h_U.rmp", {"did you mean model.h_U.ramp?"}},
        {"unknown exceed scalar", "[outputs]\nexceed = { theta_mx = 1.5 }\n", {}, "outputs.exceed.theta_mx",
         {"1.5", "did you mean outputs.exceed.theta_max?"}},
        {"unknown uncertain input", "[uncertain.kk]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n", {}, "uncertain.kk",
         {"did you mean uncertain.k?", "eps, omega1"}},
        {"unknown distribution key", "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\nupper = 1\nlowr = 0\n", {},
         "uncertain.k.lowr", {"did you mean uncertain.k.lower?"}},
        {"unknown design key", "[design]\nsamples = 64\nseeed = 3\n", {}, "design.seeed", {"3", "did you mean design.seed?"}},
        // ---- wrong types ------------------------------------------------------------------------
        {"string for a float", kBase + "eps = \"small\"\n", {}, "model.eps", {"\"small\"", "wrong type: a string", "eps >= 0"}},
        {"float for an integer", "[design]\nsamples = 10.5\n", {}, "design.samples", {"10.5", "not an integer", "1 <= samples <= 1000000000"}},
        {"string for an integer", "[solver]\nmodes = \"many\"\n", {}, "solver.modes", {"\"many\"", "1 <= modes <= 100000"}},
        {"integer for a boolean", "[effects]\nheat = 1\n", {}, "effects.heat", {"1", "true or false"}},
        {"scalar for h_U table", kBase + "h_U = \"step\"\n", {}, "model.h_U", {"\"step\"", "ramp = tau_r > 0"}},
        {"section as a value", "model = 3\n", {}, "model", {"3", "a table [model]"}},
        {"uncertain input as a value", "[uncertain]\nk = 0.9\n", {}, "uncertain.k", {"0.9", "expected a table"}},
        {"series not a list of strings", "[outputs]\nseries = [1, 2]\n", {}, "outputs.series[0]", {"1", "\"p\", \"theta\""}},
        // ---- NaN, inf, huge ---------------------------------------------------------------------
        {"NaN parameter", kBase + "omega1 = nan\n", {}, "model.omega1", {"nan", "not a finite number", "omega1 > 0"}},
        {"inf parameter", kBase + "eps = inf\n", {}, "model.eps", {"inf", "not a finite number"}},
        {"huge horizon", "[solver]\nhorizon = 1e300\n", {}, "solver.horizon", {"1e+300", "0 < horizon <= 1000000000"}},
        {"huge integer", "[design]\nsamples = 9223372036854775807\n", {}, "design.samples",
         {"9223372036854775807", "1 <= samples <= 1000000000"}},
        // ---- out-of-range model values ----------------------------------------------------------
        {"k above 1", "[model]\nk = 1.5\n", {}, "model.k", {"1.5", "0 <= k <= 1"}},
        {"k negative", "[model]\nk = -0.1\n", {}, "model.k", {"-0.1", "0 <= k <= 1"}},
        {"friction law negative", kBase + "eps = 0.3\n", {}, "model.eps", {"0.3", "1 + eps*omega1*min(eta0,0) > 0"}},
        {"eta0 at 1", kBase + "eta0 = 1\n", {}, "model.eta0", {"1", "eta0 < 1"}},
        {"x0 outside the stops", kBase + "x0 = 2\n", {}, "model.x0", {"2", "-1 <= x0 <= 1"}},
        {"Bi zero", kBase + "Bi = 0\n", {}, "model.Bi", {"0", "Bi > 0"}},
        {"ramp not positive", kBase + "h_U = { ramp = 0 }\n", {}, "model.h_U.ramp", {"0", "ramp > 0"}},
        {"load table sizes differ", kBase + "h_U = { times = [0, 1], values = [1] }\n", {}, "model.h_U.times",
         {"2 times, 1 values", "as many times as values"}},
        {"load table not increasing", kBase + "h_U = { times = [0, 2, 1], values = [1, 1, 1] }\n", {}, "model.h_U.times",
         {"1", "strictly increasing"}},
        {"unknown model kind", "[model]\nkind = \"bush2\"\n", {}, "model.kind", {"\"bush2\"", "did you mean \"bush\"?", "\"ishigami\""}},
        {"test-model key on the bush", kBase + "a = 7\n", {}, "model.a", {"7", "not used with kind = \"bush\""}},
        {"bush key on a test model", "[model]\nkind = \"ishigami\"\nk = 0.9\n", {}, "model.k",
         {"0.9", "not used with kind = \"ishigami\"", "kind, a, b"}},
        {"g-function coefficient negative", "[model]\nkind = \"gfunction\"\na = [1, -1]\n", {}, "model.a[1]", {"-1", "a_i >= 0"}},
        // ---- solver, classify, outputs ------------------------------------------------------------
        {"rtol above 1", "[solver]\nrtol = 2\n", {}, "solver.rtol", {"2", "0 < rtol < 1"}},
        {"rtol zero", "[solver]\nrtol = 0\n", {}, "solver.rtol", {"0", "0 < rtol < 1"}},
        {"modes zero", "[solver]\nmodes = 0\n", {}, "solver.modes", {"0", "1 <= modes <= 100000"}},
        {"colloc_sqrt_start string", "[solver]\ncolloc_sqrt_start = \"yes\"\n", {}, "solver.colloc_sqrt_start", {"yes", "true or false"}},
        {"colloc_rtol zero", "[solver]\ncolloc_rtol = 0\n", {}, "solver.colloc_rtol", {"0", "1e-13 <= colloc_rtol <= 0.01"}},
        {"colloc_nodes two", "[solver]\ncolloc_nodes = 2\n", {}, "solver.colloc_nodes", {"2", "3 <= colloc_nodes <= 12"}},
        {"colloc_sqrt_nodes thirteen", "[solver]\ncolloc_sqrt_nodes = 13\n", {}, "solver.colloc_sqrt_nodes", {"13", "3 <= colloc_sqrt_nodes <= 12"}},
        {"heat_step typo", "[solver]\nheat_step = \"colocation\"\n", {}, "solver.heat_step",
         {"\"colocation\"", "did you mean \"collocation\"?"}},
        {"chatter speed zero", "[solver]\nchatter_speed = 0\n", {}, "solver.chatter_speed", {"0", "0 < chatter_speed < 1"}},
        {"horizon negative", "[solver]\nhorizon = -5\n", {}, "solver.horizon", {"-5", "0 < horizon"}},
        {"path typo", "[solver]\npath = \"closedform\"\n", {}, "solver.path", {"\"closedform\"", "did you mean \"closed_form\"?"}},
        {"closed form with heat", "[model]\ngamma1 = 0.2\n[solver]\npath = \"closed_form\"\n", {}, "solver.path",
         {"\"closed_form\"", "constant pressure", "heat is on", "\"auto\" or \"rk\""}},
        {"closed form with a ramp", "[model]\nh_U = { ramp = 2 }\n[solver]\npath = \"closed_form\"\n", {}, "solver.path",
         {"model.h_U is not constant"}},
        {"window longer than the horizon", "[solver]\nhorizon = 100\n[classify]\nwindow = 200\n", {}, "classify.window",
         {"200", "solver.horizon = 100"}},
        {"classify rtol", "[classify]\nrtol = 1\n", {}, "classify.rtol", {"1", "0 < rtol < 1"}},
        {"unknown series", "[outputs]\nseries = [\"p\", \"q\"]\n", {}, "outputs.series[1]", {"\"q\"", "\"theta\""}},
        {"series twice", "[outputs]\nseries = [\"p\", \"p\"]\n", {}, "outputs.series[1]", {"\"p\"", "listed twice"}},
        {"output time after the horizon", "[outputs]\ntimes = [1, 200]\n", {}, "outputs.times[1]", {"200", "solver.horizon = 100"}},
        {"negative output time", "[outputs]\ntimes = [-1]\n", {}, "outputs.times[0]", {"-1", "0 <= t"}},
        {"grid after the horizon", "[outputs]\ngrid = { start = 0, stop = 200, points = 10 }\n", {}, "outputs.grid.stop",
         {"200", "stop <= solver.horizon = 100"}},
        {"grid inverted", "[outputs]\ngrid = { start = 50, stop = 10, points = 10 }\n", {}, "outputs.grid.stop",
         {"10", "stop > start = 50"}},
        {"grid points zero", "[outputs]\ngrid = { points = 0 }\n", {}, "outputs.grid.points", {"0", "1 <= points"}},
        {"exceed level NaN", "[outputs]\nexceed = { theta_max = nan }\n", {}, "outputs.exceed.theta_max", {"nan", "finite"}},
        // ---- effects ------------------------------------------------------------------------------
        {"heat off with gamma1 nonzero", "[model]\ngamma1 = 0.2\n[effects]\nheat = false\n", {}, "effects.heat",
         {"false", "model.gamma1 = 0.2", "heat = true while model.gamma1 != 0"}},
        {"wear off with kw uncertain",
         "[effects]\nwear = false\n[uncertain.kw]\ndistribution = \"uniform\"\nlower = 0\nupper = 0.01\n", {}, "effects.wear",
         {"false", "[uncertain.kw]", "kw"}},
        {"heat on a test model", "[model]\nkind = \"ishigami\"\n[effects]\nheat = true\n", {}, "effects.heat",
         {"true", "only for kind = \"bush\""}},
        // ---- uncertain inputs ---------------------------------------------------------------------
        {"distribution missing", "[uncertain.k]\nlower = 0.9\n", {}, "uncertain.k.distribution", {"missing", "\"uniform\""}},
        {"unknown distribution", "[uncertain.k]\ndistribution = \"gaussian\"\n", {}, "uncertain.k.distribution",
         {"\"gaussian\"", "\"normal\""}},
        {"uniform without bounds", "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\n", {}, "uncertain.k.upper",
         {"missing", "distribution = \"uniform\""}},
        {"parameter of another distribution", "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\nupper = 1\nmean = 0.95\n",
         {}, "uncertain.k.mean", {"0.95", "not used with distribution = \"uniform\"", "lower, upper"}},
        {"uniform inverted", "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.99\nupper = 0.9\n", {}, "uncertain.k.upper",
         {"0.9", "upper > lower = 0.99"}},
        {"normal std zero", "[uncertain.v0]\ndistribution = \"normal\"\nmean = 0\nstd = 0\n", {}, "uncertain.v0.std",
         {"0", "std > 0"}},
        {"lognormal sigma zero", "[uncertain.kw]\ndistribution = \"lognormal\"\nmu = -5\nsigma = 0\n", {}, "uncertain.kw.sigma",
         {"0", "sigma > 0"}},
        {"lognormal sigma negative", "[uncertain.kw]\ndistribution = \"lognormal\"\nmu = -5\nsigma = -1\n", {},
         "uncertain.kw.sigma", {"-1", "sigma > 0"}},
        {"truncnormal bounds inverted",
         "[uncertain.k]\ndistribution = \"truncnormal\"\nmean = 0.95\nstd = 0.01\nlower = 1\nupper = 0.9\n", {},
         "uncertain.k.upper", {"0.9", "upper > lower = 1"}},
        {"beta shape not positive",
         "[uncertain.k]\ndistribution = \"beta\"\nalpha = -1\nbeta = 2\nlower = 0.9\nupper = 1\n", {}, "uncertain.k.alpha",
         {"-1", "alpha > 0"}},
        {"beta second shape zero", "[uncertain.k]\ndistribution = \"beta\"\nalpha = 2\nbeta = 0\nlower = 0.9\nupper = 1\n",
         {}, "uncertain.k.beta", {"0", "beta > 0"}},
        {"triangular mode outside",
         "[uncertain.k]\ndistribution = \"triangular\"\nlower = 0.9\nmode = 0.5\nupper = 1\n", {}, "uncertain.k.mode",
         {"0.5", "0.9 <= mode <= 1"}},
        {"values empty", "[uncertain.k]\ndistribution = \"values\"\nvalues = []\n", {}, "uncertain.k.values",
         {"[]", "1 to 1000000 entries"}},
        {"support leaves the range", "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\nupper = 1.1\n", {},
         "uncertain.k.upper", {"1.1", "0 <= k <= 1"}},
        {"normal on a bounded parameter", "[uncertain.k]\ndistribution = \"normal\"\nmean = 0.95\nstd = 0.01\n", {},
         "uncertain.k.distribution", {"normal", "0 <= k <= 1", "truncate"}},
        {"support breaks the friction law", "[uncertain.eps]\ndistribution = \"uniform\"\nlower = 0\nupper = 0.3\n", {},
         "uncertain.eps.upper", {"0.3", "1 + eps*omega1*min(eta0,0) > 0", "eps = 0.3"}},
        {"joint support breaks the friction law",
         "[uncertain.eps]\ndistribution = \"uniform\"\nlower = 0\nupper = 0.15\n"
         "[uncertain.omega1]\ndistribution = \"uniform\"\nlower = 2\nupper = 4\n",
         {}, "uncertain.eps.upper", {"0.15", "eps = 0.15, omega1 = 4"}},
        {"test-model input on the bush", "[uncertain.x1]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n", {}, "uncertain.x1",
         {"unknown input", "x0"}},
        {"bush input on a test model",
         "[model]\nkind = \"ishigami\"\n[uncertain.k]\ndistribution = \"uniform\"\nlower = 0\nupper = 1\n", {},
         "uncertain.k", {"unknown input", "x1, x2, x3"}},
        // ---- designs ------------------------------------------------------------------------------
        {"unknown design kind", "[design]\nkind = \"lhss\"\n", {}, "design.kind", {"\"lhss\"", "did you mean \"lhs\"?"}},
        {"samples zero", "[design]\nsamples = 0\n", {}, "design.samples", {"0", "1 <= samples"}},
        {"seed negative", "[design]\nseed = -1\n", {}, "design.seed", {"-1", "seed >= 0"}},
        {"saltelli without inputs", "[design]\nkind = \"saltelli\"\n", {}, "design.kind",
         {"\"saltelli\"", "1 to 20 [uncertain.NAME] inputs", "has 0"}},
        {"grid without inputs", "[design]\nkind = \"grid\"\n", {}, "design.kind", {"\"grid\"", "has 0"}},
        {"grid input not uncertain", kThreeInputs + "[design]\nkind = \"grid\"\ninputs = [\"Bi\"]\n", {},
         "design.inputs[0]", {"\"Bi\"", "\"eps\", \"k\", \"x0\""}},
        {"grid inputs and points differ", kThreeInputs + "[design]\nkind = \"grid\"\ninputs = [\"k\"]\npoints = [3, 4]\n",
         {}, "design.inputs", {"[\"k\"]", "as many inputs as design.points entries (2)"}},
        {"sobol samples not a power of two", "[design]\nkind = \"sobol\"\nsamples = 1000\n", {}, "design.samples",
         {"1000", "1024"}},
        {"morris levels odd", kTwoInputs + "[design]\nkind = \"morris\"\nlevels = 5\n", {}, "design.levels",
         {"5", "an even number >= 2"}},
        {"saltelli base", kTwoInputs + "[design]\nkind = \"saltelli\"\nbase = \"lhs\"\n", {}, "design.base",
         {"\"lhs\"", "\"sobol\", \"mc\""}},
        {"correlation block too small", kTwoInputs + "[correlation]\nblock = 8\n", {}, "correlation.block",
         {"8", "16 <= block"}},
        {"grid points per input", kTwoInputs + "[design]\nkind = \"grid\"\npoints = [3, 4, 5]\n", {}, "design.points",
         {"[3, 4, 5]", "one or two entries"}},
        {"replicates with mc", "[design]\nkind = \"mc\"\nreplicates = 4\n", {}, "design.replicates",
         {"4", "\"sobol\", \"saltelli\" or \"lhs\""}},
        {"too many runs", kTwoInputs + "[design]\nkind = \"saltelli\"\nsamples = 536870912\n", {}, "design.samples",
         {"536870912", "at most 2147483647 runs", "2147483648 runs"}},
        {"morris levels", kTwoInputs + "[design]\nkind = \"morris\"\nlevels = 1\n", {}, "design.levels", {"1", "2 <= levels"}},
        {"correlation with saltelli",
         kTwoInputs + "[design]\nkind = \"saltelli\"\n[correlation]\nrank = [[1, 0.3], [0.3, 1]]\n", {}, "correlation",
         {"\"mc\", \"lhs\" or \"sobol\"", "\"saltelli\""}},
        {"correlation not positive definite",
         kThreeInputs + "[correlation]\nrank = [[1, 0.9, -0.9], [0.9, 1, 0.9], [-0.9, 0.9, 1]]\n", {}, "correlation.rank",
         {"not positive definite", "symmetric positive-definite 3x3"}},
        {"correlation not symmetric", kTwoInputs + "[correlation]\nrank = [[1, 0.3], [0.2, 1]]\n", {}, "correlation.rank[1][0]",
         {"0.2", "not symmetric"}},
        {"correlation wrong size", kTwoInputs + "[correlation]\nrank = [[1, 0.3, 0], [0.3, 1, 0], [0, 0, 1]]\n", {},
         "correlation.rank", {"3 rows", "2x2"}},
        {"correlation entry above 1", kTwoInputs + "[correlation]\nrank = [[1, 1.3], [1.3, 1]]\n", {}, "correlation.rank[0][1]",
         {"1.3", "-1 <= r <= 1"}},
        {"correlation of a certain input", kTwoInputs + "[correlation]\ninputs = [\"k\", \"x0\"]\n", {}, "correlation.inputs[1]",
         {"\"x0\"", "\"eps\", \"k\""}},
        {"target without a width", "[design]\nsamples = 64\n[design.target]\noutput = \"p_max\"\n", {},
         "design.target.ci_halfwidth", {"0", "ci_halfwidth > 0"}},
        {"target st_width without saltelli", "[design.target]\nst_width = 0.05\n", {}, "design.target.st_width",
         {"0.05", "design.kind = \"saltelli\""}},
        {"target budget below samples", "[design]\nsamples = 64\n[design.target]\nci_halfwidth = 0.01\nbudget = 10\n", {},
         "design.target.budget", {"10", "budget >= design.samples = 64"}},
        {"target on a design that cannot grow", "[design]\nkind = \"lhs\"\nsamples = 64\n[design.target]\nci_halfwidth = 0.01\n", {},
         "design.target", {"lhs", "\"mc\", \"sobol\" or \"saltelli\" with replicates = 1"}},
        {"target budget past the run limit", "[design]\nsamples = 64\n[design.target]\nci_halfwidth = 0.01\nbudget = 999999999999\n", {},
         "design.target.budget", {"999999999999", "at most 2147483647 runs"}},
        {"target unknown output", "[design.target]\noutput = \"p_mx\"\nci_halfwidth = 0.01\n", {}, "design.target.output",
         {"\"p_mx\"", "did you mean \"p_max\"?"}},
        {"sensitivity level 1", "[sensitivity]\nlevel = 1\n", {}, "sensitivity.level", {"1", "0 < level < 1"}},
        {"sensitivity unknown output", "[sensitivity]\noutputs = [\"orbit:P3\"]\n", {}, "sensitivity.outputs[0]",
         {"\"orbit:P3\"", "orbit:P1_slip"}},
        {"regime with one input", "[uncertain.k]\ndistribution = \"uniform\"\nlower = 0.9\nupper = 1\n[regime]\nbins = 10\n", {},
         "regime.inputs", {"two uncertain inputs", "has 1"}},
        {"regime bins zero", kTwoInputs + "[regime]\nbins = [0, 10]\n", {}, "regime.bins[0]", {"0", "1 <= bins <= 10000"}},
        // ---- --set ----------------------------------------------------------------------------------
        {"--set without =", kBase, S{"model.k"}, "--set", {"model.k", "KEY=VALUE"}},
        {"--set empty key part", kBase, S{"model..k=1"}, "--set", {"model..k=1", "empty key part"}},
        {"--set unknown key", kBase, S{"model.kk=0.95"}, "model.kk", {"0.95", "did you mean model.k?"}},
        {"--set out of range", kBase, S{"model.k=1.5"}, "model.k", {"1.5", "0 <= k <= 1"}},
        {"--set bare string for a number", kBase, S{"model.k=high"}, "model.k", {"\"high\"", "wrong type: a string"}},
        {"--set into a number", kBase, S{"model.k.x=1"}, "model.k", {"0.987", "a table"}},
        {"--set unknown section", kBase, S{"solvr.rtol=1e-8"}, "solvr", {"did you mean solver?"}},
        {"--set empty value", kBase, S{"solver.rtol="}, "solver.rtol", {"\"\"", "0 < rtol < 1"}},
        {"--set breaks a contradiction", "[effects]\nheat = false\n", S{"model.gamma1=0.2"}, "effects.heat",
         {"false", "model.gamma1 = 0.2"}},
    };
}

}  // namespace

TEST_CASE("Bad scenes are rejected with one line naming the key, the value and the allowed range", "[io][scene][bad]") {
    const auto cases = corpus();
    REQUIRE(cases.size() >= 30);
    for (const auto& c : cases) {
        INFO("case: " << c.name);
        bool threw = false;
        try {
            (void)parse_scene(c.text, "bad.toml", c.sets);
        } catch (const ConfigError& e) {
            threw = true;
            const std::string what = e.what();
            INFO("message: " << what);
            CHECK(e.key() == c.key);
            CHECK(what.find('\n') == std::string::npos);
            CHECK(what.rfind(c.key, 0) == 0);  // the message starts with the key
            for (const auto& s : c.contains) {
                INFO("expected substring: " << s);
                CHECK(what.find(s) != std::string::npos);
            }
            CHECK(what.find("allowed: ") != std::string::npos);
        }
        CHECK(threw);
    }
}

TEST_CASE("load_scene reports unreadable paths as ConfigError", "[io][scene][bad]") {
    try {
        (void)tribomc::io::load_scene("/nonexistent/scene.toml");
        FAIL("no exception");
    } catch (const ConfigError& e) {
        CHECK(e.key() == "/nonexistent/scene.toml");
        CHECK(std::string(e.what()).find("cannot open") != std::string::npos);
    }
    try {
        (void)tribomc::io::load_scene(TRIBOMC_SOURCE_DIR "/ensembles");
        FAIL("no exception");
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).find("is a directory") != std::string::npos);
    }
}
