// Designs: reproducible random access, LHS strata, Saltelli blocks, Morris steps, grids,
// validation messages.
#include <catch2/catch.hpp>

#include <gsl/gsl_cdf.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "tribomc/model/errors.hpp"
#include "tribomc/uq/design.hpp"
#include "tribomc/uq/rng.hpp"

using namespace tribomc;
using namespace tribomc::uq;

namespace {

DistributionSpec uni(std::string name, double lo, double hi) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = DistKind::Uniform;
    s.lower = lo;
    s.upper = hi;
    return s;
}
DistributionSpec nor(std::string name, double m, double sd) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = DistKind::Normal;
    s.mean = m;
    s.std = sd;
    return s;
}
std::vector<DistributionSpec> inputs(int d) {
    std::vector<DistributionSpec> v;
    for (int j = 0; j < d; ++j)
        v.push_back(j % 2 ? nor(fmt::format("x{}", j + 1), 1.0, 0.1) : uni(fmt::format("x{}", j + 1), -1.0, 2.0));
    return v;
}
DesignSpec spec(DesignKind kind, long samples, std::uint64_t seed = 7) {
    DesignSpec s;
    s.kind = kind;
    s.samples = samples;
    s.seed = seed;
    return s;
}
std::vector<double> sweep(const Design& des, bool unit = false) {
    std::vector<double> all(static_cast<std::size_t>(des.size() * des.dim()));
    for (long i = 0; i < des.size(); ++i) {
        if (unit)
            des.unit_row(i, all.data() + i * des.dim());
        else
            des.row(i, all.data() + i * des.dim());
    }
    return all;
}
std::string design_error(const DesignSpec& s, const std::vector<DistributionSpec>& in) {
    try {
        Design d(s, in);
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).rfind(e.key(), 0) == 0);
        return e.key();
    }
    return "";
}

}  // namespace

TEST_CASE("Row i depends only on (seed, design, i): any call order gives the sweep's rows", "[design]") {
    for (DesignKind kind : {DesignKind::MC, DesignKind::LHS, DesignKind::Sobol, DesignKind::Saltelli, DesignKind::Morris}) {
        DesignSpec s = spec(kind, 64);
        if (kind == DesignKind::LHS || kind == DesignKind::Sobol || kind == DesignKind::Saltelli) s.replicates = 3;
        const Design a(s, inputs(5));
        const std::vector<double> ref = sweep(a);
        // a second instance (another rank), rows visited backwards and in a scrambled order
        const Design b(s, inputs(5));
        std::vector<long> order(static_cast<std::size_t>(b.size()));
        std::iota(order.begin(), order.end(), 0L);
        std::reverse(order.begin(), order.end());
        for (std::size_t q = 0; q < order.size(); ++q) std::swap(order[q], order[(q * 7919) % order.size()]);
        std::vector<double> x(5);
        long mismatches = 0;
        for (long i : order) {
            b.row(i, x.data());
            for (int j = 0; j < 5; ++j) mismatches += x[static_cast<std::size_t>(j)] != ref[static_cast<std::size_t>(i * 5 + j)];
        }
        INFO(design_kind_name(kind));
        CHECK(mismatches == 0);
        // rows() is the same as row()
        std::vector<double> block(static_cast<std::size_t>(10 * 5));
        b.rows(20, 10, block.data());
        CHECK(std::equal(block.begin(), block.end(), ref.begin() + 100));
        // another seed gives other rows
        s.seed = 8;
        CHECK(sweep(Design(s, inputs(5))) != ref);
    }
}

TEST_CASE("Monte Carlo unit coordinates are uniform on (0,1)", "[design]") {
    const Design d(spec(DesignKind::MC, 40000), inputs(6));
    const std::vector<double> u = sweep(d, true);
    for (int j = 0; j < 6; ++j) {
        double m = 0, v = 0, lo = 1, hi = 0;
        for (long i = 0; i < d.size(); ++i) {
            const double x = u[static_cast<std::size_t>(i * 6 + j)];
            m += x;
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        m /= d.size();
        for (long i = 0; i < d.size(); ++i) v += std::pow(u[static_cast<std::size_t>(i * 6 + j)] - m, 2);
        v /= d.size() - 1;
        CHECK(lo > 0.0);
        CHECK(hi < 1.0);
        CHECK(std::fabs(m - 0.5) < 4.0 * std::sqrt(1.0 / 12.0 / d.size()));
        CHECK(std::fabs(v - 1.0 / 12.0) < 4.0 * std::sqrt(1.0 / 180.0 / d.size()));
    }
}

TEST_CASE("Feistel permutations are bijections of 0..n-1", "[rng]") {
    for (std::uint64_t n : {1ULL, 2ULL, 3ULL, 5ULL, 1000ULL, 4096ULL, 4097ULL}) {
        const FeistelPermutation p(n, 3, Stream::LHSPerm, 0, 11);
        std::vector<char> seen(n, 0);
        for (std::uint64_t i = 0; i < n; ++i) {
            const std::uint64_t y = p(i);
            REQUIRE(y < n);
            seen[y]++;
        }
        CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(n));
    }
    // different tweaks give different permutations
    const FeistelPermutation a(1000, 3, Stream::LHSPerm, 0, 0), b(1000, 3, Stream::LHSPerm, 0, 1);
    int same = 0;
    for (std::uint64_t i = 0; i < 1000; ++i) same += a(i) == b(i);
    CHECK(same < 10);
}

TEST_CASE("LHS puts exactly one point of each column in each stratum, per replicate", "[design][lhs]") {
    DesignSpec s = spec(DesignKind::LHS, 1000);
    s.replicates = 2;
    const Design d(s, inputs(5));
    REQUIRE(d.size() == 2000);
    REQUIRE(d.replicate_size() == 1000);
    const std::vector<double> u = sweep(d, true);
    for (int r = 0; r < 2; ++r)
        for (int j = 0; j < 5; ++j) {
            std::vector<int> count(1000, 0);
            for (long n = 0; n < 1000; ++n) {
                const double x = u[static_cast<std::size_t>((r * 1000 + n) * 5 + j)];
                const long stratum = static_cast<long>(std::floor(x * 1000.0));
                REQUIRE(stratum >= 0);
                REQUIRE(stratum < 1000);
                count[static_cast<std::size_t>(stratum)]++;
            }
            CHECK(std::count(count.begin(), count.end(), 1) == 1000);
        }
    // columns are paired at random: sample correlation of the strata near zero
    double sxy = 0, sxx = 0, syy = 0;
    for (long n = 0; n < 1000; ++n) {
        const double a = u[static_cast<std::size_t>(n * 5)] - 0.5, b = u[static_cast<std::size_t>(n * 5 + 2)] - 0.5;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    CHECK(std::fabs(sxy / std::sqrt(sxx * syy)) < 0.12);  // ~3.8 standard errors
    // the two replicates are different designs
    CHECK(u[0] != u[1000 * 5]);
}

TEST_CASE("Saltelli rows: A_B^i equals A except column i, which comes from B", "[design][saltelli]") {
    for (DesignKind base : {DesignKind::Sobol, DesignKind::MC}) {
        const int d = 4;
        DesignSpec s = spec(DesignKind::Saltelli, 16);
        s.base = base;
        s.replicates = 2;
        const Design des(s, inputs(d));
        REQUIRE(des.size() == saltelli_runs(16, d, 2));
        REQUIRE(des.size() == 16 * (d + 2) * 2);
        std::vector<double> A(d), B(d), AB(d), xA(d), xB(d), xAB(d);
        for (int r = 0; r < 2; ++r)
            for (long j = 0; j < 16; ++j) {
                const long iA = saltelli_index({r, j, SaltelliBlock::A, -1}, 16, d);
                const long iB = saltelli_index({r, j, SaltelliBlock::B, -1}, 16, d);
                CHECK(iA == (r * 16 + j) * (d + 2));
                CHECK(iB == iA + 1);
                des.unit_row(iA, A.data());
                des.unit_row(iB, B.data());
                des.row(iA, xA.data());
                des.row(iB, xB.data());
                for (int k = 0; k < d; ++k) CHECK(A[static_cast<std::size_t>(k)] != B[static_cast<std::size_t>(k)]);
                for (int i = 0; i < d; ++i) {
                    const long iAB = iA + 2 + i;
                    const SaltelliRow info = des.saltelli(iAB);
                    CHECK(info.replicate == r);
                    CHECK(info.base == j);
                    CHECK(info.block == SaltelliBlock::AB);
                    CHECK(info.input == i);
                    CHECK(saltelli_index(info, 16, d) == iAB);
                    CHECK_FALSE(des.counts_for_summary(iAB));
                    des.unit_row(iAB, AB.data());
                    des.row(iAB, xAB.data());
                    for (int k = 0; k < d; ++k) {
                        const auto kk = static_cast<std::size_t>(k);
                        CHECK(AB[kk] == (k == i ? B[kk] : A[kk]));
                        CHECK(xAB[kk] == (k == i ? xB[kk] : xA[kk]));
                    }
                }
                CHECK(des.saltelli(iA).block == SaltelliBlock::A);
                CHECK(des.saltelli(iB).block == SaltelliBlock::B);
                CHECK(des.counts_for_summary(iA));
                CHECK(des.counts_for_summary(iB));
            }
    }
    // the A and B halves of the Sobol' base are 1-D balanced per column (2d-dimensional net)
    const Design des(spec(DesignKind::Saltelli, 256), inputs(3));
    std::vector<double> row(3);
    for (int k = 0; k < 3; ++k)
        for (SaltelliBlock blk : {SaltelliBlock::A, SaltelliBlock::B}) {
            std::set<long> cells;
            for (long j = 0; j < 256; ++j) {
                des.unit_row(saltelli_index({0, j, blk, -1}, 256, 3), row.data());
                cells.insert(static_cast<long>(std::floor(row[static_cast<std::size_t>(k)] * 256)));
            }
            CHECK(cells.size() == 256);
        }
}

TEST_CASE("Morris steps change exactly one input by the signed delta", "[design][morris]") {
    const int d = 5;
    DesignSpec s = spec(DesignKind::Morris, 1);
    s.levels = 6;
    s.trajectories = 30;
    const Design des(s, inputs(d));  // x1, x3, x5 uniform (bounded), x2, x4 normal
    REQUIRE(des.size() == 30 * (d + 1));
    const double delta = 6.0 / (2.0 * 5.0);
    CHECK(des.morris_delta() == Approx(delta));
    std::vector<double> prev(d), cur(d), xprev(d), xcur(d);
    std::vector<int> moved_up(d, 0), moved_down(d, 0);
    for (long t = 0; t < 30; ++t) {
        std::vector<int> changed(d, 0);
        for (int step = 0; step <= d; ++step) {
            const long i = t * (d + 1) + step;
            des.unit_row(i, cur.data());
            des.row(i, xcur.data());
            const MorrisStep m = des.morris(i);
            CHECK(m.trajectory == t);
            CHECK(m.step == step);
            CHECK_FALSE(des.counts_for_summary(i));
            for (int k = 0; k < d; ++k) {
                const double u = cur[static_cast<std::size_t>(k)];
                // on the level grid: bounded inputs at l/(p−1), unbounded at (l + 1/2)/p
                const double l = k % 2 == 0 ? u * 5.0 : u * 6.0 - 0.5;
                CHECK(std::fabs(l - std::round(l)) < 1e-12);
                CHECK(std::round(l) >= 0);
                CHECK(std::round(l) <= 5);
            }
            if (step == 0) {
                CHECK(m.input == -1);
                CHECK(m.delta == 0.0);
            } else {
                REQUIRE(m.input >= 0);
                REQUIRE(m.input < d);
                CHECK(std::fabs(m.delta) == Approx(delta));
                changed[static_cast<std::size_t>(m.input)]++;
                (m.delta > 0 ? moved_up : moved_down)[static_cast<std::size_t>(m.input)]++;
                for (int k = 0; k < d; ++k) {
                    const auto kk = static_cast<std::size_t>(k);
                    if (k != m.input) {
                        CHECK(cur[kk] == prev[kk]);
                        CHECK(xcur[kk] == xprev[kk]);
                    } else if (k % 2 == 0) {  // bounded: the unit value moves by exactly ±Δ
                        CHECK(cur[kk] - prev[kk] == Approx(m.delta).margin(1e-12));
                        CHECK((xcur[kk] - xprev[kk]) == Approx(3.0 * m.delta).margin(1e-12));  // uniform on [−1, 2]
                    } else {  // unbounded: p/2 = 3 levels of the cell-midpoint grid
                        CHECK((cur[kk] - prev[kk]) * 6.0 == Approx(m.delta > 0 ? 3.0 : -3.0).margin(1e-12));
                        CHECK((xcur[kk] - xprev[kk]) * m.delta > 0);
                    }
                }
            }
            prev = cur;
            xprev = xcur;
        }
        for (int k = 0; k < d; ++k) CHECK(changed[static_cast<std::size_t>(k)] == 1);  // each input once
    }
    // random orientation: each input moves both ways over 30 trajectories
    for (int k = 0; k < d; ++k) {
        CHECK(moved_up[static_cast<std::size_t>(k)] > 0);
        CHECK(moved_down[static_cast<std::size_t>(k)] > 0);
    }
}

TEST_CASE("Grids include the bounds of bounded inputs, quantile midpoints of unbounded ones, medians elsewhere",
          "[design][grid]") {
    DesignSpec s = spec(DesignKind::Grid, 1);
    s.points = {11};
    s.inputs = {"k"};
    std::vector<DistributionSpec> in = {uni("eps", 0.0, 0.02), uni("k", 0.9, 1.0), nor("v0", 0.0, 0.1)};
    const Design one(s, in);
    REQUIRE(one.size() == 11);
    std::vector<double> x(3);
    for (long i = 0; i < 11; ++i) {
        one.row(i, x.data());
        CHECK(x[1] == Approx(0.9 + 0.01 * static_cast<double>(i)).epsilon(1e-15));
        CHECK(x[0] == Approx(0.01));  // median of eps
        CHECK(x[2] == Approx(0.0).margin(1e-15));
        CHECK(one.counts_for_summary(i));
    }
    one.row(0, x.data());
    CHECK(x[1] == 0.9);
    one.row(10, x.data());
    CHECK(x[1] == 1.0);
    CHECK(one.grid_values(0).size() == 11);

    s.points = {3, 4};
    s.inputs = {"v0", "k"};
    const Design two(s, in);
    REQUIRE(two.size() == 12);
    CHECK(two.grid_inputs() == std::vector<int>{2, 1});
    for (long i = 0; i < 12; ++i) {
        two.row(i, x.data());
        const long a = i / 4, b = i % 4;  // the first input varies slowest
        CHECK(x[2] == Approx(0.1 * gsl_cdf_ugaussian_Pinv((static_cast<double>(a) + 0.5) / 3.0)).margin(1e-15));
        CHECK(x[1] == Approx(0.9 + 0.1 * static_cast<double>(b) / 3.0));
    }
    // default inputs: the first points.size() uncertain inputs
    s.inputs.clear();
    s.points = {5};
    CHECK(Design(s, in).grid_inputs() == std::vector<int>{0});
}

TEST_CASE("Every design validation error names design.<key>", "[design][validation]") {
    const auto in = inputs(3);
    CHECK(design_error(spec(DesignKind::MC, 0), in) == "design.samples");
    CHECK(design_error(spec(DesignKind::LHS, -5), in) == "design.samples");
    CHECK(design_error(spec(DesignKind::Sobol, 1000), in) == "design.samples");  // not a power of two
    CHECK(design_error(spec(DesignKind::Saltelli, 100), in) == "design.samples");
    CHECK(design_error(spec(DesignKind::Sobol, 1L << 31), in) == "design.samples");
    CHECK(design_error(spec(DesignKind::Sobol, 64), inputs(41)) == "design.kind");
    CHECK(design_error(spec(DesignKind::Sobol, 64), inputs(40)).empty());
    CHECK(design_error(spec(DesignKind::Saltelli, 64), inputs(21)) == "design.kind");
    CHECK(design_error(spec(DesignKind::Saltelli, 64), inputs(20)).empty());
    CHECK(design_error(spec(DesignKind::Saltelli, 64), {}) == "design.kind");
    {
        DesignSpec s = spec(DesignKind::Saltelli, 100);  // an MC base takes any N and more inputs
        s.base = DesignKind::MC;
        CHECK(design_error(s, inputs(25)).empty());
        s.base = DesignKind::LHS;
        CHECK(design_error(s, in) == "design.base");
    }
    DesignSpec m = spec(DesignKind::Morris, 1);
    m.levels = 3;
    CHECK(design_error(m, in) == "design.levels");
    m.levels = 0;
    CHECK(design_error(m, in) == "design.levels");
    m.levels = 4;
    m.trajectories = 0;
    CHECK(design_error(m, in) == "design.trajectories");
    m.trajectories = 5;
    CHECK(design_error(m, {}) == "design.kind");
    DesignSpec g = spec(DesignKind::Grid, 1);
    CHECK(design_error(g, in) == "design.points");  // no points
    g.points = {1};
    CHECK(design_error(g, in) == "design.points");
    g.points = {3, 3, 3};
    CHECK(design_error(g, in) == "design.points");
    g.points = {3, 3};
    g.inputs = {"x1", "nope"};
    CHECK(design_error(g, in) == "design.inputs");
    g.inputs = {"x1", "x1"};
    CHECK(design_error(g, in) == "design.inputs");
    g.inputs = {"x1"};
    CHECK(design_error(g, in) == "design.inputs");
    g.inputs.clear();
    CHECK(design_error(g, inputs(1)) == "design.points");
    DesignSpec r = spec(DesignKind::MC, 10);
    r.replicates = 2;
    CHECK(design_error(r, in) == "design.replicates");
    r.kind = DesignKind::Sobol;
    r.samples = 16;
    r.replicates = 0;
    CHECK(design_error(r, in) == "design.replicates");
    // a bad distribution is reported with its own key; a duplicated input too
    auto bad = in;
    bad[1].std = 0.0;
    CHECK(design_error(spec(DesignKind::MC, 10), bad) == "uncertain.x2.std");
    // a distribution that can leave its parameter's range: a normal k
    CHECK(design_error(spec(DesignKind::MC, 10), {nor("k", 0.95, 0.01)}) == "uncertain.k.distribution");
    auto dup = in;
    dup[2].name = "x1";
    CHECK(design_error(spec(DesignKind::MC, 10), dup) == "uncertain.x1");
    // the message names the value and what is allowed
    try {
        Design d(spec(DesignKind::Sobol, 1000), in);
        FAIL("no error");
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).find("design.samples = 1000") == 0);
        CHECK(std::string(e.what()).find("512 or 1024") != std::string::npos);
    }
    CHECK(parse_design_kind("saltelli", "design.kind") == DesignKind::Saltelli);
    CHECK_THROWS_AS(parse_design_kind("halton", "design.kind"), ConfigError);
}

TEST_CASE("Designs describe themselves in one line", "[design]") {
    DesignSpec s = spec(DesignKind::Sobol, 1024);
    s.replicates = 4;
    CHECK(Design(s, inputs(3)).describe() == "sobol: 1024 samples x 4 replicates (Owen-scrambled), seed 7, 3 inputs");
    CHECK(Design(spec(DesignKind::Saltelli, 8), inputs(2)).describe() ==
          "saltelli: 8 base samples x 1 replicates, Owen-scrambled Sobol' base, 32 runs, seed 7, 2 inputs");
}
