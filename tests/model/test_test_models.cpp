// Test models of issue 5: function values and analytic Sobol indices.
#include "tribomc/model/errors.hpp"
#include "tribomc/model/test_models.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace tribomc::model;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Ishigami function values at hand-computed points", "[test_models]") {
    constexpr double pi = std::numbers::pi;
    // sin(π/2) = 1, sin²(π/2) = 1: y = 1 + a + b(π/2)⁴
    CHECK_THAT(ishigami(pi / 2, pi / 2, pi / 2, 7.0, 0.1), WithinRel(1.0 + 7.0 + 0.1 * std::pow(pi / 2, 4), 1e-15));
    // x1 = 0 kills the sin x1 terms: y = a sin² x2
    CHECK_THAT(ishigami(0.0, pi / 6, 3.0, 7.0, 0.1), WithinRel(7.0 * 0.25, 1e-14));
    CHECK_THAT(ishigami(-pi / 2, 0.0, 1.0, 7.0, 0.1), WithinRel(-1.1, 1e-15));
}

TEST_CASE("Ishigami analytic indices match the literature values for a = 7, b = 0.1", "[test_models]") {
    const AnalyticIndices r = ishigami_indices(7.0, 0.1);
    REQUIRE(r.S1.size() == 3);
    REQUIRE(r.ST.size() == 3);
    CHECK_THAT(r.S1[0], WithinAbs(0.3139, 1e-4));
    CHECK_THAT(r.S1[1], WithinAbs(0.4424, 1e-4));
    CHECK_THAT(r.S1[2], WithinAbs(0.0, 1e-15));
    CHECK_THAT(r.ST[0], WithinAbs(0.5576, 1e-4));
    CHECK_THAT(r.ST[1], WithinAbs(0.4424, 1e-4));
    CHECK_THAT(r.ST[2], WithinAbs(0.2437, 1e-4));
    CHECK_THAT(r.variance, WithinAbs(13.8446, 1e-4));
    CHECK_THAT(r.mean, WithinAbs(3.5, 1e-15));
}

TEST_CASE("Ishigami with b = 0 is additive: S1 equals ST", "[test_models]") {
    const AnalyticIndices r = ishigami_indices(7.0, 0.0);
    for (int i = 0; i < 3; ++i) CHECK_THAT(r.S1[i], WithinAbs(r.ST[i], 1e-15));
    CHECK_THAT(r.variance, WithinRel(0.5 + 49.0 / 8.0, 1e-15));
}

TEST_CASE("Ishigami analytic variance agrees with a midpoint-rule integral", "[test_models]") {
    // Independent check of V: tensor midpoint rule on [−π, π]³ (smooth periodic in x1, x2).
    constexpr double pi = std::numbers::pi;
    const int m = 120;
    const double h = 2 * pi / m;
    double s = 0, s2 = 0;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
            for (int k = 0; k < m; ++k) {
                const double y = ishigami(-pi + (i + 0.5) * h, -pi + (j + 0.5) * h, -pi + (k + 0.5) * h, 7.0, 0.1);
                s += y;
                s2 += y * y;
            }
    const double n = double(m) * m * m;
    const double mean = s / n, var = s2 / n - mean * mean;
    const AnalyticIndices r = ishigami_indices(7.0, 0.1);
    CHECK_THAT(mean, WithinAbs(r.mean, 1e-9));
    CHECK_THAT(var, WithinRel(r.variance, 1e-3));  // the x3⁴ factor converges as O(h²)
}

TEST_CASE("g-function values at hand-computed points", "[test_models]") {
    const std::vector<double> a = {0.0, 1.0};
    const std::vector<double> x0 = {0.0, 0.0}, xm = {0.5, 0.5}, x = {0.25, 1.0};
    CHECK_THAT(gfunction(x0, a), WithinRel(2.0 * 1.5, 1e-15));    // |−2| = 2: (2/1)(3/2)
    CHECK_THAT(gfunction(xm, a), WithinAbs(0.0, 1e-15));          // a_1 = 0 factor vanishes at 1/2
    CHECK_THAT(gfunction(x, a), WithinRel(1.0 * 1.5, 1e-15));     // (1/1)((2+1)/2)
    CHECK_THROWS_AS(gfunction(std::vector<double>{0.1}, a), std::invalid_argument);
}

TEST_CASE("g-function analytic indices for a = (0, 0) are 3/7 and 4/7", "[test_models]") {
    // V_i = 1/3, V = (4/3)² − 1 = 7/9: S1 = (1/3)/(7/9) = 3/7, ST = (1/3)(4/3)/(7/9) = 4/7.
    const std::vector<double> a = {0.0, 0.0};
    const AnalyticIndices r = gfunction_indices(a);
    CHECK_THAT(r.variance, WithinRel(7.0 / 9.0, 1e-15));
    for (int i = 0; i < 2; ++i) {
        CHECK_THAT(r.S1[i], WithinRel(3.0 / 7.0, 1e-15));
        CHECK_THAT(r.ST[i], WithinRel(4.0 / 7.0, 1e-15));
    }
}

TEST_CASE("g-function analytic indices for the standard a = (0, 1, 4.5, 9, 99, 99, 99, 99)", "[test_models]") {
    // Saltelli et al. (2010), Table 4 (S1 0.716, 0.179, 0.024, 0.0072, 0.0001 ×4).
    const std::vector<double> a = {0, 1, 4.5, 9, 99, 99, 99, 99};
    const AnalyticIndices r = gfunction_indices(a);
    CHECK_THAT(r.S1[0], WithinAbs(0.7162, 1e-4));
    CHECK_THAT(r.S1[1], WithinAbs(0.1790, 1e-4));
    CHECK_THAT(r.S1[2], WithinAbs(0.0237, 1e-4));
    CHECK_THAT(r.S1[3], WithinAbs(0.0072, 1e-4));
    CHECK_THAT(r.S1[7], WithinAbs(0.0001, 1e-4));
    CHECK_THAT(r.ST[0], WithinAbs(0.7871, 1e-4));
    CHECK_THAT(r.ST[1], WithinAbs(0.2422, 1e-4));
    CHECK_THAT(r.ST[2], WithinAbs(0.0343, 1e-4));
    CHECK_THAT(r.ST[3], WithinAbs(0.0105, 1e-4));
    CHECK_THAT(r.variance, WithinAbs(0.46542, 1e-5));
}

TEST_CASE("g-function rejects negative or missing coefficients naming model.a", "[test_models]") {
    try {
        (void)gfunction_indices(std::vector<double>{0.0, -0.5});
        FAIL("expected ConfigError");
    } catch (const tribomc::ConfigError& e) {
        CHECK(e.key() == "model.a[1]");
        CHECK(e.value() == "-0.5");
    }
    CHECK_THROWS_AS(gfunction_indices(std::vector<double>{}), tribomc::ConfigError);
    CHECK_THROWS_AS(ishigami_indices(NAN, 0.1), tribomc::ConfigError);
}

TEST_CASE("test-model dispatch by Params::kind", "[test_models]") {
    Params p;
    p.kind = ModelKind::Ishigami;
    CHECK(test_model_inputs(p) == std::vector<std::string>{"x1", "x2", "x3"});
    CHECK_THAT(test_model_output(p, std::vector<double>{0.0, std::numbers::pi / 2, 0.0}), WithinRel(7.0, 1e-15));
    CHECK_THAT(test_model_indices(p).ST[2], WithinAbs(0.2437, 1e-4));
    p.kind = ModelKind::GFunction;
    p.a_vec = {0.0, 0.0, 0.0, 0.0};
    CHECK(test_model_inputs(p).size() == 4);
    CHECK(test_model_inputs(p)[3] == "x4");
    CHECK_THAT(test_model_output(p, std::vector<double>{0, 0, 0, 0}), WithinRel(16.0, 1e-15));
    p.kind = ModelKind::Bush;
    CHECK(test_model_inputs(p).empty());
    CHECK_THROWS_AS(test_model_output(p, std::vector<double>{}), std::invalid_argument);
    CHECK_NOTHROW(validate_test_model(p));
}
