// What `tribomc summary` reads from a result file and prints (docs/result-file.md "/summary",
// "/sensitivity"): the loaded statistics and the functions of the summary_*.cpp files that print
// them. One concern per file: summary_load (reading), summary_physical (--units physical),
// summary_answer (the answer-first tables: bounded intervals, the one sensitivity table, flags),
// summary_text (the text layout), summary_json (--json).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tribomc/model/physical.hpp"

namespace tribomc::cli::summary {

// A statistic's solver bias from the run's accuracy pilot (/run/accuracy, solver.accuracy_pilot):
// bound = max(|bias_ci_low|, |bias_ci_high|) in the file's (dimensionless) units, ratio = bound
// over the half-width of the run's own interval of that statistic. NaN: the file has none.
struct SolverBias {
    double bound = NAN, ratio = NAN;
    bool no_flips = false;  // an indicator that never changed in the pilot: bound = 3/n (rule of three)
    bool present() const { return !std::isnan(bound); }
};

struct ScalarSummary {
    std::string name;
    double mean = NAN, std = NAN, ci_lo = NAN, ci_hi = NAN;
    std::int64_t n_valid = 0;
    std::vector<double> levels, quantiles;
    std::string unit;  // --units physical: SI unit of the values (issue 7); empty: dimensionless
    // --units physical: how the values were converted: "per_sample" (each row with its own
    // scales), "nominal" (a file without per-sample scales), "none" (a quantity of unit 1).
    std::string conversion;
    // The mean CI as stored (Student t at sensitivity.level) and the one printed: the stored one,
    // or for a fraction (values in [0, 1]) the stored one clipped to [0, 1] (docs/sensitivity.md
    // "Reading the summary"). ci_method names which.
    double t_lo = NAN, t_hi = NAN;
    std::string ci_method = "student_t";
    SolverBias bias;  // of the mean, from /run/accuracy (summary_accuracy.cpp)
};

// The range of one per-sample scale over the rows that count (--units physical).
struct ScaleRange {
    std::string name, unit;
    double nominal = NAN, min = NAN, max = NAN;
};

struct Summary {
    std::string file, version, commit, design, scene;
    std::int64_t seed = 0, n_samples = 0, n_ranks = 0;
    bool complete = false;
    double wall = 0;
    std::int64_t ok = 0, failed = 0, pending = 0;
    std::vector<ScalarSummary> scalars;
    std::vector<std::string> classes;
    std::vector<std::int64_t> counts;
    std::vector<double> prob, prob_ci;
    std::vector<SolverBias> class_bias;  // per class (empty without /run/accuracy)
    std::int64_t accuracy_pilot_rows = 0;  // /run/accuracy/pilot_rows; 0: no pilot estimate
    std::vector<std::int64_t> settled_counts;  // /summary/orbit/settled_counts (empty in older files)
    // /summary/orbit_timeline: the motion type per window (K × classes, row-major).
    struct Timeline {
        std::vector<double> edges, prob, ci;  // K + 1; K × C; K × C × 2
        std::int64_t n = 0;
        bool empty() const { return edges.size() < 2; }
    } timeline;
    // /summary/survival/<event>: P(not reached by tau) with its pointwise and simultaneous bands.
    struct Survival {
        std::string event;
        std::vector<double> tau, prob, ci, band;  // T; T; T × 2; T × 2
        std::int64_t n = 0;
    };
    std::vector<Survival> survival;
    std::string survival_unit;  // "s" when --units physical converted the times
    struct Sens {
        std::string output;
        std::vector<std::string> names;
        std::vector<std::pair<std::string, std::vector<double>>> columns;  // S1, ST, mu_star, prcc, …
        std::vector<std::pair<std::string, std::vector<double>>> cis;      // S1_ci, ST_ci (d × 2)
        std::vector<std::int64_t> ranking, negative_significant;
        std::string ranking_method;
        std::vector<std::string> undefined;
        std::int64_t sobol_n_used = -1, sobol_n_dropped = -1;
        const std::vector<double>* ci(const std::string& name) const {
            for (const auto& c : cis)
                if (c.first == name) return &c.second;
            return nullptr;
        }
    };
    std::vector<Sens> sens;
    // /summary/<scalar>/exceed/<limit>/ (outputs.exceed): P(X > limit) with its Wilson interval.
    struct Exceed {
        std::string output, limit;  // limit as stored: its text ("1.5" dimensionless, "12 K" in SI)
        std::string unit;           // the SI base unit of a limit with a unit (issue 15), else ""
        double value = NAN;         // the limit: dimensionless, or in `unit`
        double probability = NAN, lo = NAN, hi = NAN;
        std::int64_t n = 0, exceed = 0;
        SolverBias bias;
    };
    std::vector<Exceed> exceed;
    // /summary/conditional/<class>/<scalar>/: mean, std and n of the scalars given the class.
    struct Conditional {
        std::string cls, output;
        double mean = NAN, std = NAN;
        std::int64_t n = 0;
        std::string unit;  // --units physical: the SI unit of mean and std (empty: dimensionless)
    };
    std::vector<Conditional> conditional;
    // /regime: the inputs, the classes, and how many cells each class wins.
    std::vector<std::string> regime_inputs, regime_classes;
    std::vector<std::int64_t> regime_most_likely;
    std::int64_t regime_nx = 0, regime_ny = 0;
    // /convergence (stop-on-target runs).
    std::vector<double> conv_n, conv_width, conv_wall;
    std::string conv_output, conv_stop, conv_measure;
    double conv_target = NAN;
    // /bifurcation
    std::string bif_input, bif_source;
    std::int64_t bif_samples = 0, bif_points = 0;
    std::optional<model::Scales> scales;  // root attributes of a scene with [physical] (issue 7)
    bool physical_units = false;          // --units physical applied
    bool per_sample = false;              // ... with each row's own scales
    std::string scales_source;            // "columns" (/physical/scales/<scale>), "recomputed" (from /inputs), "nominal"
    std::vector<ScaleRange> scale_ranges; // per-sample scales over the rows that count
};

// summary_load.cpp
Summary load(const std::string& path);
// summary_accuracy.cpp: /run/accuracy's pilot estimate beside each interval (issue 16 item 5).
void load_accuracy(std::int64_t file, Summary& s);  // file: an hid_t, after the statistics are read
// "solver bias ≤ x, y of the interval", or "" when the file has no estimate for it. lo, hi: the
// interval as printed; `converted`: the values were put in SI, so x is y times its half-width.
std::string bias_note(const SolverBias& b, double lo, double hi, bool converted);
// summary_physical.cpp
void to_physical_units(Summary& s);
bool is_physical(const Summary& s);
bool is_physical_file(const std::string& path);
// summary_common.cpp
std::string num(double x);
std::string num4(double x);
double quantile_at(const ScalarSummary& x, double level);
bool has_settledness(const std::string& c);
std::string resume_command(const Summary& s);
struct Seizure {
    std::int64_t count = 0, n = 0;
    double probability = NAN, lo = NAN, hi = NAN;
    std::string words;
};
std::optional<Seizure> seizure(const Summary& s);
// summary_answer.cpp: the answer-first tables (docs/sensitivity.md "Reading the summary").
// A class, an exceedance or an indicator output with fewer samples than this in it (or out of
// it) is flagged as too few to rank its inputs.
inline constexpr std::int64_t kFewToRank = 10;
bool too_few_to_rank(std::int64_t count, std::int64_t n);
bool is_fraction(const std::string& scalar);      // a scalar whose values lie in [0, 1]
bool is_work_counter(const std::string& output);  // solver work (cost): shown only with --all
// Clips the printed mean CI of every fraction to [0, 1], keeping the stored one in t_lo, t_hi.
void bound_fraction_intervals(Summary& s);

// One row of the sensitivity table: an output's index per input of SensTable::inputs.
struct SensRow {
    std::string output;
    std::string method;               // "ST" (Sobol total), "|PRCC|" or "mu_star" (Morris)
    std::vector<double> value;        // per input; NaN: not estimated for this output
    std::vector<double> half_width;   // the index's CI half-width per input (NaN: none stored)
    // An indicator output: samples in it, of n; a scalar: its valid values, of n (-1: unknown).
    std::int64_t support = -1, support_n = -1;
    bool too_few = false;  // too few samples to rank its inputs (kFewToRank)
};
struct SensTable {
    std::vector<std::string> inputs;
    std::vector<SensRow> rows;
    std::vector<std::pair<std::string, std::string>> undefined;  // outputs without an index, and why
};
SensTable sensitivity_table(const Summary& s, bool all);
// A Sobol index (S1 or ST) outside [0, 1]: sampling error, with its CI half-width.
struct OutOfRange {
    std::string output, input, index;
    double value = NAN, half_width = NAN;
};
std::vector<OutOfRange> out_of_unit_interval(const Summary& s, bool all);
// An input whose Spearman and PRCC differ strongly on an output (docs/sensitivity.md).
struct Disagreement {
    std::string output, input;
    double spearman = NAN, prcc = NAN;
};
std::vector<Disagreement> spearman_prcc_disagreements(const Summary& s, bool all);
std::string disagreement_words(const Disagreement& d);

// summary_text.cpp, summary_json.cpp. `all`: --all (every table, the solver work `cost` too).
void print_tables(const Summary& s, bool all);
void print_json(const Summary& s, bool all);

}  // namespace tribomc::cli::summary
