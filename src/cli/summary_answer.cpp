// summary: what the answer-first layout needs beyond the stored numbers (issue 18 item 2;
// docs/sensitivity.md "Reading the summary"): intervals of fractions kept in [0, 1], the flag
// for counts too small to rank, one sensitivity table over outputs and inputs, Sobol indices
// outside [0, 1], and the inputs whose Spearman and PRCC disagree.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "summary_data.hpp"

namespace tribomc::cli::summary {

bool too_few_to_rank(std::int64_t count, std::int64_t n) {
    return (count > 0 && count < kFewToRank) || (n - count > 0 && n - count < kFewToRank);
}

bool is_fraction(const std::string& scalar) { return scalar == "stick_fraction" || scalar == "rest_fraction"; }

bool is_work_counter(const std::string& output) { return output == "cost"; }

// The true mean of a quantity in [0, 1] lies in [0, 1], so [lo, hi] ∩ [0, 1] holds it exactly
// when [lo, hi] does: clipping keeps the Student t interval's coverage and drops only values
// that are impossible (docs/sensitivity.md "Reading the summary").
void bound_fraction_intervals(Summary& s) {
    for (auto& x : s.scalars) {
        x.t_lo = x.ci_lo;
        x.t_hi = x.ci_hi;
        if (!is_fraction(x.name) || std::isnan(x.ci_lo)) continue;
        x.ci_lo = std::clamp(x.ci_lo, 0.0, 1.0);
        x.ci_hi = std::clamp(x.ci_hi, 0.0, 1.0);
        x.ci_method = "student_t_clipped_to_0_1";
    }
}

namespace {

const std::vector<double>* column(const Summary::Sens& z, const std::string& name) {
    for (const auto& c : z.columns)
        if (c.first == name) return &c.second;
    return nullptr;
}

double at(const std::vector<double>* v, std::size_t j) { return v && j < v->size() ? (*v)[j] : NAN; }

double half_width(const std::vector<double>* ci, std::size_t j) {
    return ci && 2 * j + 1 < ci->size() ? 0.5 * ((*ci)[2 * j + 1] - (*ci)[2 * j]) : NAN;
}

// The samples an output rests on: in the class or over the limit for an indicator output
// ("orbit:<class>", "<scalar> > <limit>"), the valid values for a scalar.
void support(const Summary& s, SensRow& row) {
    for (const auto& x : s.scalars)
        if (x.name == row.output) {
            row.support = x.n_valid;
            row.support_n = s.ok;
            row.too_few = x.n_valid < kFewToRank;
            return;
        }
    if (row.output.rfind("orbit:", 0) == 0) {
        const std::string cls = row.output.substr(6);
        std::int64_t n = 0, k = -1;
        for (std::size_t c = 0; c < s.classes.size() && c < s.counts.size(); ++c) {
            if (s.classes[c] != "failed") n += s.counts[c];
            if (s.classes[c] == cls) k = s.counts[c];
        }
        if (k >= 0) row.support = k, row.support_n = n;
    }
    for (const auto& e : s.exceed)
        if (row.output == e.output + " > " + e.limit) row.support = e.exceed, row.support_n = e.n;
    row.too_few = row.support >= 0 && too_few_to_rank(row.support, row.support_n);
}

// Why an output has no index: its stored reason for the missing ranking, else the first one.
std::string why_undefined(const Summary::Sens& z) {
    for (const auto& u : z.undefined)
        if (u.rfind("spearman:", 0) == 0 || u.rfind("prcc:", 0) == 0) return u.substr(u.find(':') + 2);
    return z.undefined.empty() ? std::string("no estimates stored") : z.undefined.front();
}

// Which outputs the table shows, in the order of the scalars, then the indicators.
std::vector<const Summary::Sens*> shown_outputs(const Summary& s, bool all) {
    std::vector<const Summary::Sens*> out;
    for (const auto& x : s.scalars)
        for (const auto& z : s.sens)
            if (z.output == x.name && (all || !is_work_counter(z.output))) out.push_back(&z);
    for (const auto& z : s.sens)
        if (std::none_of(s.scalars.begin(), s.scalars.end(), [&](const ScalarSummary& x) { return x.name == z.output; }))
            out.push_back(&z);
    return out;
}

// ST where the design gives Sobol indices, else |PRCC|, else Morris' mu_star.
SensRow table_row(const Summary& s, const Summary::Sens& z, const std::vector<std::string>& inputs) {
    SensRow row;
    row.output = z.output;
    const std::vector<double>* v = column(z, "ST");
    const std::vector<double>* ci = z.ci("ST_ci");
    row.method = "ST";
    if (!v && (v = column(z, "prcc"))) row.method = "|PRCC|", ci = z.ci("prcc_ci");
    if (!v && (v = column(z, "mu_star"))) row.method = "mu_star", ci = nullptr;
    if (!v) row.method.clear();  // e.g. a Spearman alone: the caller lists the output as undefined
    for (const auto& in : inputs) {
        const auto it = std::find(z.names.begin(), z.names.end(), in);
        const std::size_t j = static_cast<std::size_t>(it - z.names.begin());
        const double x = it == z.names.end() ? NAN : at(v, j);
        row.value.push_back(row.method == "|PRCC|" ? std::fabs(x) : x);
        row.half_width.push_back(it == z.names.end() ? NAN : half_width(ci, j));
    }
    support(s, row);
    return row;
}

}  // namespace

SensTable sensitivity_table(const Summary& s, bool all) {
    SensTable t;
    const auto outputs = shown_outputs(s, all);
    for (const auto* z : outputs)
        for (const auto& n : z->names)
            if (std::find(t.inputs.begin(), t.inputs.end(), n) == t.inputs.end()) t.inputs.push_back(n);
    for (const auto* z : outputs) {
        SensRow row = table_row(s, *z, t.inputs);
        if (row.method.empty()) t.undefined.emplace_back(z->output, why_undefined(*z));
        else t.rows.push_back(std::move(row));
    }
    return t;
}

std::vector<OutOfRange> out_of_unit_interval(const Summary& s, bool all) {
    std::vector<OutOfRange> bad;
    for (const auto* z : shown_outputs(s, all))
        for (const char* index : {"S1", "ST"}) {
            if (!all && std::string(index) == "S1") continue;  // the default table shows ST only
            const std::vector<double>* v = column(*z, index);
            for (std::size_t j = 0; v && j < z->names.size(); ++j) {
                const double x = at(v, j);
                if (std::isfinite(x) && (x < 0 || x > 1))
                    bad.push_back({z->output, z->names[j], index, x, half_width(z->ci(std::string(index) + "_ci"), j)});
            }
        }
    return bad;
}

// Strong disagreement: magnitudes 0.3 apart, or opposite signs with both at least 0.2.
std::vector<Disagreement> spearman_prcc_disagreements(const Summary& s, bool all) {
    std::vector<Disagreement> out;
    for (const auto* z : shown_outputs(s, all)) {
        const auto* rs = column(*z, "spearman");
        const auto* pr = column(*z, "prcc");
        for (std::size_t j = 0; rs && pr && j < z->names.size(); ++j) {
            const double a = at(rs, j), b = at(pr, j);
            if (!std::isfinite(a) || !std::isfinite(b)) continue;
            const bool apart = std::fabs(std::fabs(a) - std::fabs(b)) >= 0.3;
            const bool flipped = a * b < 0 && std::fabs(a) >= 0.2 && std::fabs(b) >= 0.2;
            if (apart || flipped) out.push_back({z->output, z->names[j], a, b});
        }
    }
    return out;
}

std::string disagreement_words(const Disagreement& d) {
    const bool masked = std::fabs(d.prcc) > std::fabs(d.spearman);
    return fmt::format("{} on {}: Spearman {:.3f}, PRCC {:.3f}: {}", d.input, d.output, d.spearman, d.prcc,
                       d.spearman * d.prcc < 0 ? "opposite signs, the effect reverses once the others are held"
                       : masked ? "masked, a clear effect hidden by the other inputs' spread"
                                : "borrowed, through inputs correlated with this one");
}

}  // namespace tribomc::cli::summary
