// The ensemble accuracy–cost study (issue 16; docs/work-precision.md "The ensemble study"):
// `tribomc work-precision SCENE --ensemble`. The first rows of the scene's own design (the pilot)
// are solved at a ladder of solver settings and at a tight reference; for every statistic the
// scene reports, the solver-induced bias (paired differences against the reference, with an
// interval) is set beside the sampling half-width projected at the scene's full size.
//
// Rows are shared out among the ranks and gathered by index, so every value (not the timings)
// is the same on any number of ranks.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"

namespace tribomc::ensemble {

class Sampler;

/// One setting: `--set` arguments applied on top of the scene (and its own --set values).
struct PrecisionSetting {
    std::vector<std::string> sets;  // "solver.modes=20", …
    std::string label() const;      // the sets joined by spaces
};

/// [0] the tight reference, then the default ladder (modes and tail, colloc_rtol, PDE points,
/// DOP853 rtol; not the O(N²) direct method). solver.chatter_speed is never changed: `impacts`
/// depends on it by definition. which = "direct": the tight reference and the direct method at
/// steps 0.025, 0.0125, 0.00625 on DOP853 at rtol 1e-10 (its known error law, docs/work-precision.md).
/// which = "rtol" (what a scene without heat gets): DOP853 rtol 1e-12 (the reference), 1e-4 … 1e-10.
/// Throws ConfigError("--ladder") for another name.
std::vector<PrecisionSetting> precision_ladder(const std::string& which = "default");

/// The pilot: the first `n` rows of the design; Saltelli and Morris designs in whole base indices
/// or trajectories (n rounded up to a multiple of d + 2 or d + 1). Throws ConfigError("--pilot")
/// when n < 2 or the design has fewer rows.
std::vector<std::int64_t> pilot_rows(const Sampler& sampler, std::int64_t n);

/// One setting's pilot, in pilot order (gathered on every rank).
struct PilotSolves {
    std::vector<std::string> scalars;  // io::output_names()
    std::vector<double> values;        // rows × scalars, NaN where the sample failed
    std::vector<int> cls;              // solver::OrbitClass of each row (failed for a failure)
    std::vector<double> work;          // deterministic work: steps + events
    double rank_seconds = 0.0;         // summed over the rows (all ranks)
};

/// Solve `rows` of `scene` (already at the setting) on the ranks of `comm`. Collective.
PilotSolves solve_pilot(MPI_Comm comm, const io::Scene& scene, const std::vector<std::int64_t>& rows);

/// The statistic names of ensemble_precision.csv and /run/accuracy/statistic, which `summary`
/// looks up beside its intervals: built here only, so writer and reader cannot drift apart.
inline std::string mean_statistic(const std::string& scalar) { return "mean(" + scalar + ")"; }
inline std::string exceed_statistic(const std::string& output, const std::string& limit_text) {
    return "P(" + output + " > " + limit_text + ")";
}
inline std::string class_statistic(const std::string& cls) { return "P(class=" + cls + ")"; }

/// One line of DIR/ensemble_precision.csv.
struct PrecisionRow {
    std::string setting, statistic;
    double bias = 0, lo = 0, hi = 0, halfwidth = 0, cost_per_sample = 0, class_change_rate = 0;
    /// An indicator with no flips in the pilot: its interval is the rule-of-three bound ±3/n.
    bool no_flips = false;
    /// max(|lo|, |hi|)/halfwidth (inf when halfwidth is 0 and the interval is not [0, 0]).
    double ratio() const;
};

/// Per setting: the rows of every statistic, plus what the stdout table shows.
struct SettingResult {
    PrecisionSetting setting;
    std::vector<PrecisionRow> rows;
    double work_per_sample = 0, seconds_per_sample = 0, failure_rate = 0, class_change_rate = 0;
    bool passes = false;
    std::string worst;  // the statistic with the largest ratio (or "class changes" for a grid)
    double worst_ratio = 0;
    /// The same with the indicators that never flipped set aside: their ±3/n bound needs a pilot
    /// of 30/half-width rows to reach 0.1 of the half-width (min_certifying_pilot).
    bool passes_flip_free = false;
    std::string worst_flip_free;
    double worst_ratio_flip_free = 0;
    double min_certifying_pilot = 0;
};

/// The statistics of `trial` against `ref` (the same rows). `counts` marks the rows that count
/// for /summary; n_full the rows of the full design that do; grid: no sampling half-width, the
/// rule is a class-change rate of 0. identical: trial is the reference itself.
SettingResult compare_setting(const io::Scene& scene, const PrecisionSetting& s, const PilotSolves& trial,
                              const PilotSolves& ref, const std::vector<std::int8_t>& counts, std::int64_t n_full,
                              bool grid, bool identical);

/// The cheapest passing setting (by rank-seconds per sample): its index into `results`.
/// flip_free: by passes_flip_free.
std::size_t recommend(const std::vector<SettingResult>& results, bool flip_free = false);

}  // namespace tribomc::ensemble
