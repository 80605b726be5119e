// Frictional heat in the shaft (MODEL.md "Contact pressure, wear and temperature", paper eqs.
// 19–26): the numerics behind the heat couplings, usable on their own with a prescribed flux.
//
// Every method here is written in one "kernel" form. With the heat flux Q(τ) and states
//     a_j' = −λ_j·a_j + Q(τ),   a_j(0) = 0,
// the thermal part of the contact pressure and the surface temperature are
//     p_th(τ) = 2∫₀¹θ r dr = Σ_j wp_j·a_j(τ) + qp·Q(τ),    θ(1,τ) = Σ_j wt_j·a_j(τ) + qt·Q(τ).
//  - Modal (eqs. 22–25): λ_m = μ_m²ω̃, wp = 4γ1·Bi/(Bi² + μ_m²), wt = 2γ1·μ_m²/(Bi² + μ_m²) for the
//    M Bessel modes; the modes beyond M are either dropped (tail none), replaced by their
//    quasi-static value (qp, qt from the closed sums Σ2/(Bi²+μ²) = 1/Bi, Σ2Bi/(μ²(Bi²+μ²)) = 0.5/Bi),
//    or (tail memory) by a few pseudo-modes: a Gauss–Legendre quadrature, over geometric panels
//    in μ, of the continuous (Euler–Maclaurin midpoint) version of the tail sum
//    Σ_{m>M} c(μ_m)·e^{−μ_m²ω̃t} ≈ ∫_{M+½}^∞ c(μ(x))·e^{−μ(x)²ω̃t} dx, with μ(x) from the large-μ
//    form of eq. 25. That resolves the weakly singular θ-kernel (~t^{-1/2}) down to t ≈ tail_tmin
//    after a flux jump; what the quadrature leaves of the closed sums is kept quasi-statically,
//    so the steady state stays exact.
//  - PDE (method of lines): Chebyshev collocation of θ_τ = ω̃(θ_rr + θ_r/r) in s = r² (θ is even
//    in r), Robin row eliminated, the N×N operator diagonalised once: its eigenpairs are the λ_j
//    and weights, and the algebraic boundary row gives a direct feed-through qp, qt. In time this
//    is exact (exponential) integration of the semi-discrete system, i.e. implicit and stable for
//    any step. pde_radau_solve() integrates the same semi-discrete system with Radau IIA instead
//    (an independent time integrator, for tests).
// States are advanced EXACTLY over a step on which Q is a polynomial (φ-functions).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace tribomc::solver::heat {

/// The heat parameters of one sample (canonical names, MODEL.md).
struct HeatParams {
    double Bi = 10.0;       // Biot number, > 0
    double omega_t = 0.1;   // ω̃, > 0
    double gamma1 = 0.2;    // γ1 ≥ 0
};

// ---- eq. 25 ------------------------------------------------------------------------------------

/// The first `count` positive roots μ_1 < μ_2 < … of Bi·J0(μ) − μ·J1(μ) = 0 (eq. 25), Bi > 0.
/// Root m lies in the bracket (j_{1,m−1}, j_{0,m}) (j_{1,0} = 0): f changes sign there because the
/// zeros of J0 and J1 interlace, 0 < j_{0,1} < j_{1,1} < j_{0,2} < …; each root is then found by
/// Brent's method (GSL) to a few ulps. As Bi → 0 the roots tend to j_{1,m−1} (μ_1 ≈ √(2Bi)), as
/// Bi → ∞ to j_{0,m}. Throws std::runtime_error only if GSL fails (not seen for Bi ∈ [1e-6, 1e6]).
std::vector<double> robin_roots(double Bi, int count);

/// f(μ) = Bi·J0(μ) − μ·J1(μ).
double robin_residual(double Bi, double mu);

/// Large-μ form of eq. 25 as an explicit map from μ to the (continuous) root index x:
///   x(μ) = 1 + (μ − π/4 − atan((Bi − 3/8)/(μ − Bi/(8μ))))/π,
/// from the two-term Hankel asymptotics of J0, J1; x(μ_m) = m up to O(μ_m^−3). Also dx/dμ.
double robin_index(double Bi, double mu, double* dx_dmu = nullptr);

// ---- φ-functions and exact stepping --------------------------------------------------------------

/// φ_k(−x), k = 0..kmax, for x ≥ 0: φ_0 = e^{−x}, φ_{k+1}(z) = (φ_k(z) − 1/k!)/z. Stable for all x:
/// forward recurrence for k ≤ x, Taylor series at the top and backward recurrence for k > x.
void phi_functions(double x, int kmax, double* out);

/// a(t0 + Δ) for a' = −λa + Q with Q(t0 + Δσ) = Σ_k q[k]·σ^k (σ ∈ [0,1], k = 0..n−1), exactly:
///   e^{−λΔ}·a0 + Δ·Σ_k q[k]·k!·φ_{k+1}(−λΔ).
/// `work` needs n + 1 doubles.
double advance_mode(double a0, double lambda, double delta, const double* q, int n, double* work);

/// Polynomial in σ = (t − t0)/h on [t0, t0 + h]: coefficients of the monomials σ^k.
struct StepPoly {
    double t0 = 0.0, h = 0.0;
    std::vector<double> c;  // c[k], k = 0..degree
    double operator()(double t) const;
    /// The same polynomial re-expressed on [t0, t0 + Δ] (σ' = (t − t0)/Δ): c[k]·(Δ/h)^k.
    void rescale(double delta, double* out) const;
};

/// Interpolate f on [t0, t0 + h] at `nodes` Chebyshev points of the first kind (interior points,
/// so a jump exactly at an end of the step is never sampled) and convert to monomials in σ.
StepPoly fit_step(const std::function<double(double)>& f, double t0, double h, int nodes);

// ---- kernels --------------------------------------------------------------------------------------

enum class Tail { None, QuasiStatic, Memory };

struct ModalOptions {
    /// Number of Bessel modes M (≥ 1).
    int modes = 60;
    Tail tail = Tail::Memory;
    /// Memory tail: the shortest time after a flux jump that the pseudo-modes resolve (their fastest
    /// rate is ≈ 36/tail_tmin); θ within tail_tmin of a jump misses part of the jump's √t response.
    /// Each decade less costs about tail_nodes·ln(10)/(2·ln(tail_ratio)) pseudo-modes.
    double tail_tmin = 1e-9;
    /// Memory tail quadrature: geometric panels in μ with this ratio, Gauss–Legendre nodes per panel.
    double tail_ratio = 2.0;
    int tail_nodes = 6;
};

/// The kernel form of one method (see the top of this file).
struct Kernel {
    std::vector<double> lambda, wp, wt;  // per state
    int eigen_modes = 0;  // the first eigen_modes states are eigenmodes; the rest memory-tail pseudo-modes
    double qp = 0.0, qt = 0.0;  // feed-through (quasi-static tail, or the PDE's boundary row)
    std::vector<double> mu;     // modal: the Bessel roots used (size eigen_modes); PDE: √(λ/ω̃)
    int size() const { return static_cast<int>(lambda.size()); }
    /// Steady responses to a constant unit flux: Σ w/λ + q (exact: 1/(ω̃Bi)·γ1 for both).
    double steady_p() const;
    double steady_theta() const;
};

/// Modal kernel of eqs. 22–25 with M modes and the chosen tail. Throws std::invalid_argument for
/// bad options (modes < 1, tail_tmin ≤ 0, tail_ratio ≤ 1, tail_nodes < 1) or parameters.
Kernel modal_kernel(const HeatParams& hp, const ModalOptions& o);
/// Same, from precomputed roots (size ≥ o.modes).
Kernel modal_kernel(const HeatParams& hp, const ModalOptions& o, const std::vector<double>& roots);

/// Method-of-lines kernel: Chebyshev collocation in s = r² with `points` unknowns (≥ 4) besides
/// the boundary node, diagonalised once.
Kernel pde_kernel(const HeatParams& hp, int points);

// ---- prescribed-flux solvers (for tests and studies) -------------------------------------------------

/// A flux given piecewise: on each piece [breaks[i], breaks[i+1]) it is smooth (the solver's
/// steps never straddle a break). The last piece extends to +∞.
struct PrescribedFlux {
    std::function<double(double)> Q;
    std::vector<double> breaks;  // ascending, first = 0
};

struct HeatSeries {
    std::vector<double> tau, p, theta;  // p is the thermal part p_th = 2∫θ r dr
    long work = 0;                      // mode updates
};

/// Integrate the kernel states exactly over steps of at most `h` (aligned to the flux breaks),
/// with Q interpolated on each step by `nodes` Chebyshev points, and report p_th, θ(1,·) at
/// `times` (ascending, ≥ 0). Values at a break time are right limits.
HeatSeries kernel_solve(const Kernel& k, const PrescribedFlux& f, const std::vector<double>& times,
                        double h, int nodes = 12);

/// The semi-discrete PDE (same spatial operator as pde_kernel) integrated in time by the 3-stage
/// Radau IIA method (order 5, stiffly accurate, L-stable) with constant step `h` (aligned to breaks).
HeatSeries pde_radau_solve(const HeatParams& hp, int points, const PrescribedFlux& f,
                           const std::vector<double>& times, double h);

/// The step responses of eq. 24, G_p(τ) and G_θ(1,τ), summed over the first `roots.size()` roots
/// with the exact closed-sum remainder (accurate while e^{−μ_M²ω̃τ} is negligible).
double G_p(const HeatParams& hp, const std::vector<double>& roots, double tau);
double G_theta(const HeatParams& hp, const std::vector<double>& roots, double tau);

}  // namespace tribomc::solver::heat
