// `tribomc check SCENE [--set KEY=VALUE]... [--out FILE] [--estimate-time [N]] [--json]`: validate
// a scene and print its effective values — every canonical parameter, the effects (implied or
// explicit), the solver, classify and output options, the uncertain inputs and the design
// (DESIGN.md "Command line") — and the pre-flight block: the result file's size by part, the
// peak disk use, the memory per rank, the free space and, with --estimate-time, the wall time
// (issue 19, ensemble/preflight.hpp, docs/preflight.md).
// Exit 0 when valid; a bad scene throws ConfigError, which main() turns into exit 2 with the
// one-line message on stderr. A scene `tribomc run` would refuse is still valid: the block says so.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "tribomc/cli/command.hpp"
#include "tribomc/io/cost_warning.hpp"
#include "tribomc/ensemble/events.hpp"
#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/ensemble/run.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"

namespace {

namespace ens = tribomc::ensemble;

struct CheckArgs {
    std::string scene;
    std::vector<std::string> sets;
    bool json = false;
    std::string out;                  // --out (default: the scene's name with .h5, here)
    std::int64_t time_samples = 0;    // --estimate-time [N]: pilot of N samples (0: not asked)
    int ranks = 0;                    // --ranks (0: this machine's cores)
    std::string max_output, max_memory;
    std::int64_t events_cap = ens::kDefaultEventsCap;
    bool datasets = false;            // --datasets: list every dataset of the estimate
};

ens::Preflight run_preflight(const tribomc::io::Scene& s, const CheckArgs& a) {
    ens::PreflightOptions o;
    o.out = a.out.empty() ? ens::default_output_path(a.scene) : a.out;
    o.ranks = a.ranks > 0 ? a.ranks : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    o.ranks_on_node = o.ranks;
    if (!a.max_output.empty()) o.max_output = ens::parse_size(a.max_output, "--max-output");
    if (!a.max_memory.empty()) o.max_memory = ens::parse_size(a.max_memory, "--max-memory");
    o.time = a.time_samples > 0;
    const ens::Layout L = ens::scene_layout(s, a.events_cap);
    // The pilot: at most 20 samples or 2 s (events, classes, defined statistics); with
    // --estimate-time exactly N samples, timed.
    ens::PilotOptions po;
    if (o.time) {
        po.samples = a.time_samples;
        po.max_seconds = 0;
    }
    const ens::Pilot pilot = ens::run_pilot(s, po);
    return ens::preflight(s, L, &pilot, o);
}

void run_check(const CheckArgs& a) {
    const tribomc::io::Scene s = tribomc::io::load_scene(a.scene, a.sets);
    // Issue 15: a scene whose samples would meet > ~1e5 events each (stderr; check still passes).
    if (const std::string w = tribomc::io::cost_warning(s); !w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
    const ens::Preflight pre = run_preflight(s, a);
    if (a.json) {
        tribomc::io::JsonWriter w(2);
        tribomc::io::write_scene_json(w, s, false);
        w.key("preflight").begin_object();
        ens::write_preflight_json(w, pre);
        w.end_object();
        w.end_object();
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
        std::printf("\n%s", ens::preflight_text(pre).c_str());
        if (a.datasets) std::printf("%s", ens::datasets_text(pre).c_str());
        std::printf("\n");
        std::printf("%s", tribomc::io::effective_toml(s).c_str());
    }
    std::fflush(stdout);
    tribomc::cli::set_exit_code(tribomc::cli::kOk);
}

const tribomc::cli::Registrar reg(10, [](CLI::App& app) {
    static CheckArgs args;
    CLI::App* cmd = app.add_subcommand("check", "Validate a scene file, print its effective values and the run's pre-flight "
                                                "(disk, memory, time)");
    cmd->add_option("SCENE", args.scene, "scene file (TOML, keys in docs/scenes.md)")->required();
    cmd->add_option("--set", args.sets, "override a scene key before validation: KEY=VALUE, KEY dotted (model.k=0.95); repeatable")
        ->allow_extra_args(false);
    cmd->add_flag("--json", args.json, "print one JSON object (params, effects, solver, design, uncertain, ..., preflight)");
    cmd->add_option("--out", args.out, "the result file the run would write: its filesystem's free space is shown "
                                       "(default: the scene's name with .h5, here)");
    cmd->add_option("--estimate-time", args.time_samples,
                    "estimate the run's wall time from a pilot of N samples timed here (N default 20)")
        ->expected(0, 1)
        ->default_str("20")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 30));
    cmd->add_option("--ranks", args.ranks, "ranks of the run (memory per rank, time); default: this machine's cores")
        ->check(CLI::Range(1, 1 << 20));
    cmd->add_option("--max-output", args.max_output, "as tribomc run --max-output: show whether the run fits (e.g. 500GB)");
    cmd->add_option("--max-memory", args.max_memory, "as tribomc run --max-memory (per rank, e.g. 4GB)");
    cmd->add_option("--events-cap", args.events_cap, "as tribomc run --events-cap (events stored per sample)")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
    cmd->add_flag("--datasets", args.datasets, "also list every dataset of the expected result file with its size");
    cmd->callback([] { run_check(args); });
});

}  // namespace
