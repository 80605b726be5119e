#include "tribomc/ensemble/dataset_docs.hpp"

#include <string_view>

#include "tribomc/io/h5.hpp"
#include "tribomc/model/physical.hpp"

namespace tribomc::ensemble {

namespace {

struct Quantity {
    const char* name;
    const char* units;
    const char* description;
};

// Per-sample quantities: the /samples columns and labels, and the /series names. Every model
// quantity is dimensionless (docs/model.md §8 gives the scales that turn it into SI units).
// Names marked (i14)/(i15) are written by the motion-type and runaway work of this round; their
// entries are here so that the file describes them from the first run that writes them.
constexpr Quantity kQuantities[] = {
    {"status", "", "0 ok, 1 failed, -1 not yet run; written last for each row: a row is done when status >= 0"},
    {"reason", "", "why the sample failed (a short code, then detail); empty for ok rows"},
    {"orbit", "",
     "motion type of the classification window at the end of the horizon (enum names: docs/model.md §7); "
     "meaningful only where status >= 0"},
    {"settled", "", "1 when event times and values repeat with the cycle to classify.rtol over the window, else 0"},
    {"pattern", "",
     "the symbols of one cycle of the motion: + impact at phi = +1, - impact at phi = -1, s stick begins, r rest "
     "begins (docs/model.md §7)"},
    {"orbit_timeline", "",
     "motion type in each of the K windows of equal width that tile the horizon (N x K, the enum of orbit)"},
    {"p_max", "1", "largest contact pressure p = P/P* over the horizon"},
    {"p_mean", "1", "time average of the contact pressure p over the horizon"},
    {"p_final", "1", "contact pressure p at the end of the horizon (where the sample ended)"},
    {"theta_max", "1", "largest surface temperature rise theta(1,tau) = T1/T* over the horizon"},
    {"theta_final", "1", "surface temperature rise theta(1,tau) at the end of the horizon"},
    {"wear_final", "1",
     "wear depth u^w = U^w/U0 at the end: the share of the interference worn away (1: all of it, p -> 0 without "
     "heat)"},
    {"impacts", "1", "number of impacts at the stops (a chatter sequence that ends in a rest counts once more)"},
    {"v_impact_max", "1", "largest impact speed |v| just before an impact (v = dphi/dtau)"},
    {"impact_energy", "1", "energy lost at the stops, sum over impacts of (1 - k^2) v^2 / 2 (scale: B2 (Delta_phi/t*)^2)"},
    {"stick_fraction", "1", "fraction of the horizon in stick (bush turning with the shaft, v = omega1)"},
    {"rest_fraction", "1", "fraction of the horizon at rest against the stop phi = +1"},
    {"period", "1", "cycle duration in tau of the motion type (NaN without a symbol period; settled says if it repeats)"},
    {"cycle_drift", "1",
     "relative change of the cycle duration per cycle over the window's last cycles (NaN with fewer than three)"},
    {"cost", "1", "deterministic solver work: integrator steps + located events (not wall time)"},
    {"tau_contact_lost", "1", "first time tau at which the contact opened (p = 0); NaN: not within the horizon"},
    {"tau_rest", "1", "first time tau at which the bush came to rest against a stop; NaN: not within the horizon"},
    {"tau_first_stick", "1", "first time tau of a stick phase; NaN: not within the horizon"},
    {"tau_runaway", "1",
     "time tau at which p passed solver.p_runaway while rising (thermal runaway, seizure); NaN: no runaway"},
    {"runaway_rate", "1",
     "growth rate of p per unit tau over its last e-folding before tau_runaway, 1/(tau_runaway - tau(p = p_runaway/e)); "
     "NaN: no runaway"},
    {"thermal_gain_rest", "1",
     "steady-state gain of the thermal loop with the bush at rest, g = gamma1 Psi(0) omega1 / (omega_t Bi); "
     "g >= 1 drives runaway"},
    {"thermal_gain", "1",
     "steady-state gain of the thermal loop with Psi(v)|omega1 - v| averaged (weight p) over the classification window "
     "(docs/runaway.md §3)"},
    {"y", "1", "output of the test model at the row's inputs"},
    // Series (/series/<name>, N x T, and /summary/series/<name>).
    {"phi", "1", "bush angle phi = phi2/Delta_phi on the output grid (stops at -1 and +1)"},
    {"v", "1", "bush angular velocity v = dphi/dtau on the output grid (stick: v = omega1)"},
    {"p", "1", "contact pressure p = P/P* on the output grid"},
    {"theta", "1", "surface temperature rise theta(1,tau) = T1/T* on the output grid"},
    {"wear", "1", "wear depth u^w = U^w/U0 on the output grid"},
};

const Quantity* find_quantity(std::string_view name) {
    for (const auto& q : kQuantities)
        if (name == q.name) return &q;
    return nullptr;
}

// Units "=q": the units of the captured quantity (or input); "=s" below means the scale's own.
struct Entry {
    const char* pattern;
    const char* units;
    const char* description;  // {q}: the captured quantity
};

// Specific patterns first: the first match wins.
constexpr Entry kEntries[] = {
    // /inputs, /samples, /series, /timing
    {"/inputs/names", "", "the uncertain inputs, in the column order of /inputs/values (model names or [physical] keys)"},
    {"/inputs/values", "=columns",
     "row i's uncertain inputs, a pure function of (scene, seed, i); units per column; NaN where not yet run"},
    {"/samples/*", "=q", "{d}"},
    {"/series/tau", "1", "output times tau = t/t* of the series (the scene's grid, clipped to the horizon)"},
    {"/series/*", "=q", "{d} (N x T: row i is sample i)"},
    {"/timing/sample_seconds", "s", "wall time of each sample on its rank (the only data that differs between runs)"},
    // /summary
    {"/summary/orbit/classes", "", "class names in enum order: the columns of counts, probability and the timeline"},
    {"/summary/orbit/counts", "1", "samples per class among the finished samples that count (failed ones as failed)"},
    {"/summary/orbit/settled_counts", "1", "samples per class whose motion is settled (settled = 1)"},
    {"/summary/orbit/probability", "1", "counts / samples counted: the probability of each class"},
    {"/summary/orbit/probability_ci", "1", "Wilson interval of each class probability at sensitivity.level (C x 2)"},
    {"/summary/orbit_timeline/window_edges", "1", "tau at the edges of the K timeline windows (K + 1)"},
    {"/summary/orbit_timeline/probability", "1",
     "probability of each class (columns: /summary/orbit/classes) in each window (K x C)"},
    {"/summary/orbit_timeline/probability_ci", "1", "Wilson interval of each timeline probability (K x C x 2)"},
    {"/summary/orbit_timeline/counts", "1", "samples of each class in each window (K x C)"},
    {"/summary/orbit_timeline/n", "1", "samples behind the timeline probabilities"},
    {"/summary/survival/*/tau", "1", "times tau at which the survival probability of {q} is given"},
    {"/summary/survival/*/probability", "1",
     "fraction of the ok samples whose first passage tau_{q} is later than tau (not reached counts as later)"},
    {"/summary/survival/*/probability_ci", "1", "pointwise confidence interval of the survival probability of {q} (T x 2)"},
    {"/summary/survival/*/band_simultaneous", "1",
     "simultaneous confidence band of the survival curve of {q} (T x 2): holds at every tau at once"},
    {"/summary/survival/*/n", "1", "ok samples behind the survival curve of {q}"},
    {"/summary/conditional/*/*/mean", "=q2", "mean of {q2} over the ok samples of class {q}"},
    {"/summary/conditional/*/*/std", "=q2", "standard deviation (n - 1) of {q2} over the ok samples of class {q}"},
    {"/summary/conditional/*/*/n", "1", "ok samples of class {q} with a value of {q2}"},
    {"/summary/series/*/mean", "=q", "mean of the series {q} at each output time over the ok samples that count"},
    {"/summary/series/*/std", "=q", "standard deviation (n - 1) of the series {q} at each output time"},
    {"/summary/series/*/quantile_levels", "1", "probability levels of the quantiles of the series {q}"},
    {"/summary/series/*/quantiles", "=q", "type-7 quantiles of the series {q} at each output time (Q x T)"},
    {"/summary/*/exceed/*/probability", "1", "P({q} > {q2}) over the ok samples that count with a value"},
    {"/summary/*/exceed/*/ci", "1", "Wilson interval of P({q} > {q2}) at sensitivity.level"},
    {"/summary/*/exceed/*/n", "1", "ok samples that count with a value of {q}"},
    {"/summary/*/exceed/*/exceed", "1", "of those, the samples with {q} > {q2}"},
    {"/summary/*/exceed/*/limit", "=limit",
     "the limit {q2}: dimensionless, or (written with a unit) in SI, compared with each sample's {q} in SI"},
    {"/summary/*/exceed/*/unit", "", "the SI unit of a limit written with a unit (each sample's {q} times its own scale)"},
    {"/summary/*/mean", "=q", "mean of {q} over the ok samples that count (draws of the input distribution)"},
    {"/summary/*/std", "=q", "standard deviation (n - 1) of {q} over the ok samples that count"},
    {"/summary/*/mean_ci", "=q", "confidence interval of the mean of {q} (Student t at sensitivity.level; over the R replicate means with "
                               "design.replicates = R > 1)"},
    {"/summary/*/n_valid", "1", "ok samples that count and whose {q} is not NaN"},
    {"/summary/*/quantile_levels", "1", "probability levels of the quantiles of {q}"},
    {"/summary/*/quantiles", "=q", "type-7 quantiles of {q} at quantile_levels"},
    {"/summary/*/histogram_edges", "=q", "bin edges of the histogram of {q} (Freedman-Diaconis bins)"},
    {"/summary/*/histogram_counts", "1", "samples per histogram bin of {q}"},
    // /design (docs/result-file.md "/design")
    {"/design/block", "", "the row's Saltelli block: A, B, or A_B^<input> (A with that input's column from B)"},
    {"/design/base", "", "the row's Saltelli base index j: the d + 2 rows of one base index belong together"},
    {"/design/replicate", "", "the row's replicate (independent scramble of the design)"},
    {"/design/trajectory", "", "the row's Morris trajectory"},
    {"/design/step", "", "the row's step along its Morris trajectory (0: the trajectory's start)"},
    {"/design/input", "",
     "index into /inputs/names of the input changed at this row (Morris step, Saltelli A_B^i); -1 where none"},
    {"/design/delta", "1", "signed change of the changed input's level in unit-cube units (Morris; 0 at step 0)"},
    // Scenes in physical units
    {"/physical/scales/*", "=scale", "row i's own scale {q} of eq. 15 (docs/model.md §8); NaN where the row is not mapped"},
    {"/inputs_dimensionless/names", "", "the mapped model parameters that vary per sample, in the columns of values"},
    {"/inputs_dimensionless/values", "=ones", "row i of /inputs/values mapped through eq. 15 (dimensionless)"},
    {"/inputs_dimensionless/*", "=scale", "row i's own scale {q} (files written before /physical/scales)"},
    // /run (bookkeeping), /events
    {"/run/scalars", "", "the order of the /samples scalar columns"},
    {"/run/series", "", "the order of the /series datasets"},
    // /run/accuracy (issue 16 item 5; run_accuracy.hpp)
    {"/run/accuracy/settings", "", "the effective [solver] settings the run used, one solver.KEY=VALUE a line"},
    {"/run/accuracy/statistic", "", "the statistics of the accuracy pilot (the rows of bias, bias_ci_low, ...)"},
    {"/run/accuracy/bias", "1", "(dimensionless, as /samples) paired mean of (run's setting - tight reference) of each statistic over the pilot rows"},
    {"/run/accuracy/bias_ci_low", "1", "(dimensionless, as /samples) lower end of the interval of the bias at 95 % (rule of three for an indicator that never flipped)"},
    {"/run/accuracy/bias_ci_high", "1", "(dimensionless, as /samples) upper end of the interval of the bias at 95 %"},
    {"/run/accuracy/halfwidth", "1", "(dimensionless, as /samples) sampling half-width of the statistic projected from the pilot's reference values at the run's full size"},
    {"/run/accuracy/no_flips", "", "1 where an indicator never changed between the settings (its interval is +-3/n)"},
    {"/run/accuracy/reference", "", "the --set arguments of the tight reference the run's setting was compared against"},
    {"/run/accuracy/pilot_rows", "1", "number of pilot rows: the design's first rows, solved again at both settings"},
    {"/run/accuracy/rank_seconds", "s", "CPU seconds of the pilot's solves summed over the ranks (both settings)"},
    {"/run/accuracy/failure_rate", "1", "fraction of the pilot rows that failed at either setting"},
    {"/run/accuracy/class_change_rate", "1", "fraction of the pilot rows whose motion class differs between the settings"},
    {"/run/reason_text", "", "the failure reasons staged during the run (fixed-length; copied into /samples/reason)"},
    {"/events/offsets", "", "sample i's events are rows offsets[i] .. offsets[i+1] - 1 of the event arrays (N + 1)"},
    {"/events/tau", "1", "event time tau"},
    {"/events/kind", "", "event kind (enum: impact, stick_begin, stick_end, rest_begin, rest_end, contact_lost, ...)"},
    {"/events/stop", "", "+1 or -1 for impacts and rests at a stop, 0 otherwise"},
    {"/events/v_before", "1", "bush velocity v just before an impact (NaN for other events)"},
    {"/events/v_after", "1", "bush velocity v just after an impact (NaN for other events)"},
    {"/events/dropped", "1", "events of sample i beyond the per-sample cap, counted but not stored"},
    // /sensitivity/<output>/ (docs/sensitivity.md)
    {"/sensitivity/*/names", "", "the inputs the indices of {q} are over"},
    {"/sensitivity/*/S1", "1", "first-order Sobol index of each input for {q} (Saltelli 2010)"},
    {"/sensitivity/*/S1_ci", "1", "confidence interval of S1 for {q} (d x 2)"},
    {"/sensitivity/*/ST", "1", "total Sobol index of each input for {q} (Jansen)"},
    {"/sensitivity/*/ST_ci", "1", "confidence interval of ST for {q} (d x 2)"},
    {"/sensitivity/*/negative_significant", "", "1 where the S1 interval of {q} lies below 0 (a sampling-error warning)"},
    {"/sensitivity/*/sobol_n_used", "1", "Saltelli base indices used for {q}"},
    {"/sensitivity/*/sobol_n_dropped", "1", "Saltelli base indices dropped for {q} (a failed row among their d + 2)"},
    {"/sensitivity/*/sobol_bootstrap", "1", "bootstrap resamples behind the Sobol intervals of {q}"},
    {"/sensitivity/*/mu_star", "1", "Morris mu*: mean absolute elementary effect on {q} per unit-cube step"},
    {"/sensitivity/*/mu", "1", "Morris mu: mean elementary effect on {q} per unit-cube step"},
    {"/sensitivity/*/sigma", "1", "Morris sigma: standard deviation of the elementary effects on {q}"},
    {"/sensitivity/*/morris_n", "1", "elementary effects per input behind the Morris indices of {q}"},
    {"/sensitivity/*/spearman", "1", "Spearman rank correlation of each input with {q}"},
    {"/sensitivity/*/spearman_ci", "1", "confidence interval of the Spearman correlation with {q} (d x 2)"},
    {"/sensitivity/*/prcc", "1", "partial rank correlation of each input with {q}, the other inputs' ranks removed"},
    {"/sensitivity/*/prcc_ci", "1", "confidence interval of the PRCC with {q} (d x 2)"},
    {"/sensitivity/*/correlation_n", "1", "rows behind the rank correlations of {q}"},
    {"/sensitivity/*/ranking", "", "input indices into names, most influential on {q} first"},
    {"/sensitivity/*/ranking_method", "", "the score the ranking of {q} uses (ST, mu_star or abs_prcc)"},
    {"/sensitivity/*/undefined", "", "statistics of {q} not stored, and why"},
    // /regime, /convergence, /bifurcation
    {"/regime/inputs", "", "the two inputs of the regime map"},
    {"/regime/classes", "", "class names: the values of most_likely and the last axis of counts"},
    {"/regime/edges_*", "=q", "bin edges of the regime map along {q}"},
    {"/regime/most_likely", "", "index into classes of the most likely class in each bin (-1: empty bin)"},
    {"/regime/probability", "1", "probability of the most likely class in each bin (0 in an empty bin)"},
    {"/regime/counts", "1", "samples per bin and class (nx x ny x C)"},
    {"/regime/total", "1", "samples per bin"},
    {"/convergence/n", "1", "samples after each batch of a stop-on-target run"},
    {"/convergence/ci_width", "1", "the target's interval width after each batch, in the target output's units"},
    {"/convergence/wall_seconds", "s", "wall time after each batch (cumulative)"},
    {"/convergence/target", "1", "the width the run stops at"},
    {"/convergence/output", "", "the target output"},
    {"/convergence/measure", "", "what is measured: ci_halfwidth or st_width"},
    {"/convergence/stop", "", "why the run stopped: met or budget"},
    {"/bifurcation/input", "", "the swept input"},
    {"/bifurcation/source", "", "where the impact speeds come from: events (settled motion) or v_impact_max"},
    {"/bifurcation/orbit", "", "class index (enum order of /summary/orbit/classes) of each sample"},
    {"/bifurcation/offsets", "", "sample s's impact speeds are v_impact[offsets[s] .. offsets[s+1] - 1]"},
    {"/bifurcation/v_impact", "1", "impact speeds |v| of each sample's settled motion (ragged, CSR)"},
    {"/bifurcation/truncated", "1", "samples whose stored event log ends before the classification window"},
    {"/bifurcation/*", "=q", "the swept input {q} of each sample"},
};

std::vector<std::string_view> split(std::string_view p) {
    std::vector<std::string_view> out;
    while (!p.empty()) {
        if (p.front() == '/') {
            p.remove_prefix(1);
            continue;
        }
        const std::size_t s = p.find('/');
        out.push_back(p.substr(0, s));
        p = s == std::string_view::npos ? std::string_view{} : p.substr(s);
    }
    return out;
}

// Matches `path` against `pattern`; the captured names in order.
bool match(std::string_view pattern, std::string_view path, std::vector<std::string>& caps) {
    const auto pc = split(pattern), xc = split(path);
    if (pc.size() != xc.size()) return false;
    caps.clear();
    for (std::size_t i = 0; i < pc.size(); ++i) {
        const std::string_view p = pc[i], x = xc[i];
        if (!p.empty() && p.back() == '*') {
            const std::string_view prefix = p.substr(0, p.size() - 1);
            if (x.substr(0, prefix.size()) != prefix || x.size() == prefix.size()) return false;
            caps.emplace_back(x.substr(prefix.size()));
        } else if (p != x) {
            return false;
        }
    }
    return true;
}

std::string replace_all(std::string s, const std::string& what, const std::string& with) {
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + with.size()))
        s.replace(at, what.size(), with);
    return s;
}

const char* scale_unit(std::string_view name) {
    struct S {
        const char* name;
        const char* unit;
    };
    static constexpr S kScales[] = {{"t_star", "s"}, {"P_star", "Pa"}, {"T_star", "K"}, {"U0", "m"},
                                    {"V_star", "m/s"}, {"t_T", "s"}, {"V0", "m/s"}, {"f0", "1"},
                                    {"Delta_phi", "rad"}, {"E_star", "J/m"}};
    for (const auto& s : kScales)
        if (name == s.name) return s.unit;
    return nullptr;
}

// True when the dataset has exactly these attributes already (a per-column `units` array is
// never compared: written again).
bool already_described(hid_t ds, const DatasetDoc& d) {
    if (!io::has_attr(ds, "units") || !io::has_attr(ds, "description")) return false;
    try {
        return io::read_attr_string(ds, "units") == d.units && io::read_attr_string(ds, "description") == d.description;
    } catch (const io::H5Error&) {
        return false;  // not a single string (the per-column array)
    }
}

}  // namespace

std::optional<std::string> quantity_units(const std::string& name) {
    if (const Quantity* q = find_quantity(name)) return std::string(q->units);
    if (name.rfind("orbit:", 0) == 0) return std::string("1");  // a class indicator
    if (model::is_scalar_param(name) || model::find_physical_key(name)) return input_units({name}).at(0);
    return std::nullopt;
}

std::vector<std::string> input_units(const std::vector<std::string>& names) {
    std::vector<std::string> u;
    for (const auto& n : names) {
        const model::PhysicalKey* k = model::find_physical_key(n);
        u.push_back(k ? k->unit : "1");  // model parameters and test-model inputs are dimensionless
    }
    return u;
}

std::optional<DatasetDoc> dataset_doc(const std::string& path) {
    std::vector<std::string> caps;
    for (const Entry& e : kEntries) {
        if (!match(e.pattern, path, caps)) continue;
        const std::string q = caps.empty() ? std::string() : caps[0];
        const std::string q2 = caps.size() > 1 ? caps[1] : std::string();
        DatasetDoc d{e.units, e.description};
        const std::string_view u = e.units;
        if (u == "=q" || u == "=q2") {
            const auto qu = quantity_units(u == "=q" ? q : q2);
            if (!qu) return std::nullopt;  // a quantity the table does not know: no guessing
            d.units = *qu;
        } else if (u == "=scale") {
            const char* su = scale_unit(q);
            if (!su) return std::nullopt;
            d.units = su;
        } else if (u == "=limit") {  // "12 K": in the scalar's SI unit (issue 15); "1.5": dimensionless
            d.units = q2.find(' ') == std::string::npos ? "1" : model::result_unit(q, {}).unit;
        } else if (u == "=columns" || u == "=ones") {
            d.units = "";  // per column: describe_datasets() writes the array
        }
        if (d.description == "{d}") {
            const Quantity* qq = find_quantity(q);
            if (!qq) return std::nullopt;
            d.description = qq->description;
        } else if (d.description.rfind("{d}", 0) == 0) {
            const Quantity* qq = find_quantity(q);
            if (!qq) return std::nullopt;
            d.description = qq->description + d.description.substr(3);
        }
        d.description = replace_all(replace_all(d.description, "{q2}", q2), "{q}", q);
        return d;
    }
    return std::nullopt;
}

std::vector<std::string> describe_datasets(hid_t file) {
    std::vector<std::string> unknown;
    for (const std::string& path : io::list_datasets(file)) {
        const auto doc = dataset_doc(path);
        if (!doc) {
            unknown.push_back(path);
            continue;
        }
        io::Handle ds = io::open_dataset(file, path);
        if (already_described(ds, *doc)) continue;  // written at creation: the final phase skips it
        if (path == "/inputs/values") {
            io::write_attr(ds, "units", input_units(io::read_strings(file, "inputs/names")));
        } else if (path == "/inputs_dimensionless/values") {
            const auto names = io::read_strings(file, "inputs_dimensionless/names");
            io::write_attr(ds, "units", std::vector<std::string>(names.size(), "1"));
        } else {
            io::write_attr(ds, "units", doc->units);
        }
        // The per-sample scales had a `unit` attribute first: kept, as an alias of `units`.
        if (path.rfind("/physical/scales/", 0) == 0 || path.rfind("/inputs_dimensionless/", 0) == 0)
            if (path != "/inputs_dimensionless/names" && path != "/inputs_dimensionless/values")
                io::write_attr(ds, "unit", doc->units);
        io::write_attr(ds, "description", doc->description);
    }
    return unknown;
}

}  // namespace tribomc::ensemble
