// Moments, mean CIs, proportions, class counts, conditional moments, regime maps (stats.hpp).
#include "tribomc/uq/stats.hpp"

#include "tribomc/model/errors.hpp"
#include "stats_internal.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tribomc::uq {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void check_ci_level(double level) {
    if (!(level > 0.0 && level < 1.0))
        throw ConfigError("sensitivity.level", format_number(level), "0 < level < 1");
}

double two_sided_z(double level) {
    check_ci_level(level);
    return gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * level);
}

// ----- Moments --------------------------------------------------------------------------------

void Moments::add(double x) {
    if (std::isnan(x)) {
        nan_count += 1.0;
        return;
    }
    count += 1.0;
    const double delta = x - mean;
    mean += delta / count;
    m2 += delta * (x - mean);  // Welford: δ·(x − new mean)
    min = std::min(min, x);
    max = std::max(max, x);
}

void Moments::add(std::span<const double> xs) {
    for (double x : xs) add(x);
}

void Moments::merge(const Moments& o) {
    nan_count += o.nan_count;
    if (o.count == 0.0) return;
    if (count == 0.0) {
        const double nn = nan_count;
        *this = o;
        nan_count = nn;
        return;
    }
    const double n = count + o.count;
    const double delta = o.mean - mean;
    // Chan et al. (1979) eq. 2.1b. The mean is the weighted average written symmetrically in the two
    // parts, so merge(a, b) and merge(b, a) round identically.
    mean = (count * mean + o.count * o.mean) / n;
    // count·mean can overflow for |mean| near DBL_MAX although the result is finite: then use the
    // incremental form (with infinite data both forms give inf/NaN, as they should).
    if (!std::isfinite(mean) && std::isfinite(delta)) mean = o.mean - delta * (count / n);
    m2 = m2 + o.m2 + delta * delta * (count * o.count / n);
    count = n;
    min = std::min(min, o.min);
    max = std::max(max, o.max);
}

double Moments::variance() const { return count >= 2.0 ? m2 / (count - 1.0) : kNaN; }
double Moments::population_variance() const { return count >= 1.0 ? m2 / count : kNaN; }
double Moments::stddev() const { return std::sqrt(variance()); }
double Moments::standard_error() const { return count >= 2.0 ? std::sqrt(variance() / count) : kNaN; }

Moments moments(std::span<const double> xs) {
    Moments m;
    m.add(xs);
    return m;
}

void merge_moments_flat(const double* in, double* inout, std::size_t n) {
    // memcpy (not a reinterpret_cast) between the doubles and the struct: well-defined for a
    // trivially copyable type, and the compiler turns it into plain loads and stores.
    constexpr std::size_t bytes = sizeof(Moments);
    for (std::size_t j = 0; j < n; ++j) {
        Moments a, b;
        std::memcpy(static_cast<void*>(&a), inout + j * kMomentsDoubles, bytes);
        std::memcpy(static_cast<void*>(&b), in + j * kMomentsDoubles, bytes);
        a.merge(b);
        std::memcpy(inout + j * kMomentsDoubles, &a, bytes);
    }
}

Interval mean_ci(const Moments& m, double level, MeanCiMethod method) {
    check_ci_level(level);
    if (m.count < 2.0) return {};
    const double q = method == MeanCiMethod::StudentT ? gsl_cdf_tdist_Pinv(0.5 + 0.5 * level, m.count - 1.0)
                                                      : gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * level);
    const double h = q * m.standard_error();
    return {m.mean - h, m.mean + h};
}

// ----- Proportions ----------------------------------------------------------------------------

Interval wilson_interval(std::int64_t successes, std::int64_t n, double level) {
    const double z = two_sided_z(level);
    if (n < 0 || successes < 0 || successes > n)
        throw std::invalid_argument("wilson_interval: need 0 <= successes <= n, got " + std::to_string(successes) +
                                    " of " + std::to_string(n));
    if (n == 0) return {0.0, 1.0};
    const double nn = static_cast<double>(n);
    const double p = static_cast<double>(successes) / nn;
    const double z2n = z * z / nn;
    const double centre = (p + 0.5 * z2n) / (1.0 + z2n);
    const double half = z / (1.0 + z2n) * std::sqrt(p * (1.0 - p) / nn + 0.25 * z2n / nn);
    // At p̂ = 0 (p̂ = 1) the lower (upper) bound is exactly 0 (1): centre and half are then equal
    // in exact arithmetic, but their rounded difference is not (1.08e-19 for 0 of 2000 at 95 %).
    const double lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
    const double hi = successes == n ? 1.0 : std::min(1.0, centre + half);
    return {lo, hi};
}

void ClassCounts::add(int k) {
    if (k < 0 || k >= n_classes()) {
        ++ignored;
        return;
    }
    ++counts[static_cast<std::size_t>(k)];
}

void ClassCounts::merge(const ClassCounts& o) {
    if (o.counts.size() != counts.size())
        throw std::invalid_argument("ClassCounts::merge: " + std::to_string(counts.size()) + " vs " +
                                    std::to_string(o.counts.size()) + " classes");
    for (std::size_t k = 0; k < counts.size(); ++k) counts[k] += o.counts[k];
    ignored += o.ignored;
}

std::int64_t ClassCounts::total() const {
    std::int64_t t = 0;
    for (auto c : counts) t += c;
    return t;
}

double ClassCounts::probability(int k) const {
    const std::int64_t t = total();
    if (t == 0) return kNaN;
    return static_cast<double>(counts.at(static_cast<std::size_t>(k))) / static_cast<double>(t);
}

Interval ClassCounts::probability_ci(int k, double level) const {
    return wilson_interval(counts.at(static_cast<std::size_t>(k)), total(), level);
}

ClassCounts class_counts(std::span<const int> classes, int n_classes) {
    if (n_classes < 0) throw std::invalid_argument("class_counts: negative class count");
    ClassCounts c(n_classes);
    for (int k : classes) c.add(k);
    return c;
}

std::vector<Moments> conditional_moments(std::span<const double> values, std::span<const int> classes,
                                         int n_classes) {
    if (values.size() != classes.size())
        throw std::invalid_argument("conditional_moments: " + std::to_string(values.size()) + " values but " +
                                    std::to_string(classes.size()) + " classes");
    if (n_classes < 0) throw std::invalid_argument("conditional_moments: negative class count");
    std::vector<Moments> out(static_cast<std::size_t>(n_classes));
    for (std::size_t i = 0; i < values.size(); ++i)
        if (classes[i] >= 0 && classes[i] < n_classes) out[static_cast<std::size_t>(classes[i])].add(values[i]);
    return out;
}

// ----- Regime map -----------------------------------------------------------------------------

using detail::bin_of;
using detail::check_edges;

RegimeMap regime_map(std::span<const double> x, std::span<const double> y, std::span<const int> classes,
                     int n_classes, std::span<const double> edges_x, std::span<const double> edges_y) {
    if (x.size() != y.size() || x.size() != classes.size())
        throw std::invalid_argument("regime_map: x, y and classes differ in length");
    if (n_classes < 1) throw std::invalid_argument("regime_map: need at least one class");
    check_edges(edges_x, "regime_map (x)");
    check_edges(edges_y, "regime_map (y)");
    RegimeMap r;
    r.edges_x.assign(edges_x.begin(), edges_x.end());
    r.edges_y.assign(edges_y.begin(), edges_y.end());
    r.nx = static_cast<int>(edges_x.size()) - 1;
    r.ny = static_cast<int>(edges_y.size()) - 1;
    r.n_classes = n_classes;
    const std::size_t cells = static_cast<std::size_t>(r.nx) * static_cast<std::size_t>(r.ny);
    const std::size_t K = static_cast<std::size_t>(n_classes);
    r.counts.assign(cells * K, 0);
    r.total.assign(cells, 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (classes[i] < 0 || classes[i] >= n_classes) {
            ++r.ignored;
            continue;
        }
        const long ix = bin_of(edges_x, x[i]), iy = bin_of(edges_y, y[i]);
        if (ix < 0 || iy < 0) {
            ++r.outside;
            continue;
        }
        const std::size_t c = static_cast<std::size_t>(ix) * static_cast<std::size_t>(r.ny) + static_cast<std::size_t>(iy);
        ++r.counts[c * K + static_cast<std::size_t>(classes[i])];
        ++r.total[c];
    }
    r.most_likely.assign(cells, -1);
    r.probability.assign(cells, kNaN);
    for (std::size_t c = 0; c < cells; ++c) {
        if (r.total[c] == 0) continue;
        std::size_t best = 0;
        for (std::size_t k = 1; k < K; ++k)
            if (r.counts[c * K + k] > r.counts[c * K + best]) best = k;
        r.most_likely[c] = static_cast<int>(best);
        r.probability[c] = static_cast<double>(r.counts[c * K + best]) / static_cast<double>(r.total[c]);
    }
    return r;
}

}  // namespace tribomc::uq
