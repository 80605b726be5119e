// Internal: the thermal-runaway bookkeeping of one sample (docs/runaway.md §3–§4), fed by the
// driver (solve.cpp) with the pressure and sliding factor at the nodes of every accepted step.
// The driver locates the crossing p = level itself, as an event; this keeps what the scalars need:
// the last rise through level/e (runaway_rate) and the p-weighted average sliding factor over the
// classification window (thermal_gain).
#pragma once

#include <cmath>
#include <limits>

#include "roots.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/model/thermal_gain.hpp"

namespace tribomc::solver::detail {

struct RunawayWatch {
    double level = std::numeric_limits<double>::infinity();  // solver.p_runaway (inf: not watched)
    double window_start = 0.0;                               // the classification window's start
    double fold_tau = std::numeric_limits<double>::quiet_NaN();  // the last time p rose through level/e
    // ∫s·p and ∫p (trapezoid over the nodes) over the window and over the whole run (§3, eq. R7)
    double sp_w = 0.0, p_w = 0.0, sp_all = 0.0, p_all = 0.0;

    bool watched() const { return std::isfinite(level); }

    /// One piece [t0, t1] of an accepted step with p and the sliding factor s at both ends.
    void add(double t0, double t1, double p0, double p1, double s0, double s1) {
        if (!(t1 > t0)) return;
        sp_all += 0.5 * (s0 * p0 + s1 * p1) * (t1 - t0);
        p_all += 0.5 * (p0 + p1) * (t1 - t0);
        if (t1 <= window_start) return;
        if (t0 < window_start) {  // the piece inside the window, linearly interpolated at its start
            const double w = (window_start - t0) / (t1 - t0);
            p0 += w * (p1 - p0);
            s0 += w * (s1 - s0);
            t0 = window_start;
        }
        sp_w += 0.5 * (s0 * p0 + s1 * p1) * (t1 - t0);
        p_w += 0.5 * (p0 + p1) * (t1 - t0);
    }

    /// A step [ta, tb] in which p rose through level/e (pa < level/e <= pb): the crossing, by
    /// bisection on p_at (the step's dense output).
    template <class P>
    void rise(double ta, double tb, double pa, double pb, P&& p_at) {
        const double fold = level / std::exp(1.0);
        if (!(watched() && pa < fold && pb >= fold)) return;
        int it = 0;
        bool capped = false;
        fold_tau = bracket_root([&](double t) { return p_at(t) - fold; }, ta, pa - fold, tb, pb - fold, it, kRootMaxIter,
                                &capped);
    }

    /// 1/(tau_runaway − the last rise through level/e): the growth rate over the last e-folding.
    double rate(double tau_runaway) const { return 1.0 / (tau_runaway - fold_tau); }

    /// thermal_gain (eq. R7): over the window, or over the run when it ended before the window.
    double gain(const model::Params& p) const {
        if (p_w > 0.0) return model::thermal_gain(p, sp_w / p_w);
        return p_all > 0.0 ? model::thermal_gain(p, sp_all / p_all) : 0.0;
    }
};

}  // namespace tribomc::solver::detail
