// Rank correlations, PRCC, Morris elementary effects and rankings (sensitivity.hpp).
// Reference values computed with scipy 1.10 / numpy 1.24 as stated beside each.
#include "tribomc/uq/sensitivity.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace tribomc::uq;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Average ranks give ties the mean of the ranks they span", "[sensitivity][ranks]") {
    const std::vector<double> x = {1, 2, 2, 3, 5, 4, 7, 7, 7, 10};
    const std::vector<double> want = {1, 2.5, 2.5, 4, 6, 5, 8, 8, 8, 10};  // scipy.stats.rankdata
    CHECK(average_ranks(x) == want);
    const auto r = average_ranks(std::vector<double>{3.0, NAN, 1.0});
    CHECK(r[0] == 2.0);
    CHECK(std::isnan(r[1]));
    CHECK(r[2] == 1.0);
}

TEST_CASE("Spearman with ties matches scipy.stats.spearmanr", "[sensitivity][spearman]") {
    const std::vector<double> x = {1, 2, 2, 3, 5, 4, 7, 7, 7, 10};
    const std::vector<double> y = {2, 1, 4, 3, 6, 6, 5, 9, 8, 7};
    const Correlation c = spearman(x, y);
    CHECK(c.n == 10);
    CHECK_THAT(c.r, WithinAbs(0.8333968471730913, 1e-14));
    CHECK_THAT(c.p_value, WithinAbs(0.002742425159260854, 1e-9));
    // Fisher z with se = sqrt(1.06/(n − 3)) (numpy)
    CHECK_THAT(c.ci.lo, WithinAbs(0.41070468479057193, 1e-9));
    CHECK_THAT(c.ci.hi, WithinAbs(0.9612309350871729, 1e-9));
}

TEST_CASE("Spearman is 1 for any strictly increasing map and drops NaN pairs", "[sensitivity][spearman]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2, 2);
    std::vector<double> x(500), y(500), z(500);
    for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] = u(rng);
        y[i] = std::exp(3 * x[i]) + x[i];  // strictly increasing, far from linear
        z[i] = -std::pow(x[i], 3);        // strictly decreasing
    }
    y[10] = NAN;
    const Correlation c = spearman(x, y);
    CHECK(c.n == 499);
    CHECK_THAT(c.r, WithinAbs(1.0, 1e-15));
    CHECK(c.ci.lo == c.r);
    CHECK(c.p_value == 0.0);
    CHECK_THAT(spearman(x, z).r, WithinAbs(-1.0, 1e-15));
    CHECK(std::isnan(spearman(x, std::vector<double>(500, 2.0)).r));  // constant: undefined
}

TEST_CASE("Spearman of independent data is near zero and its CI covers zero", "[sensitivity][spearman]") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> x(2000), y(2000);
    for (auto& v : x) v = u(rng);
    for (auto& v : y) v = u(rng);
    const Correlation c = spearman(x, y);
    CHECK(std::fabs(c.r) < 0.07);  // 3 standard errors (1/sqrt(2000) ≈ 0.022)
    CHECK(c.ci.contains(0.0));
    CHECK(c.p_value > 0.01);
}

TEST_CASE("PRCC matches a numpy rank-regression computation on a small data set", "[sensitivity][prcc]") {
    // y = x1³ − 0.5 x2 + 0.2 sin(7 x3); numpy: rankdata, lstsq residuals on [1, other ranks], corrcoef.
    const std::vector<double> X = {0.1, 0.7, 0.3, 0.5, 0.2, 0.9, 0.9, 0.4, 0.1, 0.3, 0.9, 0.6, 0.7, 0.1, 0.5,
                                   0.2, 0.5, 0.8, 0.8, 0.8, 0.2, 0.4, 0.3, 0.4, 0.6, 0.6, 0.7, 0.05, 0.15, 0.95};
    std::vector<double> y;
    for (std::size_t r = 0; r < 10; ++r)
        y.push_back(std::pow(X[3 * r], 3) - 0.5 * X[3 * r + 1] + 0.2 * std::sin(7 * X[3 * r + 2]));
    const auto p = prcc(MatrixView{X, 3}, y);
    REQUIRE(p.size() == 3);
    const double r[3] = {0.5183134168111683, -0.693650153599139, -0.4919844777731127};
    const double pv[3] = {0.18818976121372022, 0.05637461813930417, 0.21557530589697274};
    const double lo[3] = {-0.2935911721292402, -0.9392305100661031, -0.8885928139325202};
    const double hi[3] = {0.895802248189956, 0.021562400324652016, 0.3255542483814209};
    for (int i = 0; i < 3; ++i) {
        CHECK(p[i].n == 10);
        CHECK_THAT(p[i].r, WithinAbs(r[i], 1e-12));
        CHECK_THAT(p[i].p_value, WithinAbs(pv[i], 1e-9));
        CHECK_THAT(p[i].ci.lo, WithinAbs(lo[i], 1e-9));
        CHECK_THAT(p[i].ci.hi, WithinAbs(hi[i], 1e-9));
    }
}

TEST_CASE("PRCC separates monotone effects from a non-influential input", "[sensitivity][prcc]") {
    // y = exp(x1) − 2 x2³ + 0.05 ε: increasing in x1, decreasing in x2, x3 inert.
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> e(0, 1);
    const std::size_t n = 1000;
    std::vector<double> X(3 * n), y(n);
    for (std::size_t r = 0; r < n; ++r) {
        for (int c = 0; c < 3; ++c) X[3 * r + c] = u(rng);
        y[r] = std::exp(X[3 * r]) - 2 * std::pow(X[3 * r + 1], 3) + 0.05 * e(rng);
    }
    y[5] = NAN;  // a failed sample: dropped listwise
    X[3 * 7 + 2] = NAN;
    const auto p = prcc(MatrixView{X, 3}, y);
    CHECK(p[0].n == 998);
    CHECK(p[0].r > 0.9);
    CHECK(p[1].r < -0.8);  // measured −0.895 (ranks are only approximately linear in each other)
    CHECK(std::fabs(p[2].r) < 0.1);
    CHECK(p[2].ci.contains(0.0));
    CHECK(p[0].p_value < 1e-10);
    const auto s = spearman_columns(MatrixView{X, 3}, y);
    CHECK(s[0].n == 999);  // pairwise removal per column
    CHECK(s[2].n == 998);
    // PRCC removes the other input's share: |PRCC| ≥ |Spearman| for the two active inputs.
    CHECK(std::fabs(p[0].r) > std::fabs(s[0].r));
    CHECK(std::fabs(p[1].r) > std::fabs(s[1].r));
}

TEST_CASE("PRCC is NaN for an input that the others determine and with too few rows", "[sensitivity][prcc]") {
    std::vector<double> X, y;
    for (int r = 0; r < 20; ++r) {
        const double a = r * 0.05, b = std::sin(r * 1.3);
        X.insert(X.end(), {a, b, 2 * a + 1});  // x3 is an increasing function of x1: same ranks
        y.push_back(a + b);
    }
    const auto p = prcc(MatrixView{X, 3}, y);
    CHECK(std::isnan(p[0].r));
    CHECK(std::isnan(p[2].r));
    CHECK_FALSE(std::isnan(p[1].r));
    const auto few = prcc(MatrixView{std::span<const double>(X).first(9), 3}, std::span<const double>(y).first(3));
    CHECK(std::isnan(few[0].r));
    CHECK_THROWS_AS(prcc(MatrixView{X, 3}, std::span<const double>(y).first(5)), std::invalid_argument);
}

namespace {
// A Morris trajectory in 3-D from a start point and an order of moves with step +-0.5.
std::vector<double> path(std::vector<double> x, const std::vector<int>& order, const std::vector<double>& step) {
    std::vector<double> pts = x;
    for (std::size_t s = 0; s < order.size(); ++s) {
        x[static_cast<std::size_t>(order[s])] += step[s];
        pts.insert(pts.end(), x.begin(), x.end());
    }
    return pts;
}
}  // namespace

TEST_CASE("Morris on a linear function: mu = mu* up to sign = the slopes, sigma = 0", "[sensitivity][morris]") {
    const auto f = [](const double* x) { return 2 * x[0] - 3 * x[1] + 0.5 * x[2]; };
    std::vector<double> pts, out;
    const std::vector<std::vector<double>> starts = {{0, 0, 0}, {0.5, 0.5, 0.5}, {0.5, 0, 0.5}, {0, 0.5, 0}};
    const std::vector<std::vector<int>> orders = {{0, 1, 2}, {2, 1, 0}, {1, 0, 2}, {0, 2, 1}};
    for (std::size_t t = 0; t < 4; ++t) {
        std::vector<double> step(3);
        for (int s = 0; s < 3; ++s) step[s] = starts[t][orders[t][s]] == 0 ? 0.5 : -0.5;
        const auto p = path(starts[t], orders[t], step);
        for (std::size_t r = 0; r < 4; ++r) out.push_back(f(&p[3 * r]));
        pts.insert(pts.end(), p.begin(), p.end());
    }
    const auto traj = morris_trajectories(MatrixView{pts, 3}, out);
    REQUIRE(traj.size() == 4);
    CHECK(traj[1].changed == std::vector<int>{2, 1, 0});
    CHECK(traj[1].delta == std::vector<double>{-0.5, -0.5, -0.5});
    const MorrisIndices m = morris(traj, 3);
    const double slope[3] = {2, -3, 0.5};
    for (int i = 0; i < 3; ++i) {
        CHECK(m.n[i] == 4);
        CHECK_THAT(m.mu[i], WithinAbs(slope[i], 1e-14));
        CHECK_THAT(m.mu_star[i], WithinAbs(std::fabs(slope[i]), 1e-14));
        CHECK_THAT(m.sigma[i], WithinAbs(0.0, 1e-14));
    }
}

TEST_CASE("Morris on y = x1 x2 sees the interaction in sigma and no effect of x3", "[sensitivity][morris]") {
    // Trajectory 1 from (0,0,0) moving x1, x2, x3 by +0.5: EE1 = x2 = 0, EE2 = x1 = 0.5, EE3 = 0.
    // Trajectory 2 from (0.5,0.5,0) moving x2 −0.5, x1 −0.5, x3 +0.5: EE2 = 0.5, EE1 = x2 = 0, EE3 = 0.
    // Trajectory 3 from (0,0.5,0) moving x1 +0.5, x2 −0.5, x3 +0.5: EE1 = 0.5, EE2 = 0.5.
    std::vector<MorrisTrajectory> t;
    const auto f = [](const std::vector<double>& p, std::size_t r) { return p[3 * r] * p[3 * r + 1]; };
    const std::vector<std::vector<double>> starts = {{0, 0, 0}, {0.5, 0.5, 0}, {0, 0.5, 0}};
    const std::vector<std::vector<int>> orders = {{0, 1, 2}, {1, 0, 2}, {0, 1, 2}};
    const std::vector<std::vector<double>> steps = {{0.5, 0.5, 0.5}, {-0.5, -0.5, 0.5}, {0.5, -0.5, 0.5}};
    for (int k = 0; k < 3; ++k) {
        const auto p = path(starts[k], orders[k], steps[k]);
        std::vector<double> y;
        for (std::size_t r = 0; r < 4; ++r) y.push_back(f(p, r));
        t.push_back(morris_trajectory(MatrixView{p, 3}, y));
    }
    const MorrisIndices m = morris(t, 3);
    // EE1 = {0, 0, 0.5}, EE2 = {0.5, 0.5, 0.5}
    CHECK_THAT(m.mu[0], WithinAbs(0.5 / 3, 1e-15));
    CHECK_THAT(m.sigma[0], WithinAbs(std::sqrt(1.0 / 12.0), 1e-15));  // sample std of {0, 0, 0.5}
    CHECK_THAT(m.mu[1], WithinAbs(0.5, 1e-15));
    CHECK_THAT(m.sigma[1], WithinAbs(0.0, 1e-15));
    CHECK(m.mu_star[2] == 0.0);
}

TEST_CASE("Morris skips steps next to a failed sample and rejects malformed trajectories", "[sensitivity][morris]") {
    MorrisTrajectory t{{0, 1}, {0.5, 0.5}, {1.0, NAN, 3.0}};
    const MorrisIndices m = morris(std::vector<MorrisTrajectory>{t, MorrisTrajectory{{1, 0}, {-0.5, 0.25}, {0, 1, 2}}}, 2);
    CHECK(m.n == std::vector<std::int64_t>{1, 1});
    CHECK(m.mu[0] == 4.0);   // (2 − 1)/0.25
    CHECK(m.mu[1] == -2.0);  // (1 − 0)/(−0.5)
    CHECK(std::isnan(m.sigma[0]));
    CHECK_THROWS_AS(morris(std::vector<MorrisTrajectory>{MorrisTrajectory{{2}, {0.5}, {0, 1}}}, 2), std::invalid_argument);
    CHECK_THROWS_AS(morris(std::vector<MorrisTrajectory>{MorrisTrajectory{{0}, {0.0}, {0, 1}}}, 2), std::invalid_argument);
    const std::vector<double> two_moves = {0, 0, 0.5, 0.5, 0.5, 0.5};
    CHECK_THROWS_AS(morris_trajectory(MatrixView{two_moves, 2}, std::vector<double>{0, 1, 2}), std::invalid_argument);
}

TEST_CASE("Ranking uses ST, else mu*, else |PRCC|, NaN last", "[sensitivity][ranking]") {
    const std::vector<double> st = {0.1, NAN, 0.7, 0.3}, mu = {5, 1, 2, 3}, pr = {-0.9, 0.2, 0.5, -0.1};
    Ranking r = rank_inputs(st, mu, pr);
    CHECK(r.method == RankingMethod::TotalSobol);
    CHECK(r.order == std::vector<int>{2, 3, 0, 1});
    r = rank_inputs(std::vector<double>(4, NAN), mu, pr);
    CHECK(r.method == RankingMethod::MorrisMuStar);
    CHECK(r.order == std::vector<int>{0, 3, 2, 1});
    r = rank_inputs({}, {}, pr);
    CHECK(r.method == RankingMethod::AbsPRCC);
    CHECK(std::string(to_string(r.method)) == "abs_prcc");
    CHECK(r.order == std::vector<int>{0, 2, 1, 3});
    CHECK(rank_inputs({}, {}, {}).method == RankingMethod::None);
    CHECK(order_by_score(std::vector<double>{1, 2, 2, NAN, 0}) == std::vector<int>{1, 2, 0, 4, 3});
    CHECK_THROWS_AS(rank_inputs(st, std::vector<double>{1, 2}, {}), std::invalid_argument);
}

TEST_CASE("Morris trajectories from the design's per-row step arrays", "[sensitivity][morris]") {
    // Two trajectories in d = 2 (rows t·3 + s), y = 3 x1 − x2: step entries at s = 0 are ignored.
    const std::vector<double> x = {0, 0, 2.0 / 3, 0, 2.0 / 3, 2.0 / 3, 1, 1, 1, 1.0 / 3, 1.0 / 3, 1.0 / 3};
    std::vector<double> y;
    for (std::size_t r = 0; r < 6; ++r) y.push_back(3 * x[2 * r] - x[2 * r + 1]);
    const std::vector<int> inputs = {-1, 0, 1, -1, 1, 0};
    const std::vector<double> deltas = {0, 2.0 / 3, 2.0 / 3, 0, -2.0 / 3, -2.0 / 3};
    const auto t = morris_trajectories(y, inputs, deltas, 2);
    REQUIRE(t.size() == 2);
    CHECK(t[1].changed == std::vector<int>{1, 0});
    // The same trajectories as inferred from the points.
    const auto u = morris_trajectories(MatrixView{x, 2}, y);
    CHECK(u[1].changed == t[1].changed);
    CHECK_THAT(u[1].delta[0], WithinAbs(t[1].delta[0], 1e-15));
    const MorrisIndices m = morris(t, 2);
    CHECK_THAT(m.mu[0], WithinAbs(3.0, 1e-14));
    CHECK_THAT(m.mu[1], WithinAbs(-1.0, 1e-14));
    CHECK_THROWS_AS(morris_trajectories(y, std::span<const int>(inputs).first(5), deltas, 2), std::invalid_argument);
}
