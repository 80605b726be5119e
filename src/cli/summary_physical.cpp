// summary --units physical: each sample converted with its own scales (issue 7, docs/result-file.md).
#include <algorithm>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "summary_data.hpp"
#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/si_values.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/uq/stats.hpp"
#include "tribomc/uq/survival.hpp"

namespace tribomc::cli::summary {

using io::Handle;

namespace {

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
    if (!s.survival.empty()) s.survival_unit.assign(1, 's');  // not = "s": GCC 12 -Wrestrict false positive
}

}  // namespace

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

}  // namespace tribomc::cli::summary
