// Roots of eq. 25, Bi·J0(μ) − μ·J1(μ) = 0, with GSL's Bessel functions and Brent's method.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_bessel.h>

#include <cfloat>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "tribomc/solver/heat.hpp"

namespace tribomc::solver::heat {

double robin_residual(double Bi, double mu) {
    return Bi * gsl_sf_bessel_J0(mu) - mu * gsl_sf_bessel_J1(mu);
}

double robin_index(double Bi, double mu, double* dx_dmu) {
    // Hankel asymptotics: J0 ∝ cos χ + sin χ/(8μ), J1 ∝ sin χ + 3cos χ/(8μ), χ = μ − π/4, so eq. 25
    // reads tan χ = (Bi − 3/8)/(μ − Bi/(8μ)) = R(μ), and root m has χ = (m − 1)π + atan R.
    const double d = mu - Bi / (8.0 * mu);
    const double R = (Bi - 0.375) / d;
    if (dx_dmu) {
        const double dd = 1.0 + Bi / (8.0 * mu * mu);
        const double dR = -(Bi - 0.375) * dd / (d * d);
        *dx_dmu = (1.0 - dR / (1.0 + R * R)) / M_PI;
    }
    return 1.0 + (mu - M_PI / 4.0 - std::atan(R)) / M_PI;
}

namespace {
struct RootParams {
    double Bi;
};
double f_gsl(double mu, void* p) { return robin_residual(static_cast<RootParams*>(p)->Bi, mu); }
}  // namespace

namespace {

std::vector<double> compute_roots(double Bi, int count) {
    std::vector<double> mu;
    if (count <= 0) return mu;
    mu.reserve(static_cast<std::size_t>(count));
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> s(
        gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
    RootParams rp{Bi};
    gsl_function F{&f_gsl, &rp};
    for (int m = 1; m <= count; ++m) {
        // Bracket (j_{1,m−1}, j_{0,m}): f(j_{1,m−1}) = Bi·J0(j_{1,m−1}) has the sign (−1)^{m−1} of
        // J0 between j_{0,m−1} and j_{0,m}; f(j_{0,m}) = −j_{0,m}·J1(j_{0,m}) the opposite one.
        const double lo = (m == 1) ? 0.0 : gsl_sf_bessel_zero_J1(static_cast<unsigned>(m - 1));
        const double hi = gsl_sf_bessel_zero_J0(static_cast<unsigned>(m));
        const double flo = robin_residual(Bi, lo), fhi = robin_residual(Bi, hi);
        if (!(flo * fhi < 0.0)) {
            // Only when the root sits within round-off of a bracket end: Bi ≪ 1 and huge m (the
            // root is j_{1,m−1} + Bi/j_{1,m−1} + O(Bi²/μ³)), or Bi ≫ 1 (root → j_{0,m}).
            double r = (std::fabs(flo) < std::fabs(fhi)) ? lo + Bi / std::max(lo, 1.0) : hi;
            if (r > hi) r = hi;
            mu.push_back(r);
            continue;
        }
        int status = gsl_root_fsolver_set(s.get(), &F, lo, hi);
        double r = 0.5 * (lo + hi);
        for (int it = 0; it < 200 && status == GSL_SUCCESS; ++it) {
            status = gsl_root_fsolver_iterate(s.get());
            if (status != GSL_SUCCESS) break;
            r = gsl_root_fsolver_root(s.get());
            const double a = gsl_root_fsolver_x_lower(s.get()), b = gsl_root_fsolver_x_upper(s.get());
            status = gsl_root_test_interval(a, b, 0.0, 4.0 * DBL_EPSILON);
            if (status == GSL_SUCCESS) break;
            if (status != GSL_CONTINUE) break;
            status = GSL_SUCCESS;
        }
        if (status != GSL_SUCCESS) {
            gsl_set_error_handler(old);
            throw std::runtime_error("robin_roots: Brent failed for root " + std::to_string(m) +
                                     " at Bi = " + std::to_string(Bi) + ": " + gsl_strerror(status));
        }
        mu.push_back(r);
    }
    gsl_set_error_handler(old);
    return mu;
}

}  // namespace

std::vector<double> robin_roots(double Bi, int count) {
    if (!(Bi > 0.0) || !std::isfinite(Bi)) throw std::invalid_argument("robin_roots: Bi must be > 0 and finite");
    if (count <= 0) return {};
    // Each root depends on Bi and its index only: the last Bi's roots (per thread) serve every
    // sample of an ensemble with a fixed Biot number (the root search was ~1/3 of a Figure 3
    // sample's set-up, 0.13 ms).
    thread_local double cached_bi = 0.0;
    thread_local std::vector<double> cached;
    if (!(Bi == cached_bi && static_cast<int>(cached.size()) >= count)) {
        cached = compute_roots(Bi, count);
        cached_bi = Bi;
    }
    return {cached.begin(), cached.begin() + count};
}

}  // namespace tribomc::solver::heat
