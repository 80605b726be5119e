// Survival curves of first-passage times with confidence bands (docs/classes.md §7): the
// empirical P(τ > t) of a sample whose times are all observed up to one common horizon (a time
// not reached within it is NaN, i.e. censored at the horizon for every sample alike, where the
// Kaplan–Meier estimator reduces to this one), with a pointwise Wilson interval at each t and a
// simultaneous band over all the given t at once: the intersection of the Dvoretzky–Kiefer–
// Wolfowitz band (Massart's constant) at α/2 with Bonferroni-adjusted Wilson intervals at α/(2T)
// (docs/classes.md §7: DKW alone is ±ε everywhere, far too wide where P is near 0 or 1).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tribomc/uq/stats.hpp"

namespace tribomc::uq {

struct SurvivalCurve {
    std::vector<double> t;            // where the curve is evaluated
    std::vector<double> probability;  // P(τ > t): the fraction of the n times above t (NaN counts as above)
    std::vector<Interval> pointwise;  // Wilson score interval at each t (for reading one t)
    std::vector<Interval> band;       // simultaneous: covers the whole curve at the t at once with probability >= level
    std::int64_t n = 0;
    double band_halfwidth = 0.0;      // ε of its DKW part (at α/2), before clipping to [0, 1]
};

/// The DKW–Massart half-width ε = sqrt(ln(2/α)/(2n)), α = 1 − level: P(sup_t |Ŝ(t) − S(t)| > ε) ≤ α
/// for n independent draws, any continuous or discrete distribution. n = 0 gives 1.
double dkw_halfwidth(std::int64_t n, double level);

/// The survival curve of `times` (n values, NaN = not reached) at the points `t`.
SurvivalCurve survival_curve(std::span<const double> times, std::span<const double> t, double level);

}  // namespace tribomc::uq
