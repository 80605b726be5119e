// Paired bias estimates (uq/paired_bias.hpp; docs/work-precision.md "The ensemble study"), against
// values worked by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "tribomc/uq/paired_bias.hpp"

using namespace tribomc::uq;

TEST_CASE("paired_mean_bias: the mean of the differences with the Student-t interval") {
    // differences 1, 2, 3, 4: mean 2.5, sd sqrt(5/3), t_{0.975,3} = 3.182446305
    const std::vector<double> a = {11, 12, 13, 14}, b = {10, 10, 10, 10};
    const Bias r = paired_mean_bias(a, b);
    const double h = 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2.0;
    CHECK(r.bias == Approx(2.5));
    CHECK(r.lo == Approx(2.5 - h).epsilon(1e-9));
    CHECK(r.hi == Approx(2.5 + h).epsilon(1e-9));
    CHECK(std::isnan(paired_mean_bias(std::vector<double>{1.0}, std::vector<double>{0.0}).bias));
}

TEST_CASE("paired_indicator_bias: no flips gives the rule-of-three bound, flips the t-interval") {
    const std::vector<std::int8_t> same = {1, 0, 1, 0, 0, 1, 0, 0, 0, 0};
    const Bias none = paired_indicator_bias(same, same);
    CHECK(none.bias == 0.0);
    CHECK(none.lo == Approx(-0.3));
    CHECK(none.hi == Approx(0.3));
    const Bias self = paired_indicator_bias(same, same, true);
    CHECK((self.lo == 0.0 && self.hi == 0.0));
    // 40 pairs, 4 flips up, 0 down: bias 0.1; the t-interval (sd of 4 ones in 40: sqrt(3.6/39))
    std::vector<std::int8_t> a(40, 0), b(40, 0);
    for (int i = 0; i < 4; ++i) a[static_cast<std::size_t>(i)] = 1;
    const Bias up = paired_indicator_bias(a, b);
    // t_{0.975,39} from scipy; GSL's inverse agrees to ~4e-9 relative
    const double h = 2.022690911734728 * std::sqrt(3.6 / 39.0) / std::sqrt(40.0);
    CHECK(up.bias == Approx(0.1));
    CHECK(0.1 - up.lo == Approx(h).epsilon(1e-7));
    CHECK(up.hi - 0.1 == Approx(h).epsilon(1e-7));
}

TEST_CASE("paired_quantile_bias: a constant shift is the bias, with a zero-width interval") {
    std::vector<double> b, a;
    for (int i = 0; i < 101; ++i) {
        b.push_back(i * i * 0.01);
        a.push_back(i * i * 0.01 + 0.5);
    }
    const std::vector<double> levels = {0.1, 0.5, 0.9};
    for (const Bias& r : paired_quantile_bias(a, b, levels)) {
        CHECK(r.bias == Approx(0.5));
        CHECK(r.lo == Approx(0.5));
        CHECK(r.hi == Approx(0.5));
    }
}

TEST_CASE("half-widths: mean, order-statistic quantile and Wilson proportion at the full size") {
    const std::vector<double> x = {1, 2, 3, 4, 5};  // sd sqrt(2.5)
    CHECK(mean_halfwidth(x, 100) == Approx(1.959963985 * std::sqrt(2.5) / 10.0));
    // 0..1000 in steps of 1: Q(q) = 1000 q, so the half-width is 1000·z·sqrt(q(1-q)/N)
    std::vector<double> u;
    for (int i = 0; i <= 1000; ++i) u.push_back(i);
    CHECK(quantile_halfwidth(u, 0.5, 400) == Approx(1000 * 1.959963985 * 0.5 / 20.0).epsilon(1e-6));
    // Wilson at p = 0: z/(1 + z²/n) · z/(2n)
    const double z = 1.959963985, n = 1000;
    CHECK(proportion_halfwidth(0.0, 1000) == Approx(z / (1 + z * z / n) * z / (2 * n)));
}
