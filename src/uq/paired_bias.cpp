// Paired bias estimates (paired_bias.hpp; docs/work-precision.md "The ensemble study").
#include "tribomc/uq/paired_bias.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "tribomc/uq/stats.hpp"

namespace tribomc::uq {

namespace {

constexpr double kZ95 = 1.959963984540054;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean and sample standard deviation of a − b.
void diff_moments(std::span<const double> a, std::span<const double> b, double& mean, double& sd) {
    Moments m;
    for (std::size_t i = 0; i < a.size(); ++i) m.add(a[i] - b[i]);
    mean = m.mean;
    sd = m.count >= 2 ? m.stddev() : kNaN;
}

// The 2.5 % and 97.5 % points of a sample (sorted in place).
void percentile_95(std::vector<double>& v, double& lo, double& hi) {
    std::sort(v.begin(), v.end());
    const std::vector<double> lv = {0.025, 0.975};
    const std::vector<double> q = quantiles_sorted(v, lv);
    lo = q[0];
    hi = q[1];
}

}  // namespace

Bias paired_mean_bias(std::span<const double> a, std::span<const double> b) {
    const std::size_t n = a.size();
    if (n < 2 || b.size() != n) return {kNaN, kNaN, kNaN};
    double mean = 0, sd = 0;
    diff_moments(a, b, mean, sd);
    const double h = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(n - 1)) * sd / std::sqrt(static_cast<double>(n));
    return {mean, mean - h, mean + h};
}

std::vector<Bias> paired_quantile_bias(std::span<const double> a, std::span<const double> b,
                                       std::span<const double> levels, int resamples, std::uint64_t seed) {
    const std::size_t n = a.size(), L = levels.size();
    std::vector<Bias> out(L, Bias{kNaN, kNaN, kNaN});
    if (n < 2 || b.size() != n) return out;
    const std::vector<double> qa = quantiles(a, levels), qb = quantiles(b, levels);
    std::vector<std::vector<double>> boot(L);
    std::mt19937_64 rng(seed);  // fixed: the same interval on any rank count
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    std::vector<double> ra(n), rb(n);
    for (int r = 0; r < resamples; ++r) {
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t j = pick(rng);  // one index draws the pair: the resample stays paired
            ra[i] = a[j];
            rb[i] = b[j];
        }
        std::sort(ra.begin(), ra.end());
        std::sort(rb.begin(), rb.end());
        const std::vector<double> xa = quantiles_sorted(ra, levels), xb = quantiles_sorted(rb, levels);
        for (std::size_t l = 0; l < L; ++l) boot[l].push_back(xa[l] - xb[l]);
    }
    for (std::size_t l = 0; l < L; ++l) {
        out[l].bias = qa[l] - qb[l];
        percentile_95(boot[l], out[l].lo, out[l].hi);
    }
    return out;
}

Bias paired_indicator_bias(std::span<const std::int8_t> a, std::span<const std::int8_t> b, bool identical) {
    const std::size_t n = a.size();
    if (n == 0 || b.size() != n) return {kNaN, kNaN, kNaN};
    if (identical) return {0.0, 0.0, 0.0};
    std::vector<double> da(n), db(n, 0.0);
    long flips = 0;
    for (std::size_t i = 0; i < n; ++i) {
        da[i] = static_cast<double>(a[i] - b[i]);
        flips += a[i] != b[i];
    }
    const double rule3 = 3.0 / static_cast<double>(n);
    if (flips == 0) return {0.0, -rule3, rule3};
    Bias t = paired_mean_bias(da, db);
    t.lo = std::min(t.lo, t.bias - rule3);
    t.hi = std::max(t.hi, t.bias + rule3);
    return t;
}

double mean_halfwidth(std::span<const double> pilot, std::int64_t n_full) {
    Moments m;
    m.add(pilot);
    return m.count >= 2 ? kZ95 * m.stddev() / std::sqrt(static_cast<double>(n_full)) : kNaN;
}

double quantile_halfwidth(std::span<const double> pilot, double q, std::int64_t n_full) {
    if (pilot.size() < 2) return kNaN;
    const double d = kZ95 * std::sqrt(q * (1.0 - q) / static_cast<double>(n_full));
    const std::vector<double> lv = {std::max(0.0, q - d), std::min(1.0, q + d)};
    const std::vector<double> x = quantiles(pilot, lv);
    return 0.5 * (x[1] - x[0]);
}

double proportion_halfwidth(double p, std::int64_t n_full) {
    const double n = static_cast<double>(n_full), z2 = kZ95 * kZ95;
    return kZ95 / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
}

}  // namespace tribomc::uq
