// Quantiles (type 7), histograms (numpy conventions), exceedance probabilities.
#include "tribomc/uq/stats.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace tribomc::uq;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Type-7 quantiles match numpy.quantile's default", "[stats][quantile]") {
    // numpy.quantile([3,1,4,1,5,9,2,6,5,3], [0,.1,.25,.5,.9,1,.33]) = [1, 1, 2.25, 3.5, 6.3, 9, 2.97]
    // by hand: sorted 1 1 2 3 3 4 5 5 6 9, h = 9p: p = .25 → x[2] + .25(x[3] − x[2]) = 2.25 …
    const std::vector<double> d = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3};
    const std::vector<double> lv = {0, .1, .25, .5, .9, 1, .33};
    const std::vector<double> want = {1, 1, 2.25, 3.5, 6.3, 9, 2.97};
    const auto q = quantiles(d, lv);
    REQUIRE(q.size() == want.size());
    for (std::size_t i = 0; i < q.size(); ++i) CHECK_THAT(q[i], WithinAbs(want[i], 1e-14));
}

TEST_CASE("Quantiles filter NaN before sorting", "[stats][quantile]") {
    const std::vector<double> d = {NAN, 3, 1, 4, NAN, 1, 5, 9, 2, 6, 5, 3, NAN};
    const std::vector<double> lv = {0.25, 0.5};
    const auto q = quantiles(d, lv);
    CHECK_THAT(q[0], WithinAbs(2.25, 1e-14));
    CHECK_THAT(q[1], WithinAbs(3.5, 1e-14));
    CHECK(sorted_without_nan(d).size() == 10);
    CHECK(std::isnan(quantiles(std::vector<double>{NAN}, lv)[0]));
}

TEST_CASE("quantile_sorted handles one value, infinite ends and bad levels", "[stats][quantile]") {
    const std::vector<double> one = {4.0};
    CHECK(quantile_sorted(one, 0.3) == 4.0);
    const std::vector<double> inf = {-INFINITY, 0.0, 1.0, INFINITY};
    CHECK(quantile_sorted(inf, 0.0) == -INFINITY);
    CHECK(quantile_sorted(inf, 1.0) == INFINITY);
    CHECK_THAT(quantile_sorted(inf, 0.5), WithinAbs(0.5, 1e-15));
    CHECK_THROWS_AS(quantile_sorted(one, 1.5), std::invalid_argument);
    CHECK_THROWS_AS(quantile_sorted(one, NAN), std::invalid_argument);
}

TEST_CASE("Freedman-Diaconis histogram matches numpy.histogram(bins='fd')", "[stats][histogram]") {
    // x_i = i²/100, i = 0..49: IQR = 13.5075 − 1.5025 = 12.005, h = 2·IQR·50^(−1/3) = 6.5173,
    // ⌈24.01/h⌉ = 4 bins; numpy: edges linspace(0, 24.01, 5), counts 25 10 8 7.
    std::vector<double> x;
    for (int i = 0; i < 50; ++i) x.push_back(i * i / 100.0);
    const Histogram h = histogram(x);
    REQUIRE(h.counts.size() == 4);
    CHECK(h.counts == std::vector<std::int64_t>{25, 10, 8, 7});
    const std::vector<double> e = {0.0, 6.0025, 12.005, 18.0075, 24.01};
    for (std::size_t i = 0; i < e.size(); ++i) CHECK_THAT(h.edges[i], WithinAbs(e[i], 1e-12));
    CHECK(h.edges.back() == 24.01);  // the last edge is the maximum exactly
    // numpy.histogram(x, bins=5): counts 22 9 7 6 6, edges 0, 4.802, …
    const Histogram h5 = histogram(x, 5);
    CHECK(h5.counts == std::vector<std::int64_t>{22, 9, 7, 6, 6});
    CHECK_THAT(h5.edges[1], WithinAbs(4.802, 1e-12));
}

TEST_CASE("Histogram with a chosen bin count, NaN and out-of-range values", "[stats][histogram]") {
    const std::vector<double> x = {0.0, 0.5, 1.0, 1.0, 2.0, NAN, INFINITY, 3.99, 4.0};
    const Histogram h = histogram(x, 4);
    CHECK(h.edges == std::vector<double>{0.0, 1.0, 2.0, 3.0, 4.0});
    CHECK(h.counts == std::vector<std::int64_t>{2, 2, 1, 2});  // last bin closed: 3.99 and 4.0
    const std::vector<double> edges = {1.0, 2.0, 3.0};
    CHECK(histogram_counts(x, edges) == std::vector<std::int64_t>{2, 1});  // 0, 0.5, 3.99, 4, inf outside
}

TEST_CASE("Histogram edges for constant data and for no data follow numpy", "[stats][histogram]") {
    const Histogram c = histogram(std::vector<double>{2.0, 2.0, 2.0});
    CHECK(c.edges == std::vector<double>{1.5, 2.5});
    CHECK(c.counts == std::vector<std::int64_t>{3});
    const Histogram n = histogram(std::vector<double>{NAN}, 2);
    CHECK(n.edges == std::vector<double>{0.0, 0.5, 1.0});
    CHECK(n.counts == std::vector<std::int64_t>{0, 0});
    CHECK_THROWS_AS(uniform_edges(1.0, 1.0, 3), std::invalid_argument);
    CHECK_THROWS_AS(histogram_counts(std::vector<double>{1.0}, std::vector<double>{1.0}), std::invalid_argument);
}

TEST_CASE("Freedman-Diaconis falls back to Sturges when the IQR vanishes and honours max_bins", "[stats][histogram]") {
    // 100 values, 90 of them equal: IQR = 0 → Sturges ⌈log2 100⌉ + 1 = 8 bins.
    std::vector<double> x(90, 1.0);
    for (int i = 0; i < 10; ++i) x.push_back(2.0 + i);
    const std::vector<double> s = sorted_without_nan(x);
    CHECK(freedman_diaconis_bins(s) == 8);
    // A far outlier would ask for ~1e6 bins: clamped.
    std::vector<double> y;
    for (int i = 0; i < 1000; ++i) y.push_back(i / 1000.0);
    y.push_back(1e6);
    CHECK(freedman_diaconis_bins(sorted_without_nan(y), 200) == 200);
    CHECK(histogram(y, 0, 200).counts.size() == 200);
}

TEST_CASE("Exceedance probability with its Wilson interval", "[stats][exceed]") {
    // 8 of 10 valid values exceed 1.5 (NaN ignored; equal to the limit does not exceed).
    const std::vector<double> x = {2, 3, 1.5, 1.6, 1.7, 9, NAN, 4, 0.1, 5, 6};
    const Exceedance e = exceedance(x, 1.5, 0.95);
    CHECK(e.n == 10);
    CHECK(e.exceed == 8);
    CHECK(e.probability == 0.8);
    CHECK_THAT(e.ci.lo, WithinAbs(0.4902, 1e-4));
    CHECK_THAT(e.ci.hi, WithinAbs(0.9433, 1e-4));
    const Exceedance none = exceedance(std::vector<double>{NAN}, 0.0, 0.95);
    CHECK(none.n == 0);
    CHECK(std::isnan(none.probability));
    CHECK(none.ci.lo == 0.0);
    CHECK(none.ci.hi == 1.0);
}
