// summary: the text layout (answers first: classes, exceedances, scalars, one sensitivity table).
#include <algorithm>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "summary_data.hpp"

namespace tribomc::cli::summary {

std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
    return out;
}

void print_too_few_note() {
    fmt::print("(too few to rank: fewer than {} samples in it or outside it; its probability stands, but a sensitivity\n"
               "ranking of its indicator is noise)\n", kFewToRank);
}

// The classes no sample fell into, in one line (--all: as rows of the table).
void print_unseen_classes(const Summary& s, const std::vector<std::size_t>& unseen) {
    if (unseen.empty()) return;
    std::vector<std::string> names;
    for (std::size_t k : unseen) names.push_back(s.classes[k]);
    const std::size_t k = unseen.front();
    const double hi = 2 * k + 1 < s.prob_ci.size() ? s.prob_ci[2 * k + 1] : NAN;
    fmt::print("not seen (0 samples; P below {}, the Wilson upper bound): {}\n", num(hi), join(names));
}

// The motion type of the classification window; settled and unsettled counts where the file has them.
void print_class_table(const Summary& s, bool all) {
    const bool st = s.settled_counts.size() == s.classes.size();
    fmt::print("{:<16} {:>8}{} {:>12} {:>27}\n", "motion type", "count",
               st ? fmt::format(" {:>8} {:>9}", "settled", "unsettled") : "", "probability", "95% CI (Wilson)");
    std::int64_t n = 0;
    for (std::size_t k = 0; k < s.classes.size() && k < s.counts.size(); ++k) n += s.classes[k] == "failed" ? 0 : s.counts[k];
    bool few = false;
    std::vector<std::size_t> unseen;
    for (std::size_t k = 0; k < s.classes.size() && k < s.counts.size(); ++k) {
        if (!all && s.counts[k] == 0) {
            unseen.push_back(k);
            continue;
        }
        const bool flag = s.classes[k] != "failed" && too_few_to_rank(s.counts[k], n);
        few = few || flag;
        const double lo = 2 * k + 1 < s.prob_ci.size() ? s.prob_ci[2 * k] : NAN;
        const double hi = 2 * k + 1 < s.prob_ci.size() ? s.prob_ci[2 * k + 1] : NAN;
        std::string settled;
        if (st && has_settledness(s.classes[k]))
            settled = fmt::format(" {:>8} {:>9}", s.settled_counts[k], s.counts[k] - s.settled_counts[k]);
        else if (st)
            settled = fmt::format(" {:>8} {:>9}", "-", "-");
        fmt::print("{:<16} {:>8}{} {:>12} {:>27}{}\n", s.classes[k], s.counts[k], settled,
                   num(k < s.prob.size() ? s.prob[k] : NAN), fmt::format("[{}, {}]", num(lo), num(hi)),
                   std::string(flag ? "  too few to rank" : "") +
                       (k < s.class_bias.size() ? bias_note(s.class_bias[k], lo, hi, false) : ""));
    }
    print_unseen_classes(s, unseen);
    if (few) print_too_few_note();
    if (st)
        fmt::print("(settled: event times and values repeat to classify.rtol over the window; '-': a class without a "
                   "period)\n");
    fmt::print("\n");
}

// The motion type over time: one row per window, one column per class that occurs in any window.
void print_timeline_table(const Summary& s) {
    const auto& t = s.timeline;
    const std::size_t C = s.classes.size(), K = t.empty() ? 0 : t.edges.size() - 1;
    if (K == 0 || t.prob.size() != K * C) return;
    std::vector<std::size_t> cols;
    for (std::size_t c = 0; c < C; ++c)
        for (std::size_t w = 0; w < K; ++w)
            if (t.prob[w * C + c] > 0) {
                cols.push_back(c);
                break;
            }
    const bool sec = s.physical_units && s.scales;
    fmt::print("motion type over time ({} windows; probability per window over {} samples{})\n", K, t.n,
               sec ? "; windows in tau, t = tau * t_star at the nominal t_star" : "");
    std::string head = fmt::format("{:<18}", sec ? "window t [s]" : "window tau");
    for (std::size_t c : cols) head += fmt::format(" {:>14}", s.classes[c]);
    fmt::print("{}\n", head);
    double widest = 0;
    for (std::size_t w = 0; w < K; ++w) {
        const double f = sec ? s.scales->t_star : 1.0;
        std::string line = fmt::format("{:<18}", fmt::format("[{}, {}]", num4(t.edges[w] * f), num4(t.edges[w + 1] * f)));
        for (std::size_t c : cols) {
            line += fmt::format(" {:>14}", num4(t.prob[w * C + c]));
            if (2 * (w * C + c) + 1 < t.ci.size())
                widest = std::max(widest, 0.5 * (t.ci[2 * (w * C + c) + 1] - t.ci[2 * (w * C + c)]));
        }
        fmt::print("{}\n", line);
    }
    fmt::print("(95% Wilson intervals per cell in --json and /summary/orbit_timeline/probability_ci; the widest half-width "
               "is {})\n\n",
               num4(widest));
}

// Survival at a quarter, half, three quarters and the whole of the horizon (the nearest stored points).
void print_survival_table(const Summary& s) {
    if (s.survival.empty()) return;
    const std::string u = s.survival_unit.empty() ? "tau" : "t [" + s.survival_unit + "]";
    fmt::print("survival: P(not reached by {}) over the ok samples; 95% Wilson interval at each time (pointwise) and the\n"
               "band that holds for the whole curve at once (simultaneous: DKW and Bonferroni-Wilson, docs/classes.md)\n",
               u == "tau" ? "tau" : "t");
    fmt::print("{:<14} {:>10} {:>8} {:>10} {:>26} {:>26}\n", "event", u, "n", "P", "95% CI (pointwise)",
               "95% band (simultaneous)");
    for (const auto& v : s.survival) {
        if (v.tau.empty()) continue;
        for (double q : {0.25, 0.5, 0.75, 1.0}) {
            const double at = v.tau.front() + q * (v.tau.back() - v.tau.front());
            std::size_t k = 0;
            for (std::size_t i = 1; i < v.tau.size(); ++i)
                if (std::fabs(v.tau[i] - at) < std::fabs(v.tau[k] - at)) k = i;
            auto iv = [&](const std::vector<double>& x) {
                return 2 * k + 1 < x.size() ? fmt::format("[{}, {}]", num(x[2 * k]), num(x[2 * k + 1])) : std::string("-");
            };
            fmt::print("{:<14} {:>10} {:>8} {:>10} {:>26} {:>26}\n", v.event, num(v.tau[k]), v.n,
                       num(k < v.prob.size() ? v.prob[k] : NAN), iv(v.ci), iv(v.band));
        }
    }
    fmt::print("\n");
}

void print_header(const Summary& s) {
    fmt::print("{}: tribomc {} ({}), design {}, seed {}, {} samples, {} ranks, {:.3g} s, {}\n", s.file, s.version,
               s.commit, s.design, s.seed, s.n_samples, s.n_ranks, s.wall, s.complete ? "complete" : "INCOMPLETE");
    fmt::print("samples: {} ok, {} failed, {} not run\n", s.ok, s.failed, s.pending);
    if (!s.complete) {
        if (s.pending > 0)
            fmt::print("INCOMPLETE: {} of {} rows not yet run (the run was killed, or is still running); the statistics\n"
                       "below are absent or partial. Finish the file (only the missing rows are computed) with:\n",
                       s.pending, s.n_samples);
        else
            fmt::print("INCOMPLETE: every row is done, but the final phase (/summary, /sensitivity) did not finish.\n"
                       "Finish the file (nothing is recomputed) with:\n");
        fmt::print("  {}\n", resume_command(s));
    }
    fmt::print("\n");
    if (s.physical_units) {
        fmt::print("physical units, nominal scales: t_star = {} s, P_star = {} Pa, T_star = {} K, U0 = {} m, V_star = {} m/s\n",
                   num(s.scales->t_star), num(s.scales->P_star), num(s.scales->T_star), num(s.scales->U0),
                   num(s.scales->V_star));
        if (s.per_sample) {
            fmt::print("each sample converted with its own scales ({}); statistics of the converted values\n",
                       s.scales_source == "columns" ? "/physical/scales/<scale>"
                                                    : "recomputed from /inputs through eq. 15: the file has no per-sample scale columns");
            for (const auto& r : s.scale_ranges)
                if (std::isfinite(r.min) && r.max > r.min)
                    fmt::print("  {:<10} varies over the samples: [{}, {}] {}\n", r.name, num(r.min), num(r.max), r.unit);
        } else {
            fmt::print("converted with the NOMINAL scales: the file's scene does not parse, so its samples' scales are unknown;\n"
                       "exact only when no uncertain input enters the scales\n");
        }
        fmt::print("\n");
    }
}

void print_exceed_table(const Summary& s) {
    if (s.exceed.empty()) return;
    fmt::print("{:<28} {:>8} {:>8} {:>12} {:>27}\n", "exceedance (outputs.exceed)", "exceed", "of n", "probability",
               "95% CI (Wilson)");
    bool few = false, dimensionless = false;
    for (const auto& x : s.exceed) {
        dimensionless = dimensionless || x.unit.empty();
        const bool flag = too_few_to_rank(x.exceed, x.n);
        few = few || flag;
        fmt::print("{:<28} {:>8} {:>8} {:>12} {:>27}{}\n", "P(" + x.output + " > " + x.limit + ")", x.exceed, x.n,
                   num(x.probability), fmt::format("[{}, {}]", num(x.lo), num(x.hi)),
                   std::string(flag ? "  too few to rank" : "") + bias_note(x.bias, x.lo, x.hi, false));
    }
    if (few) print_too_few_note();
    // A limit with a unit was compared with each sample's value in SI by the run (issue 15).
    if (s.scales && dimensionless)
        fmt::print("(a limit without a unit is in the scene's dimensionless units; write e.g. \"12 K\" for SI)\n");
    fmt::print("\n");
}

// The main scalars (cost, solver work, only with --all); the interval of a fraction stays in [0, 1].
void print_scalar_table(const Summary& s, bool all) {
    if (s.scalars.empty()) return;
    const bool u = s.physical_units;
    fmt::print("{:<16}{} {:>8} {:>12} {:>12} {:>27} {:>12} {:>12} {:>12}\n", "scalar", u ? fmt::format(" {:<6}", "unit") : "",
               "n_valid", "mean", "std", "mean 95% CI", "q05", "median", "q95");
    std::vector<std::string> fractions;
    for (const auto& x : s.scalars) {
        if (!all && is_work_counter(x.name)) continue;
        if (x.ci_method != "student_t") fractions.push_back(x.name);
        fmt::print("{:<16}{} {:>8} {:>12} {:>12} {:>27} {:>12} {:>12} {:>12}{}\n", x.name,
                   u ? fmt::format(" {:<6}", x.unit.empty() ? "1" : x.unit) : "", x.n_valid, num(x.mean), num(x.std),
                   fmt::format("[{}, {}]", num(x.ci_lo), num(x.ci_hi)), num(quantile_at(x, 0.05)), num(quantile_at(x, 0.5)),
                   num(quantile_at(x, 0.95)), bias_note(x.bias, x.ci_lo, x.ci_hi, !x.unit.empty()));
    }
    fmt::print("(mean 95% CI: Student t{}; q05, median, q95: sample quantiles{})\n",
               fractions.empty() ? std::string()
                                 : ", clipped to [0, 1] for the fractions (" + join(fractions) + "), which cannot leave it",
               all ? std::string() : "; solver work (cost) with --all");
    if (s.accuracy_pilot_rows > 0)
        fmt::print("(solver bias: the larger end of the bias interval of the run's setting against the tight reference, "
                   "from its accuracy pilot of {} rows (/run/accuracy, docs/result-file.md), and its share of the "
                   "interval's half-width)\n",
                   s.accuracy_pilot_rows);
    fmt::print("\n");
}

// A table cell; '!' marks a Sobol index outside [0, 1] (sampling error, said below the table).
std::string cell(double v, const std::string& method) {
    if (!std::isfinite(v)) return "-";
    const bool outside = method == "ST" && (v < 0 || v > 1);
    return fmt::format("{:.3f}{}", v, outside ? "!" : "");
}

// The pairs whose Spearman and PRCC disagree strongly, one line each (docs/sensitivity.md).
void print_disagreements(const Summary& s, bool all) {
    const auto dis = spearman_prcc_disagreements(s, all);
    if (dis.empty()) return;
    fmt::print("Spearman and PRCC disagree (PRCC removes the linear effect of the other inputs, Spearman does not;\n"
               "docs/sensitivity.md, \"When Spearman and PRCC disagree\"):\n");
    for (const auto& d : dis) fmt::print("  {}\n", disagreement_words(d));
}

// Outputs without an index, grouped by the reason.
void print_undefined(const SensTable& t) {
    std::vector<std::string> reasons;
    for (const auto& u : t.undefined)
        if (std::find(reasons.begin(), reasons.end(), u.second) == reasons.end()) reasons.push_back(u.second);
    for (const auto& why : reasons) {
        std::vector<std::string> outs;
        for (const auto& u : t.undefined)
            if (u.second == why) outs.push_back(u.first);
        fmt::print("no index for {} ({})\n", join(outs), why);
    }
}

// One table, outputs by inputs: ST, or |PRCC| without Sobol indices (docs/sensitivity.md).
void print_sensitivity_table(const Summary& s, bool all) {
    const SensTable t = sensitivity_table(s, all);
    if (t.rows.empty() && t.undefined.empty()) return;
    std::size_t w = 16;
    for (const auto& r : t.rows) w = std::max(w, r.output.size());
    fmt::print("sensitivity: which input drives each output (ST: total Sobol index, the share of the output's variance\n"
               "due to the input, interactions included; |PRCC|: absolute partial rank correlation, used where the design\n"
               "gives no Sobol indices; mu_star: Morris' mean absolute elementary effect)\n");
    if (t.rows.empty()) {
        print_undefined(t);
        fmt::print("\n");
        return;
    }
    std::string head = fmt::format("{:<{}} {:<8}", "output", w, "method");
    for (const auto& in : t.inputs) head += fmt::format(" {:>9}", in);
    fmt::print("{}\n", head);
    bool few = false;
    for (const auto& r : t.rows) {
        std::string line = fmt::format("{:<{}} {:<8}", r.output, w, r.method);
        for (std::size_t j = 0; j < t.inputs.size(); ++j) line += fmt::format(" {:>9}", cell(r.value[j], r.method));
        if (r.too_few) {
            line += fmt::format("  too few to rank ({} of {})", r.support, r.support_n);
            few = true;
        }
        fmt::print("{}\n", line);
    }
    if (few) print_too_few_note();
    for (const auto& o : out_of_unit_interval(s, all))
        fmt::print("{} of {} on {} = {:.3f} lies outside [0, 1]: sampling error (95% CI half-width {}); more samples narrow it\n",
                   o.index, o.input, o.output, o.value, std::isfinite(o.half_width) ? fmt::format("{:.3f}", o.half_width) : "-");
    print_disagreements(s, all);
    print_undefined(t);
    if (!all) fmt::print("(each output's S1, ST, Spearman, PRCC with their intervals, and the solver work: summary --all)\n");
    fmt::print("\n");
}

// --all: the mean of each scalar given the class.
void print_conditional_table(const Summary& s) {
    if (s.conditional.empty()) return;
    // One column per class that occurred: the mean of each scalar given the class (n on top).
    std::vector<std::string> cls;
    for (const auto& c : s.conditional)
        if (std::find(cls.begin(), cls.end(), c.cls) == cls.end()) cls.push_back(c.cls);
    auto find = [&](const std::string& k, const std::string& out) -> const Summary::Conditional* {
        for (const auto& c : s.conditional)
            if (c.cls == k && c.output == out) return &c;
        return nullptr;
    };
    std::string head = fmt::format("{:<16}", "mean given class");
    std::string counts = fmt::format("{:<16}", "  n");
    if (s.physical_units) {
        head += fmt::format(" {:<6}", "unit");
        counts += fmt::format(" {:<6}", "");
    }
    for (const auto& k : cls) {
        head += fmt::format(" {:>14}", k);
        std::int64_t n = 0;
        for (const auto& c : s.conditional)
            if (c.cls == k) n = std::max(n, c.n);
        counts += fmt::format(" {:>14}", n);
    }
    fmt::print("{}\n{}\n", head, counts);
    for (const auto& x : s.scalars) {
        std::string line = fmt::format("{:<16}", x.name);
        if (s.physical_units) line += fmt::format(" {:<6}", x.unit.empty() ? "1" : x.unit);
        for (const auto& k : cls) {
            const auto* c = find(k, x.name);
            line += fmt::format(" {:>14}", c ? num(c->mean) : std::string("-"));
        }
        fmt::print("{}\n", line);
    }
    fmt::print("\n");
}

// --all: each output's estimates (S1, ST, mu_star, Spearman, PRCC) with their intervals.
void print_sensitivity_blocks(const Summary& s) {
    for (const auto& z : s.sens) {
        if (z.columns.empty()) {  // nothing defined, e.g. a constant output
            fmt::print("sensitivity of {}: not defined ({})\n\n", z.output,
                       z.undefined.empty() ? std::string("no estimates stored") : z.undefined.front());
            continue;
        }
        fmt::print("sensitivity of {} (most influential first{})\n", z.output,
                   z.ranking_method.empty() ? std::string() : ", ranked by " + z.ranking_method);
        if (z.sobol_n_used >= 0)
            fmt::print("  Sobol: {} base indices used, {} dropped (a failed sample among their rows)\n", z.sobol_n_used,
                       z.sobol_n_dropped);
        std::string head = fmt::format("  {:>4} {:<10}", "rank", "input");
        for (const auto& c : z.columns) {
            head += fmt::format(" {:>10}", c.first);
            if (z.ci(c.first + "_ci")) head += fmt::format(" {:>21}", c.first + " 95% CI");
        }
        fmt::print("{}\n", head);
        std::vector<std::int64_t> order = z.ranking;
        if (order.empty())
            for (std::size_t j = 0; j < z.names.size(); ++j) order.push_back(static_cast<std::int64_t>(j));
        int place = 0;
        for (std::int64_t j : order) {
            if (j < 0 || static_cast<std::size_t>(j) >= z.names.size()) continue;
            const std::size_t u = static_cast<std::size_t>(j);
            std::string line = fmt::format("  {:>4} {:<10}", ++place, z.names[u]);
            for (const auto& c : z.columns) {
                line += fmt::format(" {:>10}", num4(u < c.second.size() ? c.second[u] : NAN));
                if (const auto* ci = z.ci(c.first + "_ci"))
                    line += fmt::format(" {:>21}", 2 * u + 1 < ci->size() ? fmt::format("[{:.4f}, {:.4f}]", (*ci)[2 * u], (*ci)[2 * u + 1])
                                                                         : std::string("-"));
            }
            if (u < z.negative_significant.size() && z.negative_significant[u]) line += "  (S1 significantly negative)";
            fmt::print("{}\n", line);
        }
        for (const auto& why : z.undefined) fmt::print("  not stored: {}\n", why);
        fmt::print("\n");
    }
}

// The regime map, the bifurcation diagram and the convergence of a stop-on-target run, where stored.
void print_post_pass_extras(const Summary& s) {
    if (!s.regime_most_likely.empty()) {
        fmt::print("regime map over {} x {} ({} x {} bins): cells where each class is the most likely\n",
                   s.regime_inputs.at(0), s.regime_inputs.at(1), s.regime_nx, s.regime_ny);
        std::vector<std::int64_t> wins(s.regime_classes.size(), 0);
        std::int64_t empty = 0;
        for (auto c : s.regime_most_likely) {
            if (c >= 0 && static_cast<std::size_t>(c) < wins.size()) ++wins[static_cast<std::size_t>(c)];
            else ++empty;
        }
        for (std::size_t k = 0; k < wins.size(); ++k)
            if (wins[k] > 0) fmt::print("  {:<16} {:>6} cells\n", s.regime_classes[k], wins[k]);
        if (empty > 0) fmt::print("  {:<16} {:>6} cells\n", "(empty)", empty);
        fmt::print("\n");
    }
    if (!s.bif_input.empty())
        fmt::print("bifurcation diagram: {} samples along {}, {} impact speeds (from {})\n\n", s.bif_samples, s.bif_input,
                   s.bif_points, s.bif_source);
    if (!s.conv_n.empty()) {
        fmt::print("convergence of {} (target {} {}; {})\n", s.conv_output, s.conv_measure == "st_width" ? "widest ST CI" : "CI half-width",
                   num(s.conv_target), s.conv_stop);
        fmt::print("  {:>10} {:>12} {:>10}\n", "N", s.conv_measure == "st_width" ? "ST CI width" : "CI half-w.", "wall s");
        for (std::size_t b = 0; b < s.conv_n.size(); ++b)
            fmt::print("  {:>10} {:>12} {:>10}\n", num(s.conv_n[b]), num(b < s.conv_width.size() ? s.conv_width[b] : NAN),
                       num(b < s.conv_wall.size() ? s.conv_wall[b] : NAN));
        fmt::print("\n");
    }
}

// Answers first: what moves how (classes, P(seizure)), how often limits are passed, the main
// scalars, which input matters; then the motion over time, survival and the rest (--all: all).
void print_tables(const Summary& s, bool all) {
    print_header(s);
    if (!s.classes.empty()) {
        print_class_table(s, all);
        if (const auto z = seizure(s)) fmt::print("{}\n\n", z->words);
    }
    print_exceed_table(s);
    print_scalar_table(s, all);
    print_sensitivity_table(s, all);
    if (!s.classes.empty()) {
        print_timeline_table(s);
        print_survival_table(s);
    }
    if (all) {
        print_conditional_table(s);
        print_sensitivity_blocks(s);
    }
    print_post_pass_extras(s);
}

}  // namespace tribomc::cli::summary
