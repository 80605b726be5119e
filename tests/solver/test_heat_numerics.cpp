// Heat numerics on their own (issue 3, phase 1): roots of eq. 25, φ-functions, exact stepping,
// modal kernel with its tails, the PDE by diagonalisation and by Radau IIA, against the step
// responses of eq. 24.
#include <gsl/gsl_sf_bessel.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tribomc/solver/heat.hpp"

using namespace tribomc::solver::heat;

namespace {

double order(double e1, double e2, double n1, double n2) { return std::log(e1 / e2) / std::log(n2 / n1); }

// On/off flux: Q0 on [0, t1), 0 after; reference from G of eq. 24 with 20000 roots.
struct OnOff {
    HeatParams hp;
    double t1 = 1.0, Q0 = 2.5;
    std::vector<double> roots;
    explicit OnOff(HeatParams h) : hp(h), roots(robin_roots(h.Bi, 20000)) {}
    PrescribedFlux flux() const {
        const double a = t1, q = Q0;
        return {[a, q](double t) { return t < a ? q : 0.0; }, {0.0, t1}};
    }
    double p(double t) const {
        const double c = 2.0 * hp.gamma1 / hp.omega_t * Q0;
        return c * (G_p(hp, roots, t) - (t > t1 ? G_p(hp, roots, t - t1) : 0.0));
    }
    double theta(double t) const {
        const double c = hp.gamma1 / hp.omega_t * Q0;
        return c * (G_theta(hp, roots, t) - (t > t1 ? G_theta(hp, roots, t - t1) : 0.0));
    }
};

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-3); }

}  // namespace

TEST_CASE("heat: eq. 25 roots match the published tables for Bi = 1 and 10", "[heat]") {
    // Incropera & DeWitt, table 5.1 (infinite cylinder), and Carslaw & Jaeger app. IV.
    const auto r1 = robin_roots(1.0, 3);
    CHECK(r1[0] == Approx(1.2558).margin(5e-5));
    CHECK(r1[1] == Approx(4.0795).margin(5e-5));
    CHECK(r1[2] == Approx(7.1558).margin(5e-5));
    const auto r10 = robin_roots(10.0, 3);
    CHECK(r10[0] == Approx(2.1795).margin(5e-5));
    CHECK(r10[1] == Approx(5.0332).margin(5e-5));
    CHECK(r10[2] == Approx(7.9569).margin(5e-5));
}

TEST_CASE("heat: roots lie in the interlacing brackets, solve eq. 25 and are the only sign changes", "[heat]") {
    for (double Bi : {1e-3, 0.1, 1.0, 10.0, 1e3}) {
        const int M = 5000;
        const auto r = robin_roots(Bi, M);
        REQUIRE(static_cast<int>(r.size()) == M);
        for (int m = 1; m <= M; ++m) {
            const double lo = m == 1 ? 0.0 : gsl_sf_bessel_zero_J1(static_cast<unsigned>(m - 1));
            const double hi = gsl_sf_bessel_zero_J0(static_cast<unsigned>(m));
            const double mu = r[m - 1];
            INFO("Bi = " << Bi << ", m = " << m);
            REQUIRE(mu > lo);
            REQUIRE(mu < hi);
            // |f| relative to the size of its terms, i.e. a root to a few ulps.
            // Newton correction |f/f'| (f' = −Bi·J1 − μ·J0) below a few ulps of μ.
            const double fp = -Bi * gsl_sf_bessel_J1(mu) - mu * gsl_sf_bessel_J0(mu);
            REQUIRE(std::fabs(robin_residual(Bi, mu) / fp) <= 1e-14 * mu);
        }
        // The interlacing claim itself: j_{1,m-1} < j_{0,m} < j_{1,m}, and one sign change of f per
        // bracket (dense sampling of the first 40), none between brackets.
        for (int m = 1; m <= 40; ++m) {
            const double lo = m == 1 ? 0.0 : gsl_sf_bessel_zero_J1(static_cast<unsigned>(m - 1));
            const double hi = gsl_sf_bessel_zero_J1(static_cast<unsigned>(m));
            REQUIRE(gsl_sf_bessel_zero_J0(static_cast<unsigned>(m)) > lo);
            REQUIRE(gsl_sf_bessel_zero_J0(static_cast<unsigned>(m)) < hi);
            int changes = 0;
            double prev = robin_residual(Bi, lo + 1e-9);
            for (int i = 1; i <= 400; ++i) {
                const double x = lo + 1e-9 + (hi - lo - 2e-9) * i / 400.0;
                const double f = robin_residual(Bi, x);
                if (f * prev < 0.0) ++changes;
                prev = f;
            }
            INFO("Bi = " << Bi << ", interval (j1," << m - 1 << ", j1," << m << ")");
            CHECK(changes == 1);
        }
    }
}

TEST_CASE("heat: roots in the limits Bi -> 0 and Bi -> infinity", "[heat]") {
    const double Bi = 1e-3;
    const auto r = robin_roots(Bi, 3);
    CHECK(r[0] == Approx(std::sqrt(2.0 * Bi) * (1.0 - Bi / 8.0)).epsilon(1e-6));  // small-μ expansion
    CHECK(r[1] - gsl_sf_bessel_zero_J1(1) == Approx(Bi / gsl_sf_bessel_zero_J1(1)).epsilon(1e-3));
    const auto R = robin_roots(1e3, 3);
    for (int m = 1; m <= 3; ++m) {
        const double j0 = gsl_sf_bessel_zero_J0(static_cast<unsigned>(m));
        CHECK(j0 - R[m - 1] == Approx(j0 / 1e3).epsilon(2e-2));  // μ_m ≈ j0m(1 − 1/Bi)
    }
    // 20 000 roots at both extremes, still increasing and separated by ≈ π.
    for (double b : {1e-3, 1e3}) {
        const auto big = robin_roots(b, 20000);
        CHECK(big.back() - big[big.size() - 2] == Approx(M_PI).epsilon(1e-6));
    }
}

TEST_CASE("heat: closed sums converge at the expected rates", "[heat]") {
    for (double Bi : {1e-3, 1.0, 10.0, 1e3}) {
        const auto r = robin_roots(Bi, 20000);
        auto sums = [&](int M, double& st, double& sp) {
            st = sp = 0.0;
            for (int m = M; m-- > 0;) {
                const double d = Bi * Bi + r[m] * r[m];
                st += 2.0 / d;
                sp += 2.0 * Bi / (r[m] * r[m] * d);
            }
        };
        double st, sp;
        sums(20000, st, sp);
        // Tail of Σ2/(Bi²+μ²) is ≈ Σ 2/μ_m² ≈ 2/(π²M) once μ_M ≫ Bi.
        INFO("Bi = " << Bi);
        CHECK((1.0 / Bi - st) == Approx(2.0 / (M_PI * M_PI * 20000)).epsilon(0.02));
        CHECK(std::fabs(0.5 / Bi - sp) * Bi < 1e-8);
        double st1, sp1, st2, sp2;
        sums(100, st1, sp1);
        sums(200, st2, sp2);
        if (Bi <= 10.0) {
            CHECK(order(1.0 / Bi - st1, 1.0 / Bi - st2, 100, 200) == Approx(1.0).margin(0.05));
            CHECK(order(0.5 / Bi - sp1, 0.5 / Bi - sp2, 100, 200) == Approx(3.0).margin(0.35));
        }
    }
    // MODEL.md: at Bi = 1e3 even 20 000 roots leave Σ2/(Bi²+μ²) about 1 % short.
    const auto r = robin_roots(1e3, 20000);
    double st = 0.0;
    for (int m = 20000; m-- > 0;) st += 2.0 / (1e6 + r[m] * r[m]);
    CHECK((1e-3 - st) / 1e-3 == Approx(0.01).epsilon(0.05));
}

TEST_CASE("heat: the large-mu index map reproduces the roots", "[heat]") {
    for (double Bi : {1e-3, 1.0, 10.0, 1e3}) {
        const auto r = robin_roots(Bi, 2000);
        double worst = 0.0;
        for (int m = 60; m <= 2000; ++m) worst = std::max(worst, std::fabs(robin_index(Bi, r[m - 1]) - m));
        INFO("Bi = " << Bi);
        CHECK(worst < 2e-6);
    }
}

TEST_CASE("heat: phi functions are accurate to round-off for all arguments", "[heat]") {
    double out[14];
    for (double x : {0.0, 1e-9, 1e-3, 0.3, 1.0, 2.5, 6.9, 10.0, 12.5, 13.01, 20.0, 55.0, 300.0, 1e4, 1e9}) {
        phi_functions(x, 13, out);
        for (int k = 0; k <= 13; ++k) {
            long double ref;
            if (x < 40.0) {
                // φ_k(−x) = e^{−x}·Σ_j x^j/(j!·(k−1)!·(j+k)) (k ≥ 1): positive terms, no cancellation.
                if (k == 0) {
                    ref = expl(-static_cast<long double>(x));
                } else {
                    long double f = 1, t = 1, s = 0;
                    for (int i = 1; i < k; ++i) f *= i;
                    for (int j = 0; j < 400; ++j) {
                        s += t / (f * (j + k));
                        t *= static_cast<long double>(x) / (j + 1);
                    }
                    ref = expl(-static_cast<long double>(x)) * s;
                }
            } else {
                // (e^z − Σ_{j<k} z^j/j!)/z^k: for x ≥ 40 the sum's terms grow, no cancellation.
                long double z = -static_cast<long double>(x), s = 0, t = 1;
                for (int j = 0; j < k; ++j) {
                    s += t;
                    t *= z / (j + 1);
                }
                ref = (expl(z) - s) / powl(z, k);
                if (k == 0 && x > 700.0) continue;  // e^{−x} underflows in double: 0 is right
            }
            INFO("x = " << x << ", k = " << k);
            CHECK(std::fabs(static_cast<double>((out[k] - ref) / ref)) < 2e-14);
        }
    }
}

TEST_CASE("heat: exact stepping is exact for polynomial flux and stable for any lambda*h", "[heat]") {
    // Q(σ) = 1 + 2σ − 2σ² on a step: one step equals 64 substeps (semigroup) to round-off.
    const std::vector<double> q = {1.0, 2.0, -2.0};
    double work[8];
    for (double lam : {0.0, 1e-6, 0.5, 30.0, 1e4, 1e12}) {
        const double h = 0.1;
        const double one = advance_mode(0.7, lam, h, q.data(), 3, work);
        double a = 0.7;
        const int n = 64;
        for (int i = 0; i < n; ++i) {
            const double s0 = static_cast<double>(i) / n, d = 1.0 / n;
            // Q on the substep in its own σ': Q(s0 + dσ') expanded.
            const double c0 = 1 + 2 * s0 - 2 * s0 * s0, c1 = (2 - 4 * s0) * d, c2 = -2 * d * d;
            const double qq[3] = {c0, c1, c2};
            a = advance_mode(a, lam, h / n, qq, 3, work);
        }
        INFO("lambda = " << lam);
        CHECK(one == Approx(a).epsilon(1e-13));
        CHECK(std::isfinite(one));
    }
    // λ·h → ∞: a → Q(end)/λ − Q'(end)/λ² …
    const double lam = 1e9;
    CHECK(advance_mode(5.0, lam, 0.1, q.data(), 3, work) == Approx(1.0 / lam).epsilon(1e-6));
    // λ = 0: a = a0 + ∫Q = 0.7 + 0.1·(1 + 1 − 2/3).
    CHECK(advance_mode(0.7, 0.0, 0.1, q.data(), 3, work) == Approx(0.7 + 0.1 * (4.0 / 3.0)).epsilon(1e-15));
}

TEST_CASE("heat: step polynomials reproduce smooth fluxes", "[heat]") {
    const auto P = fit_step([](double t) { return 1.0 + t * t * t; }, 2.0, 0.5, 6);
    for (double t : {2.0, 2.1, 2.37, 2.5}) CHECK(P(t) == Approx(1.0 + t * t * t).epsilon(1e-14));
    const auto E = fit_step([](double t) { return std::exp(-3.0 * t); }, 0.0, 0.2, 12);
    for (double t : {0.0, 0.05, 0.2}) CHECK(E(t) == Approx(std::exp(-3.0 * t)).epsilon(1e-14));
    double c[12];
    E.rescale(0.1, c);
    double s = 0;
    for (int k = 11; k >= 0; --k) s = s * 1.0 + c[k];
    CHECK(s == Approx(std::exp(-0.3)).epsilon(1e-14));
}

TEST_CASE("heat: every kernel has the exact steady state gamma1/(omega_t*Bi)", "[heat]") {
    for (double Bi : {1e-3, 1.0, 10.0, 1e3}) {
        const HeatParams hp{Bi, 0.1, 0.2};
        const double exact = hp.gamma1 / (hp.omega_t * Bi);
        for (Tail t : {Tail::QuasiStatic, Tail::Memory}) {
            ModalOptions o;
            o.tail = t;
            const Kernel k = modal_kernel(hp, o);
            INFO("Bi = " << Bi << ", tail = " << static_cast<int>(t));
            CHECK(k.steady_p() == Approx(exact).epsilon(1e-11));
            CHECK(k.steady_theta() == Approx(exact).epsilon(1e-11));
        }
        const Kernel pk = pde_kernel(hp, 32);
        // The eigensolver's absolute error ε·‖A‖ is felt in λ_1 ≈ 2Bi·ω̃ when Bi is tiny.
        CHECK(pk.steady_p() == Approx(exact).epsilon(Bi < 0.01 ? 1e-8 : 1e-10));
        CHECK(pk.steady_theta() == Approx(exact).epsilon(Bi < 0.01 ? 1e-8 : 1e-10));
    }
}

TEST_CASE("heat: short-time asymptotics of eq. 26", "[heat]") {
    OnOff ref(HeatParams{10.0, 0.1, 0.2});
    ModalOptions o;  // defaults: 60 modes, memory tail
    const Kernel k = modal_kernel(ref.hp, o, ref.roots);
    const std::vector<double> times = {1e-7, 1e-6, 1e-5};
    const auto s = kernel_solve(k, ref.flux(), times, 0.05);
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i], c = ref.hp.gamma1 / ref.hp.omega_t * ref.Q0;
        const double lead = c * 2.0 * std::sqrt(ref.hp.omega_t * t / M_PI);
        // next term of the expansion: −(Bi − ½)ω̃τ (relative size ≈ (Bi − ½)√(πω̃τ)/2).
        const double next = -c * (ref.hp.Bi - 0.5) * ref.hp.omega_t * t;
        INFO("tau = " << t);
        CHECK(s.theta[i] == Approx(lead).epsilon(0.02));
        CHECK(std::fabs(s.theta[i] - lead - next) < 0.05 * std::fabs(next));
        // G_p ≈ ω̃τ; with the heat lost through the surface, p_th ≈ 2γ1Qτ·(1 − (4/3)Bi·√(ω̃τ/π)).
        const double p1 = 2.0 * ref.hp.gamma1 * ref.Q0 * t, corr = -(4.0 / 3.0) * ref.hp.Bi * std::sqrt(ref.hp.omega_t * t / M_PI);
        CHECK(s.p[i] == Approx(p1).epsilon(0.02));
        CHECK(std::fabs(s.p[i] / p1 - 1.0 - corr) < 0.05 * std::fabs(corr));
    }
}

TEST_CASE("heat: modal truncation orders (p ~ M^-3, theta ~ M^-1, memory tail ~ M^-3)", "[heat]") {
    OnOff ref(HeatParams{10.0, 0.1, 0.2});
    const std::vector<double> times = {0.5, 1.0 + 1e-6, 1.0 + 1e-4};
    auto errs = [&](int M, Tail tail, double& ep, double& et_steady, double& et_jump) {
        ModalOptions o;
        o.modes = M;
        o.tail = tail;
        const auto s = kernel_solve(modal_kernel(ref.hp, o, ref.roots), ref.flux(), times, 0.05);
        ep = std::fabs(s.p[1] - ref.p(times[1]));
        et_steady = std::fabs(s.theta[0] - ref.theta(times[0]));
        et_jump = std::fabs(s.theta[1] - ref.theta(times[1]));
    };
    double p1, s1, j1, p2, s2, j2;
    errs(50, Tail::None, p1, s1, j1);
    errs(100, Tail::None, p2, s2, j2);
    CHECK(order(p1, p2, 50, 100) == Approx(3.0).margin(0.2));
    CHECK(order(s1, s2, 50, 100) == Approx(1.0).margin(0.1));
    errs(20, Tail::Memory, p1, s1, j1);
    errs(60, Tail::Memory, p2, s2, j2);
    CHECK(order(j1, j2, 20, 60) > 2.5);
    CHECK(j2 < 2e-8);  // absolute, 1e-6 after the jump, at the default settings
    CHECK(p2 < 1e-11);
}

TEST_CASE("heat: the quasi-static tail misses theta after a jump, the memory tail does not", "[heat]") {
    // MODEL.md: with 100 modes θ(1,·) is off by ~3e-2 at 1e-6 after a jump and ~3e-3 at 1e-4.
    OnOff ref(HeatParams{10.0, 0.1, 0.2});
    const std::vector<double> times = {1.0 + 1e-6, 1.0 + 1e-4, 1.0 + 1e-2, 3.0};
    ModalOptions o;
    o.modes = 100;
    o.tail = Tail::QuasiStatic;
    const auto q = kernel_solve(modal_kernel(ref.hp, o, ref.roots), ref.flux(), times, 0.05);
    o.tail = Tail::Memory;
    const auto m = kernel_solve(modal_kernel(ref.hp, o, ref.roots), ref.flux(), times, 0.05);
    CHECK(rel(q.theta[0], ref.theta(times[0])) > 1e-2);
    CHECK(rel(q.theta[0], ref.theta(times[0])) < 5e-2);
    CHECK(rel(q.theta[1], ref.theta(times[1])) > 1e-3);
    CHECK(rel(q.theta[1], ref.theta(times[1])) < 5e-3);
    CHECK(rel(q.p[0], ref.p(times[0])) < 5e-6);
    for (std::size_t i = 0; i < times.size(); ++i) {
        CHECK(rel(m.theta[i], ref.theta(times[i])) < 1e-8);
        CHECK(rel(m.p[i], ref.p(times[i])) < 1e-11);
    }
}

TEST_CASE("heat: PDE kernel converges spectrally and agrees with the modal method", "[heat]") {
    OnOff ref(HeatParams{10.0, 0.1, 0.2});
    // Not at the jump itself: there the PDE's boundary value has a feed-through jump β·ΔQ = O(N^-2).
    const std::vector<double> times = {0.3, 0.999, 1.0 + 1e-2, 1.1, 2.0};
    ModalOptions o;
    const auto m = kernel_solve(modal_kernel(ref.hp, o, ref.roots), ref.flux(), times, 0.05);
    double prev = 1.0;
    for (int N : {12, 16, 24, 32}) {
        const Kernel k = pde_kernel(ref.hp, N);
        CHECK(k.lambda[0] == Approx(ref.roots[0] * ref.roots[0] * ref.hp.omega_t).epsilon(1e-9));
        const auto s = kernel_solve(k, ref.flux(), times, 0.05);
        double e = 0.0;
        for (std::size_t i = 0; i < times.size(); ++i)
            e = std::max({e, rel(s.theta[i], m.theta[i]), rel(s.p[i], m.p[i])});
        INFO("N = " << N << ", error " << e);
        CHECK(e < prev);
        if (N >= 24) CHECK(e < 1e-6);
        prev = e;
    }
    CHECK(prev < 1e-8);
}

TEST_CASE("heat: Radau IIA in time agrees with the diagonalised PDE and converges", "[heat]") {
    OnOff ref(HeatParams{10.0, 0.1, 0.2});
    const std::vector<double> times = {0.5, 1.0, 1.5, 3.0};
    const Kernel k = pde_kernel(ref.hp, 24);
    const auto d = kernel_solve(k, ref.flux(), times, 0.05);
    std::vector<double> err;
    for (double h : {0.02, 0.01, 0.005}) {
        const auto r = pde_radau_solve(ref.hp, 24, ref.flux(), times, h);
        double e = 0.0;
        for (std::size_t i = 0; i < times.size(); ++i)
            e = std::max({e, std::fabs(r.theta[i] - d.theta[i]), std::fabs(r.p[i] - d.p[i])});
        err.push_back(e);
    }
    // Stiff order of Radau IIA(3) with the flux jump: ≥ 3 (stage order); 5 for smooth data.
    CHECK(order(err[0], err[1], 1, 2) > 2.8);
    CHECK(order(err[1], err[2], 1, 2) > 2.8);
    CHECK(err[2] < 1e-7);
}

TEST_CASE("heat: modal and PDE agree at the extreme Biot numbers", "[heat]") {
    for (double Bi : {1e-3, 1e3}) {
        HeatParams hp{Bi, 0.1, 0.2};
        PrescribedFlux f{[](double t) { return 1.0 + 0.5 * std::sin(3.0 * t); }, {0.0}};
        const std::vector<double> times = {0.1, 0.5, 1.0, 5.0, 20.0};
        ModalOptions o;
        const auto m = kernel_solve(modal_kernel(hp, o), f, times, 0.05);
        const auto p = kernel_solve(pde_kernel(hp, 48), f, times, 0.05);
        for (std::size_t i = 0; i < times.size(); ++i) {
            INFO("Bi = " << Bi << ", tau = " << times[i]);
            CHECK(rel(m.theta[i], p.theta[i]) < 1e-6);
            CHECK(rel(m.p[i], p.p[i]) < 1e-6);
        }
    }
}
