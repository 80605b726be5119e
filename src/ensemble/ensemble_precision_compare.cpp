// The statistics of one setting against the tight reference, and the recommendation
// (ensemble_precision.hpp; docs/work-precision.md "The ensemble study").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tribomc/ensemble/ensemble_precision.hpp"
#include "tribomc/solver/result.hpp"
#include "tribomc/uq/paired_bias.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt_level(double q) {
    char b[32];
    std::snprintf(b, sizeof b, "q%g", q);
    return b;
}

struct Ctx {
    SettingResult& out;
    std::int64_t n_full;
    bool grid, identical;
    void add(const std::string& stat, const uq::Bias& b, double hw, bool no_flips = false) {
        PrecisionRow r;
        r.setting = out.setting.label();
        r.statistic = stat;
        r.bias = b.bias;
        r.lo = b.lo;
        r.hi = b.hi;
        r.halfwidth = grid ? kNaN : hw;
        r.no_flips = no_flips;
        out.rows.push_back(r);
    }
    void indicator(const std::string& stat, const std::vector<std::int8_t>& a, const std::vector<std::int8_t>& b) {
        double p = 0;
        bool flips = false;
        for (std::size_t i = 0; i < b.size(); ++i) {
            p += b[i];
            flips = flips || a[i] != b[i];
        }
        p /= std::max<double>(1.0, static_cast<double>(b.size()));
        add(stat, uq::paired_indicator_bias(a, b, identical), uq::proportion_halfwidth(p, n_full), !flips && !identical);
    }
};

// mean, quantiles and exceedances of scalar c over the counting rows where both are finite; the
// rows where only one is finite (a first passage reached at one setting) as the indicator
// "P(c defined)".
void scalar_stats(Ctx& cx, const io::Scene& scene, std::size_t c, const std::string& name, const PilotSolves& t,
                  const PilotSolves& r, const std::vector<std::int8_t>& counts) {
    const std::size_t S = r.scalars.size();
    std::vector<double> a, b, ref_all;
    std::vector<std::int8_t> fa, fb;
    bool mismatch = false;
    for (std::size_t k = 0; k < counts.size(); ++k) {
        if (!counts[k]) continue;
        const double x = t.values[k * S + c], y = r.values[k * S + c];
        fa.push_back(std::isfinite(x));
        fb.push_back(std::isfinite(y));
        mismatch = mismatch || fa.back() != fb.back();
        if (std::isfinite(y)) ref_all.push_back(y);
        if (std::isfinite(x) && std::isfinite(y)) {
            a.push_back(x);
            b.push_back(y);
        }
    }
    if (ref_all.size() < 2) return;  // not reported: (almost) never defined
    if (mismatch) cx.indicator("P(" + name + " defined)", fa, fb);
    cx.add(mean_statistic(name), uq::paired_mean_bias(a, b), uq::mean_halfwidth(ref_all, cx.n_full));
    const std::vector<double>& lv = uq::default_quantile_levels();
    const std::vector<uq::Bias> qb = uq::paired_quantile_bias(a, b, lv);
    // At an atom of the distribution (p_final = 0 of lost contact, an integer count) the
    // order-statistic half-width is 0; floor it at 1e-6 of the scalar's spread, the resolution
    // below which a difference is the solver's round-off (docs/work-precision.md).
    uq::Moments m;
    m.add(ref_all);
    const double floor = 1e-6 * m.stddev();
    for (std::size_t l = 0; l < lv.size(); ++l)
        cx.add(fmt_level(lv[l]) + "(" + name + ")", qb[l],
               std::max(floor, uq::quantile_halfwidth(ref_all, lv[l], cx.n_full)));
    const auto it = scene.problem.outputs.exceed.find(name);
    if (it == scene.problem.outputs.exceed.end()) return;
    for (const auto& lim : it->second) {
        if (lim.physical()) continue;  // compared in SI per sample: not in this study (docs/work-precision.md)
        std::vector<std::int8_t> ia, ib;
        for (std::size_t i = 0; i < a.size(); ++i) {
            ia.push_back(a[i] > lim.value);
            ib.push_back(b[i] > lim.value);
        }
        cx.indicator(exceed_statistic(name, lim.text), ia, ib);
    }
}

void class_stats(Ctx& cx, const PilotSolves& t, const PilotSolves& r, const std::vector<std::int8_t>& counts) {
    for (int c = 0; c < solver::kOrbitClassCount; ++c) {
        std::vector<std::int8_t> a, b;
        bool seen = false;
        for (std::size_t k = 0; k < counts.size(); ++k)
            if (counts[k]) {
                a.push_back(t.cls[k] == c);
                b.push_back(r.cls[k] == c);
                seen = seen || a.back() || b.back();
            }
        if (seen) cx.indicator(class_statistic(solver::to_string(static_cast<solver::OrbitClass>(c))), a, b);
    }
}

}  // namespace

SettingResult compare_setting(const io::Scene& scene, const PrecisionSetting& s, const PilotSolves& trial,
                              const PilotSolves& ref, const std::vector<std::int8_t>& counts, std::int64_t n_full,
                              bool grid, bool identical) {
    SettingResult out;
    out.setting = s;
    const std::size_t n = ref.cls.size();
    double changed = 0, failed = 0, work = 0;
    for (std::size_t k = 0; k < n; ++k) {
        changed += trial.cls[k] != ref.cls[k];
        failed += trial.cls[k] == static_cast<int>(solver::OrbitClass::failed);
        work += trial.work[k];
    }
    out.class_change_rate = changed / static_cast<double>(n);
    out.failure_rate = failed / static_cast<double>(n);
    out.work_per_sample = work / static_cast<double>(n);
    out.seconds_per_sample = trial.rank_seconds / static_cast<double>(n);
    Ctx cx{out, n_full, grid, identical};
    for (std::size_t c = 0; c < ref.scalars.size(); ++c)
        if (ref.scalars[c] != "cost")  // the work counter itself: it changes with the setting by design
            scalar_stats(cx, scene, c, ref.scalars[c], trial, ref, counts);
    class_stats(cx, trial, ref, counts);
    for (auto& r : out.rows) {
        r.cost_per_sample = out.seconds_per_sample;
        r.class_change_rate = out.class_change_rate;
    }
    if (grid) {
        out.passes = out.passes_flip_free = out.class_change_rate == 0;
        out.worst = out.worst_flip_free = "class changes";
        out.worst_ratio = out.class_change_rate;
        return out;
    }
    out.passes = out.passes_flip_free = true;
    out.worst_ratio = out.worst_ratio_flip_free = -1;
    for (const auto& r : out.rows) {
        const double q = r.ratio();
        const bool ok = q <= 0.1;  // NaN (no interval) fails
        out.passes = out.passes && ok;
        if (!(q <= out.worst_ratio)) {
            out.worst_ratio = q;
            out.worst = r.statistic;
        }
        if (r.no_flips) {  // ±3/n ≤ 0.1·hw needs n ≥ 30/hw
            out.min_certifying_pilot = std::max(out.min_certifying_pilot, std::ceil(30.0 / r.halfwidth));
            continue;
        }
        out.passes_flip_free = out.passes_flip_free && ok;
        if (!(q <= out.worst_ratio_flip_free)) {
            out.worst_ratio_flip_free = q;
            out.worst_flip_free = r.statistic;
        }
    }
    return out;
}

std::size_t recommend(const std::vector<SettingResult>& results, bool flip_free) {
    std::size_t best = 0;  // the reference passes by construction
    for (std::size_t i = 1; i < results.size(); ++i)
        if ((flip_free ? results[i].passes_flip_free : results[i].passes) &&
            results[i].seconds_per_sample < results[best].seconds_per_sample)
            best = i;
    return best;
}

}  // namespace tribomc::ensemble
