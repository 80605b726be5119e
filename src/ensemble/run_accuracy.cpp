// /run/accuracy (run_accuracy.hpp; docs/result-file.md "/run/accuracy").
#include "tribomc/ensemble/run_accuracy.hpp"

#include <cmath>
#include <sstream>

#include "tribomc/ensemble/ensemble_precision.hpp"
#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/uq/design.hpp"

namespace tribomc::ensemble {

std::vector<std::string> effective_solver_settings(const io::Scene& scene) {
    // The [solver] section of the effective TOML `check` prints, as --set arguments.
    std::istringstream in(io::effective_toml(scene, false));
    std::vector<std::string> out;
    bool in_solver = false;
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.front() == '[') {
            in_solver = line == "[solver]";
            continue;
        }
        const auto eq = line.find(" = ");
        if (in_solver && eq != std::string::npos)
            out.push_back("solver." + line.substr(0, eq) + "=" + line.substr(eq + 3));
    }
    return out;
}

namespace {

// The run's setting against the tight reference on the pilot rows, as `work-precision
// --ensemble --pilot N` compares them (the same rows, counts and n_full), so its CSV row for this
// setting and these entries agree.
std::vector<SummaryEntry> pilot_entries(MPI_Comm comm, const io::Scene& scene, const Sampler& sampler) {
    const std::vector<std::int64_t> rows = pilot_rows(sampler, scene.problem.solver.accuracy_pilot);
    std::vector<std::int8_t> counts;
    for (auto i : rows) counts.push_back(sampler.counts_for_summary(i));
    std::int64_t n_full = 0;
    for (std::int64_t i = 0; i < sampler.rows(); ++i) n_full += sampler.counts_for_summary(i);
    const bool grid = sampler.design().kind() == uq::DesignKind::Grid;
    const PrecisionSetting tight = precision_ladder(scene.problem.effects.heat ? "default" : "rtol")[0];
    const io::Scene ref_scene = io::parse_scene(scene.text, scene.origin, tight.sets);
    const PilotSolves trial = solve_pilot(comm, scene, rows);
    const PilotSolves ref = solve_pilot(comm, ref_scene, rows);
    PrecisionSetting own;
    own.sets = effective_solver_settings(scene);
    const SettingResult res = compare_setting(scene, own, trial, ref, counts, n_full, grid, false);

    std::vector<std::string> stat;
    std::vector<double> bias, lo, hi, hw;
    std::vector<std::int64_t> no_flips;
    for (const PrecisionRow& r : res.rows) {
        // No NaN in the file (DESIGN.md): a statistic without a bias interval is left out; a grid
        // design has no half-width, so its halfwidth dataset is absent (write_entries drops it).
        if (!std::isfinite(r.bias) || !std::isfinite(r.lo) || !std::isfinite(r.hi)) continue;
        stat.push_back(r.statistic);
        bias.push_back(r.bias);
        lo.push_back(r.lo);
        hi.push_back(r.hi);
        hw.push_back(r.halfwidth);
        no_flips.push_back(r.no_flips ? 1 : 0);
    }
    const std::string g = "run/accuracy/";
    std::vector<SummaryEntry> e;
    e.push_back(SummaryEntry::strings(g + "statistic", stat));
    e.push_back(SummaryEntry::doubles(g + "bias", bias));
    e.push_back(SummaryEntry::doubles(g + "bias_ci_low", lo));
    e.push_back(SummaryEntry::doubles(g + "bias_ci_high", hi));
    e.push_back(SummaryEntry::doubles(g + "halfwidth", hw));
    e.push_back(SummaryEntry::ints(g + "no_flips", no_flips));
    e.push_back(SummaryEntry::strings(g + "reference", tight.sets));
    e.push_back(SummaryEntry::ints(g + "pilot_rows", {static_cast<std::int64_t>(rows.size())}, {0}));
    e.push_back(SummaryEntry::doubles(g + "rank_seconds", {trial.rank_seconds + ref.rank_seconds}, {0}));
    e.push_back(SummaryEntry::doubles(g + "failure_rate", {res.failure_rate}, {0}));
    e.push_back(SummaryEntry::doubles(g + "class_change_rate", {res.class_change_rate}, {0}));
    return e;
}

}  // namespace

std::vector<SummaryEntry> run_accuracy_entries(MPI_Comm comm, const io::Scene& scene, const Sampler& sampler) {
    std::vector<SummaryEntry> e;
    e.push_back(SummaryEntry::strings("run/accuracy/settings", effective_solver_settings(scene)));
    if (scene.problem.solver.accuracy_pilot > 0) {
        auto p = pilot_entries(comm, scene, sampler);
        e.insert(e.end(), p.begin(), p.end());
    }
    return e;
}

}  // namespace tribomc::ensemble
