// summary --json: one JSON object with the same information as the text.
#include <algorithm>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "summary_data.hpp"
#include "tribomc/io/json.hpp"

namespace tribomc::cli::summary {


// Pairs [lo, hi] of a flat array, as an array of arrays, `per` pairs per row (per = 0: one level).
void pairs_json(io::JsonWriter& w, const std::vector<double>& x, std::size_t per = 0) {
    w.begin_array();
    for (std::size_t r = 0; per > 0 && r * per * 2 < x.size(); ++r) {
        w.begin_array();
        for (std::size_t k = r * per * 2; k + 1 < std::min(x.size(), (r + 1) * per * 2); k += 2)
            w.begin_array().value(x[k]).value(x[k + 1]).end_array();
        w.end_array();
    }
    for (std::size_t k = 0; per == 0 && k + 1 < x.size(); k += 2) w.begin_array().value(x[k]).value(x[k + 1]).end_array();
    w.end_array();
}

// "orbit_timeline" (K rows of the classes' probabilities) and "survival" ({event: curve}).
void write_motion_json(io::JsonWriter& w, const Summary& s) {
    const std::size_t C = s.classes.size();
    if (!s.timeline.empty() && C > 0) {
        const std::size_t K = s.timeline.edges.size() - 1;
        w.key("orbit_timeline").begin_object().field("window_edges", s.timeline.edges).field("classes", s.classes);
        w.field("n", s.timeline.n).key("probability").begin_array();
        for (std::size_t r = 0; r < K && (r + 1) * C <= s.timeline.prob.size(); ++r)
            w.value(std::vector<double>(s.timeline.prob.begin() + static_cast<long>(r * C),
                                        s.timeline.prob.begin() + static_cast<long>((r + 1) * C)));
        w.end_array().key("probability_ci");
        pairs_json(w, s.timeline.ci, C);
        w.end_object();
    }
    if (s.survival.empty()) return;
    w.key("survival").begin_object();
    for (const auto& v : s.survival) {
        w.key(v.event).begin_object().field("n", v.n).field("unit", s.survival_unit.empty() ? "1" : s.survival_unit);
        w.field(s.survival_unit.empty() ? "tau" : "t", v.tau).field("probability", v.prob).key("probability_ci");
        pairs_json(w, v.ci);
        w.key("band_simultaneous");
        pairs_json(w, v.band);
        w.end_object();
    }
    w.end_object();
}

// Per class: fewer than kFewToRank samples in it or outside it (failed samples not counted).
std::vector<bool> class_flags(const Summary& s) {
    std::int64_t n = 0;
    for (std::size_t k = 0; k < s.classes.size() && k < s.counts.size(); ++k) n += s.classes[k] == "failed" ? 0 : s.counts[k];
    std::vector<bool> flag;
    for (std::size_t k = 0; k < s.classes.size() && k < s.counts.size(); ++k)
        flag.push_back(s.classes[k] != "failed" && too_few_to_rank(s.counts[k], n));
    return flag;
}

// The one sensitivity table of the text, its flags and the Spearman/PRCC disagreements.
void write_sensitivity_table_json(io::JsonWriter& w, const Summary& s, bool all) {
    const SensTable t = sensitivity_table(s, all);
    w.key("sensitivity_table").begin_object().field("inputs", t.inputs).field("too_few_below", kFewToRank);
    w.key("rows").begin_array();
    for (const auto& r : t.rows) {
        w.begin_object().field("output", r.output).field("method", r.method).field("values", r.value);
        w.field("half_width", r.half_width);
        if (r.support >= 0) w.field("support", r.support).field("support_n", r.support_n);
        w.field("too_few_to_rank", r.too_few);
        w.end_object();
    }
    w.end_array().key("outside_unit_interval").begin_array();
    for (const auto& o : out_of_unit_interval(s, all))
        w.begin_object().field("output", o.output).field("input", o.input).field("index", o.index).field("value", o.value)
            .field("half_width", o.half_width).end_object();
    w.end_array().key("spearman_prcc_disagree").begin_array();
    for (const auto& d : spearman_prcc_disagreements(s, all))
        w.begin_object().field("output", d.output).field("input", d.input).field("spearman", d.spearman)
            .field("prcc", d.prcc).field("words", disagreement_words(d)).end_object();
    w.end_array().key("undefined").begin_object();
    for (const auto& [output, why] : t.undefined) w.field(output, why);
    w.end_object().end_object();
}

// "solver_bias": {bound, of_halfwidth} from /run/accuracy (summary_accuracy.cpp), when the file has it.
void write_bias_object(io::JsonWriter& w, const SolverBias& b) {
    w.begin_object().field("bound", b.bound).field("of_halfwidth", b.ratio).field("no_flips", b.no_flips).end_object();
}

void write_bias_json(io::JsonWriter& w, const SolverBias& b) {
    if (!b.present()) return;
    w.key("solver_bias");
    write_bias_object(w, b);
}

// "scalars": the statistics of each scalar, with the interval method.
void write_scalars_json(io::JsonWriter& w, const Summary& s) {
    w.key("scalars").begin_object();
    for (const auto& x : s.scalars) {
        w.key(x.name).begin_object();
        w.field("n_valid", x.n_valid).field("mean", x.mean).field("std", x.std);
        if (s.physical_units)
            w.field("unit", x.unit.empty() ? "1" : x.unit).field("conversion", x.conversion.empty() ? "none" : x.conversion);
        w.key("mean_ci").begin_array().value(x.ci_lo).value(x.ci_hi).end_array().field("mean_ci_method", x.ci_method);
        if (x.ci_method != "student_t") w.key("mean_ci_student_t").begin_array().value(x.t_lo).value(x.t_hi).end_array();
        w.field("quantile_levels", x.levels).field("quantiles", x.quantiles);
        write_bias_json(w, x.bias);
        w.end_object();
    }
    w.end_object();
}

// "orbit" (with P(seizure) and the motion over time) and "exceed".
void write_orbit_json(io::JsonWriter& w, const Summary& s) {
    if (!s.classes.empty()) {
        w.key("orbit").begin_object();
        w.field("classes", s.classes).field("counts", s.counts).field("probability", s.prob);
        w.key("probability_ci").begin_array();
        for (std::size_t k = 0; k + 1 < s.prob_ci.size(); k += 2)
            w.begin_array().value(s.prob_ci[k]).value(s.prob_ci[k + 1]).end_array();
        w.end_array();
        if (!s.settled_counts.empty()) w.field("settled_counts", s.settled_counts);
        w.field("too_few_to_rank", class_flags(s));
        if (s.accuracy_pilot_rows > 0) {
            w.key("solver_bias").begin_array();
            for (const SolverBias& b : s.class_bias) {
                if (b.present()) write_bias_object(w, b);
                else w.null();
            }
            w.end_array();
        }
        w.end_object();
        if (const auto z = seizure(s)) {  // a physical file: P(runaway) is P(seizure) (issue 15)
            w.key("seizure").begin_object().field("count", z->count).field("n", z->n).field("probability", z->probability);
            w.key("ci").begin_array().value(z->lo).value(z->hi).end_array();
            w.field("words", z->words).end_object();
        }
        write_motion_json(w, s);
    }
    if (!s.exceed.empty()) {
        w.key("exceed").begin_array();
        for (const auto& x : s.exceed) {
            w.begin_object().field("output", x.output).field("limit", x.value).field("exceed", x.exceed);
            w.field("unit", x.unit.empty() ? "dimensionless" : x.unit).field("limit_text", x.limit);
            w.field("n", x.n).field("probability", x.probability).field("too_few_to_rank", too_few_to_rank(x.exceed, x.n));
            w.key("ci").begin_array().value(x.lo).value(x.hi).end_array();
            write_bias_json(w, x.bias);
            w.end_object();
        }
        w.end_array();
    }
}

// "conditional": {class: {scalar: {mean, std, n}}}.
void write_conditional_json(io::JsonWriter& w, const Summary& s) {
    if (!s.conditional.empty()) {
        w.key("conditional").begin_object();
        std::vector<std::string> done;
        for (const auto& c : s.conditional) {
            if (std::find(done.begin(), done.end(), c.cls) != done.end()) continue;
            done.push_back(c.cls);
            w.key(c.cls).begin_object();
            for (const auto& d : s.conditional)
                if (d.cls == c.cls) {
                    w.key(d.output).begin_object().field("mean", d.mean).field("std", d.std).field("n", d.n);
                    if (s.physical_units) w.field("unit", d.unit.empty() ? "1" : d.unit);
                    w.end_object();
                }
            w.end_object();
        }
        w.end_object();
    }
}

// "sensitivity": every stored estimate per output.
void write_sensitivity_json(io::JsonWriter& w, const Summary& s) {
    w.key("sensitivity").begin_object();
    for (const auto& z : s.sens) {
        w.key(z.output).begin_object().field("names", z.names);
        for (const auto& c : z.columns) w.field(c.first, c.second);
        for (const auto& c : z.cis) {
            w.key(c.first).begin_array();
            for (std::size_t k = 0; k + 1 < c.second.size(); k += 2)
                w.begin_array().value(c.second[k]).value(c.second[k + 1]).end_array();
            w.end_array();
        }
        if (!z.negative_significant.empty()) w.field("negative_significant", z.negative_significant);
        if (z.sobol_n_used >= 0) w.field("sobol_n_used", z.sobol_n_used).field("sobol_n_dropped", z.sobol_n_dropped);
        w.field("ranking", z.ranking);
        if (!z.ranking_method.empty()) w.field("ranking_method", z.ranking_method);
        std::vector<std::string> ranked;
        for (auto j : z.ranking)
            if (j >= 0 && static_cast<std::size_t>(j) < z.names.size()) ranked.push_back(z.names[static_cast<std::size_t>(j)]);
        w.field("ranked_names", ranked);
        if (!z.undefined.empty()) w.field("undefined", z.undefined);
        w.end_object();
    }
    w.end_object();
}

void print_json(const Summary& s, bool all) {
    io::JsonWriter w(2);
    w.begin_object();
    w.field("file", s.file).field("tribomc_version", s.version).field("git_commit", s.commit);
    w.field("design", s.design).field("seed", s.seed).field("n_samples", s.n_samples).field("n_ranks", s.n_ranks);
    w.field("complete", s.complete).field("wall_seconds", s.wall);
    w.field("units", s.physical_units ? "physical" : "dimensionless");
    if (s.physical_units) {
        w.field("conversion", s.per_sample ? "per_sample" : "nominal").field("scales_source", s.scales_source);
        w.key("scales").begin_object();
        for (const auto& r : s.scale_ranges) {
            w.key(r.name).begin_object().field("unit", r.unit).field("nominal", r.nominal);
            w.field("min", std::isfinite(r.min) ? r.min : NAN).field("max", std::isfinite(r.max) ? r.max : NAN).end_object();
        }
        w.end_object();
    }
    w.key("intervals").begin_object();  // which interval each kind of number carries (docs/sensitivity.md)
    w.field("probability", "Wilson score (classes, exceedances, timeline, survival pointwise)");
    w.field("mean", "Student t; for a fraction (stick_fraction, rest_fraction) clipped to [0, 1]");
    w.field("sobol", "percentile bootstrap, or t over replicates").end_object();
    w.key("status").begin_object().field("ok", s.ok).field("failed", s.failed).field("not_run", s.pending).end_object();
    if (!s.complete) w.key("resume").begin_object().field("rows_remaining", s.pending).field("command", resume_command(s)).end_object();
    write_scalars_json(w, s);
    write_orbit_json(w, s);
    write_conditional_json(w, s);
    write_sensitivity_table_json(w, s, all);
    write_sensitivity_json(w, s);
    if (!s.regime_most_likely.empty()) {
        w.key("regime").begin_object().field("inputs", s.regime_inputs).field("classes", s.regime_classes);
        w.field("bins", std::vector<std::int64_t>{s.regime_nx, s.regime_ny}).field("most_likely", s.regime_most_likely);
        w.end_object();
    }
    if (!s.bif_input.empty())
        w.key("bifurcation").begin_object().field("input", s.bif_input).field("source", s.bif_source)
            .field("samples", s.bif_samples).field("points", s.bif_points).end_object();
    if (!s.conv_n.empty()) {
        w.key("convergence").begin_object().field("output", s.conv_output).field("target", s.conv_target);
        w.field("stop", s.conv_stop).field("n", s.conv_n).field("ci_width", s.conv_width).field("wall_seconds", s.conv_wall);
        w.end_object();
    }
    w.end_object();
    std::puts(w.str().c_str());
}

}  // namespace tribomc::cli::summary
