// The event root finders' iteration caps (issue 6 item 5): hitting a cap is reported through
// `capped` (the solver then fails the sample with reason "root_cap"), never silently.
#include <catch2/catch.hpp>
#include <cmath>

#include "../../src/solver/roots.hpp"

using namespace tribomc::solver::detail;

TEST_CASE("bracket_root closes a smooth bracket to adjacent doubles without reporting a cap", "[roots]") {
    auto g = [](double t) { return t * t * t - 0.3; };
    int it = 0;
    bool capped = true;
    const double r = bracket_root(g, 0.0, g(0.0), 1.0, g(1.0), it, kRootMaxIter, &capped);
    CHECK_FALSE(capped);
    CHECK(it < 60);
    CHECK(g(r) >= 0.0);
    CHECK(g(std::nextafter(r, 0.0)) < 0.0);
    CHECK(r == Approx(std::cbrt(0.3)).epsilon(1e-15));
}

TEST_CASE("bracket_root reports its cap on a root it cannot close (cbrt at 0) and with a tiny cap", "[roots]") {
    // cbrt(t) at t = 0: the bracket [-1, 1] must shrink to ~1e-308 to meet the relative width test;
    // regula falsi with damping and every fourth step a bisection does not get there in 200.
    auto g = [](double t) { return std::cbrt(t); };
    int it = 0;
    bool capped = false;
    const double r = bracket_root(g, -1.0, -1.0, 1.0, 1.0, it, kRootMaxIter, &capped);
    CHECK(capped);
    CHECK(it == kRootMaxIter);
    CHECK(g(r) >= 0.0);  // still a valid right end
    // a smooth function with a cap of 3
    auto h = [](double t) { return t * t * t - 0.3; };
    capped = false;
    bracket_root(h, 0.0, h(0.0), 1.0, h(1.0), it, 3, &capped);
    CHECK(capped);
    CHECK(it == 3);
}

TEST_CASE("bracket_root_newton reports a cap only when its bracketing finish caps too", "[roots]") {
    int it = 0;
    bool capped = true;
    auto smooth = [](double t, double& d) {
        d = 3.0 * t * t;
        return t * t * t - 0.3;
    };
    double d = 0.0;
    const double r = bracket_root_newton(smooth, 0.0, smooth(0.0, d), 1.0, smooth(1.0, d), it, kRootNewtonMaxIter, &capped);
    CHECK_FALSE(capped);
    CHECK(it < 20);
    CHECK(r == Approx(std::cbrt(0.3)).epsilon(1e-15));
    // cbrt at 0 on [-1, 0.7]: Newton overshoots (x → −2x), bisection takes over and the bracket
    // stays far wider than round-off relative to its ends; the Newton phase and then the
    // bracketing finish both reach their caps.
    auto bad = [](double t, double& dd) {
        dd = t == 0.0 ? INFINITY : 1.0 / (3.0 * std::cbrt(t * t));
        return std::cbrt(t);
    };
    capped = false;
    bracket_root_newton(bad, -1.0, -1.0, 0.7, std::cbrt(0.7), it, kRootNewtonMaxIter, &capped);
    CHECK(capped);
    CHECK(it == kRootNewtonMaxIter + kRootMaxIter);
}
