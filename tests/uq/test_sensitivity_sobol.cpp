// Sobol indices from a Saltelli design (sensitivity.hpp) validated on the analytic test models
// (model/test_models.hpp): accuracy within standard errors, bootstrap coverage over seeds, the
// N^(-1/2) convergence of plain Monte Carlo, failed-sample dropping and determinism.
// Set TRIBOMC_PRINT_TABLES=1 to print the estimate/CI/analytic tables.
#include "tribomc/model/errors.hpp"
#include "tribomc/model/test_models.hpp"
#include "tribomc/uq/sensitivity.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

using namespace tribomc::uq;
namespace mdl = tribomc::model;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

struct SaltelliRun {
    std::vector<double> fA, fB, fAB;  // N, N, N × d
    std::size_t d = 0;
    MatrixView ab() const { return MatrixView{fAB, d}; }
};

using Model = std::function<double(const std::vector<double>&)>;

// Plain Monte Carlo Saltelli design on [lo, hi]^d: rows of A and B from mt19937_64 (53-bit
// uniforms built by hand so the stream is the same with any standard library).
SaltelliRun saltelli_mc(const Model& f, std::size_t d, std::size_t N, std::uint64_t seed, double lo, double hi) {
    std::mt19937_64 rng(seed);
    const auto u = [&] { return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
    SaltelliRun r;
    r.d = d;
    std::vector<double> a(d), b(d), x(d);
    for (std::size_t n = 0; n < N; ++n) {
        for (auto& v : a) v = u();
        for (auto& v : b) v = u();
        r.fA.push_back(f(a));
        r.fB.push_back(f(b));
        for (std::size_t i = 0; i < d; ++i) {
            x = a;
            x[i] = b[i];
            r.fAB.push_back(f(x));
        }
    }
    return r;
}

Model ishigami_model() {
    return [](const std::vector<double>& x) { return mdl::ishigami(x[0], x[1], x[2], 7.0, 0.1); };
}
const std::vector<double> kG = {0, 1, 4.5, 9, 99, 99, 99, 99};
Model g_model() {
    return [](const std::vector<double>& x) { return mdl::gfunction(x, kG); };
}

bool print_tables() { return std::getenv("TRIBOMC_PRINT_TABLES") != nullptr; }

void print_table(const char* title, const SobolIndices& s, const mdl::AnalyticIndices& a) {
    std::printf("%s (N = %lld, bootstrap %d)\n  input   S1      S1 CI                analytic   ST      ST CI                analytic\n",
                title, static_cast<long long>(s.n_used), s.bootstrap);
    for (std::size_t i = 0; i < s.S1.size(); ++i)
        std::printf("  x%-5zu %7.4f [%7.4f, %7.4f]  %7.4f   %7.4f [%7.4f, %7.4f]  %7.4f\n", i + 1, s.S1[i],
                    s.S1_ci[i].lo, s.S1_ci[i].hi, a.S1[i], s.ST[i], s.ST_ci[i].lo, s.ST_ci[i].hi, a.ST[i]);
}

// Least-squares slope of log y against log x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        mx += std::log(x[i]);
        my += std::log(y[i]);
    }
    mx /= x.size();
    my /= y.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
        sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
    }
    return sxy / sxx;
}

}  // namespace

TEST_CASE("Sobol estimators on a 4-row design match the formulas evaluated by numpy", "[sobol]") {
    const std::vector<double> fA = {1, 2, 3, 4}, fB = {2, 0, 1, 5}, fAB = {1.5, 3, 0.5, 2, 2, 3, 4.5, 4};
    const SobolIndices s = sobol_saltelli(fA, fB, MatrixView{fAB, 2}, SobolOptions{0, 0.95, 1});
    CHECK(s.mean == 2.25);
    CHECK(s.variance == 2.4375);
    CHECK_THAT(s.S1[0], WithinAbs(0.6025641025641025, 1e-15));  // 1.46875 / 2.4375 by hand
    CHECK_THAT(s.S1[1], WithinAbs(-0.05128205128205128, 1e-15));
    CHECK_THAT(s.ST[0], WithinAbs(0.19230769230769232, 1e-15));
    CHECK_THAT(s.ST[1], WithinAbs(0.20512820512820512, 1e-15));
    CHECK(std::isnan(s.S1_ci[0].lo));  // bootstrap = 0: no intervals
    CHECK(s.bootstrap == 0);
}

TEST_CASE("Sobol indices of Ishigami at N = 2^14 are within 4 bootstrap standard errors", "[sobol][ishigami]") {
    const auto run = saltelli_mc(ishigami_model(), 3, 1 << 14, 42, -std::numbers::pi, std::numbers::pi);
    const SobolIndices s = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{500, 0.95, 7});
    const auto a = mdl::ishigami_indices(7.0, 0.1);
    if (print_tables()) print_table("Ishigami a = 7, b = 0.1", s, a);
    CHECK(s.n_used == 1 << 14);
    CHECK(s.n_dropped == 0);
    CHECK(s.bootstrap == 500);
    CHECK_THAT(s.variance, WithinRel(a.variance, 0.03));
    for (int i = 0; i < 3; ++i) {
        INFO("input x" << i + 1 << ": S1 " << s.S1[i] << " ± " << s.S1_se[i] << ", ST " << s.ST[i] << " ± " << s.ST_se[i]);
        CHECK(std::fabs(s.S1[i] - a.S1[i]) < 4 * s.S1_se[i]);
        CHECK(std::fabs(s.ST[i] - a.ST[i]) < 4 * s.ST_se[i]);
        CHECK(s.S1_se[i] < 0.03);  // the standard errors are those of N = 16384, not of a broken estimator
        CHECK(s.ST_se[i] < 0.03);
        CHECK(s.S1_ci[i].width() > 2 * s.S1_se[i]);  // ≈ 3.92 se for a near-normal bootstrap
        CHECK(s.S1_ci[i].width() < 6 * s.S1_se[i]);
        CHECK(s.negative_significant[i] == 0);
    }
}

TEST_CASE("Sobol indices of the g-function at N = 2^14 are within 4 bootstrap standard errors", "[sobol][gfunction]") {
    const auto run = saltelli_mc(g_model(), kG.size(), 1 << 14, 43, 0.0, 1.0);
    const SobolIndices s = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{500, 0.95, 8});
    const auto a = mdl::gfunction_indices(kG);
    if (print_tables()) print_table("g-function a = (0, 1, 4.5, 9, 99, 99, 99, 99)", s, a);
    for (std::size_t i = 0; i < kG.size(); ++i) {
        INFO("input x" << i + 1 << ": S1 " << s.S1[i] << " ± " << s.S1_se[i] << ", ST " << s.ST[i] << " ± " << s.ST_se[i]);
        CHECK(std::fabs(s.S1[i] - a.S1[i]) < 4 * s.S1_se[i]);
        CHECK(std::fabs(s.ST[i] - a.ST[i]) < 4 * s.ST_se[i]);
    }
    // The ranking by ST recovers the order of the coefficients a_i for the influential inputs.
    const Ranking r = rank_inputs(s.ST, {}, {});
    CHECK(r.method == RankingMethod::TotalSobol);
    CHECK(std::vector<int>(r.order.begin(), r.order.begin() + 4) == std::vector<int>{0, 1, 2, 3});
}

TEST_CASE("95 % bootstrap CIs cover the analytic indices in at least 85 % of 32 seeds at N = 2^14", "[sobol][coverage]") {
    const std::size_t N = 1 << 14;
    const int seeds = 32;
    struct Case {
        const char* name;
        Model f;
        std::size_t d;
        double lo, hi;
        mdl::AnalyticIndices a;
    };
    const std::vector<Case> cases = {
        {"ishigami", ishigami_model(), 3, -std::numbers::pi, std::numbers::pi, mdl::ishigami_indices(7.0, 0.1)},
        {"gfunction", g_model(), kG.size(), 0.0, 1.0, mdl::gfunction_indices(kG)}};
    for (const auto& c : cases) {
        int covered = 0, total = 0;
        std::vector<int> per_index(2 * c.d, 0);
        for (int k = 0; k < seeds; ++k) {
            const auto run = saltelli_mc(c.f, c.d, N, 1000 + static_cast<std::uint64_t>(k), c.lo, c.hi);
            const SobolIndices s = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{200, 0.95, 5000u + k});
            for (std::size_t i = 0; i < c.d; ++i) {
                const bool c1 = s.S1_ci[i].contains(c.a.S1[i]), cT = s.ST_ci[i].contains(c.a.ST[i]);
                covered += c1 + cT;
                per_index[i] += c1;
                per_index[c.d + i] += cT;
                total += 2;
            }
        }
        const double frac = double(covered) / total;
        INFO(c.name << ": coverage " << frac);
        if (print_tables()) {
            std::printf("%s coverage over %d seeds: %.3f; per index (S1 then ST):", c.name, seeds, frac);
            for (int v : per_index) std::printf(" %d", v);
            std::printf("\n");
        }
        CHECK(frac >= 0.85);
        for (int v : per_index) CHECK(v >= 24);  // no single index badly under-covered (≥ 75 %)
    }
}

TEST_CASE("RMSE of plain-MC Sobol estimates falls like N^(-1/2) from N = 2^8 to 2^14", "[sobol][convergence]") {
    const int reps = 40;
    std::vector<double> Ns, rmse_is1, rmse_ist, rmse_gs1;
    const auto ai = mdl::ishigami_indices(7.0, 0.1);
    const auto ag = mdl::gfunction_indices(kG);
    for (int p = 8; p <= 14; p += 2) {
        const std::size_t N = std::size_t{1} << p;
        double e1 = 0, eT = 0, eg = 0;
        for (int k = 0; k < reps; ++k) {
            const std::uint64_t seed = 100000u * p + k;
            const auto ri = saltelli_mc(ishigami_model(), 3, N, seed, -std::numbers::pi, std::numbers::pi);
            const SobolIndices si = sobol_saltelli(ri.fA, ri.fB, ri.ab(), SobolOptions{0, 0.95, 1});
            for (int i = 0; i < 3; ++i) {
                e1 += std::pow(si.S1[i] - ai.S1[i], 2);
                eT += std::pow(si.ST[i] - ai.ST[i], 2);
            }
            const auto rg = saltelli_mc(g_model(), kG.size(), N, seed + 7, 0.0, 1.0);
            const SobolIndices sg = sobol_saltelli(rg.fA, rg.fB, rg.ab(), SobolOptions{0, 0.95, 1});
            for (std::size_t i = 0; i < kG.size(); ++i) eg += std::pow(sg.S1[i] - ag.S1[i], 2);
        }
        Ns.push_back(double(N));
        rmse_is1.push_back(std::sqrt(e1 / (3.0 * reps)));
        rmse_ist.push_back(std::sqrt(eT / (3.0 * reps)));
        rmse_gs1.push_back(std::sqrt(eg / (double(kG.size()) * reps)));
    }
    const double s1 = loglog_slope(Ns, rmse_is1), sT = loglog_slope(Ns, rmse_ist), sg = loglog_slope(Ns, rmse_gs1);
    if (print_tables())
        std::printf("RMSE slopes (N = 2^8 … 2^14, %d seeds): Ishigami S1 %.3f, ST %.3f; g-function S1 %.3f\n", reps, s1,
                    sT, sg);
    INFO("slopes: Ishigami S1 " << s1 << ", ST " << sT << "; g-function S1 " << sg);
    CHECK(s1 >= -0.6);
    CHECK(s1 <= -0.4);
    CHECK(sT >= -0.6);
    CHECK(sT <= -0.4);
    CHECK(sg >= -0.6);
    CHECK(sg <= -0.4);
}

TEST_CASE("A base index with any failed row is dropped as a whole and counted", "[sobol][nan]") {
    auto run = saltelli_mc(ishigami_model(), 3, 512, 9, -std::numbers::pi, std::numbers::pi);
    const SobolOptions opt{100, 0.9, 3};
    // Reference: the same design with base indices 3, 10 and 200 removed.
    SaltelliRun kept;
    kept.d = 3;
    for (std::size_t n = 0; n < 512; ++n) {
        if (n == 3 || n == 10 || n == 200) continue;
        kept.fA.push_back(run.fA[n]);
        kept.fB.push_back(run.fB[n]);
        for (std::size_t i = 0; i < 3; ++i) kept.fAB.push_back(run.fAB[n * 3 + i]);
    }
    run.fAB[3 * 3 + 2] = NAN;  // one A_B^3 row of index 3
    run.fA[10] = NAN;
    run.fB[200] = NAN;
    const SobolIndices s = sobol_saltelli(run.fA, run.fB, run.ab(), opt);
    const SobolIndices r = sobol_saltelli(kept.fA, kept.fB, kept.ab(), opt);
    CHECK(s.n_dropped == 3);
    CHECK(s.n_used == 509);
    for (int i = 0; i < 3; ++i) {
        CHECK(s.S1[i] == r.S1[i]);
        CHECK(s.ST[i] == r.ST[i]);
        CHECK(s.S1_ci[i].lo == r.S1_ci[i].lo);
        CHECK(s.ST_ci[i].hi == r.ST_ci[i].hi);
        CHECK_FALSE(std::isnan(s.S1[i]));
    }
}

TEST_CASE("Bootstrap intervals are reproducible from the seed", "[sobol][determinism]") {
    const auto run = saltelli_mc(ishigami_model(), 3, 1024, 5, -std::numbers::pi, std::numbers::pi);
    const SobolIndices a = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{150, 0.95, 11});
    const SobolIndices b = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{150, 0.95, 11});
    const SobolIndices c = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{150, 0.95, 12});
    for (int i = 0; i < 3; ++i) {
        CHECK(a.S1_ci[i].lo == b.S1_ci[i].lo);
        CHECK(a.S1_ci[i].hi == b.S1_ci[i].hi);
        CHECK(a.ST_se[i] == b.ST_se[i]);
        CHECK(a.S1[i] == c.S1[i]);             // point estimates do not depend on the seed
        CHECK(a.S1_ci[i].lo != c.S1_ci[i].lo);  // the resamples do
    }
}

TEST_CASE("Sobol indices do not depend on the output's offset", "[sobol]") {
    // Centring by f0: adding 1e4 to every output leaves S1 unchanged to rounding. (Uncentred,
    // the Saltelli estimator would move by ~1e4·mean(f_ABi − f_A)/V, here ~10.)
    auto run = saltelli_mc(ishigami_model(), 3, 2048, 21, -std::numbers::pi, std::numbers::pi);
    const SobolIndices s = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{0, 0.95, 1});
    for (auto* v : {&run.fA, &run.fB, &run.fAB})
        for (auto& x : *v) x += 1e4;
    const SobolIndices t = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{0, 0.95, 1});
    for (int i = 0; i < 3; ++i) {
        CHECK_THAT(t.S1[i], WithinAbs(s.S1[i], 1e-9));
        CHECK_THAT(t.ST[i], WithinAbs(s.ST[i], 1e-9));
    }
    CHECK_THAT(t.mean, WithinRel(s.mean + 1e4, 1e-14));
}

TEST_CASE("A significantly negative S1 is reported as it is and flagged", "[sobol]") {
    // Synthetic outputs with f_ABi − f_A = −(f_B − f0): the Saltelli estimator of S1_1 is −Var(f_B)/V < 0.
    std::mt19937_64 rng(3);
    std::normal_distribution<double> nd(0, 1);
    const std::size_t N = 2000;
    std::vector<double> fA(N), fB(N), fAB(2 * N);
    for (std::size_t n = 0; n < N; ++n) {
        fA[n] = nd(rng);
        fB[n] = nd(rng);
        fAB[2 * n] = fA[n] - fB[n];  // input 1: negative
        fAB[2 * n + 1] = nd(rng);    // input 2: unrelated
    }
    const SobolIndices s = sobol_saltelli(fA, fB, MatrixView{fAB, 2}, SobolOptions{200, 0.95, 1});
    CHECK(s.S1[0] < -0.8);
    CHECK(s.S1_ci[0].hi < 0.0);
    CHECK(s.negative_significant[0] == 1);
    CHECK(s.negative_significant[1] == 0);
}

TEST_CASE("A constant output gives NaN indices, an indicator output works", "[sobol]") {
    const std::vector<double> c(100, 1.0), cab(300, 1.0);
    const SobolIndices s = sobol_saltelli(c, c, MatrixView{cab, 3});
    CHECK(std::isnan(s.S1[0]));
    CHECK(std::isnan(s.ST_ci[2].hi));
    CHECK(s.n_used == 100);
    // Class indicator 1{x1 > 0} of the Ishigami inputs: only x1 matters (S1_1 = ST_1 = 1).
    const auto run = saltelli_mc([](const std::vector<double>& x) { return x[0] > 0 ? 1.0 : 0.0; }, 3, 4096, 77, -1, 1);
    const SobolIndices ind = sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{100, 0.95, 2});
    CHECK_THAT(ind.S1[0], WithinAbs(1.0, 0.06));
    CHECK_THAT(ind.ST[0], WithinAbs(1.0, 0.06));
    CHECK(ind.ST[1] == 0.0);
    CHECK(ind.ST[2] == 0.0);
}

TEST_CASE("Sobol options and shapes are checked", "[sobol]") {
    const std::vector<double> f(10, 1.0), fab(20, 1.0);
    try {
        (void)sobol_saltelli(f, f, MatrixView{fab, 2}, SobolOptions{-1, 0.95, 1});
        FAIL("expected ConfigError");
    } catch (const tribomc::ConfigError& e) {
        CHECK(e.key() == "sensitivity.bootstrap");
        CHECK(e.value() == "-1");
    }
    try {
        (void)sobol_saltelli(f, f, MatrixView{fab, 2}, SobolOptions{10, 1.5, 1});
        FAIL("expected ConfigError");
    } catch (const tribomc::ConfigError& e) {
        CHECK(e.key() == "sensitivity.level");
    }
    CHECK_THROWS_AS(sobol_saltelli(f, std::vector<double>(9, 1.0), MatrixView{fab, 2}), std::invalid_argument);
    CHECK_THROWS_AS(sobol_saltelli(f, f, MatrixView{std::span<const double>(fab).first(19), 2}), std::invalid_argument);
}

namespace {
// The saltelli design's row order (uq/design.hpp): per base index j rows A_j, B_j, A_B^0_j, …
std::vector<double> interleave(const SaltelliRun& r) {
    std::vector<double> y;
    for (std::size_t j = 0; j < r.fA.size(); ++j) {
        y.push_back(r.fA[j]);
        y.push_back(r.fB[j]);
        for (std::size_t k = 0; k < r.d; ++k) y.push_back(r.fAB[j * r.d + k]);
    }
    return y;
}
}  // namespace

TEST_CASE("sobol_saltelli_rows reads the design's interleaved row order", "[sobol]") {
    const auto run = saltelli_mc(ishigami_model(), 3, 1000, 8, -std::numbers::pi, std::numbers::pi);
    const std::vector<double> y = interleave(run);
    const SobolOptions opt{50, 0.95, 4};
    const SobolIndices a = sobol_saltelli(run.fA, run.fB, run.ab(), opt);
    const SobolIndices b = sobol_saltelli_rows(y, 3, opt);
    for (int i = 0; i < 3; ++i) {
        CHECK(a.S1[i] == b.S1[i]);
        CHECK(a.ST[i] == b.ST[i]);
        CHECK(a.S1_ci[i].lo == b.S1_ci[i].lo);
    }
    CHECK_THROWS_AS(sobol_saltelli_rows(std::span<const double>(y).first(11), 3), std::invalid_argument);
}

TEST_CASE("Replicate-based Sobol CIs are the t-intervals of the per-replicate estimates", "[sobol][replicates]") {
    const int R = 8;
    const std::size_t N = 2048;
    std::vector<double> y;
    std::vector<SobolIndices> each;
    for (int r = 0; r < R; ++r) {
        const auto run = saltelli_mc(ishigami_model(), 3, N, 600 + r, -std::numbers::pi, std::numbers::pi);
        const auto yr = interleave(run);
        y.insert(y.end(), yr.begin(), yr.end());
        each.push_back(sobol_saltelli(run.fA, run.fB, run.ab(), SobolOptions{0, 0.95, 1}));
    }
    y[5] = NAN;  // base index 0 of replicate 0: dropped there
    each[0] = sobol_saltelli_rows(std::span<const double>(y).first(N * 5), 3, SobolOptions{0, 0.95, 1});
    const SobolIndices s = sobol_saltelli_replicates(y, 3, R, 0.95);
    const auto a = mdl::ishigami_indices(7.0, 0.1);
    CHECK(s.n_dropped == 1);
    CHECK(s.n_used == static_cast<std::int64_t>(R * N - 1));
    for (int i = 0; i < 3; ++i) {
        Moments m;
        for (const auto& e : each) m.add(e.S1[i]);
        CHECK_THAT(s.S1[i], WithinAbs(m.mean, 1e-15));
        CHECK_THAT(s.S1_se[i], WithinRel(m.standard_error(), 1e-12));
        const Interval ci = mean_ci(m, 0.95);
        CHECK(s.S1_ci[i].lo == ci.lo);
        CHECK(s.S1_ci[i].hi == ci.hi);
        // Same accuracy as one design of R·N base samples: within 4 standard errors of the analytic value.
        CHECK(std::fabs(s.S1[i] - a.S1[i]) < 4 * s.S1_se[i]);
        CHECK(std::fabs(s.ST[i] - a.ST[i]) < 4 * s.ST_se[i]);
    }
    const SobolIndices one = sobol_saltelli_replicates(std::span<const double>(y).first(N * 5), 3, 1, 0.95);
    CHECK(std::isnan(one.S1_ci[0].lo));
    CHECK(one.S1[0] == each[0].S1[0]);
    CHECK_THROWS_AS(sobol_saltelli_replicates(y, 3, 3, 0.95), std::invalid_argument);
}
