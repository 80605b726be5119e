// Quantiles, histograms and exceedance probabilities (stats.hpp).
#include "stats_internal.hpp"
#include "tribomc/uq/stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tribomc::uq {

namespace detail {

long bin_of(std::span<const double> edges, double x) {
    const std::size_t nb = edges.size() - 1;
    if (!(x >= edges.front() && x <= edges.back())) return -1;  // also NaN
    if (x == edges.back()) return static_cast<long>(nb - 1);
    const auto it = std::upper_bound(edges.begin(), edges.end(), x);
    return static_cast<long>(it - edges.begin()) - 1;
}

void check_edges(std::span<const double> e, const char* what) {
    if (e.size() < 2) throw std::invalid_argument(std::string(what) + ": need at least 2 edges");
    for (std::size_t i = 1; i < e.size(); ++i)
        if (!(e[i] > e[i - 1])) throw std::invalid_argument(std::string(what) + ": edges must increase strictly");
}

}  // namespace detail

// ----- Quantiles ------------------------------------------------------------------------------
// Hand-written rather than gsl_stats_quantile_from_sorted_data: GSL's is the same type-7 rule but
// silently extrapolates for p outside [0, 1] and has no NaN handling; this is four lines.

double quantile_sorted(std::span<const double> sorted, double p) {
    if (!(p >= 0.0 && p <= 1.0))
        throw std::invalid_argument("quantile level " + std::to_string(p) + " outside [0, 1]");
    if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
    const double h = static_cast<double>(sorted.size() - 1) * p;
    const double fl = std::floor(h);
    const std::size_t j = static_cast<std::size_t>(fl);
    if (j + 1 >= sorted.size()) return sorted.back();
    const double g = h - fl;
    if (g == 0.0) return sorted[j];  // exact order statistic (also avoids inf − inf at the ends)
    return sorted[j] + g * (sorted[j + 1] - sorted[j]);
}

std::vector<double> quantiles_sorted(std::span<const double> sorted, std::span<const double> levels) {
    std::vector<double> q;
    q.reserve(levels.size());
    for (double p : levels) q.push_back(quantile_sorted(sorted, p));
    return q;
}

std::vector<double> sorted_without_nan(std::span<const double> data) {
    std::vector<double> v;
    v.reserve(data.size());
    for (double x : data)
        if (!std::isnan(x)) v.push_back(x);
    std::sort(v.begin(), v.end());
    return v;
}

std::vector<double> quantiles(std::span<const double> data, std::span<const double> levels) {
    const std::vector<double> s = sorted_without_nan(data);
    return quantiles_sorted(s, levels);
}

const std::vector<double>& default_quantile_levels() {
    static const std::vector<double> levels = {0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99};
    return levels;
}

// ----- Histograms -----------------------------------------------------------------------------

std::vector<double> uniform_edges(double lo, double hi, int bins) {
    if (bins < 1) throw std::invalid_argument("uniform_edges: bins = " + std::to_string(bins) + " (need >= 1)");
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
        throw std::invalid_argument("uniform_edges: need finite lo < hi, got [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]");
    std::vector<double> e(static_cast<std::size_t>(bins) + 1);
    const double step = (hi - lo) / bins;  // numpy.linspace: i·step + lo, last point exactly hi
    for (int i = 0; i < bins; ++i) e[static_cast<std::size_t>(i)] = i * step + lo;
    e.back() = hi;
    return e;
}

int freedman_diaconis_bins(std::span<const double> sorted, int max_bins) {
    if (max_bins < 1) throw std::invalid_argument("freedman_diaconis_bins: max_bins must be >= 1");
    const std::size_t n = sorted.size();
    if (n < 2 || !(sorted.back() > sorted.front())) return 1;
    const double range = sorted.back() - sorted.front();
    const double iqr = quantile_sorted(sorted, 0.75) - quantile_sorted(sorted, 0.25);
    double bins;
    if (iqr > 0.0 && std::isfinite(iqr)) {
        const double h = 2.0 * iqr * std::pow(static_cast<double>(n), -1.0 / 3.0);
        bins = std::ceil(range / h);
    } else {
        bins = std::ceil(std::log2(static_cast<double>(n))) + 1.0;  // Sturges
    }
    if (!(bins >= 1.0)) bins = 1.0;
    return static_cast<int>(std::min(bins, static_cast<double>(max_bins)));
}

std::vector<double> histogram_edges(std::span<const double> data, int bins, int max_bins) {
    if (bins < 0) throw std::invalid_argument("histogram_edges: bins = " + std::to_string(bins) + " (need >= 0)");
    std::vector<double> finite;
    finite.reserve(data.size());
    for (double x : data)
        if (std::isfinite(x)) finite.push_back(x);
    std::sort(finite.begin(), finite.end());
    if (bins == 0) bins = freedman_diaconis_bins(finite, max_bins);
    if (finite.empty()) return uniform_edges(0.0, 1.0, bins);
    double lo = finite.front(), hi = finite.back();
    if (lo == hi) {
        lo -= 0.5;
        hi += 0.5;
    }
    return uniform_edges(lo, hi, bins);
}

std::vector<std::int64_t> histogram_counts(std::span<const double> data, std::span<const double> edges) {
    detail::check_edges(edges, "histogram_counts");
    std::vector<std::int64_t> counts(edges.size() - 1, 0);
    for (double x : data) {
        const long b = detail::bin_of(edges, x);
        if (b >= 0) ++counts[static_cast<std::size_t>(b)];
    }
    return counts;
}

Histogram histogram(std::span<const double> data, int bins, int max_bins) {
    Histogram h;
    h.edges = histogram_edges(data, bins, max_bins);
    h.counts = histogram_counts(data, h.edges);
    return h;
}

// ----- Exceedance -----------------------------------------------------------------------------

Exceedance exceedance(std::span<const double> data, double threshold, double level) {
    check_ci_level(level);
    Exceedance e;
    e.threshold = threshold;
    for (double x : data) {
        if (std::isnan(x)) continue;
        ++e.n;
        if (x > threshold) ++e.exceed;
    }
    if (e.n > 0) e.probability = static_cast<double>(e.exceed) / static_cast<double>(e.n);
    e.ci = wilson_interval(e.exceed, e.n, level);
    return e;
}

}  // namespace tribomc::uq
