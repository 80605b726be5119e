// summary: reading the statistics of a result file into a Summary (docs/result-file.md).
#include <algorithm>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "summary_data.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::cli::summary {

using io::Handle;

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
            if (ci.size() == 2) x.ci_lo = x.t_lo = ci[0], x.ci_hi = x.t_hi = ci[1];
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
            for (const char* m : {"S1_ci", "ST_ci", "spearman_ci", "prcc_ci"})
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
    load_accuracy(f, s);  // after the statistics it sets beside (summary_accuracy.cpp)
    return s;
}

}  // namespace tribomc::cli::summary
