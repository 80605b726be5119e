// Survival curves of first-passage times (uq/survival.hpp; docs/classes.md §7): the estimator on a
// hand-counted example, the DKW half-width in closed form, and the coverage of both bands against
// the exact survival function of exponential times (replicated with a fixed seed).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tribomc/uq/survival.hpp"

using namespace tribomc;

TEST_CASE("survival: P(tau > t) counts the times after t and the ones never reached", "[survival]") {
    const std::vector<double> times = {1.0, 2.0, NAN, 3.0};
    const std::vector<double> t = {0.0, 1.5, 2.0, 10.0};
    const uq::SurvivalCurve c = uq::survival_curve(times, t, 0.95);
    REQUIRE(c.probability.size() == 4);
    CHECK(c.n == 4);
    CHECK(c.probability[0] == 1.0);
    CHECK(c.probability[1] == 0.75);
    CHECK(c.probability[2] == 0.5);  // reached at exactly t = 2 is no longer surviving at 2
    CHECK(c.probability[3] == 0.25); // the NaN (never reached) survives the whole horizon
    for (std::size_t k = 0; k < t.size(); ++k) {
        CHECK(c.pointwise[k].contains(c.probability[k]));
        CHECK(c.band[k].contains(c.probability[k]));
        CHECK(c.band[k].width() >= c.pointwise[k].width());  // simultaneous is never narrower
    }
    // a time 0 (the state holds at the start) is reached at once
    CHECK(uq::survival_curve(std::vector<double>{0.0, NAN}, std::vector<double>{0.0}, 0.95).probability[0] == 0.5);
    // no samples: no estimate, the whole unit interval
    const auto e = uq::survival_curve(std::vector<double>{}, std::vector<double>{1.0}, 0.95);
    CHECK(std::isnan(e.probability[0]));
    CHECK(e.band[0].lo == 0.0);
    CHECK(e.band[0].hi == 1.0);
}

TEST_CASE("survival: the DKW-Massart half-width sqrt(ln(2/alpha)/(2n))", "[survival]") {
    CHECK(uq::dkw_halfwidth(2000, 0.95) == Approx(std::sqrt(std::log(40.0) / 4000.0)).epsilon(1e-14));
    CHECK(uq::dkw_halfwidth(100, 0.99) == Approx(std::sqrt(std::log(200.0) / 200.0)).epsilon(1e-14));
    CHECK(uq::dkw_halfwidth(0, 0.95) == 1.0);
}

TEST_CASE("survival: the pointwise interval covers S(t) at one t about 95 % of the time, the band the whole curve "
          "at least 95 %", "[survival]") {
    // Exponential first-passage times with rate 1/40 on a horizon of 100 (NaN beyond it), n = 300,
    // 2000 replicates; the exact survival is exp(−t/40). Uniforms from the raw 64-bit engine
    // (its output is fixed by the standard) through the inverse CDF.
    std::mt19937_64 rng(20240611);
    const int n = 300, reps = 2000;
    std::vector<double> t;
    for (int i = 0; i <= 100; ++i) t.push_back(i);
    int covered_at_50 = 0, covered_all = 0, dkw_all = 0;
    std::vector<double> x(static_cast<std::size_t>(n));
    for (int r = 0; r < reps; ++r) {
        for (auto& v : x) {
            const double u = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
            v = -40.0 * std::log(u);
            if (v > 100.0) v = NAN;
        }
        const uq::SurvivalCurve c = uq::survival_curve(x, t, 0.95);
        covered_at_50 += c.pointwise[50].contains(std::exp(-50.0 / 40.0));
        bool all = true, dkw = true;
        for (std::size_t k = 0; k < t.size(); ++k) {
            const double S = std::exp(-t[k] / 40.0);
            all = all && c.band[k].contains(S);
            dkw = dkw && std::fabs(c.probability[k] - S) <= c.band_halfwidth;
        }
        covered_all += all;
        dkw_all += dkw;
    }
    const double pw = static_cast<double>(covered_at_50) / reps, sim = static_cast<double>(covered_all) / reps;
    INFO("pointwise coverage at t = 50: " << pw << ", simultaneous band: " << sim << ", DKW part alone (alpha/2): "
                                          << static_cast<double>(dkw_all) / reps);
    CHECK(pw > 0.93);  // binomial sd of a 95 % coverage over 2000 replicates: 0.005
    CHECK(pw < 0.97);
    CHECK(sim >= 0.95);
    CHECK(static_cast<double>(dkw_all) / reps >= 0.975);
}
