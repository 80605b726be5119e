// The collocation step of the heat-coupled system (solver.heat_step = "collocation", the default):
// its Gauss–Lobatto tables, its convergence order with uniform steps (2n − 2 at the nodes on a
// smooth solution; 5/2 from a flux jump, the rate the τ^{3/2} term of p allows; the first step in
// √τ that removes that limit), its kernel responses ψ_α to the half-integer powers, and agreement
// with the independent DOP853 step on the Figure 3 scene. The hard cases (test_heat_hard.cpp) run
// both steps too.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "../../src/solver/colloc.hpp"
#include "../../src/solver/psi.hpp"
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
    pr.solver.colloc_sqrt_start = false;  // the plain rule on every step (the test below: with it)
    pr.solver.colloc_rtol = 1e-12;        // the fixed-point iteration converges to this (not the error control)
    pr.outputs.grid_start = 0.0;
    pr.outputs.grid_stop = 1.8;
    pr.outputs.grid_points = 3;
    pr.classify.window = 0.5;
    return pr;
}

// The first flight with heat (γ1 = 0.2) by modal M = 400 on the DOP853 step at rtol 1e-13.
solver::SampleResult first_flight_reference() {
    auto ref = first_flight(0.2, 8, 0.0);
    ref.solver.heat_step = solver::HeatStep::RK;
    ref.solver.modes = 400;
    ref.solver.rtol = 1e-13;
    ref.solver.atol = 1e-15;
    return solver::solve(ref);
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
    return a.size() == b.size() ? e : INFINITY;
}

// ψ_α(x) = ∫₀¹ e^{−x(1−t)}·t^α dt by adaptive quadrature, in u = √(1 − t) (smooth for half-integer
// α too) over the part where the integrand is above e^{−60}.
double psi_quad(double x, double alpha) {
    struct P {
        double x, a;
    } prm{x, alpha};
    gsl_function f;
    f.function = [](double u, void* v) {
        const auto* q = static_cast<const P*>(v);
        const double t = 1.0 - u * u;
        return std::exp(-q->x * u * u) * std::pow(t, q->a) * 2.0 * u;
    };
    f.params = &prm;
    const double umax = std::sqrt(std::min(1.0, 60.0 / x));
    gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
    double r = 0.0, e = 0.0;
    // asks for 1e-15; the 61-point rule on this smooth integrand gets there even where its
    // estimate cannot show it (GSL's "tolerance cannot be achieved"): the handler is off for it
    const gsl_error_handler_t* old = gsl_set_error_handler_off();
    gsl_integration_qag(&f, 0.0, umax, 0.0, 2e-14, 1000, GSL_INTEG_GAUSS61, w, &r, &e);
    gsl_set_error_handler(old);
    gsl_integration_workspace_free(w);
    return r;
}

}  // namespace

TEST_CASE("collocation: the fast Dawson integral against GSL's", "[heat][colloc]") {
    // Measured: 2.5e-15 at most, near y = 3.95, where against 40-digit quadrature GSL errs by 8e-16
    // and the fit (to GSL's values) by 1.9e-15; elsewhere both are within 6.5e-16 of it.
    double worst = 0.0;
    for (int i = 0; i <= 200000; ++i) {
        const double y = 0.5 * std::pow(400.0, i / 200000.0);  // 0.5 … 200, every panel and the tail
        const double g = gsl_sf_dawson(y);
        worst = std::max(worst, std::fabs(solver::detail::dawson(y) - g) / g);
    }
    INFO("worst relative difference " << worst);
    CHECK(worst <= 3e-15);
}

TEST_CASE("collocation: kernel responses psi to integer and half-integer powers", "[heat][colloc]") {
    // psi.hpp's three regimes (Taylor below x = 1, the forward recurrences, the asymptotic series
    // from x = 40) and its mode-parallel form against adaptive quadrature.
    for (bool half : {false, true}) {
        double worst[13] = {};
        for (double x : {1e-9, 1e-4, 0.01, 0.3, 0.999, 1.0, 1.7, 4.0, 12.0, 39.9, 40.0, 150.0, 1e4, 1e8}) {
            double pm[13], e = 0.0;
            solver::detail::psi_mode(x, half, 12, pm, &e);
            CHECK(e == Approx(std::exp(-x)).epsilon(1e-15).margin(1e-300));
            // (two equal modes: a one-element Eigen map trips GCC's -Warray-bounds on the packet path)
            double xs[2] = {x, x}, rs[2] = {1.0 / x, 1.0 / x}, es[2] = {std::exp(-x), std::exp(-x)}, wi[2], wh[2], pc[13] = {};
            if (x >= 1.0)
                solver::detail::psi_columns(2, xs, rs, es, half, 12, wi, wh, [&](int m, const auto& v) { pc[m] = v(1); });
            for (int m = 0; m <= 12; ++m) {
                const double a = half ? 0.5 * m : m, q = psi_quad(x, a);
                double err = std::fabs(pm[m] - q) / q;
                if (x >= 1.0) err = std::max(err, std::fabs(pc[m] - q) / q);
                if (x >= solver::detail::kPsiDead) err = std::max(err, std::fabs(solver::detail::psi_asym(x, half, m) - q) / q);
                worst[m] = std::max(worst[m], err);
            }
        }
        // The forward recurrence from x = 1 amplifies round-off by up to Γ(α+1) (measured, integer
        // powers: 2.3e-16 at m = 0, 5.6e-13 at m = 7 (the default 8 nodes), 8.3e-8 at m = 12;
        // half-integer powers: at most 7.0e-14 up to m = 12).
        for (int m = 0; m <= 12; ++m) {
            INFO("half " << half << ", m = " << m << ": worst relative error " << worst[m]);
            CHECK(worst[m] <= 1e-14 * std::max(1.0, std::tgamma((half ? 0.5 * m : m) + 1.0)));
        }
    }
}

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
    const auto r = first_flight_reference();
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

TEST_CASE("collocation: the first step in sqrt(tau) after the flux jump", "[heat][colloc]") {
    // The same scene and reference as above. The first step as a polynomial in s = √τ represents
    // the τ^{k+1/2} terms the flux jump leaves in p, θ and v: with uniform steps h = 0.1 it reaches
    // the reference's own accuracy (measured p 3.2e-13, v 1.9e-12, θ 3.7e-13, flat down to
    // h = 0.00625), where the plain first step errs by p 4.2e-9, v 5.9e-8, θ 1.2e-8 and converges
    // at the 5/2 rate of the test above.
    const auto r = first_flight_reference();
    REQUIRE(r.ok());
    double e[2][3];
    for (bool sq : {false, true}) {
        auto pr = first_flight(0.2, 8, 0.1);
        pr.solver.modes = 400;
        pr.solver.colloc_sqrt_start = sq;
        const auto a = solver::solve(pr);
        REQUIRE(a.ok());
        e[sq][0] = max_abs_diff(a.series.p, r.series.p);
        e[sq][1] = max_abs_diff(a.series.v, r.series.v);
        e[sq][2] = max_abs_diff(a.series.theta, r.series.theta);
    }
    INFO("plain: p " << e[0][0] << ", v " << e[0][1] << ", theta " << e[0][2] << "; sqrt start: p " << e[1][0] << ", v "
                     << e[1][1] << ", theta " << e[1][2]);
    CHECK(e[1][0] <= 1e-11);
    CHECK(e[1][1] <= 1e-10);
    CHECK(e[1][2] <= 1e-11);
    for (int c = 0; c < 3; ++c) CHECK(e[0][c] >= 1e3 * e[1][c]);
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
