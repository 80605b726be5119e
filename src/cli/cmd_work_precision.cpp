// `tribomc work-precision SCENE [--set KEY=VALUE]... [--out DIR] [--repeats N] [--quick] [--no-plot]`:
// the accuracy–cost study (issue 3 item 5; solver/work_precision.hpp). Writes DIR/work_precision.csv
// and, when Debian's python3 with matplotlib is there, DIR/work_precision.png via
// scripts/plot_work_precision.py (docs/work-precision.md).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tribomc/cli/command.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/work_precision.hpp"
#include "wp_ensemble.hpp"

namespace {

using namespace tribomc;
namespace fs = std::filesystem;

struct WpArgs {
    std::string scene;
    std::vector<std::string> sets;
    std::string out = "work-precision";
    int repeats = 3;
    bool quick = false;
    bool no_plot = false;
    std::string plot_script;
    std::vector<std::string> methods;
    bool ensemble = false;  // --ensemble: the study over the scene's design (cmd_wp_ensemble.cpp)
    std::int64_t pilot = 200;
    std::string ladder = "default";
};

// The plotting script: --plot-script, else scripts/ next to the working directory or above the binary.
std::string find_script(const WpArgs& a, const char* argv0) {
    if (!a.plot_script.empty()) return a.plot_script;
    std::vector<fs::path> cands = {fs::path("scripts/plot_work_precision.py")};
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec && argv0) exe = fs::path(argv0);
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
        cands.push_back(d / "scripts/plot_work_precision.py");
    for (const auto& c : cands)
        if (fs::exists(c, ec)) return c.string();
    return "";
}

std::string shell_quote(const std::string& s) {
    std::string r = "'";
    for (char ch : s) r += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return r + "'";
}

// --out must be a folder or a path where one can be made, checked before the study (minutes)
// runs: the nearest existing ancestor must be a folder this user can write to.
void check_out_dir(const std::string& out) {
    const std::string allowed = "a folder, or a path where one can be created";
    std::error_code ec;
    fs::path p = fs::path(out);
    if (fs::exists(p, ec) && !fs::is_directory(p, ec)) throw ConfigError("--out", out, allowed, "a file, not a folder");
    fs::path q = p;
    while (!q.empty() && !fs::exists(q, ec)) q = q.parent_path();
    if (q.empty()) q = ".";
    if (!fs::is_directory(q, ec)) throw ConfigError("--out", out, allowed, q.string() + " is a file, not a folder");
    if (::access(q.c_str(), W_OK | X_OK) != 0)
        throw ConfigError("--out", out, allowed, "folder " + q.string() + ": " + std::strerror(errno));
}

void run_wp(const WpArgs& a) {
    check_out_dir(a.out);
    if (a.ensemble) {
        cli::WpEnsembleArgs e{a.scene, a.sets, a.out, a.pilot, a.ladder, a.no_plot, ""};
        cli::set_exit_code(cli::run_wp_ensemble(e));
        return;
    }
    if (!a.plot_script.empty() && !fs::is_regular_file(a.plot_script))
        throw ConfigError("--plot-script", a.plot_script, "the path of scripts/plot_work_precision.py", "no such file");
    const io::Scene sc = io::load_scene(a.scene, a.sets);
    if (!sc.problem.effects.heat)
        throw ConfigError("effects.heat", "false", "true (the study sweeps the heat methods; set model.gamma1 > 0)");
    if (a.repeats < 1 || a.repeats > 100) throw ConfigError("--repeats", std::to_string(a.repeats), "1 <= repeats <= 100");
    solver::StudyOptions o;
    o.sweeps = solver::default_sweeps(a.quick);
    if (!a.methods.empty()) {
        std::vector<solver::Sweep> keep;
        for (const auto& m : a.methods) {
            bool found = false;
            for (const auto& s : o.sweeps)
                if (s.method == m) {
                    keep.push_back(s);
                    found = true;
                }
            if (!found)
                throw ConfigError("--method", m, "colloc, rk, modal-none, modal-quasistatic, modal-memory, pde, direct");
        }
        o.sweeps = keep;
    }
    o.repeats = a.repeats;
    o.progress = [](const std::string& s) {
        std::fprintf(stderr, "work-precision: %s\n", s.c_str());
        std::fflush(stderr);
    };
    const solver::Study st = solver::run_study(sc.problem, o);
    fs::create_directories(a.out);
    const fs::path csv = fs::path(a.out) / "work_precision.csv";
    {
        std::ofstream f(csv);
        if (!f) throw std::runtime_error("cannot write " + csv.string());
        solver::write_csv(st, f);
    }
    std::printf("wrote %s\n", csv.string().c_str());
    if (st.reference.ok()) {
        // θ within 1e-3 after each impact, default settings against the reference (issue 3 item 8).
        const auto pi = solver::post_impact_errors(
            sc.problem, solver::reference_setting(sc.problem, o));
        const fs::path pcsv = fs::path(a.out) / "post_impact.csv";
        std::ofstream f(pcsv);
        f << "impact_tau,err_theta_within_1e-3,theta_ref_at_1e-3\n";
        double worst = 0.0;
        for (const auto& x : pi) {
            char b[128];
            std::snprintf(b, sizeof b, "%.9g,%.6e,%.9g\n", x.tau, x.err_theta, x.theta_ref);
            f << b;
            worst = std::max(worst, x.err_theta);
        }
        std::printf("wrote %s (%zu impacts; default settings, worst theta error within 1e-3 after an impact: %.3e)\n",
                    pcsv.string().c_str(), pi.size(), worst);
    }
    if (!a.no_plot) {
        const std::string script = find_script(a, nullptr);
        const fs::path png = fs::path(a.out) / "work_precision.png";
        if (script.empty() || !fs::exists("/usr/bin/python3")) {
            std::printf("no plot: run /usr/bin/python3 scripts/plot_work_precision.py %s %s\n", csv.string().c_str(),
                        png.string().c_str());
        } else {
            const std::string cmd = "/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(csv.string()) + " " +
                                    shell_quote(png.string());
            if (std::system(cmd.c_str()) == 0) std::printf("wrote %s\n", png.string().c_str());
            else std::printf("plot failed: %s\n", cmd.c_str());
        }
    }
    std::fflush(stdout);
    if (!st.reference.ok()) {
        std::fprintf(stderr, "work-precision: the reference run failed: %s\n", st.reference.reason.c_str());
        cli::set_exit_code(cli::kOther);
        return;
    }
    cli::set_exit_code(cli::kOk);
}

const cli::Registrar reg(50, [](CLI::App& app) {
    static WpArgs args;
    CLI::App* cmd = app.add_subcommand("work-precision", "Accuracy-cost study of the heat methods (CSV and PNG)");
    cmd->add_option("scene", args.scene, "scene file (the Figure 3 scene: ensembles/paper-fig3.toml)")->required();
    cmd->add_option("--set", args.sets, "override a scene key: solver.horizon=40 (repeatable)");
    cmd->add_option("--out", args.out, "output directory (default: work-precision)");
    cmd->add_option("--repeats", args.repeats, "runs per setting; the wall time is their median (default 3)");
    cmd->add_option("--method", args.methods,
                    "sweep only these methods: colloc, rk, modal-none, modal-quasistatic, modal-memory, pde, direct");
    cmd->add_flag("--quick", args.quick, "three settings per method (a smoke run)");
    cmd->add_flag("--ensemble", args.ensemble,
                  "the ensemble study: solver bias of every reported statistic against its sampling half-width, "
                  "on the first --pilot rows of the scene's design (under mpiexec like run)");
    cmd->add_option("--pilot", args.pilot, "--ensemble: rows of the design solved at every setting (default 200)");
    cmd->add_option("--ladder", args.ladder,
                    "--ensemble: default (modes and tail, colloc_rtol, PDE points, DOP853 rtol), or direct (the "
                    "O(N^2) direct method's steps 0.025 to 0.00625), or rtol (DOP853 only: a scene without heat)");
    cmd->add_flag("--no-plot", args.no_plot, "write the CSV only");
    cmd->add_option("--plot-script", args.plot_script, "path of scripts/plot_work_precision.py");
    cmd->callback([] { run_wp(args); });
});

}  // namespace
