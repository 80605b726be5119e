// Summary statistics (stats.hpp): moments and their merge, mean CIs, Wilson intervals, class
// counts, conditional moments, regime maps. Reference values from numpy/scipy where stated.
#include "tribomc/model/errors.hpp"
#include "tribomc/uq/stats.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

using namespace tribomc::uq;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }
}  // namespace

TEST_CASE("Moments of a small sample match the two-pass formulas", "[stats][moments]") {
    const std::vector<double> y = {2.1, 2.5, 1.9, 2.8, 2.2, 2.4};
    const Moments m = moments(y);
    CHECK(m.count == 6.0);
    CHECK_THAT(m.mean, WithinRel(2.316666666666667, 1e-15));
    CHECK_THAT(m.variance(), WithinRel(0.10166666666666664, 1e-13));  // numpy var(ddof=1)
    CHECK_THAT(m.population_variance(), WithinRel(0.10166666666666664 * 5 / 6, 1e-13));
    CHECK(m.min == 1.9);
    CHECK(m.max == 2.8);
    CHECK(m.nan_count == 0.0);
}

TEST_CASE("Moments skip NaN and count it", "[stats][moments]") {
    const std::vector<double> y = {1.0, NAN, 3.0, NAN};
    const Moments m = moments(y);
    CHECK(m.count == 2.0);
    CHECK(m.nan_count == 2.0);
    CHECK(m.mean == 2.0);
    CHECK(m.variance() == 2.0);
    const Moments empty;
    CHECK(std::isnan(empty.variance()));
    CHECK(std::isnan(moments(std::vector<double>{5.0}).variance()));
    CHECK(std::isnan(moments(std::vector<double>{5.0}).standard_error()));
}

TEST_CASE("Moments merged in any order agree with each other and the exact value to ~1e-15", "[stats][moments]") {
    // Offset data (mean 1e3, std 1): the regime where naive Σx² loses digits and Chan's merge must not.
    std::mt19937_64 rng(12345);
    std::normal_distribution<double> nd(1000.0, 1.0);
    const std::size_t n = 20000;
    std::vector<double> x(n);
    for (auto& v : x) v = nd(rng);

    const Moments seq = moments(x);
    // Reference with compensated two-pass sums in long double.
    long double s = 0;
    for (double v : x) s += v;
    const long double mu = s / n;
    long double ss = 0;
    for (double v : x) ss += (v - mu) * (v - mu);
    CHECK(rel(seq.mean, double(mu)) < 1e-15);
    CHECK(rel(seq.m2, double(ss)) < 1e-13);  // Welford's sequential error grows with n (≈3e-14 here)

    // 64 chunks of random sizes, merged in several random orders and as a balanced tree.
    std::vector<std::size_t> cut = {0, n};
    std::uniform_int_distribution<std::size_t> u(1, n - 1);
    while (cut.size() < 65) cut.push_back(u(rng));
    std::sort(cut.begin(), cut.end());
    cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    std::vector<Moments> parts;
    for (std::size_t c = 0; c + 1 < cut.size(); ++c)
        parts.push_back(moments(std::span<const double>(x.data() + cut[c], cut[c + 1] - cut[c])));

    double worst_mean = 0, worst_m2 = 0;  // vs the exact reference
    double spread_mean = 0, spread_m2 = 0;  // between merge orders
    Moments first;
    for (int trial = 0; trial < 10; ++trial) {
        std::shuffle(parts.begin(), parts.end(), rng);
        Moments acc;
        for (const auto& p : parts) acc.merge(p);
        CHECK(acc.count == double(n));
        CHECK(acc.min == seq.min);
        CHECK(acc.max == seq.max);
        if (trial == 0) first = acc;
        spread_mean = std::max(spread_mean, rel(acc.mean, first.mean));
        spread_m2 = std::max(spread_m2, rel(acc.m2, first.m2));
        worst_mean = std::max(worst_mean, rel(acc.mean, double(mu)));
        worst_m2 = std::max(worst_m2, rel(acc.m2, double(ss)));
        // Balanced tree (the shape of an MPI reduction).
        std::vector<Moments> level = parts;
        while (level.size() > 1) {
            std::vector<Moments> next;
            for (std::size_t i = 0; i < level.size(); i += 2) {
                Moments a = level[i];
                if (i + 1 < level.size()) a.merge(level[i + 1]);
                next.push_back(a);
            }
            level = next;
        }
        spread_mean = std::max(spread_mean, rel(level[0].mean, first.mean));
        spread_m2 = std::max(spread_m2, rel(level[0].m2, first.m2));
        worst_mean = std::max(worst_mean, rel(level[0].mean, double(mu)));
        worst_m2 = std::max(worst_m2, rel(level[0].m2, double(ss)));
    }
    CHECK(worst_mean < 1e-15);
    CHECK(worst_m2 < 1e-14);
    CHECK(spread_mean < 1e-15);
    CHECK(spread_m2 < 1e-14);
    WARN("merge orders: worst relative error mean " << worst_mean << ", m2 " << worst_m2 << "; spread mean "
                                                    << spread_mean << ", m2 " << spread_m2 << "; sequential m2 "
                                                    << rel(seq.m2, double(ss)));
}

TEST_CASE("Moments merge with empty parts and keeps NaN counts", "[stats][moments]") {
    Moments a = moments(std::vector<double>{1.0, 2.0, NAN});
    Moments e;
    e.nan_count = 3;
    Moments b = a;
    b.merge(Moments{});
    CHECK(b.count == 2.0);
    CHECK(b.mean == 1.5);
    Moments c = e;
    c.merge(a);
    CHECK(c.count == 2.0);
    CHECK(c.mean == 1.5);
    CHECK(c.nan_count == 4.0);
    CHECK(c.min == 1.0);
}

TEST_CASE("merge_moments_flat reduces arrays of Moments laid out as doubles", "[stats][moments]") {
    std::vector<Moments> a = {moments(std::vector<double>{1, 2, 3}), moments(std::vector<double>{10})};
    std::vector<Moments> b = {moments(std::vector<double>{4, 5}), moments(std::vector<double>{20, 30})};
    // What an MPI reduction sees: flat buffers of 2 × kMomentsDoubles doubles.
    std::vector<double> fa(2 * kMomentsDoubles), fb(2 * kMomentsDoubles);
    std::memcpy(fa.data(), a.data(), sizeof(Moments) * 2);
    std::memcpy(fb.data(), b.data(), sizeof(Moments) * 2);
    CHECK(fa[0] == 3.0);  // count first
    CHECK(fa[1] == 2.0);  // then mean
    merge_moments_flat(fb.data(), fa.data(), 2);
    std::memcpy(static_cast<void*>(a.data()), fa.data(), sizeof(Moments) * 2);
    CHECK(a[0].count == 5.0);
    CHECK_THAT(a[0].mean, WithinRel(3.0, 1e-15));
    CHECK_THAT(a[0].m2, WithinRel(10.0, 1e-15));
    CHECK(a[0].max == 5.0);
    CHECK(a[1].count == 3.0);
    CHECK_THAT(a[1].mean, WithinRel(20.0, 1e-15));
    CHECK_THAT(a[1].m2, WithinRel(200.0, 1e-15));
    CHECK(a[1].min == 10.0);
}

TEST_CASE("Mean CI matches scipy's t and normal intervals", "[stats][ci]") {
    const Moments m = moments(std::vector<double>{2.1, 2.5, 1.9, 2.8, 2.2, 2.4});
    const Interval t = mean_ci(m, 0.95);  // scipy.stats.t.interval(0.95, 5, mean, sem)
    // GSL's gsl_cdf_tdist_Pinv is accurate to ~1e-9 relative (scipy's t.ppf to ~1e-15).
    CHECK_THAT(t.lo, WithinAbs(1.9820519007281368, 1e-8));
    CHECK_THAT(t.hi, WithinAbs(2.651281432605197, 1e-8));
    const Interval z = mean_ci(m, 0.90, MeanCiMethod::Normal);  // scipy.stats.norm.interval(0.9, ...)
    CHECK_THAT(z.lo, WithinAbs(2.1025547082198064, 1e-12));
    CHECK_THAT(z.hi, WithinAbs(2.5307786251135274, 1e-12));
    CHECK(std::isnan(mean_ci(moments(std::vector<double>{1.0}), 0.95).lo));
}

TEST_CASE("A CI level outside (0, 1) is a ConfigError naming sensitivity.level", "[stats][ci]") {
    const Moments m = moments(std::vector<double>{1, 2, 3});
    try {
        (void)mean_ci(m, 95.0);
        FAIL("expected ConfigError");
    } catch (const tribomc::ConfigError& e) {
        CHECK(e.key() == "sensitivity.level");
        CHECK(e.value() == "95");
        CHECK(std::string(e.what()) == "sensitivity.level = 95 (allowed: 0 < level < 1)");
    }
    CHECK_THROWS_AS(wilson_interval(1, 2, 0.0), tribomc::ConfigError);
    CHECK_THROWS_AS(exceedance(std::vector<double>{1.0}, 0.0, NAN), tribomc::ConfigError);
}

TEST_CASE("Wilson interval for 8 of 10 at 95 % is [0.4902, 0.9433]", "[stats][wilson]") {
    const Interval w = wilson_interval(8, 10, 0.95);
    CHECK_THAT(w.lo, WithinAbs(0.4902, 1e-4));
    CHECK_THAT(w.hi, WithinAbs(0.9433, 1e-4));
    CHECK_THAT(w.lo, WithinAbs(0.4901624715366418, 1e-12));
    CHECK_THAT(w.hi, WithinAbs(0.9433178485456248, 1e-12));
}

TEST_CASE("Wilson interval bounds are exactly 0 at no successes and exactly 1 at all, for every n", "[stats][wilson]") {
    // centre − half at p̂ = 0 rounds to ±1e-19 for some n (1.08e-19 at 0 of 2000 before the fix).
    int n_checked = 0;
    for (std::int64_t n = 1; n <= 5000; n += (n < 100 ? 1 : 37)) {
        for (double level : {0.9, 0.95, 0.99}) {
            const Interval z = wilson_interval(0, n, level);
            const Interval a = wilson_interval(n, n, level);
            REQUIRE(z.lo == 0.0);
            REQUIRE(a.hi == 1.0);
            // the other bound is the mirror image, and the interval is not degenerate
            REQUIRE(z.hi == Approx(1.0 - a.lo).epsilon(1e-12));
            REQUIRE(z.hi > 0.0);
            ++n_checked;
        }
    }
    CHECK(n_checked == 3 * 232);
    CHECK(wilson_interval(0, 2000, 0.95).lo == 0.0);
    // one success: strictly inside (0, 1)
    CHECK(wilson_interval(1, 2000, 0.95).lo > 0.0);
}

TEST_CASE("Wilson interval at the edges stays in [0, 1] and is not degenerate", "[stats][wilson]") {
    const Interval w0 = wilson_interval(0, 20, 0.95);
    CHECK(w0.lo == 0.0);
    CHECK_THAT(w0.hi, WithinAbs(0.16112515805281938, 1e-12));
    const Interval w1 = wilson_interval(20, 20, 0.95);
    CHECK_THAT(w1.lo, WithinAbs(0.8388748419471806, 1e-12));
    CHECK(w1.hi == 1.0);
    const Interval w3 = wilson_interval(3, 1000, 0.95);
    CHECK_THAT(w3.lo, WithinAbs(0.0010207838811386186, 1e-12));
    CHECK_THAT(w3.hi, WithinAbs(0.008783014053503173, 1e-12));
    const Interval none = wilson_interval(0, 0, 0.95);
    CHECK(none.lo == 0.0);
    CHECK(none.hi == 1.0);
    CHECK_THROWS_AS(wilson_interval(5, 4, 0.95), std::invalid_argument);
}

TEST_CASE("Class counts, probabilities and their merge", "[stats][classes]") {
    const std::vector<int> cls = {0, 2, 2, 1, 2, -1, 7, 2, 0, 2};
    ClassCounts c = class_counts(cls, 3);
    CHECK(c.counts == std::vector<std::int64_t>{2, 1, 5});
    CHECK(c.ignored == 2);
    CHECK(c.total() == 8);
    CHECK_THAT(c.probability(2), WithinRel(5.0 / 8.0, 1e-15));
    const Interval ci = c.probability_ci(2, 0.95);
    const Interval w = wilson_interval(5, 8, 0.95);
    CHECK(ci.lo == w.lo);
    CHECK(ci.hi == w.hi);
    ClassCounts d(3);
    d.add(1);
    d.add(1);
    c.merge(d);
    CHECK(c.counts == std::vector<std::int64_t>{2, 3, 5});
    CHECK(std::isnan(ClassCounts(3).probability(0)));
    CHECK_THROWS_AS(c.merge(ClassCounts(4)), std::invalid_argument);
}

TEST_CASE("Conditional moments split a scalar by class", "[stats][classes]") {
    const std::vector<double> v = {1, 10, 2, 20, NAN, 3};
    const std::vector<int> cls = {0, 1, 0, 1, 1, 0};
    const auto m = conditional_moments(v, cls, 3);
    REQUIRE(m.size() == 3);
    CHECK(m[0].count == 3.0);
    CHECK(m[0].mean == 2.0);
    CHECK(m[0].variance() == 1.0);
    CHECK(m[1].count == 2.0);
    CHECK(m[1].nan_count == 1.0);
    CHECK(m[1].mean == 15.0);
    CHECK(m[2].count == 0.0);
}

TEST_CASE("Regime map counts per bin per class and picks the most likely class", "[stats][regime]") {
    // 2 × 2 grid on [0, 1]²; classes 0..2.
    const std::vector<double> ex = {0.0, 0.5, 1.0}, ey = {0.0, 0.5, 1.0};
    const std::vector<double> x = {0.1, 0.2, 0.3, 0.6, 0.7, 0.9, 1.0, 0.4, 1.5, NAN, 0.2};
    const std::vector<double> y = {0.1, 0.2, 0.4, 0.1, 0.2, 0.9, 1.0, 0.6, 0.5, 0.5, 0.3};
    const std::vector<int> c = {0, 1, 1, 2, 2, 0, 1, 2, 0, 0, 9};
    const RegimeMap r = regime_map(x, y, c, 3, ex, ey);
    REQUIRE(r.nx == 2);
    REQUIRE(r.ny == 2);
    // cell (0,0): classes 0,1,1 → 1 with 2/3
    CHECK(r.counts[0 * 3 + 0] == 1);
    CHECK(r.counts[0 * 3 + 1] == 2);
    CHECK(r.most_likely[0] == 1);
    CHECK_THAT(r.probability[0], WithinRel(2.0 / 3.0, 1e-15));
    // cell (0,1): x = 0.4, y = 0.6 → class 2
    CHECK(r.most_likely[1] == 2);
    CHECK(r.probability[1] == 1.0);
    // cell (1,0): classes 2, 2
    CHECK(r.most_likely[2] == 2);
    CHECK(r.total[2] == 2);
    // cell (1,1): (0.9,0.9) class 0 and (1,1) class 1 (last bin closed): a tie → the lower class
    CHECK(r.total[3] == 2);
    CHECK(r.most_likely[3] == 0);
    CHECK(r.probability[3] == 0.5);
    CHECK(r.outside == 2);  // x = 1.5 and x = NaN
    CHECK(r.ignored == 1);  // class 9
    const RegimeMap empty = regime_map(std::vector<double>{}, std::vector<double>{}, std::vector<int>{}, 3, ex, ey);
    CHECK(empty.most_likely[0] == -1);
    CHECK(std::isnan(empty.probability[0]));
}
