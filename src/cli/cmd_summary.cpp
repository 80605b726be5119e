// `tribomc summary FILE.h5 [--json] [--top OUTPUT [N]]`: the statistics stored in a result file (DESIGN.md
// "/summary", "/sensitivity"), as tables, or one JSON object with --json. Serial HDF5, no MPI.
#include <algorithm>
#include <fmt/core.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "summary_top.hpp"
#include "tribomc/cli/command.hpp"
#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/si_values.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/uq/stats.hpp"
#include "tribomc/uq/survival.hpp"
#include "tribomc/io/scene.hpp"

namespace {

using namespace tribomc;
using io::Handle;

struct ScalarSummary {
    std::string name;
    double mean = NAN, std = NAN, ci_lo = NAN, ci_hi = NAN;
    std::int64_t n_valid = 0;
    std::vector<double> levels, quantiles;
    std::string unit;  // --units physical: SI unit of the values (issue 7); empty: dimensionless
    // --units physical: how the values were converted: "per_sample" (each row with its own
    // scales), "nominal" (a file without per-sample scales), "none" (a quantity of unit 1).
    std::string conversion;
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

double read_one(hid_t f, const std::string& p) {
    if (!io::exists(f, p)) return NAN;
    auto v = io::read_doubles(f, p);
    return v.empty() ? NAN : v[0];
}

// The motion statistics (docs/classes.md §7); a file written before them has none of these.
void load_motion(hid_t f, Summary& s) {
    if (io::exists(f, "summary/orbit/settled_counts")) s.settled_counts = io::read_int64s(f, "summary/orbit/settled_counts");
    if (io::exists(f, "summary/orbit_timeline/probability")) {
        const std::string b = "summary/orbit_timeline/";
        s.timeline.edges = io::read_doubles(f, b + "window_edges");
        s.timeline.prob = io::read_doubles(f, b + "probability");
        s.timeline.ci = io::read_doubles(f, b + "probability_ci");
        if (io::exists(f, b + "n")) s.timeline.n = io::read_int64s(f, b + "n").at(0);
    }
    if (!io::exists(f, "summary/survival")) return;
    for (const auto& ev : io::list_group(f, "summary/survival")) {
        const std::string b = "summary/survival/" + ev + "/";
        if (!io::exists(f, b + "probability")) continue;
        Summary::Survival v;
        v.event = ev;
        v.tau = io::read_doubles(f, b + "tau");
        v.prob = io::read_doubles(f, b + "probability");
        v.ci = io::read_doubles(f, b + "probability_ci");
        if (io::exists(f, b + "band_simultaneous")) v.band = io::read_doubles(f, b + "band_simultaneous");
        if (io::exists(f, b + "n")) v.n = io::read_int64s(f, b + "n").at(0);
        s.survival.push_back(std::move(v));
    }
}

Summary load(const std::string& path) {
    io::require_hdf5_file(path);  // no such file, a directory, unreadable, not HDF5: one line, exit 2
    Handle f = io::open_file(path, false);
    if (!io::has_attr(f, "scene") || !io::exists(f, "samples/status"))
        throw ConfigError("FILE", path, "an HDF5 result file of tribomc run", "no scene attribute or /samples");
    Summary s;
    s.file = path;
    s.version = io::read_attr_string(f, "tribomc_version");
    s.commit = io::read_attr_string(f, "git_commit");
    s.design = io::read_attr_string(f, "design");
    s.scene = io::read_attr_string(f, "scene");
    s.seed = io::read_attr_int(f, "seed");
    s.n_samples = io::read_attr_int(f, "n_samples");
    s.n_ranks = io::read_attr_int(f, "n_ranks");
    s.complete = io::read_attr_int(f, "complete") != 0;
    s.wall = io::read_attr_double(f, "wall_seconds");
    s.scales = io::read_scales_h5(f);
    {
        Handle ds = io::open_dataset(f, "samples/status");
        const std::int64_t B = 1 << 16;
        std::vector<std::int8_t> b(static_cast<std::size_t>(B));
        for (std::int64_t r = 0; r < s.n_samples; r += B) {
            const std::int64_t n = std::min(B, s.n_samples - r);
            io::read_rows(ds, H5T_NATIVE_INT8, r, n, b.data());
            for (std::int64_t j = 0; j < n; ++j) {
                const int st = b[static_cast<std::size_t>(j)];
                (st == 0 ? s.ok : st == 1 ? s.failed : s.pending)++;
            }
        }
    }
    const std::vector<std::string> names =
        io::exists(f, "run/scalars") ? io::read_strings(f, "run/scalars") : std::vector<std::string>{};
    for (const auto& n : names) {
        const std::string b = "summary/" + n + "/";
        if (!io::exists(f, b + "mean")) continue;
        ScalarSummary x;
        x.name = n;
        x.mean = read_one(f, b + "mean");
        x.std = read_one(f, b + "std");
        if (io::exists(f, b + "mean_ci")) {
            auto ci = io::read_doubles(f, b + "mean_ci");
            if (ci.size() == 2) x.ci_lo = ci[0], x.ci_hi = ci[1];
        }
        if (io::exists(f, b + "n_valid")) x.n_valid = io::read_int64s(f, b + "n_valid").at(0);
        if (io::exists(f, b + "quantiles")) {
            x.levels = io::read_doubles(f, b + "quantile_levels");
            x.quantiles = io::read_doubles(f, b + "quantiles");
        }
        s.scalars.push_back(std::move(x));
    }
    for (const auto& n : names) {
        const std::string b = "summary/" + n + "/exceed";
        if (!io::exists(f, b)) continue;
        for (const auto& lim : io::list_group(f, b)) {
            const std::string e = b + "/" + lim + "/";
            Summary::Exceed x;
            x.output = n;
            x.limit = lim;
            x.probability = read_one(f, e + "probability");
            x.value = io::exists(f, e + "limit") ? read_one(f, e + "limit") : std::stod(lim);  // files before issue 15: the name
            if (io::exists(f, e + "unit")) x.unit = io::read_strings(f, e + "unit").at(0);
            if (io::exists(f, e + "ci")) {
                auto ci = io::read_doubles(f, e + "ci");
                if (ci.size() == 2) x.lo = ci[0], x.hi = ci[1];
            }
            if (io::exists(f, e + "n")) x.n = io::read_int64s(f, e + "n").at(0);
            if (io::exists(f, e + "exceed")) x.exceed = io::read_int64s(f, e + "exceed").at(0);
            s.exceed.push_back(std::move(x));
        }
    }
    if (io::exists(f, "summary/conditional")) {
        for (const auto& cls : io::list_group(f, "summary/conditional"))
            for (const auto& n : names) {
                const std::string b = "summary/conditional/" + cls + "/" + n + "/";
                if (!io::exists(f, b + "mean")) continue;
                Summary::Conditional c;
                c.cls = cls;
                c.output = n;
                c.mean = read_one(f, b + "mean");
                c.std = read_one(f, b + "std");
                if (io::exists(f, b + "n")) c.n = io::read_int64s(f, b + "n").at(0);
                s.conditional.push_back(std::move(c));
            }
    }
    if (io::exists(f, "summary/orbit/classes")) {
        s.classes = io::read_strings(f, "summary/orbit/classes");
        s.counts = io::read_int64s(f, "summary/orbit/counts");
        s.prob = io::read_doubles(f, "summary/orbit/probability");
        s.prob_ci = io::read_doubles(f, "summary/orbit/probability_ci");
    }
    load_motion(f, s);
    if (io::exists(f, "sensitivity")) {
        for (const auto& out : io::list_group(f, "sensitivity")) {
            const std::string b = "sensitivity/" + out + "/";
            Summary::Sens z;
            z.output = out;
            if (io::exists(f, b + "names")) z.names = io::read_strings(f, b + "names");
            for (const char* m : {"S1", "ST", "mu_star", "sigma", "spearman", "prcc"})
                if (io::exists(f, b + m)) z.columns.emplace_back(m, io::read_doubles(f, b + m));
            for (const char* m : {"S1_ci", "ST_ci"})
                if (io::exists(f, b + m)) z.cis.emplace_back(m, io::read_doubles(f, b + m));
            if (io::exists(f, b + "ranking")) z.ranking = io::read_int64s(f, b + "ranking");
            if (io::exists(f, b + "ranking_method")) z.ranking_method = io::read_strings(f, b + "ranking_method").at(0);
            if (io::exists(f, b + "negative_significant"))
                z.negative_significant = io::read_int64s(f, b + "negative_significant");
            if (io::exists(f, b + "undefined")) z.undefined = io::read_strings(f, b + "undefined");
            if (io::exists(f, b + "sobol_n_used")) z.sobol_n_used = io::read_int64s(f, b + "sobol_n_used").at(0);
            if (io::exists(f, b + "sobol_n_dropped")) z.sobol_n_dropped = io::read_int64s(f, b + "sobol_n_dropped").at(0);
            s.sens.push_back(std::move(z));
        }
    }
    if (io::exists(f, "regime/most_likely")) {
        s.regime_inputs = io::read_strings(f, "regime/inputs");
        s.regime_classes = io::read_strings(f, "regime/classes");
        s.regime_most_likely = io::read_int64s(f, "regime/most_likely");
        Handle ds = io::open_dataset(f, "regime/most_likely");
        const auto d = io::dims(ds);
        if (d.size() == 2) s.regime_nx = static_cast<std::int64_t>(d[0]), s.regime_ny = static_cast<std::int64_t>(d[1]);
    }
    if (io::exists(f, "convergence/n")) {
        s.conv_n = io::read_doubles(f, "convergence/n");
        s.conv_width = io::read_doubles(f, "convergence/ci_width");
        s.conv_wall = io::read_doubles(f, "convergence/wall_seconds");
        if (io::exists(f, "convergence/output")) s.conv_output = io::read_strings(f, "convergence/output").at(0);
        if (io::exists(f, "convergence/stop")) s.conv_stop = io::read_strings(f, "convergence/stop").at(0);
        if (io::exists(f, "convergence/measure")) s.conv_measure = io::read_strings(f, "convergence/measure").at(0);
        s.conv_target = read_one(f, "convergence/target");
    }
    if (io::exists(f, "bifurcation/input")) {
        s.bif_input = io::read_strings(f, "bifurcation/input").at(0);
        s.bif_source = io::read_strings(f, "bifurcation/source").at(0);
        s.bif_samples = static_cast<std::int64_t>(io::read_int64s(f, "bifurcation/orbit").size());
        s.bif_points = static_cast<std::int64_t>(io::read_doubles(f, "bifurcation/v_impact").size());
    }
    return s;
}

// The orbit class of every row by the names of the file's own enum (a file written before the
// classes were revised has `drifting`; DESIGN.md: map classes by name, never by position).
struct RowClasses {
    std::vector<std::int8_t> code;
    std::map<int, std::string> name;  // enum value -> class name
};
RowClasses row_classes(hid_t f, std::int64_t N) {
    RowClasses c;
    if (!io::exists(f, "samples/orbit")) return c;
    Handle ds = io::open_dataset(f, "samples/orbit");
    Handle type(H5Dget_type(ds), Handle::Kind::Datatype, "H5Dget_type", f, "samples/orbit");
    if (H5Tget_class(type) != H5T_ENUM || H5Tget_size(type) != 1) return c;
    const int members = H5Tget_nmembers(type);
    for (int k = 0; k < members; ++k) {
        std::int8_t value = 0;
        char* name = H5Tget_member_name(type, static_cast<unsigned>(k));
        if (name && H5Tget_member_value(type, static_cast<unsigned>(k), &value) >= 0) c.name[value] = name;
        H5free_memory(name);
    }
    c.code.resize(static_cast<std::size_t>(N));
    if (N > 0) io::read_rows(ds, type, 0, N, c.code.data());
    return c;
}

// The class-conditional mean and std of scalar `name` recomputed from its rows in SI (`si`), over
// the rows that count, for every class /summary/conditional has (issue 15: conditional means in SI).
void conditional_in_si(Summary& s, const std::string& name, const std::vector<double>& si, const std::vector<char>& counts,
                       const RowClasses& rc) {
    if (rc.code.size() != si.size()) return;
    for (auto& c : s.conditional) {
        if (c.output != name) continue;
        std::vector<double> v;
        for (std::size_t i = 0; i < si.size(); ++i) {
            const auto it = rc.name.find(rc.code[i]);
            if (counts[i] && it != rc.name.end() && it->second == c.cls) v.push_back(si[i]);
        }
        const uq::Moments m = uq::moments(v);
        c.mean = m.count > 0 ? m.mean : NAN;
        c.std = m.stddev();
        c.n = static_cast<std::int64_t>(m.count);
        c.unit = model::result_unit(name, {}).unit;
    }
}

// --units physical (issue 7). A scene's uncertain inputs may enter the scales (Omega → f0 → t*,
// V*, E*; E1, nu1, U0, R1 → P*; ...), so every sample has its own: each row's value is converted
// with its row's scales and the statistics are computed again from the converted values, over the
// rows /summary counts (ok rows that are draws of the input distribution:
// Sampler::counts_for_summary), with the same estimators (uq: Student-t mean CI at
// sensitivity.level, type-7 quantiles at the stored levels). The row scales are the file's
// /physical/scales/<scale> columns (the run's final phase), or, in a file without them
// (written before they existed), recomputed from /inputs with the scene's own eq. 15 map
// (io::sample_scales_h5). Only a scene that no longer parses falls back to the nominal scales,
// exact when no scale-defining input is uncertain; the output says which was done.
double level_or_default(const std::optional<io::Scene>& scene) { return scene ? scene->sensitivity.level : 0.95; }

struct PerSample {
    const io::Scene& scene;
    const std::vector<char>& counts;  // the rows /summary counts
};

// --units physical for the survival curves: times in s. With per-sample scales each sample's
// first-passage time is converted with its own t* (t = τ·t*ᵢ) and the curve is computed again
// at t = τ·t* (nominal t*) of the stored points, with the same estimators (uq/survival.hpp);
// otherwise the stored curve's points are multiplied by the nominal t*.
void survival_in_seconds(Summary& s, hid_t f, const PerSample* ps, double level) {
    const double ts = s.scales->t_star;
    for (auto& v : s.survival) {
        for (double& t : v.tau) t *= ts;
        const std::string column = "samples/tau_" + v.event;
        if (!ps || !io::exists(f, column)) continue;
        std::vector<double> times, buf(1 << 14);
        Handle ds = io::open_dataset(f, column);
        for (std::int64_t r = 0; r < s.n_samples; r += static_cast<std::int64_t>(buf.size())) {
            const std::int64_t n = std::min(static_cast<std::int64_t>(buf.size()), s.n_samples - r);
            io::read_rows(ds, H5T_NATIVE_DOUBLE, r, n, buf.data());
            const std::vector<model::Scales> sc = io::sample_scales_h5(f, ps->scene, r, n);
            for (std::int64_t j = 0; j < n; ++j)
                if (ps->counts[static_cast<std::size_t>(r + j)])
                    times.push_back(buf[static_cast<std::size_t>(j)] * sc[static_cast<std::size_t>(j)].t_star);
        }
        const uq::SurvivalCurve c = uq::survival_curve(times, v.tau, level);
        v.prob = c.probability;
        v.n = c.n;
        v.ci.clear();
        v.band.clear();
        for (std::size_t k = 0; k < c.t.size(); ++k) {
            v.ci.insert(v.ci.end(), {c.pointwise[k].lo, c.pointwise[k].hi});
            v.band.insert(v.band.end(), {c.band[k].lo, c.band[k].hi});
        }
    }
    if (!s.survival.empty()) s.survival_unit = "s";
}

void to_physical_units(Summary& s) {
    std::optional<io::Scene> scene;
    try {
        scene = io::parse_scene(s.scene, s.file + ":scene");
    } catch (const ConfigError&) {
        // A scene this version does not read: only the stored nominal scales can be used.
    }
    if (!s.scales && scene && scene->physical) s.scales = io::nominal_scales(*scene);  // killed before its final phase
    if (!s.scales)
        throw ConfigError("--units", "physical", "a result file of a scene with [physical] (root attribute units = \"physical\")",
                          "this file stores no scales: its scene is dimensionless");
    struct Col {
        const char* name;
        double model::Scales::*member;
        const char* unit;
    };
    const Col cols[] = {{"t_star", &model::Scales::t_star, "s"},   {"P_star", &model::Scales::P_star, "Pa"},
                        {"T_star", &model::Scales::T_star, "K"},   {"U0", &model::Scales::U0, "m"},
                        {"V_star", &model::Scales::V_star, "m/s"}, {"Delta_phi", &model::Scales::Delta_phi, "rad"},
                        {"E_star", &model::Scales::E_star, "J/m"}};
    for (const auto& c : cols) s.scale_ranges.push_back({c.name, c.unit, (*s.scales).*(c.member), INFINITY, -INFINITY});
    Handle f = io::open_file(s.file, false);
    s.per_sample = scene && scene->physical;
    s.scales_source = !s.per_sample ? "nominal" : io::has_sample_scales_h5(f) ? "columns" : "recomputed";
    s.physical_units = true;
    if (!s.per_sample) {
        survival_in_seconds(s, f, nullptr, level_or_default(scene));
        for (auto& x : s.scalars) {
            const model::UnitScale u = model::result_unit(x.name, *s.scales);
            if (!u.known) continue;
            for (double* v : {&x.mean, &x.std, &x.ci_lo, &x.ci_hi}) *v *= u.factor;
            for (double& q : x.quantiles) q *= u.factor;
            x.unit = u.unit;
            x.conversion = u.unit == "1" ? "none" : "nominal";
            for (auto& c : s.conditional)
                if (c.output == x.name && u.unit != "1") {
                    c.mean *= u.factor;
                    c.std *= u.factor;
                    c.unit = u.unit;
                }
        }
        return;
    }
    const ensemble::Sampler sampler(ensemble::run_scene(*scene));
    const double level = scene->sensitivity.level;
    const std::int64_t N = s.n_samples;
    std::vector<char> counts(static_cast<std::size_t>(N), 0);
    const std::int64_t B = 1 << 14;
    {
        Handle ds = io::open_dataset(f, "samples/status");
        std::vector<std::int8_t> st(static_cast<std::size_t>(B));
        for (std::int64_t r = 0; r < N; r += B) {
            const std::int64_t n = std::min(B, N - r);
            io::read_rows(ds, H5T_NATIVE_INT8, r, n, st.data());
            for (std::int64_t j = 0; j < n; ++j)
                counts[static_cast<std::size_t>(r + j)] =
                    st[static_cast<std::size_t>(j)] == 0 && (r + j >= sampler.rows() || sampler.counts_for_summary(r + j));
        }
    }
    // The scales' ranges over the rows that count.
    for (std::int64_t r = 0; r < N; r += B) {
        const std::int64_t n = std::min(B, N - r);
        const std::vector<model::Scales> sc = io::sample_scales_h5(f, *scene, r, n);
        for (std::int64_t j = 0; j < n; ++j) {
            if (!counts[static_cast<std::size_t>(r + j)]) continue;
            for (std::size_t k = 0; k < std::size(cols); ++k) {
                const double v = sc[static_cast<std::size_t>(j)].*(cols[k].member);
                if (std::isnan(v)) continue;
                s.scale_ranges[k].min = std::min(s.scale_ranges[k].min, v);
                s.scale_ranges[k].max = std::max(s.scale_ranges[k].max, v);
            }
        }
    }
    const RowClasses classes = row_classes(f, N);
    for (auto& x : s.scalars) {
        const model::UnitScale u = model::result_unit(x.name, *s.scales);
        if (!u.known) continue;
        x.unit = u.unit;
        if (u.unit == "1") {  // counts and fractions: nothing to convert
            x.conversion = "none";
            continue;
        }
        x.conversion = "per_sample";
        // One column of converted values of the rows that count (as the post-pass holds one).
        const std::vector<double> all = ensemble::scalar_si_column(f, *scene, x.name, N);
        std::vector<double> v;
        for (std::int64_t i = 0; i < N; ++i)
            if (counts[static_cast<std::size_t>(i)]) v.push_back(all[static_cast<std::size_t>(i)]);
        const uq::Moments m = uq::moments(v);
        x.n_valid = static_cast<std::int64_t>(m.count);
        x.mean = m.count > 0 ? m.mean : NAN;
        x.std = m.stddev();
        const uq::Interval ci = uq::mean_ci(m, level);
        x.ci_lo = ci.lo;
        x.ci_hi = ci.hi;
        const std::vector<double> sorted = uq::sorted_without_nan(v);
        if (sorted.empty()) x.quantiles.assign(x.levels.size(), NAN);
        else if (!x.levels.empty()) x.quantiles = uq::quantiles_sorted(sorted, x.levels);
        conditional_in_si(s, x.name, all, counts, classes);
    }
    const PerSample rows{*scene, counts};
    survival_in_seconds(s, f, &rows, level);
}

// A result file of a scene with [physical]: its root scales, or (a run killed before its final
// phase) a scene that has the table.
bool is_physical(const Summary& s);
bool is_physical_file(const std::string& path) {
    io::require_hdf5_file(path);
    Handle f = io::open_file(path, false);
    Summary s;
    s.file = path;
    s.scales = io::read_scales_h5(f);
    if (io::has_attr(f, "scene")) s.scene = io::read_attr_string(f, "scene");
    return is_physical(s);
}
bool is_physical(const Summary& s) {
    if (s.scales) return true;
    try {
        return io::parse_scene(s.scene, s.file + ":scene").physical.has_value();
    } catch (const ConfigError&) {
        return false;
    }
}

// The command that finishes an incomplete file: its own scene (`run FILE.h5 --resume`), as many
// ranks as the run that created it, this binary. As root Open MPI needs two variables to start.
std::string shell_word(const std::string& w) {
    const bool plain = !w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=+-") ==
                                         std::string::npos;
    if (plain) return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string resume_command(const Summary& s) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string bin = ec ? std::string("tribomc") : self.string();
    const std::string root = ::geteuid() == 0 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " : "";
    return fmt::format("{}mpiexec -q -n {} {} run {} --resume", root, std::max<std::int64_t>(s.n_ranks, 1), shell_word(bin),
                       shell_word(s.file));
}

std::string num(double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : std::string("-"); }
std::string num4(double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : std::string("-"); }

double quantile_at(const ScalarSummary& x, double level) {
    for (std::size_t k = 0; k < x.levels.size() && k < x.quantiles.size(); ++k)
        if (std::fabs(x.levels[k] - level) < 1e-12) return x.quantiles[k];
    return NAN;
}

// A class with a settledness: the pattern classes that have a symbol period (docs/classes.md §3).
bool has_settledness(const std::string& c) {
    return c.rfind("P1_", 0) == 0 || c.rfind("P2_", 0) == 0 || c.rfind("P0_", 0) == 0 || c == "periodic_other";
}

// The motion type of the classification window; settled and unsettled counts where the file has them.
void print_class_table(const Summary& s) {
    const bool st = s.settled_counts.size() == s.classes.size();
    fmt::print("{:<16} {:>8}{} {:>12} {:>27}\n", "motion type", "count",
               st ? fmt::format(" {:>8} {:>9}", "settled", "unsettled") : "", "probability", "95% CI (Wilson)");
    for (std::size_t k = 0; k < s.classes.size() && k < s.counts.size(); ++k) {
        const double lo = 2 * k + 1 < s.prob_ci.size() ? s.prob_ci[2 * k] : NAN;
        const double hi = 2 * k + 1 < s.prob_ci.size() ? s.prob_ci[2 * k + 1] : NAN;
        std::string settled;
        if (st && has_settledness(s.classes[k]))
            settled = fmt::format(" {:>8} {:>9}", s.settled_counts[k], s.counts[k] - s.settled_counts[k]);
        else if (st)
            settled = fmt::format(" {:>8} {:>9}", "-", "-");
        fmt::print("{:<16} {:>8}{} {:>12} {:>27}\n", s.classes[k], s.counts[k], settled,
                   num(k < s.prob.size() ? s.prob[k] : NAN), "[" + num(lo) + ", " + num(hi) + "]");
    }
    if (st)
        fmt::print("(settled: event times and values repeat to classify.rtol over the window; '-': a class without a "
                   "period)\n");
    fmt::print("\n");
}

// P(runaway) of a file of a scene with [physical], in words (issue 15; docs/runaway.md §4): there
// thermal runaway is the seizure of the bush. nullopt for dimensionless files and files whose
// enum has no `runaway` (written before it existed).
struct Seizure {
    std::int64_t count = 0, n = 0;
    double probability = NAN, lo = NAN, hi = NAN;
    std::string words;
};
std::optional<Seizure> seizure(const Summary& s) {
    if (!s.scales) return std::nullopt;
    const auto it = std::find(s.classes.begin(), s.classes.end(), "runaway");
    const auto k = static_cast<std::size_t>(it - s.classes.begin());
    if (it == s.classes.end() || k >= s.counts.size() || 2 * k + 1 >= s.prob_ci.size()) return std::nullopt;
    Seizure z;
    z.count = s.counts[k];
    for (auto c : s.counts) z.n += c;
    z.probability = k < s.prob.size() ? s.prob[k] : NAN;
    z.lo = s.prob_ci[2 * k];
    z.hi = s.prob_ci[2 * k + 1];
    double P = NAN, H = NAN;  // the scene's p_runaway and horizon
    try {
        const io::Scene sc = io::parse_scene(s.scene, s.file + ":scene");
        const double pr = sc.problem.solver.p_runaway;
        P = std::isnan(pr) ? 100.0 * sc.problem.params.h_U.max_value() : pr;
        H = sc.problem.solver.horizon;
    } catch (const ConfigError&) {
    }
    z.words = fmt::format("P(seizure) = {} [{}, {}] (95% Wilson): {} of {} samples seized within the horizon (tau = {}, "
                          "{} s at the nominal t_star): thermal runaway, the contact pressure rising without bound "
                          "(through solver.p_runaway = {}, {} Pa at the nominal P_star)",
                          num(z.probability), num(z.lo), num(z.hi), z.count == 0 ? std::string("none") : std::to_string(z.count),
                          z.n, num(H), num(H * s.scales->t_star), num(P), num(P * s.scales->P_star));
    for (const auto& x : s.scalars)
        if (x.name == "tau_runaway" && x.n_valid > 0)
            z.words += fmt::format("; time to seizure {} {} (median; 5-95 %: {} to {})", num(quantile_at(x, 0.5)),
                                   x.unit.empty() ? "tau" : x.unit, num(quantile_at(x, 0.05)), num(quantile_at(x, 0.95)));
    return z;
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
        std::string line = fmt::format("{:<18}", "[" + num4(t.edges[w] * f) + ", " + num4(t.edges[w + 1] * f) + "]");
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
                return 2 * k + 1 < x.size() ? "[" + num(x[2 * k]) + ", " + num(x[2 * k + 1]) + "]" : std::string("-");
            };
            fmt::print("{:<14} {:>10} {:>8} {:>10} {:>26} {:>26}\n", v.event, num(v.tau[k]), v.n,
                       num(k < v.prob.size() ? v.prob[k] : NAN), iv(v.ci), iv(v.band));
        }
    }
    fmt::print("\n");
}

void print_tables(const Summary& s) {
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
    if (!s.scalars.empty()) {
        const bool u = s.physical_units;
        fmt::print("{:<16}{} {:>8} {:>12} {:>12} {:>27} {:>12} {:>12} {:>12}\n", "scalar", u ? fmt::format(" {:<6}", "unit") : "",
                   "n_valid", "mean", "std", "mean 95% CI", "q05", "median", "q95");
        for (const auto& x : s.scalars)
            fmt::print("{:<16}{} {:>8} {:>12} {:>12} {:>27} {:>12} {:>12} {:>12}\n", x.name,
                       u ? fmt::format(" {:<6}", x.unit.empty() ? "1" : x.unit) : "", x.n_valid, num(x.mean), num(x.std),
                       "[" + num(x.ci_lo) + ", " + num(x.ci_hi) + "]", num(quantile_at(x, 0.05)),
                       num(quantile_at(x, 0.5)), num(quantile_at(x, 0.95)));
        fmt::print("\n");
    }
    if (!s.classes.empty()) {
        print_class_table(s);
        if (const auto z = seizure(s)) fmt::print("{}\n\n", z->words);
        print_timeline_table(s);
        print_survival_table(s);
    }
    if (!s.exceed.empty()) {
        fmt::print("{:<28} {:>8} {:>8} {:>12} {:>27}\n", "exceedance (outputs.exceed)", "exceed", "of n", "probability",
                   "95% CI (Wilson)");
        bool dimensionless = false;
        for (const auto& x : s.exceed) {
            dimensionless = dimensionless || x.unit.empty();
            fmt::print("{:<28} {:>8} {:>8} {:>12} {:>27}\n", "P(" + x.output + " > " + x.limit + ")", x.exceed, x.n,
                       num(x.probability), "[" + num(x.lo) + ", " + num(x.hi) + "]");
        }
        // A limit with a unit was compared with each sample's value in SI by the run (issue 15).
        if (s.scales && dimensionless)
            fmt::print("(a limit without a unit is in the scene's dimensionless units; write e.g. \"12 K\" for SI)\n");
        fmt::print("\n");
    }
    if (!s.conditional.empty()) {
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
                    line += fmt::format(" {:>21}", 2 * u + 1 < ci->size() ? "[" + fmt::format("{:.4f}", (*ci)[2 * u]) + ", " +
                                                                               fmt::format("{:.4f}", (*ci)[2 * u + 1]) + "]"
                                                                         : std::string("-"));
            }
            if (u < z.negative_significant.size() && z.negative_significant[u]) line += "  (S1 significantly negative)";
            fmt::print("{}\n", line);
        }
        for (const auto& why : z.undefined) fmt::print("  not stored: {}\n", why);
        fmt::print("\n");
    }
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

void print_json(const Summary& s) {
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
    w.key("status").begin_object().field("ok", s.ok).field("failed", s.failed).field("not_run", s.pending).end_object();
    if (!s.complete) w.key("resume").begin_object().field("rows_remaining", s.pending).field("command", resume_command(s)).end_object();
    w.key("scalars").begin_object();
    for (const auto& x : s.scalars) {
        w.key(x.name).begin_object();
        w.field("n_valid", x.n_valid).field("mean", x.mean).field("std", x.std);
        if (s.physical_units)
            w.field("unit", x.unit.empty() ? "1" : x.unit).field("conversion", x.conversion.empty() ? "none" : x.conversion);
        w.key("mean_ci").begin_array().value(x.ci_lo).value(x.ci_hi).end_array();
        w.field("quantile_levels", x.levels).field("quantiles", x.quantiles);
        w.end_object();
    }
    w.end_object();
    if (!s.classes.empty()) {
        w.key("orbit").begin_object();
        w.field("classes", s.classes).field("counts", s.counts).field("probability", s.prob);
        w.key("probability_ci").begin_array();
        for (std::size_t k = 0; k + 1 < s.prob_ci.size(); k += 2)
            w.begin_array().value(s.prob_ci[k]).value(s.prob_ci[k + 1]).end_array();
        w.end_array();
        if (!s.settled_counts.empty()) w.field("settled_counts", s.settled_counts);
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
            w.field("n", x.n).field("probability", x.probability);
            w.key("ci").begin_array().value(x.lo).value(x.hi).end_array().end_object();
        }
        w.end_array();
    }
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

tribomc::cli::Registrar reg(40, [](CLI::App& app) {
    auto path = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto units = std::make_shared<std::string>("auto");
    auto top = std::make_shared<std::vector<std::string>>();
    CLI::App* sub = app.add_subcommand("summary", "Print the statistics and rankings stored in a result file");
    sub->add_option("FILE", *path, "Result file of tribomc run (HDF5)")->required();
    sub->add_flag("--json", *json, "One JSON object on stdout instead of tables");
    sub->add_option("--units", *units,
                    "physical: pressure in Pa, temperature rise in K, wear in m, time in s (the default for a scene with "
                    "[physical]), or dimensionless (the default otherwise)")
        ->check(CLI::IsMember({"auto", "dimensionless", "physical"}));
    sub->add_option("--top", *top,
                    "OUTPUT [N]: only the N samples (default 10) with the largest OUTPUT, with their inputs; indices "
                    "0-based as solve --sample takes them")
        ->expected(1, 2);
    sub->callback([path, json, units, top] {
        if (!top->empty()) {
            const bool physical = *units == "physical" || (*units == "auto" && is_physical_file(*path));
            tribomc::cli::print_top(*path, *top, *json, physical);
            tribomc::cli::set_exit_code(tribomc::cli::kOk);
            return;
        }
        Summary s;
        try {
            s = load(*path);
        } catch (const tribomc::io::H5Error& e) {  // a damaged or foreign HDF5 file is bad input
            throw tribomc::ConfigError("FILE", *path, "a result file of tribomc run", e.what());
        }
        if (*units == "physical" || (*units == "auto" && is_physical(s))) to_physical_units(s);
        if (*json) print_json(s);
        else print_tables(s);
        tribomc::cli::set_exit_code(tribomc::cli::kOk);
    });
});

}  // namespace
