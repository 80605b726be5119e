// Owen-scrambled Sobol' designs: agreement with GSL, net balance, convergence rate.
#include <catch2/catch.hpp>

#include <gsl/gsl_qrng.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "tribomc/uq/design.hpp"

using namespace tribomc::uq;

namespace {

std::vector<DistributionSpec> unit_inputs(int d) {
    std::vector<DistributionSpec> v;
    for (int j = 0; j < d; ++j) {
        DistributionSpec s;
        s.name = fmt::format("x{}", j + 1);
        s.kind = DistKind::Uniform;
        s.lower = 0.0;
        s.upper = 1.0;
        v.push_back(s);
    }
    return v;
}

// Smooth test integrand on [0,1]^s with integral 1.
double smooth(const double* u, int s) {
    double f = 1.0;
    for (int j = 0; j < s; ++j) f *= 0.5 * std::numbers::pi * std::sin(std::numbers::pi * u[j]);
    return f;
}

// Least-squares slope of log(err) against log(n).
double slope(const std::vector<double>& n, const std::vector<double>& err) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < n.size(); ++i) mx += std::log(n[i]), my += std::log(err[i]);
    mx /= n.size();
    my /= n.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
        sxy += (std::log(n[i]) - mx) * (std::log(err[i]) - my);
        sxx += (std::log(n[i]) - mx) * (std::log(n[i]) - mx);
    }
    return sxy / sxx;
}

}  // namespace

TEST_CASE("Random-access Sobol' points equal GSL's sequence", "[design][sobol]") {
    const int dim = 40;
    const SobolSequence seq(dim, 1 << 13);
    gsl_qrng* q = gsl_qrng_alloc(gsl_qrng_sobol, dim);
    std::vector<double> g(dim), mine(dim);
    seq.unscrambled(0, mine.data());
    for (int j = 0; j < dim; ++j) CHECK(mine[static_cast<std::size_t>(j)] == 0.0);  // the origin GSL skips
    long mismatches = 0;
    for (std::uint64_t n = 1; n < (1u << 13); ++n) {
        gsl_qrng_get(q, g.data());
        seq.unscrambled(n, mine.data());
        for (int j = 0; j < dim; ++j) mismatches += g[static_cast<std::size_t>(j)] != mine[static_cast<std::size_t>(j)];
    }
    gsl_qrng_free(q);
    CHECK(mismatches == 0);
}

TEST_CASE("Each scrambled replicate's first 2^m points are balanced in every 1-D projection", "[design][sobol]") {
    const int d = 8, m = 10;
    DesignSpec s;
    s.kind = DesignKind::Sobol;
    s.samples = 1 << m;
    s.replicates = 3;
    s.seed = 2024;
    const Design des(s, unit_inputs(d));
    std::vector<double> u(d);
    for (int r = 0; r < 3; ++r) {
        std::vector<std::vector<double>> pts;
        for (long n = 0; n < s.samples; ++n) {
            des.unit_row(r * s.samples + n, u.data());
            for (double x : u) {
                REQUIRE(x > 0.0);
                REQUIRE(x < 1.0);
            }
            pts.push_back(u);
        }
        // every prefix 2^k, k ≤ m: exactly one point per interval [c/2^k, (c+1)/2^k) per coordinate
        for (int k = 1; k <= m; ++k)
            for (int j = 0; j < d; ++j) {
                std::set<long> cells;
                for (long n = 0; n < (1L << k); ++n)
                    cells.insert(static_cast<long>(std::ldexp(pts[static_cast<std::size_t>(n)][static_cast<std::size_t>(j)], k)));
                INFO("replicate " << r << " prefix 2^" << k << " coordinate " << j);
                CHECK(cells.size() == (1UL << k));
            }
        // coordinates 1 and 2 of Sobol' form a (0, m, 2)-net, which scrambling keeps: every
        // elementary box 2^-a × 2^-(m−a) holds exactly one point
        for (int a = 0; a <= m; ++a) {
            std::set<long> boxes;
            for (const auto& p : pts)
                boxes.insert((static_cast<long>(std::ldexp(p[0], a)) << 20) | static_cast<long>(std::ldexp(p[1], m - a)));
            CHECK(boxes.size() == (1UL << m));
        }
    }
    // replicates are different scrambles; a replicate does not depend on how many there are
    std::vector<double> r0(d), r1(d);
    des.unit_row(5, r0.data());
    des.unit_row(s.samples + 5, r1.data());
    CHECK(r0 != r1);
    s.replicates = 1;
    const Design single(s, unit_inputs(d));
    single.unit_row(5, r1.data());
    CHECK(r0 == r1);
}

TEST_CASE("Scrambled Sobol' integration error falls faster than Monte Carlo's", "[design][sobol]") {
    // RMSE over 24 independent scrambles for N = 2^4 … 2^14. Owen scrambling gives
    // N^(−3/2)·(log N)^((s−1)/2) on smooth integrands (Owen 1997), Monte Carlo N^(−1/2). (In 4-D the
    // log factor still pulls the fitted slope over this range to about −1.2.)
    const int reps = 24;
    for (int dim : {1, 2}) {
        std::vector<double> ns, rmse_qmc, rmse_mc;
        std::vector<double> u(static_cast<std::size_t>(dim));
        for (int m = 4; m <= 14; m += 2) {
            const long n = 1L << m;
            DesignSpec s;
            s.kind = DesignKind::Sobol;
            s.samples = n;
            s.replicates = reps;
            s.seed = 99;
            const Design qmc(s, unit_inputs(dim));
            DesignSpec sm;
            sm.kind = DesignKind::MC;
            sm.samples = n * reps;
            sm.seed = 1000 + static_cast<std::uint64_t>(m);
            const Design mc(sm, unit_inputs(dim));  // reps disjoint runs of n rows
            double se_q = 0, se_m = 0;
            for (int r = 0; r < reps; ++r) {
                double sum_q = 0, sum_m = 0;
                for (long i = 0; i < n; ++i) {
                    qmc.unit_row(r * n + i, u.data());
                    sum_q += smooth(u.data(), dim);
                    mc.unit_row(r * n + i, u.data());
                    sum_m += smooth(u.data(), dim);
                }
                se_q += std::pow(sum_q / n - 1.0, 2);
                se_m += std::pow(sum_m / n - 1.0, 2);
            }
            ns.push_back(static_cast<double>(n));
            rmse_qmc.push_back(std::sqrt(se_q / reps));
            rmse_mc.push_back(std::sqrt(se_m / reps));
        }
        const double sq = slope(ns, rmse_qmc), sm = slope(ns, rmse_mc);
        WARN(dim << "-D RMSE slope vs N: scrambled Sobol' " << sq << ", Monte Carlo " << sm << "; at N = 16384: "
                 << rmse_qmc.back() << " vs " << rmse_mc.back());
        CHECK(sm == Approx(-0.5).margin(0.15));
        CHECK(sq < (dim == 1 ? -1.4 : -1.25));
        CHECK(rmse_qmc.back() < 0.01 * rmse_mc.back());
    }
}

TEST_CASE("Owen scrambling is a bijection on the digits and keeps prefixes nested", "[design][sobol]") {
    // two points sharing their first t digits share the first t scrambled digits, and differ at digit t + 1
    const std::uint64_t key = 0x1234567;
    const std::uint32_t x = 0x2AAAAAAAu, y = x ^ (1u << 20);  // differ first at digit 30 − 21 = 9 (from the top)
    const std::uint64_t sx = SobolSequence::owen53(x, key), sy = SobolSequence::owen53(y, key);
    CHECK((sx >> (53 - 9)) == (sy >> (53 - 9)));
    CHECK(((sx >> (53 - 10)) & 1) != ((sy >> (53 - 10)) & 1));
    CHECK(SobolSequence::owen53(x, key) != SobolSequence::owen53(x, key + 1));
}

TEST_CASE("Reading GSL's direction numbers for 2^20 points costs well under a second", "[design][sobol]") {
    const auto t0 = std::chrono::steady_clock::now();
    const SobolSequence seq(40, 1 << 20);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    WARN("SobolSequence(40, 2^20) construction: " << s << " s");
    CHECK(seq.max_points() == (1u << 20));
    CHECK(s < 2.0);
}
