// The datasets the other writers add to a result file, for the pre-flight estimate (preflight.hpp;
// docs/preflight.md §1). Each block below mirrors one writer, named in its comment; a dataset a
// writer adds must be listed here too (tests/ensemble/check_preflight.py fails on any dataset of a
// real file that this list does not name).
#include <algorithm>
#include <cmath>

#include "tribomc/ensemble/motion_summary.hpp"
#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/ensemble/run_accuracy.hpp"
#include "tribomc/ensemble/sensitivity_pass.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/solver/result.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

namespace {

using T = DatasetSpec::Type;
constexpr int kClasses = solver::kOrbitClassCount;
constexpr int kFailed = static_cast<int>(solver::OrbitClass::failed);
constexpr std::int64_t kMaxHistogramBins = 1000;  // uq::histogram's default cap

/// Bytes a string takes in the global heap: a 16-byte object header and its text, 8-aligned.
std::int64_t heap_text(std::int64_t length) { return 16 + (length + 7) / 8 * 8; }

/// What the pilot says about one scalar column (or, without a pilot, the upper estimate).
struct Column {
    bool defined = true;   // some finite value: moments, quantiles, histogram
    bool varies = true;    // not constant: sensitivity indices defined
    std::int64_t bins = kMaxHistogramBins;
};

Column column(const Pilot* p, std::size_t c, std::int64_t n) {
    Column k;
    if (!p || c >= p->values.size()) return k;
    std::vector<double> v;
    for (double x : p->values[c])
        if (std::isfinite(x)) v.push_back(x);
    std::sort(v.begin(), v.end());
    k.defined = !v.empty();
    k.varies = v.size() > 1 && v.front() < v.back();
    // Freedman–Diaconis bins grow as n^(1/3) (uq::freedman_diaconis_bins): scaled from the pilot.
    if (v.size() < 2) k.bins = 1;
    else
        k.bins = std::clamp<std::int64_t>(
            static_cast<std::int64_t>(std::ceil(uq::freedman_diaconis_bins(v, kMaxHistogramBins) *
                                                std::cbrt(static_cast<double>(n) / static_cast<double>(v.size())))),
            1, kMaxHistogramBins);
    return k;
}

struct Builder {
    std::vector<FinishDataset> v;
    Part part = Part::Summary;
    void add(const std::string& path, T type, std::vector<hsize_t> dims) { v.push_back({{path, type, std::move(dims), part}}); }
    void f64(const std::string& path, hsize_t n) { add(path, T::F64, {n}); }
    void f64(const std::string& path, std::vector<hsize_t> dims) { add(path, T::F64, std::move(dims)); }
    void i64(const std::string& path, hsize_t n) { add(path, T::I64, {n}); }
    void i64(const std::string& path, std::vector<hsize_t> dims) { add(path, T::I64, std::move(dims)); }
    void strings(const std::string& path, const std::vector<std::string>& s) {
        std::int64_t heap = 0;
        for (const auto& x : s) heap += heap_text(static_cast<std::int64_t>(x.size()));
        v.push_back({{path, T::VlenString, {s.size()}, part}, heap});
    }
    void text(const std::string& path, std::int64_t count, std::int64_t length_each) {
        v.push_back({{path, T::VlenString, {static_cast<hsize_t>(count)}, part}, count * heap_text(length_each)});
    }
};

std::vector<std::string> class_names() {
    std::vector<std::string> n;
    for (int k = 0; k < kClasses; ++k) n.emplace_back(solver::to_string(static_cast<solver::OrbitClass>(k)));
    return n;
}

bool class_present(const Pilot* p, int k) {
    return !p || (static_cast<std::size_t>(k) < p->class_counts.size() && p->class_counts[static_cast<std::size_t>(k)] > 0);
}

// Mean events stored per sample (at most the cap).
double stored_events(const Layout& L, const Pilot* p, bool at_cap) {
    if (at_cap || !p || p->events.empty()) return static_cast<double>(L.events_cap);
    double s = 0;
    for (std::int64_t e : p->events) s += static_cast<double>(std::min(e, L.events_cap));
    return s / static_cast<double>(p->events.size());
}

// /design (design_h5.cpp), written while the file is created: where each row sits in a saltelli
// or morris design.
void design_part(Builder& b, const io::Scene& s, const Layout& L) {
    b.part = Part::Rows;
    const auto N = static_cast<hsize_t>(L.n);
    const std::size_t first = b.v.size();
    if (s.design.kind == uq::DesignKind::Saltelli) {
        b.add("design/block", T::I8, {N});
        b.i64("design/base", N);
        b.add("design/replicate", T::I32, {N});
        b.add("design/input", T::I32, {N});
    } else if (s.design.kind == uq::DesignKind::Morris) {
        b.i64("design/trajectory", N);
        b.add("design/step", T::I32, {N});
        b.add("design/input", T::I32, {N});
        b.f64("design/delta", N);
    }
    for (std::size_t i = first; i < b.v.size(); ++i) b.v[i].phase1 = true;
}

// /samples/reason's text (run.cpp finish_file); /inputs_dimensionless and /physical/scales
// (physical_h5.cpp).
void rows_part(Builder& b, const io::Scene& s, const Layout& L, const Pilot* p) {
    b.part = Part::Rows;
    // Every row's reason is a heap object, the empty ones too (16 bytes).
    const double failed = p && p->samples > 0 ? static_cast<double>(p->failed) / static_cast<double>(p->samples) : 0.0;
    const double text = failed * static_cast<double>(heap_text(static_cast<std::int64_t>(p ? p->reason_bytes : 0)) - 16);
    b.v.push_back({{"samples/reason", T::VlenString, {}, Part::Rows},
                   static_cast<std::int64_t>(static_cast<double>(L.n) * (16.0 + text)), false});
    if (!s.physical) return;
    const std::vector<std::string> names = io::dimensionless_input_names(s);
    b.strings("inputs_dimensionless/names", names);
    b.f64("inputs_dimensionless/values", {static_cast<hsize_t>(L.n), names.size()});
    const auto sc = io::nominal_scales(s);
    for (const auto& [name, value] : {std::pair{"t_star", sc->t_star}, {"P_star", sc->P_star}, {"T_star", sc->T_star},
                                      {"U0", sc->U0}, {"V_star", sc->V_star}, {"t_T", sc->t_T}, {"V0", sc->V0},
                                      {"f0", sc->f0}, {"Delta_phi", sc->Delta_phi}, {"E_star", sc->E_star}})
        if (!std::isnan(value)) b.f64(std::string("physical/scales/") + name, static_cast<hsize_t>(L.n));
}

// /events (events.cpp assemble_events).
void events_part(Builder& b, const Layout& L, const Pilot* p, bool at_cap) {
    if (!L.events) return;
    b.part = Part::Events;
    const auto N = static_cast<hsize_t>(L.n);
    const auto E = static_cast<hsize_t>(std::llround(static_cast<double>(L.n) * stored_events(L, p, at_cap)));
    b.i64("events/offsets", N + 1);
    b.i64("events/dropped", N);
    b.f64("events/tau", E);
    b.add("events/kind", T::I8, {E});
    b.add("events/stop", T::I8, {E});
    b.f64("events/v_before", E);
    b.f64("events/v_after", E);
}

// /summary (run.cpp finish_file: moments, classes, conditional; postpass.cpp: quantiles,
// histograms, exceedance, series bands) and /convergence (target.cpp).
void summary_part(Builder& b, const io::Scene& s, const Layout& L, const Pilot* p) {
    b.part = Part::Summary;
    const auto Q = static_cast<hsize_t>(uq::default_quantile_levels().size());
    const bool bush = s.problem.params.kind == model::ModelKind::Bush;
    for (std::size_t c = 0; c < L.scalars.size(); ++c) {
        const std::string base = "summary/" + L.scalars[c] + "/";
        const Column k = column(p, c, L.n);
        b.i64(base + "n_valid", 1);
        if (!k.defined) continue;
        b.f64(base + "mean", 1);
        b.f64(base + "std", 1);
        b.f64(base + "mean_ci", 2);
        b.f64(base + "quantile_levels", Q);
        b.f64(base + "quantiles", Q);
        b.f64(base + "histogram_edges", static_cast<hsize_t>(k.bins + 1));
        b.i64(base + "histogram_counts", static_cast<hsize_t>(k.bins));
        const auto it = s.problem.outputs.exceed.find(L.scalars[c]);
        if (it == s.problem.outputs.exceed.end()) continue;
        for (const solver::ExceedLimit& lim : it->second) {
            const std::string e = base + "exceed/" + lim.text + "/";
            b.f64(e + "probability", 1);
            b.f64(e + "ci", 2);
            b.i64(e + "n", 1);
            b.i64(e + "exceed", 1);
            b.f64(e + "limit", 1);
            if (lim.physical()) b.strings(e + "unit", {model::result_unit(L.scalars[c], {}).unit});
        }
    }
    if (bush) {
        b.strings("summary/orbit/classes", class_names());
        b.i64("summary/orbit/counts", kClasses);
        b.f64("summary/orbit/probability", kClasses);
        b.f64("summary/orbit/probability_ci", {kClasses, 2});
        for (int k = 0; k < kClasses; ++k) {
            if (k == kFailed || !class_present(p, k)) continue;
            const std::string cls = solver::to_string(static_cast<solver::OrbitClass>(k));
            for (const auto& sc : L.scalars) {
                const std::string base = "summary/conditional/" + cls + "/" + sc + "/";
                b.f64(base + "mean", 1);
                b.f64(base + "std", 1);
                b.i64(base + "n", 1);
            }
        }
    }
    const auto Tn = static_cast<hsize_t>(L.T());
    for (const auto& name : L.series) {
        const std::string base = "summary/series/" + name + "/";
        b.f64(base + "mean", Tn);
        b.f64(base + "std", Tn);
        b.f64(base + "quantile_levels", Q);
        b.f64(base + "quantiles", {Q, Tn});
    }
    if (s.target.enabled) {
        hsize_t batches = 1;  // doubling batches within the budget (target.hpp)
        for (long n = s.design.samples; n <= s.target.budget / 2; n *= 2) ++batches;
        for (const char* x : {"n", "ci_width", "wall_seconds"}) b.f64(std::string("convergence/") + x, batches);
        b.f64("convergence/target", 1);
        for (const char* x : {"output", "measure", "stop"}) b.text(std::string("convergence/") + x, 1, 16);
    }
}

// /summary/orbit/settled_counts, /summary/orbit_timeline and /summary/survival (motion_summary.cpp),
// on the survival curves' own grid.
void motion_part(Builder& b, const io::Scene& s, const Layout& L) {
    if (L.timeline <= 0) return;
    b.part = Part::Summary;
    const auto K = static_cast<hsize_t>(L.timeline), C = static_cast<hsize_t>(kClasses);
    b.i64("summary/orbit/settled_counts", C);
    const std::string t = "summary/orbit_timeline/";
    b.f64(t + "window_edges", K + 1);
    b.f64(t + "probability", {K, C});
    b.f64(t + "probability_ci", {K, C, 2});
    b.i64(t + "counts", {K, C});
    b.i64(t + "n", 1);
    const auto T = static_cast<hsize_t>(survival_grid(s.problem.outputs.grid(), s.problem.solver.horizon).size());
    for (const auto& [event, column] : survival_events()) {
        if (std::find(L.scalars.begin(), L.scalars.end(), column) == L.scalars.end()) continue;
        const std::string base = "summary/survival/" + event + "/";
        b.f64(base + "tau", T);
        b.f64(base + "probability", T);
        b.f64(base + "probability_ci", {T, 2});
        b.f64(base + "band_simultaneous", {T, 2});
        b.i64(base + "n", 1);
    }
}

// One /sensitivity/<output>/ group (sensitivity_pass.cpp sensitivity_entries).
void sensitivity_output(Builder& b, const io::Scene& s, const std::string& out, const std::vector<std::string>& names,
                        bool varies, std::int64_t corr_rows) {
    const std::string base = "sensitivity/" + out + "/";
    const auto d = static_cast<hsize_t>(s.uncertain.size()), dv = static_cast<hsize_t>(names.size());
    b.strings(base + "names", names);
    const uq::DesignKind kind = s.design.kind;
    if (kind == uq::DesignKind::Saltelli) {
        if (varies) {
            b.f64(base + "S1", d);
            b.f64(base + "ST", d);
            if (s.design.replicates > 1 || s.sensitivity.bootstrap > 0) {
                b.f64(base + "S1_ci", {d, 2});
                b.f64(base + "ST_ci", {d, 2});
                b.i64(base + "negative_significant", d);
            }
        }
        for (const char* x : {"sobol_n_used", "sobol_n_dropped", "sobol_bootstrap"}) b.i64(base + x, 1);
    }
    if (kind == uq::DesignKind::Morris) {
        if (varies)
            for (const char* x : {"mu_star", "mu", "sigma"}) b.f64(base + x, d);
        b.i64(base + "morris_n", d);
    }
    // PRCC needs more rows than inputs + 1 (uq::prcc); whether a regression is exactly determined
    // (an output that is a function of one input) only the data can tell: not estimated.
    const bool prcc = varies && corr_rows > static_cast<std::int64_t>(dv) + 1;
    for (const char* x : {"spearman", "prcc"}) {
        if (!varies || (!prcc && std::string(x) == "prcc")) continue;
        b.f64(base + x, dv);
        b.f64(base + x + "_ci", {dv, 2});
    }
    if (varies) {
        b.i64(base + "ranking", dv);
        b.text(base + "ranking_method", 1, 8);
    }
    if (!prcc) b.text(base + "undefined", 4, 80);  // "method: reason" lines
    b.i64(base + "correlation_n", 1);
}

// /sensitivity, /regime, /bifurcation (sensitivity_pass.cpp analysis_items and analysis_pass).
void sensitivity_part(Builder& b, const io::Scene& s, const Layout& L, const Pilot* p) {
    b.part = Part::Sensitivity;
    const bool bush = s.problem.params.kind == model::ModelKind::Bush;
    if (L.d() >= 1) {
        // Rank correlations are over the inputs that vary (a grid holds the others at their medians).
        std::vector<std::string> names = L.inputs;
        if (s.design.kind == uq::DesignKind::Grid) {
            const std::size_t swept = s.design.points.empty() ? 1 : s.design.points.size();
            if (swept < names.size()) names.resize(swept);
        }
        const std::vector<std::string>& listed = s.sensitivity.outputs;
        // Rows of the rank correlations: draws of the input distribution (saltelli: the A and B
        // blocks), every row of a Morris design.
        const std::int64_t corr_rows = s.design.kind == uq::DesignKind::Saltelli ? 2 * L.n / (L.d() + 2) : L.n;
        for (std::size_t c = 0; c < L.scalars.size(); ++c) {
            const std::string& out = L.scalars[c];
            if (!listed.empty() && std::find(listed.begin(), listed.end(), out) == listed.end()) continue;
            sensitivity_output(b, s, out, names, column(p, c, L.n).varies, corr_rows);
        }
        for (int k = 0; bush && k < kClasses; ++k) {
            if (k == kFailed) continue;
            const std::string name = std::string("orbit:") + solver::to_string(static_cast<solver::OrbitClass>(k));
            const bool named = std::find(listed.begin(), listed.end(), name) != listed.end();
            // A class indicator varies when the class occurs in some but not all ok rows.
            std::int64_t ok = 0;
            if (p) for (std::int64_t c : p->class_counts) ok += c;
            const bool varies = !p || (class_present(p, k) && p->class_counts[static_cast<std::size_t>(k)] < ok);
            if (listed.empty() ? varies : named) sensitivity_output(b, s, name, names, varies, corr_rows);
        }
    }
    if (s.regime && bush) {
        const auto nx = static_cast<hsize_t>(s.regime->bins.at(0)), ny = static_cast<hsize_t>(s.regime->bins.at(1));
        b.strings("regime/inputs", s.regime->inputs);
        b.strings("regime/classes", class_names());
        b.f64("regime/edges_" + s.regime->inputs[0], nx + 1);
        b.f64("regime/edges_" + s.regime->inputs[1], ny + 1);
        b.i64("regime/most_likely", {nx, ny});
        b.f64("regime/probability", {nx, ny});
        b.i64("regime/counts", {nx, ny, static_cast<hsize_t>(kClasses)});
        b.i64("regime/total", {nx, ny});
    }
    const bool one_input_grid = s.design.kind == uq::DesignKind::Grid && (s.design.points.size() <= 1);
    if (bush && one_input_grid && L.d() >= 1) {
        const auto N = static_cast<hsize_t>(L.n);
        // Settled impact speeds per sample: from /events at most kBifurcationMaxImpacts, else one.
        double per = L.events ? kBifurcationMaxImpacts : 1.0;
        if (L.events && p && !p->settled_impacts.empty()) {
            per = 0;
            for (std::int64_t x : p->settled_impacts) per += static_cast<double>(x);
            per /= static_cast<double>(p->settled_impacts.size());
        }
        b.strings("bifurcation/input", {L.inputs.front()});
        b.text("bifurcation/source", 1, 12);
        b.f64("bifurcation/" + L.inputs.front(), N);
        b.i64("bifurcation/orbit", N);
        b.i64("bifurcation/offsets", N + 1);
        b.f64("bifurcation/v_impact", static_cast<hsize_t>(std::llround(per * static_cast<double>(L.n))));
        b.i64("bifurcation/truncated", 1);
    }
}

}  // namespace

// /run/accuracy (run_accuracy.hpp): the effective [solver] settings always; with a pilot, one row
// per statistic, estimated as every scalar's mean and quantiles, its exceedances and the classes.
void accuracy_part(Builder& b, const io::Scene& s, const Layout& L) {
    b.part = Part::Summary;
    b.strings("run/accuracy/settings", effective_solver_settings(s));
    if (s.problem.solver.accuracy_pilot <= 0) return;
    std::size_t S = L.scalars.size() * (1 + uq::default_quantile_levels().size()) + solver::kOrbitClassCount;
    for (const auto& [name, limits] : s.problem.outputs.exceed) S += limits.size();
    b.strings("run/accuracy/statistic", std::vector<std::string>(S, "q0.05(theta_final)"));
    for (const char* c : {"bias", "bias_ci_low", "bias_ci_high", "halfwidth"}) b.f64(std::string("run/accuracy/") + c, S);
    b.i64("run/accuracy/no_flips", S);
    b.strings("run/accuracy/reference", std::vector<std::string>(5, "solver.heat_step=collocation"));
    b.i64("run/accuracy/pilot_rows", 1);
    for (const char* c : {"rank_seconds", "failure_rate", "class_change_rate"})
        b.f64(std::string("run/accuracy/") + c, 1);
}

std::vector<FinishDataset> finish_datasets(const io::Scene& s, const Layout& L, const Pilot* p, bool events_at_cap) {
    Builder b;
    design_part(b, s, L);
    rows_part(b, s, L, p);
    events_part(b, L, p, events_at_cap);
    summary_part(b, s, L, p);
    motion_part(b, s, L);
    sensitivity_part(b, s, L, p);
    accuracy_part(b, s, L);
    return std::move(b.v);
}

}  // namespace tribomc::ensemble
