// The analysis part of the post-pass (issue 5; DESIGN.md "/sensitivity", "/regime", and the
// additions documented in docs/sensitivity.md: "/bifurcation", "/convergence"): Sobol indices from a
// saltelli design, Morris mu*/sigma from a morris design, Spearman and PRCC from any design, the
// ranking per output, the regime map and the bifurcation diagram.
//
// This file only reads columns from the result file and arranges them; every statistic comes from
// tribomc::uq (stats.hpp, sensitivity.hpp), which does no I/O. The design is rebuilt from the scene
// the file stores (root attribute `scene`), so the pass needs nothing but the file and gives the same
// numbers after a resume or when rerun.
//
// Failed samples (status 1) and rows not run (status −1) enter every estimator as NaN, so
//  - Sobol: a base index with any failed row among its d + 2 is dropped as a whole (n_dropped);
//  - Morris: a step next to a failed row is skipped;
//  - Spearman, PRCC: failed rows are dropped (listwise for PRCC).
// Outputs: every scalar column (or [sensitivity] outputs) and, for the bush model, the indicator
// `orbit:<class>` (1 when a sample is in the class, 0 otherwise, NaN when failed) of each class with
// 0 < count < n over the ok rows; indicators named in [sensitivity] outputs are kept even when
// constant (their indices are then undefined and left out, see below).
//
// Finiteness: an undefined statistic (a constant output, no CI without bootstrap, too few rows) is
// not stored: the entries returned here hold finite numbers only, and write_entries() (postpass.hpp)
// refuses to write anything else. The entry `/sensitivity/<output>/undefined` lists, as strings,
// the methods left out and why. A per-input array with one undefined entry is left out whole;
// `ranking` still orders the defined scores of its method (undefined ones last).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/uq/design.hpp"

namespace tribomc::ensemble {

/// One analysis item of the post-pass; items are shared out among the ranks like columns.
struct AnalysisItem {
    enum class Kind { Sensitivity, Regime, Bifurcation };
    Kind kind = Kind::Sensitivity;
    std::string output;  // Sensitivity: a scalar name or "orbit:<class>"
};

/// The items a file calls for: /sensitivity/<output> for each output (see above; the class
/// indicators need the orbit column, so the status and orbit columns are read here), /regime when
/// the scene has [regime], /bifurcation for a one-input grid design over k (bush model).
std::vector<AnalysisItem> analysis_items(hid_t f, const Layout& L, const io::Scene& scene);

/// The entries of the given items (paths under "sensitivity/", "regime/", "bifurcation/"). Reads at
/// most the inputs table and two columns at a time. The bootstrap resamples are seeded by
/// design.seed, so every output of one file uses the same resamples.
std::vector<SummaryEntry> analysis_pass(hid_t f, const Layout& L, const io::Scene& scene, const uq::Design& design,
                                        const std::vector<AnalysisItem>& items);

/// An analysis output from the rows: a scalar's `column` with NaN where status ≠ 0, or for
/// "orbit:CLASS" the class indicator (1 in the class, 0 not, NaN where status ≠ 0; `column` unused).
/// Throws std::invalid_argument for an unknown class. Shared by the post-pass and the target run.
std::vector<double> output_values(const std::string& output, std::span<const std::int8_t> status,
                                  std::span<const std::int8_t> orbit, std::vector<double> column);

/// The /sensitivity/<output>/ entries of one output column y (one value per row, NaN for failed
/// rows), with the inputs X (rows × d) as stored in /inputs/values: the pure arrangement step of
/// analysis_pass, exposed for tests. `undefined` receives "method: reason" lines.
std::vector<SummaryEntry> sensitivity_entries(const std::string& output, const std::vector<std::string>& names,
                                              const uq::Design& design, const uq::SensitivitySpec& spec,
                                              std::span<const double> X, std::span<const double> y);

/// Bifurcation diagram of a grid in k (docs/sensitivity.md "/bifurcation"), from per-sample impact
/// velocities of the settled motion. Ragged (CSR) storage: sample s's velocities are
/// v_impact[offsets[s] .. offsets[s+1]). `source` says where they came from.
struct Bifurcation {
    std::string input;                 // the swept input ("k")
    std::vector<double> values;        // its value per sample (grid order)
    std::vector<std::int64_t> orbit;   // the sample's orbit class
    std::vector<std::int64_t> offsets; // samples + 1
    std::vector<double> v_impact;      // |v| before each impact of the settled motion
    std::string source;                // "events" (the last classify window) or "v_impact_max"
    std::int64_t truncated = 0;        // samples whose stored event log was cut by the events cap
                                       // (no velocities: the settled window is not in the file)
};

/// At most this many impacts per sample are kept (the last ones of the window): enough to show a
/// periodic orbit's distinct impact speeds and the spread of a non-periodic one.
constexpr int kBifurcationMaxImpacts = 64;

/// The impact speeds |v_before| of the impacts with tau >= t_from (the settled motion: the classify
/// window at the end of the horizon), at most the last kBifurcationMaxImpacts. Pure; `kind` holds
/// solver::EventKind values.
std::vector<double> settled_impact_speeds(std::span<const double> tau, std::span<const int> kind,
                                          std::span<const double> v_before, double t_from);

/// The diagram of a one-input grid design (bush model): from /events when the file has them (the
/// impacts of the classify window of each sample), else one point per sample, v_impact_max.
/// X, status and orbit are the file's /inputs/values, /samples/status and /samples/orbit; failed
/// samples keep their class and no velocities.
/// The /bifurcation entries of a file (empty when its scene is not a one-input grid of the bush
/// model), computed from the file alone: for a caller that assembles /events after the post-pass.
std::vector<SummaryEntry> bifurcation_entries(hid_t f);

Bifurcation bifurcation(hid_t f, const Layout& L, const io::Scene& scene, const uq::Design& design,
                        const std::vector<double>& X, const std::vector<std::int8_t>& status,
                        const std::vector<std::int8_t>& orbit);

}  // namespace tribomc::ensemble
