#include "tribomc/uq/survival.hpp"

#include <algorithm>
#include <cmath>

namespace tribomc::uq {

double dkw_halfwidth(std::int64_t n, double level) {
    check_ci_level(level);
    if (n <= 0) return 1.0;
    return std::sqrt(std::log(2.0 / (1.0 - level)) / (2.0 * static_cast<double>(n)));
}

SurvivalCurve survival_curve(std::span<const double> times, std::span<const double> t, double level) {
    SurvivalCurve c;
    c.t.assign(t.begin(), t.end());
    c.n = static_cast<std::int64_t>(times.size());
    // Each part of the band fails with probability at most α/2, so their intersection with at most α.
    const double alpha = 1.0 - level;
    c.band_halfwidth = dkw_halfwidth(c.n, 1.0 - 0.5 * alpha);
    const double bonferroni = 1.0 - 0.5 * alpha / static_cast<double>(std::max<std::size_t>(t.size(), 1));
    std::vector<double> reached;  // the times that were reached, sorted
    for (double x : times)
        if (!std::isnan(x)) reached.push_back(x);
    std::sort(reached.begin(), reached.end());
    const std::int64_t never = c.n - static_cast<std::int64_t>(reached.size());
    for (double ti : t) {
        // still surviving at ti: reached strictly after ti, or never reached
        const auto after = reached.end() - std::upper_bound(reached.begin(), reached.end(), ti);
        const std::int64_t alive = never + static_cast<std::int64_t>(after);
        const double p = c.n > 0 ? static_cast<double>(alive) / static_cast<double>(c.n) : NAN;
        c.probability.push_back(p);
        c.pointwise.push_back(wilson_interval(alive, c.n, level));
        const Interval w = wilson_interval(alive, c.n, bonferroni);
        c.band.push_back(c.n > 0 ? Interval{std::max({0.0, p - c.band_halfwidth, w.lo}), std::min({1.0, p + c.band_halfwidth, w.hi})}
                                 : Interval{0.0, 1.0});
    }
    return c;
}

}  // namespace tribomc::uq
