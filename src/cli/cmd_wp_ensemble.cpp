// `tribomc work-precision SCENE --ensemble [--pilot N] [--out DIR]`, under mpiexec like `run`
// (issue 16; ensemble/ensemble_precision.hpp; docs/work-precision.md "The ensemble study").
// Writes DIR/ensemble_precision.csv, DIR/settings.csv, DIR/recommended.txt and, with Debian's
// python3 and matplotlib, DIR/ensemble_precision.png (scripts/plot_ensemble_precision.py).
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "tribomc/cli/command.hpp"
#include "tribomc/ensemble/ensemble_precision.hpp"
#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/result.hpp"
#include "wp_ensemble.hpp"

namespace tribomc::cli {

namespace {

namespace fs = std::filesystem;
using ensemble::SettingResult;

std::string num(double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.6e", x);
    return b;
}

// The scene, refused when the study cannot apply to it (before any solve, the same on every rank).
io::Scene checked_scene(const WpEnsembleArgs& a) {
    io::Scene sc = io::load_scene(a.scene, a.sets);
    if (sc.uncertain.empty())
        throw ConfigError("uncertain", "(none)",
                          "a scene with at least one [uncertain.NAME] table (for one trajectory: tribomc "
                          "work-precision SCENE without --ensemble)",
                          "the scene has no uncertain inputs, so it has no ensemble to study");
    if (sc.problem.params.kind != model::ModelKind::Bush)
        throw ConfigError("model.kind", "a test model", "the bush model (the study varies its solver settings)");
    if (!sc.problem.effects.heat && a.ladder != "rtol")
        throw ConfigError("--ladder", a.ladder, "rtol for a scene without heat (effects.heat = false)",
                          "the ladder varies the heat method's knobs");
    return sc;
}

void write_outputs(const fs::path& dir, const std::vector<SettingResult>& res, std::size_t best) {
    fs::create_directories(dir);
    std::ofstream f(dir / "ensemble_precision.csv");
    f << "setting,statistic,bias,bias_ci_low,bias_ci_high,halfwidth,cost_per_sample,class_change_rate\n";
    for (const auto& s : res)
        for (const auto& r : s.rows)
            f << r.setting << ',' << r.statistic << ',' << num(r.bias) << ',' << num(r.lo) << ',' << num(r.hi) << ','
              << num(r.halfwidth) << ',' << num(r.cost_per_sample) << ',' << num(r.class_change_rate) << '\n';
    std::ofstream g(dir / "settings.csv");
    g << "setting,seconds_per_sample,work_per_sample,failure_rate,class_change_rate,worst_statistic,worst_ratio,"
         "passes,recommended,worst_flip_free,worst_ratio_flip_free,passes_flip_free\n";
    for (std::size_t i = 0; i < res.size(); ++i) {
        const auto& s = res[i];
        g << s.setting.label() << ',' << num(s.seconds_per_sample) << ',' << num(s.work_per_sample) << ','
          << num(s.failure_rate) << ',' << num(s.class_change_rate) << ',' << s.worst << ',' << num(s.worst_ratio)
          << ',' << (s.passes ? 1 : 0) << ',' << (i == best ? 1 : 0) << ',' << s.worst_flip_free << ','
          << num(s.worst_ratio_flip_free) << ',' << (s.passes_flip_free ? 1 : 0) << '\n';
    }
    std::ofstream h(dir / "recommended.txt");
    for (const auto& kv : res[best].setting.sets) h << kv << '\n';
    if (!f || !g || !h) throw std::runtime_error("cannot write the study's files in " + dir.string());
}

// Every setting's pilot values, for checks outside the program (numpy on the file).
void write_pilot(const fs::path& dir, const std::vector<ensemble::PilotSolves>& solves,
                 const std::vector<std::int64_t>& rows) {
    std::ofstream f(dir / "pilot.csv");
    f << "setting,row,class,work";
    for (const auto& n : solves[0].scalars) f << ',' << n;
    f << '\n';
    const std::size_t S = solves[0].scalars.size();
    for (std::size_t s = 0; s < solves.size(); ++s)
        for (std::size_t k = 0; k < rows.size(); ++k) {
            f << s << ',' << rows[k] << ',' << solver::to_string(static_cast<solver::OrbitClass>(solves[s].cls[k]))
              << ',' << solves[s].work[k];
            for (std::size_t c = 0; c < S; ++c) {
                char b[40];
                std::snprintf(b, sizeof b, "%.17g", solves[s].values[k * S + c]);
                f << ',' << b;
            }
            f << '\n';
        }
    if (!f) throw std::runtime_error("cannot write " + (dir / "pilot.csv").string());
}

// n: the pilot rows that count for the statistics (of `rows` solved).
void print_table(const std::vector<SettingResult>& res, std::size_t best, std::size_t rows, std::int64_t n,
                 std::int64_t n_full) {
    std::printf("ensemble work-precision: %zu pilot rows (%lld count for the statistics), half-widths projected at "
                "N = %lld; the tight reference is setting 0; solver.chatter_speed kept at the scene's value (impacts "
                "depends on it)\n",
                rows, static_cast<long long>(n), static_cast<long long>(n_full));
    std::printf("%3s %9s %11s %6s %9s %8s %-24s %4s %8s %-24s %4s  %s\n", "#", "ms/sample", "work/sample", "failed",
                "class-chg", "worst", "worst statistic", "pass", "worst*", "worst statistic*", "pass*", "setting (--set)");
    for (std::size_t i = 0; i < res.size(); ++i) {
        const auto& s = res[i];
        std::printf("%3zu %9.4f %11.1f %6.4f %9.4f %8.3g %-24s %4s %8.3g %-24s %4s  %s\n", i,
                    1e3 * s.seconds_per_sample, s.work_per_sample, s.failure_rate, s.class_change_rate, s.worst_ratio,
                    s.worst.c_str(), s.passes ? "yes" : "no", s.worst_ratio_flip_free, s.worst_flip_free.c_str(),
                    s.passes_flip_free ? "yes" : "no", s.setting.label().c_str());
    }
    std::printf("worst: max(|bias_ci_low|, |bias_ci_high|) / projected half-width of the worst statistic; pass: "
                "<= 0.1 for every statistic. *: the same with the indicators that never flipped set aside\n");
    std::string args;
    for (const auto& kv : res[best].setting.sets) args += " --set " + kv;
    std::printf("recommended (setting %zu, %.4f ms/sample):%s\n", best, 1e3 * res[best].seconds_per_sample,
                args.c_str());
    if (best == 0) std::printf("  no cheaper setting of the ladder passes: the tight reference is recommended\n");
    else if (res[best].worst == "class changes")  // a grid design: no half-width, the rule is no class change
        std::printf("  by the grid design's rule: class-change rate %.3g\n", res[best].class_change_rate);
    else std::printf("  binding statistic: %s (%.3g of its half-width)\n", res[best].worst.c_str(), res[best].worst_ratio);
    const std::size_t alt = ensemble::recommend(res, true);
    if (alt == best) return;
    double need = 0;
    for (const auto& s : res) need = std::max(need, s.min_certifying_pilot);
    args.clear();
    for (const auto& kv : res[alt].setting.sets) args += " --set " + kv;
    std::printf("with the indicators that never flipped set aside (their bias is bounded by 3/n = %.3g only; a pilot "
                "of %.0f rows would bound it by 0.1 of the half-width):\n  setting %zu, %.4f ms/sample:%s\n  binding "
                "statistic: %s (%.3g of its half-width)\n",
                3.0 / static_cast<double>(n), need, alt, 1e3 * res[alt].seconds_per_sample, args.c_str(),
                res[alt].worst_flip_free.c_str(), res[alt].worst_ratio_flip_free);
}

std::string find_plot_script(const WpEnsembleArgs& a) {
    if (!a.plot_script.empty()) return a.plot_script;
    std::vector<fs::path> cands = {fs::path("scripts/plot_ensemble_precision.py")};
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
        cands.push_back(d / "scripts/plot_ensemble_precision.py");
    for (const auto& c : cands)
        if (fs::exists(c, ec)) return c.string();
    return "";
}

void plot(const WpEnsembleArgs& a, const fs::path& dir) {
    const std::string script = find_plot_script(a);
    const fs::path png = dir / "ensemble_precision.png";
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir.string() + "' '" + png.string() + "'";
    if (script.empty() || !fs::exists("/usr/bin/python3"))
        std::printf("no plot: run /usr/bin/python3 scripts/plot_ensemble_precision.py %s %s\n", dir.c_str(), png.c_str());
    else if (std::system(cmd.c_str()) == 0) std::printf("wrote %s\n", png.c_str());
    else std::printf("plot failed: %s\n", cmd.c_str());
}

int study(const WpEnsembleArgs& a, int rank) {
    const double t0 = MPI_Wtime();
    const io::Scene base = checked_scene(a);
    const ensemble::Sampler sampler(ensemble::run_scene(base));
    const std::vector<std::int64_t> rows = ensemble::pilot_rows(sampler, a.pilot);
    std::vector<std::int8_t> counts;
    for (auto i : rows) counts.push_back(sampler.counts_for_summary(i));
    std::int64_t n_full = 0;
    for (std::int64_t i = 0; i < sampler.rows(); ++i) n_full += sampler.counts_for_summary(i);
    const bool grid = sampler.design().kind() == uq::DesignKind::Grid;
    const auto ladder = ensemble::precision_ladder(a.ladder);
    std::vector<ensemble::PilotSolves> solves;
    double rank_seconds = 0;
    for (const auto& s : ladder) {
        std::vector<std::string> sets = a.sets;
        sets.insert(sets.end(), s.sets.begin(), s.sets.end());
        solves.push_back(ensemble::solve_pilot(MPI_COMM_WORLD, io::load_scene(a.scene, sets), rows));
        rank_seconds += solves.back().rank_seconds;
        if (rank == 0) std::fprintf(stderr, "work-precision --ensemble: %s: %.3f rank-s\n", s.label().c_str(),
                                    solves.back().rank_seconds);
    }
    if (rank != 0) return kOk;
    std::vector<SettingResult> res;
    for (std::size_t i = 0; i < ladder.size(); ++i)
        res.push_back(ensemble::compare_setting(base, ladder[i], solves[i], solves[0], counts, n_full, grid, i == 0));
    const std::size_t best = ensemble::recommend(res);
    const fs::path dir(a.out);
    write_outputs(dir, res, best);
    write_pilot(dir, solves, rows);
    print_table(res, best, rows.size(), std::count(counts.begin(), counts.end(), std::int8_t{1}), n_full);
    std::printf("wrote %s/ensemble_precision.csv, settings.csv, recommended.txt, pilot.csv; the study: %.2f rank-seconds of "
                "solves, %.2f s wall\n",
                dir.c_str(), rank_seconds, MPI_Wtime() - t0);
    if (!a.no_plot) plot(a, dir);
    std::fflush(stdout);
    return kOk;
}

}  // namespace

int run_wp_ensemble(const WpEnsembleArgs& a) {
    int rank = 0;
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    int code = kOk;
    try {
        code = study(a, rank);
    } catch (const ConfigError& e) {  // found the same on every rank, before any collective call
        if (rank == 0) std::fprintf(stderr, "error: %s\n", e.what());
        code = kBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error (rank %d): %s\n", rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, kOther);
    }
    MPI_Finalize();
    return code;
}

}  // namespace tribomc::cli
