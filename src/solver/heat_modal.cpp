// Exact exponential stepping (φ-functions), step polynomials, the modal kernel with its tails,
// the prescribed-flux driver and the step responses of eq. 24.
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "tribomc/solver/heat.hpp"

namespace tribomc::solver::heat {

namespace {
constexpr int kMaxFact = 64;
const std::array<double, kMaxFact + 1>& factorials() {
    static const std::array<double, kMaxFact + 1> f = [] {
        std::array<double, kMaxFact + 1> a{};
        a[0] = 1.0;
        for (int k = 1; k <= kMaxFact; ++k) a[k] = a[k - 1] * k;
        return a;
    }();
    return f;
}
}  // namespace

// Hand-written: GSL has no φ-functions. Error analysis (φ_{k+1}(−x) ≈ 1/(k!(k+1+x))): the forward
// recurrence φ_{k+1} = (1/k! − φ_k)/x multiplies relative errors by ≈ k/x, the backward one
// φ_k = 1/k! − x·φ_{k+1} by ≈ x/(k+1); so forward while k < x, backward above, both contracting.
void phi_functions(double x, int kmax, double* out) {
    const auto& F = factorials();
    if (kmax > kMaxFact - 40) throw std::invalid_argument("phi_functions: kmax too large");
    out[0] = std::exp(-x);
    if (kmax == 0) return;
    if (x == 0.0) {
        for (int k = 1; k <= kmax; ++k) out[k] = 1.0 / F[k];
        return;
    }
    out[1] = -std::expm1(-x) / x;
    int k = 1;
    for (; k < kmax && k < x; ++k) out[k + 1] = (1.0 / F[k] - out[k]) / x;
    if (k >= kmax) return;
    // φ_kmax(−x) by its Taylor series Σ_j (−x)^j/(j + kmax)!, with kmax ≥ x: terms shrink at least
    // by x/(kmax + 1) < 1, so cancellation is bounded (≲ e²) and 60 terms are plenty.
    double term = 1.0 / F[kmax], sum = term;
    for (int j = 1; j < 200; ++j) {
        term *= -x / (kmax + j);
        sum += term;
        if (std::fabs(term) < 1e-17 * std::fabs(sum)) break;
    }
    out[kmax] = sum;
    for (int i = kmax - 1; i > k; --i) out[i] = 1.0 / F[i] - x * out[i + 1];
}

double advance_mode(double a0, double lambda, double delta, const double* q, int n, double* work) {
    const auto& F = factorials();
    phi_functions(lambda * delta, n, work);
    double s = 0.0;
    for (int k = n - 1; k >= 0; --k) s += q[k] * F[k] * work[k + 1];
    return work[0] * a0 + delta * s;
}

double StepPoly::operator()(double t) const {
    const double s = h > 0.0 ? (t - t0) / h : 0.0;
    double r = 0.0;
    for (std::size_t k = c.size(); k-- > 0;) r = r * s + c[k];
    return r;
}

void StepPoly::rescale(double delta, double* out) const {
    const double f = h > 0.0 ? delta / h : 0.0;
    double fk = 1.0;
    for (std::size_t k = 0; k < c.size(); ++k, fk *= f) out[k] = c[k] * fk;
}

StepPoly fit_step(const std::function<double(double)>& f, double t0, double h, int nodes) {
    if (nodes < 1) throw std::invalid_argument("fit_step: nodes must be >= 1");
    const int N = nodes;
    // cos(πk(j + ½)/N) for this N, computed once per thread (fit_step runs once per RK step).
    thread_local int tab_n = 0;
    thread_local std::vector<double> tab;
    if (tab_n != N) {
        tab.assign(static_cast<std::size_t>((N + 1) * N), 0.0);  // rows 0..N−1: DCT; row N: nodes
        for (int j = 0; j < N; ++j) tab[static_cast<std::size_t>(N * N + j)] = std::cos(M_PI * (j + 0.5) / N);
        for (int k = 0; k < N; ++k)
            for (int j = 0; j < N; ++j) tab[static_cast<std::size_t>(k * N + j)] = std::cos(M_PI * k * (j + 0.5) / N);
        tab_n = N;
    }
    std::vector<double> fv(static_cast<std::size_t>(N));
    for (int j = 0; j < N; ++j) fv[j] = f(t0 + 0.5 * h * (tab[static_cast<std::size_t>(N * N + j)] + 1.0));
    // Chebyshev coefficients (discrete cosine transform at first-kind points).
    std::vector<double> ck(static_cast<std::size_t>(N), 0.0);
    for (int k = 0; k < N; ++k) {
        double s = 0.0;
        for (int j = 0; j < N; ++j) s += fv[j] * tab[static_cast<std::size_t>(k * N + j)];
        ck[k] = (k == 0 ? 1.0 : 2.0) * s / N;
    }
    // Σ c_k T_k(2σ − 1) as monomials in σ: T_{k+1} = 2(2σ − 1)T_k − T_{k−1}.
    StepPoly P;
    P.t0 = t0;
    P.h = h;
    P.c.assign(static_cast<std::size_t>(N), 0.0);
    std::vector<double> Tm(static_cast<std::size_t>(N + 1), 0.0), T(static_cast<std::size_t>(N + 1), 0.0),
        Tn(static_cast<std::size_t>(N + 1), 0.0);
    Tm[0] = 1.0;           // T_0
    T[0] = -1.0, T[1] = 2.0;  // T_1 = 2σ − 1
    P.c[0] += ck[0];
    if (N > 1)
        for (int i = 0; i < 2; ++i) P.c[i] += ck[1] * T[i];
    for (int k = 1; k + 1 < N; ++k) {
        for (int i = 0; i <= k + 1; ++i) {
            const double sT = (i > 0 ? 4.0 * T[i - 1] : 0.0) - 2.0 * T[i];
            Tn[i] = sT - Tm[i];
        }
        for (int i = 0; i <= k + 1; ++i) P.c[i] += ck[k + 1] * Tn[i];
        std::swap(Tm, T);
        std::swap(T, Tn);
    }
    return P;
}

double Kernel::steady_p() const {
    double s = qp;
    for (int j = size(); j-- > 0;) s += wp[j] / lambda[j];
    return s;
}
double Kernel::steady_theta() const {
    double s = qt;
    for (int j = size(); j-- > 0;) s += wt[j] / lambda[j];
    return s;
}

Kernel modal_kernel(const HeatParams& hp, const ModalOptions& o) {
    if (o.modes < 1) throw std::invalid_argument("modal_kernel: modes must be >= 1");
    return modal_kernel(hp, o, robin_roots(hp.Bi, o.modes));
}

Kernel modal_kernel(const HeatParams& hp, const ModalOptions& o, const std::vector<double>& roots) {
    const double Bi = hp.Bi, wt_ = hp.omega_t, g1 = hp.gamma1;
    if (!(Bi > 0.0) || !(wt_ > 0.0) || !(g1 >= 0.0))
        throw std::invalid_argument("modal_kernel: need Bi > 0, omega_t > 0, gamma1 >= 0");
    if (o.modes < 1 || static_cast<int>(roots.size()) < o.modes)
        throw std::invalid_argument("modal_kernel: modes must be >= 1 and <= roots given");
    if (o.tail == Tail::Memory && (!(o.tail_tmin > 0.0) || !(o.tail_ratio > 1.0) || o.tail_nodes < 1))
        throw std::invalid_argument("modal_kernel: need tail_tmin > 0, tail_ratio > 1, tail_nodes >= 1");
    const int M = o.modes;
    Kernel k;
    k.eigen_modes = M;
    k.mu.assign(roots.begin(), roots.begin() + M);
    double sum_t = 0.0, sum_p = 0.0;  // Σ_{m≤M} 2/(Bi²+μ²), Σ_{m≤M} 2Bi/(μ²(Bi²+μ²)) (small first)
    for (int m = M; m-- > 0;) {
        const double mu = roots[m], d = Bi * Bi + mu * mu;
        sum_t += 2.0 / d;
        sum_p += 2.0 * Bi / (mu * mu * d);
    }
    for (int m = 0; m < M; ++m) {
        const double mu = roots[m], d = Bi * Bi + mu * mu;
        k.lambda.push_back(mu * mu * wt_);
        k.wp.push_back(4.0 * g1 * Bi / d);
        k.wt.push_back(2.0 * g1 * mu * mu / d);
    }
    if (o.tail == Tail::None) return k;
    // Quasi-static remainder Σ_{m>M} w/λ from the closed sums (MODEL.md).
    double qp = (2.0 * g1 / wt_) * (0.5 / Bi - sum_p);
    double qt = (g1 / wt_) * (1.0 / Bi - sum_t);
    if (o.tail == Tail::Memory) {
        // Start of the continuous tail: x(μ_a) = M + 1/2 (midpoint rule for Σ_{m>M}).
        double lo = roots[M - 1], hi = roots[M - 1] + M_PI;
        while (robin_index(Bi, hi) < M + 0.5) hi += M_PI;
        for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
            const double mid = 0.5 * (lo + hi);
            (robin_index(Bi, mid) < M + 0.5 ? lo : hi) = mid;
        }
        const double mu_a = 0.5 * (lo + hi);
        const double mu_max = std::max(std::sqrt(36.0 / (wt_ * o.tail_tmin)), mu_a * o.tail_ratio);
        std::unique_ptr<gsl_integration_glfixed_table, decltype(&gsl_integration_glfixed_table_free)> gl(
            gsl_integration_glfixed_table_alloc(static_cast<std::size_t>(o.tail_nodes)),
            &gsl_integration_glfixed_table_free);
        if (!gl) throw std::runtime_error("modal_kernel: GSL Gauss–Legendre table allocation failed");
        for (double a = mu_a; a < mu_max * (1.0 - 1e-12);) {
            const double b = std::min(a * o.tail_ratio, mu_max);
            for (int i = 0; i < o.tail_nodes; ++i) {
                double xi = 0.0, wi = 0.0;
                gsl_integration_glfixed_point(a, b, static_cast<std::size_t>(i), &xi, &wi, gl.get());
                double dx = 0.0;
                robin_index(Bi, xi, &dx);
                const double d = Bi * Bi + xi * xi, lam = xi * xi * wt_;
                const double wpj = wi * dx * 4.0 * g1 * Bi / d, wtj = wi * dx * 2.0 * g1 * xi * xi / d;
                k.lambda.push_back(lam);
                k.wp.push_back(wpj);
                k.wt.push_back(wtj);
                k.mu.push_back(xi);
                qp -= wpj / lam;
                qt -= wtj / lam;
            }
            a = b;
        }
        // Euler–Maclaurin end correction of the midpoint rule (∫_{m−½}^{m+½} f = f(m) + f''(m)/24 + …):
        // Σ_{m>M} f(m) − ∫_{M+½}^∞ f dx ≈ +f'(M+½)/24, with f(x) = c(μ(x))·e^{−ω̃μ²t}: f' = μ'(x)·(c'(μ) − 2ω̃μ·c·t)·e^{−λ_a t}.
        // Its t·e^{−λt} part is the λ-derivative of e^{−λt}, taken as a centred difference over
        // λ_a(1 ± 1/10) (relative error ≈ (λt)²/600 of this correction). Without it θ is off by
        // ≈ π·2γ1/(12ω̃μ_a³)·ΔQ after a jump ΔQ (4e-7 at M = 60, Bi = 10, ω̃ = 0.1).
        {
            double dx = 0.0;
            robin_index(Bi, mu_a, &dx);
            const double mup = 1.0 / dx;  // dμ/dx
            const double d = Bi * Bi + mu_a * mu_a, lam = mu_a * mu_a * wt_;
            const double ct = 2.0 * g1 * mu_a * mu_a / d, cpt = 4.0 * g1 * mu_a * Bi * Bi / (d * d);
            const double cp = 4.0 * g1 * Bi / d, cpp = -8.0 * g1 * Bi * mu_a / (d * d);
            const double del = 0.1 * lam;
            // (1/24)·μ'·[c'·e^{−λt} − 2ω̃μ·c·t·e^{−λt}],  t·e^{−λt} ≈ (e^{−(λ−δ)t} − e^{−(λ+δ)t})/(2δ)
            const double f0t = mup * cpt / 24.0, f1t = -mup * 2.0 * wt_ * mu_a * ct / 24.0;
            const double f0p = mup * cpp / 24.0, f1p = -mup * 2.0 * wt_ * mu_a * cp / 24.0;
            const double lams[3] = {lam, lam - del, lam + del};
            const double wts[3] = {f0t, f1t / (2.0 * del), -f1t / (2.0 * del)};
            const double wps[3] = {f0p, f1p / (2.0 * del), -f1p / (2.0 * del)};
            for (int i = 0; i < 3; ++i) {
                k.lambda.push_back(lams[i]);
                k.wt.push_back(wts[i]);
                k.wp.push_back(wps[i]);
                qp -= wps[i] / lams[i];
                qt -= wts[i] / lams[i];
            }
        }
        k.mu.resize(static_cast<std::size_t>(M));
    }
    k.qp = qp;
    k.qt = qt;
    return k;
}

HeatSeries kernel_solve(const Kernel& k, const PrescribedFlux& f, const std::vector<double>& times,
                        double h, int nodes) {
    if (!(h > 0.0)) throw std::invalid_argument("kernel_solve: h must be > 0");
    HeatSeries out;
    const int n = k.size();
    std::vector<double> a(static_cast<std::size_t>(n), 0.0), work(static_cast<std::size_t>(nodes + 2)),
        q(static_cast<std::size_t>(nodes));
    double t = 0.0;
    std::size_t ib = 0;  // next break > t
    auto next_break = [&](double tt) {
        while (ib < f.breaks.size() && f.breaks[ib] <= tt) ++ib;
        return ib < f.breaks.size() ? f.breaks[ib] : INFINITY;
    };
    for (double T : times) {
        while (t < T) {
            const double tb = next_break(t);
            const double t1 = std::min({t + h, T, tb});
            const StepPoly P = fit_step(f.Q, t, t1 - t, nodes);
            for (int j = 0; j < n; ++j) a[j] = advance_mode(a[j], k.lambda[j], t1 - t, P.c.data(), nodes, work.data());
            out.work += n;
            t = t1;
        }
        const double Q = f.Q(T);
        double p = k.qp * Q, th = k.qt * Q;
        for (int j = n; j-- > 0;) {
            p += k.wp[j] * a[j];
            th += k.wt[j] * a[j];
        }
        out.tau.push_back(T);
        out.p.push_back(p);
        out.theta.push_back(th);
    }
    return out;
}

double G_p(const HeatParams& hp, const std::vector<double>& roots, double tau) {
    const double Bi = hp.Bi;
    double s = 0.0, part = 0.0;
    for (std::size_t m = roots.size(); m-- > 0;) {
        const double mu = roots[m], c = 2.0 * Bi / (mu * mu * (Bi * Bi + mu * mu));
        part += c;
        s += c * -std::expm1(-mu * mu * hp.omega_t * tau);
    }
    return s + (0.5 / Bi - part);
}

double G_theta(const HeatParams& hp, const std::vector<double>& roots, double tau) {
    const double Bi = hp.Bi;
    double s = 0.0, part = 0.0;
    for (std::size_t m = roots.size(); m-- > 0;) {
        const double mu = roots[m], c = 2.0 / (Bi * Bi + mu * mu);
        part += c;
        s += c * -std::expm1(-mu * mu * hp.omega_t * tau);
    }
    return s + (1.0 / Bi - part);
}

}  // namespace tribomc::solver::heat
