// The collocation step of the heat-coupled system (solver.heat_step = "collocation", the default):
// its Gauss–Lobatto tables, its convergence order with uniform steps (2n − 2 at the nodes on a
// smooth solution; 5/2 from a flux jump, the rate the τ^{3/2} term of p allows), and agreement
// with the independent DOP853 step on the Figure 3 scene. The hard cases (test_heat_hard.cpp) run
// both steps too.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "../../src/solver/colloc.hpp"
#include "test_heat_cases.hpp"

using namespace tribomc;
using namespace heat_cases;

namespace {

double integral_of_power(const std::vector<double>& w, const std::vector<double>& x, int k) {
    double s = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) s += w[i] * std::pow(x[i], k);
    return s;
}

// The Figure 3 scene up to τ = 1.8 (before the first impact at 1.85), outputs at the step ends
// of every step size below: τ = 0.9 and 1.8.
solver::Problem first_flight(double gamma1, int nodes, double h) {
    auto pr = fig3();
    pr.params.gamma1 = gamma1;
    pr.solver.horizon = 1.8;
    pr.solver.colloc_nodes = nodes;
    pr.solver.fixed_step = h;
    pr.outputs.grid_start = 0.0;
    pr.outputs.grid_stop = 1.8;
    pr.outputs.grid_points = 3;
    pr.classify.window = 0.5;
    return pr;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
    return a.size() == b.size() ? e : INFINITY;
}

}  // namespace

TEST_CASE("collocation: Gauss-Lobatto tables", "[heat][colloc]") {
    for (int n = 3; n <= 12; ++n) {
        const auto& T = solver::detail::lobatto(n);
        INFO("n = " << n);
        REQUIRE(T.n == n);
        CHECK(T.sigma.front() == 0.0);
        CHECK(T.sigma.back() == 1.0);
        for (int i = 0; i < n; ++i) {
            CHECK(T.sigma[static_cast<std::size_t>(i)] + T.sigma[static_cast<std::size_t>(n - 1 - i)] == Approx(1.0).margin(1e-15));
            if (i > 0) CHECK(T.sigma[static_cast<std::size_t>(i)] > T.sigma[static_cast<std::size_t>(i - 1)]);
        }
        // The tables come from monomial coefficients on [0, 1]: round-off grows with n (~1e-10 at 12).
        const double eps = n <= 10 ? 1e-12 : 1e-9;
        // Lobatto quadrature: exact to degree 2n − 3.
        for (int k = 0; k <= 2 * n - 3; ++k) CHECK(integral_of_power(T.b, T.sigma, k) == Approx(1.0 / (k + 1)).epsilon(eps));
        // The embedded rule: exact to degree n − 2, not beyond.
        for (int k = 0; k <= n - 2; ++k) CHECK(integral_of_power(T.bhat, T.sigma, k) == Approx(1.0 / (k + 1)).epsilon(eps));
        CHECK(std::fabs(integral_of_power(T.bhat, T.sigma, n - 1) - 1.0 / n) > 1e-8);
        // A's rows integrate the interpolant: exact for σ^k, k ≤ n − 1, up to every node.
        for (int i = 0; i < n; ++i)
            for (int k = 0; k <= n - 1; ++k) {
                double s = 0.0;
                for (int j = 0; j < n; ++j)
                    s += T.A[static_cast<std::size_t>(i * n + j)] * std::pow(T.sigma[static_cast<std::size_t>(j)], k);
                CHECK(s == Approx(std::pow(T.sigma[static_cast<std::size_t>(i)], k + 1) / (k + 1)).margin(eps));
            }
        // Lagrange basis: ℓ_k(σ_j) = δ_kj.
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j) {
                double v = 0.0;
                for (int m = n; m-- > 0;) v = v * T.sigma[static_cast<std::size_t>(j)] + T.L[static_cast<std::size_t>(k * n + m)];
                CHECK(v == Approx(k == j ? 1.0 : 0.0).margin(100 * eps));
            }
    }
    CHECK_THROWS(solver::detail::LobattoTable(2));
    CHECK_THROWS(solver::detail::LobattoTable(13));
}

TEST_CASE("collocation: nodal order 2n - 2 on a smooth solution with uniform steps", "[heat][colloc]") {
    // γ1 = 1e-12: the heat coupling runs (every mode, the thermal weights) but p ≈ h_U, so the
    // solution is smooth; v and φ at τ = 0.9, 1.8 (step ends) against a DOP853 run at rtol 1e-14.
    auto ref = first_flight(1e-12, 8, 0.0);
    ref.solver.heat_step = solver::HeatStep::RK;
    ref.solver.rtol = 1e-14;
    ref.solver.atol = 1e-16;
    const auto r = solver::solve(ref);
    REQUIRE(r.ok());
    for (int n : {3, 4}) {
        std::vector<double> err;
        for (double h : {0.9, 0.45, 0.225}) {
            const auto a = solver::solve(first_flight(1e-12, n, h));
            REQUIRE(a.ok());
            err.push_back(std::max(max_abs_diff(a.series.v, r.series.v), max_abs_diff(a.series.phi, r.series.phi)));
        }
        for (std::size_t i = 1; i < err.size(); ++i) {
            const double order = std::log2(err[i - 1] / err[i]);
            INFO("n = " << n << ", errors " << err[i - 1] << " -> " << err[i] << ", order " << order);
            // n = 3: 4.00, 4.00 measured; n = 4: 6.0 on the first halving (then round-off)
            if (n == 3 || i == 1) CHECK(order == Approx(2.0 * n - 2.0).margin(0.3));
        }
    }
}

TEST_CASE("collocation: a flux jump limits uniform steps to order 5/2 (the tau^{3/2} term of p)", "[heat][colloc]") {
    // The step load switches the flux on at τ = 0: p − h_U ~ τ^{3/2}, v ~ τ^{5/2}. With uniform steps
    // the first step's error is O(h^{5/2}) and sets the rate (measured 2.49–2.51 in p, θ and v from
    // h = 0.05 on); the adaptive steps grade towards the jump instead (test below).
    auto ref = first_flight(0.2, 8, 0.0);
    ref.solver.heat_step = solver::HeatStep::RK;
    ref.solver.modes = 400;
    ref.solver.rtol = 1e-13;
    ref.solver.atol = 1e-15;
    const auto r = solver::solve(ref);
    REQUIRE(r.ok());
    std::vector<double> ep, ev;
    for (double h : {0.05, 0.025, 0.0125}) {
        auto pr = first_flight(0.2, 8, h);
        pr.solver.modes = 400;
        const auto a = solver::solve(pr);
        REQUIRE(a.ok());
        ep.push_back(max_abs_diff(a.series.p, r.series.p));
        ev.push_back(max_abs_diff(a.series.v, r.series.v));
    }
    for (std::size_t i = 1; i < ep.size(); ++i) {
        INFO("p " << ep[i - 1] << " -> " << ep[i] << ", v " << ev[i - 1] << " -> " << ev[i]);
        CHECK(std::log2(ep[i - 1] / ep[i]) == Approx(2.5).margin(0.25));
        CHECK(std::log2(ev[i - 1] / ev[i]) == Approx(2.5).margin(0.25));
    }
}

TEST_CASE("collocation: agrees with the DOP853 step on the Figure 3 scene, with and without wear", "[heat][colloc]") {
    for (double kw : {0.0, 0.01}) {
        auto pr = fig3(kw);
        const auto a = solver::solve(pr);
        pr.solver.heat_step = solver::HeatStep::RK;
        const auto b = solver::solve(pr);
        REQUIRE(a.ok());
        REQUIRE(b.ok());
        const double ep = norm(a.series.p, b.series.p), et = norm(a.series.theta, b.series.theta),
                     ew = norm(a.series.wear, b.series.wear);
        REQUIRE(a.events.size() == b.events.size());
        double dt = 0.0;
        for (std::size_t i = 0; i < a.events.size(); ++i) {
            CHECK(a.events[i].kind == b.events[i].kind);
            dt = std::max(dt, std::fabs(a.events[i].tau - b.events[i].tau));
        }
        INFO("kw " << kw << ": p " << ep << ", theta " << et << ", wear " << ew << ", event times " << dt << ", steps "
                   << a.work.steps << " / " << b.work.steps);
        CHECK(ep <= 1e-7);
        CHECK(et <= 1e-6);
        CHECK(ew <= 1e-7);
        CHECK(dt <= 1e-7);
        // The extrema are refined within each step: at least the maximum over a grid of spacing
        // 1e-3 (40 001 points), and above it by no more than a smooth maximum can lie between
        // its points (~f''·(5e-4)²). (The DOP853 step's sampled maxima fall short by ~1e-5.)
        auto fine = fig3(kw);
        fine.outputs.grid_points = 40001;
        fine.outputs.series = {"p", "theta"};
        const auto f = solver::solve(fine);
        REQUIRE(f.ok());
        const double gp = *std::max_element(f.series.p.begin(), f.series.p.end()),
                     gt = *std::max_element(f.series.theta.begin(), f.series.theta.end());
        INFO("p_max " << a.scalars.p_max << " (grid " << gp << ", DOP853 " << b.scalars.p_max << "), theta_max "
                      << a.scalars.theta_max << " (grid " << gt << ", DOP853 " << b.scalars.theta_max << ")");
        CHECK(a.scalars.p_max >= gp - 1e-12);
        CHECK(a.scalars.p_max <= gp + 1e-6);
        CHECK(a.scalars.theta_max >= gt - 1e-12);
        CHECK(a.scalars.theta_max <= gt + 1e-6);
        CHECK(a.scalars.p_max >= b.scalars.p_max - 1e-9);
        // fewer steps than the DOP853 step
        CHECK(a.work.steps * 2 < b.work.steps);
    }
}
