// `tribomc check SCENE [--set KEY=VALUE]... [--json]`: validate a scene and print its effective
// values — every canonical parameter, the effects (implied or explicit), the solver, classify
// and output options, the uncertain inputs and the design (DESIGN.md "Command line").
// Exit 0 when valid; a bad scene throws ConfigError, which main() turns into exit 2 with the
// one-line message on stderr.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "tribomc/cli/command.hpp"
#include "tribomc/io/cost_warning.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"

namespace {

struct CheckArgs {
    std::string scene;
    std::vector<std::string> sets;
    bool json = false;
};

void run_check(const CheckArgs& a) {
    const tribomc::io::Scene s = tribomc::io::load_scene(a.scene, a.sets);
    // Issue 15: a scene whose samples would meet > ~1e5 events each (stderr; check still passes).
    if (const std::string w = tribomc::io::cost_warning(s); !w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
    if (a.json) {
        tribomc::io::JsonWriter w(2);
        tribomc::io::write_scene_json(w, s);
        std::printf("%s\n", w.str().c_str());
    } else {
        std::printf("# %s: valid scene; effective values (defaults filled in, --set applied)\n", s.origin.c_str());
        std::printf("# %zu uncertain inputs, %lld runs planned", s.uncertain.size(), tribomc::io::planned_runs(s));
        if (s.target.enabled) {  // [design.target]: the first batch; the run doubles it within the budget
            long long last = s.design.samples;
            while (last <= s.target.budget / 2) last *= 2;
            std::printf(" in the first batch, up to %lld with [design.target]",
                        tribomc::io::planned_runs(s) / std::max(1L, s.design.samples) * last);
        }
        std::printf("\n\n");
        std::printf("%s", tribomc::io::effective_toml(s).c_str());
    }
    std::fflush(stdout);
    tribomc::cli::set_exit_code(tribomc::cli::kOk);
}

const tribomc::cli::Registrar reg(10, [](CLI::App& app) {
    static CheckArgs args;
    CLI::App* cmd = app.add_subcommand("check", "Validate a scene file and print its effective values");
    cmd->add_option("SCENE", args.scene, "scene file (TOML, keys in docs/scenes.md)")->required();
    cmd->add_option("--set", args.sets, "override a scene key before validation: KEY=VALUE, KEY dotted (model.k=0.95); repeatable")
        ->allow_extra_args(false);
    cmd->add_flag("--json", args.json, "print one JSON object (params, effects, solver, design, uncertain, ...)");
    cmd->callback([] { run_check(args); });
});

}  // namespace
