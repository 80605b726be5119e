// The radial heat equation by the method of lines: Chebyshev collocation in s = r².
//
// θ is even in r, θ(r) = f(s), s = r², and θ_rr + θ_r/r = 4(s·f'' + f'), θ_r = 2r·f'. So on
// s ∈ [0, 1]:  f_τ = 4ω̃(s·f_ss + f_s), regular at s = 0 (the operator degenerates there; no
// condition is imposed), and 2f_s(1) + Bi·f(1) = (γ1/ω̃)·Q at s = 1. Chebyshev–Gauss–Lobatto
// collocation: the boundary row is algebraic and eliminated, f(1) = β·Q + ρᵀf_I, leaving
// f_I' = A·f_I + b·Q on the `points` other nodes. p_th = 2∫θ r dr = ∫₀¹ f ds (Clenshaw–Curtis).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "tribomc/solver/heat.hpp"

namespace tribomc::solver::heat {

namespace {

struct SemiDiscrete {
    Eigen::MatrixXd A;      // N×N
    Eigen::VectorXd b;      // N
    Eigen::VectorXd rho;    // f(1) = beta·Q + rhoᵀ f_I
    double beta = 0.0;
    Eigen::VectorXd wI;     // ∫ f ds = w0·f(1) + wIᵀ f_I
    double w0 = 0.0;
};

SemiDiscrete semi_discrete(const HeatParams& hp, int N) {
    if (N < 4) throw std::invalid_argument("pde: points must be >= 4");
    if (!(hp.Bi > 0.0) || !(hp.omega_t > 0.0) || !(hp.gamma1 >= 0.0))
        throw std::invalid_argument("pde: need Bi > 0, omega_t > 0, gamma1 >= 0");
    // CGL nodes x_j = cos(πj/N), j = 0..N (x_0 = 1 ↔ s = 1), differentiation matrix (Trefethen,
    // "Spectral Methods in MATLAB", cheb.m) with the negative-sum trick for the diagonal.
    const int n1 = N + 1;
    Eigen::VectorXd x(n1);
    for (int j = 0; j < n1; ++j) x[j] = std::cos(M_PI * j / N);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n1, n1);
    auto cw = [&](int j) { return (j == 0 || j == N ? 2.0 : 1.0) * ((j % 2) ? -1.0 : 1.0); };
    for (int i = 0; i < n1; ++i)
        for (int j = 0; j < n1; ++j)
            if (i != j) D(i, j) = cw(i) / cw(j) / (x[i] - x[j]);
    for (int i = 0; i < n1; ++i) D(i, i) = -D.row(i).sum();
    const Eigen::MatrixXd Ds = 2.0 * D;  // d/ds with s = (x + 1)/2
    Eigen::VectorXd s = (x.array() + 1.0) / 2.0;
    Eigen::MatrixXd L = 4.0 * (s.asDiagonal() * (Ds * Ds) + Ds);
    // Robin row: (2·Ds(0,0) + Bi)·f_0 + 2·Σ_{j≥1} Ds(0,j)·f_j = (γ1/ω̃)·Q.
    const double den = 2.0 * Ds(0, 0) + hp.Bi;
    SemiDiscrete sd;
    sd.beta = (hp.gamma1 / hp.omega_t) / den;
    sd.rho = -2.0 * Ds.row(0).tail(N).transpose() / den;
    const Eigen::MatrixXd LII = L.bottomRightCorner(N, N);
    const Eigen::VectorXd LI0 = L.col(0).tail(N);
    sd.A = hp.omega_t * (LII + LI0 * sd.rho.transpose());
    sd.b = hp.omega_t * sd.beta * LI0;
    // Clenshaw–Curtis weights on [−1, 1] (clencurt.m), halved for [0, 1].
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n1);
    {
        const int Nn = N;
        Eigen::VectorXd v = Eigen::VectorXd::Ones(Nn - 1);
        auto th = [&](int j) { return M_PI * j / Nn; };
        if (Nn % 2 == 0) {
            w[0] = w[Nn] = 1.0 / (Nn * Nn - 1.0);
            for (int k = 1; k < Nn / 2; ++k)
                for (int j = 1; j < Nn; ++j) v[j - 1] -= 2.0 * std::cos(2 * k * th(j)) / (4.0 * k * k - 1.0);
            for (int j = 1; j < Nn; ++j) v[j - 1] -= std::cos(Nn * th(j)) / (Nn * Nn - 1.0);
        } else {
            w[0] = w[Nn] = 1.0 / (Nn * Nn);
            for (int k = 1; k <= (Nn - 1) / 2; ++k)
                for (int j = 1; j < Nn; ++j) v[j - 1] -= 2.0 * std::cos(2 * k * th(j)) / (4.0 * k * k - 1.0);
        }
        for (int j = 1; j < Nn; ++j) w[j] = 2.0 * v[j - 1] / Nn;
    }
    w *= 0.5;
    sd.w0 = w[0];
    sd.wI = w.tail(N);
    return sd;
}

}  // namespace

Kernel pde_kernel(const HeatParams& hp, int points) {
    const SemiDiscrete sd = semi_discrete(hp, points);
    const int N = points;
    Eigen::EigenSolver<Eigen::MatrixXd> es(sd.A);
    if (es.info() != Eigen::Success) throw std::runtime_error("pde_kernel: eigen decomposition failed");
    const Eigen::VectorXcd ev = es.eigenvalues();
    const Eigen::MatrixXcd V = es.eigenvectors();
    for (int m = 0; m < N; ++m)
        if (std::fabs(ev[m].imag()) > 1e-8 * std::abs(ev[m]) || !(ev[m].real() < 0.0))
            throw std::runtime_error("pde_kernel: collocation operator has a non-real or non-negative eigenvalue");
    const Eigen::MatrixXd Vr = V.real();
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Vr);
    const Eigen::VectorXd c = lu.solve(sd.b);
    const Eigen::RowVectorXd th_row = sd.rho.transpose() * Vr;
    const Eigen::RowVectorXd p_row = (sd.w0 * sd.rho + sd.wI).transpose() * Vr;
    std::vector<int> order(static_cast<std::size_t>(N));
    for (int m = 0; m < N; ++m) order[m] = m;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return ev[a].real() > ev[b].real(); });
    Kernel k;
    k.eigen_modes = N;
    for (int m : order) {
        const double lam = -ev[m].real();
        k.lambda.push_back(lam);
        k.wt.push_back(th_row[m] * c[m]);
        k.wp.push_back(p_row[m] * c[m]);
        k.mu.push_back(std::sqrt(lam / hp.omega_t));
    }
    k.qt = sd.beta;
    k.qp = sd.w0 * sd.beta;
    return k;
}

HeatSeries pde_radau_solve(const HeatParams& hp, int points, const PrescribedFlux& f,
                           const std::vector<double>& times, double h) {
    if (!(h > 0.0)) throw std::invalid_argument("pde_radau_solve: h must be > 0");
    const SemiDiscrete sd = semi_discrete(hp, points);
    const int N = points;
    const double r6 = std::sqrt(6.0);
    const double c[3] = {(4.0 - r6) / 10.0, (4.0 + r6) / 10.0, 1.0};
    const double a[3][3] = {{(88.0 - 7.0 * r6) / 360.0, (296.0 - 169.0 * r6) / 1800.0, (-2.0 + 3.0 * r6) / 225.0},
                            {(296.0 + 169.0 * r6) / 1800.0, (88.0 + 7.0 * r6) / 360.0, (-2.0 - 3.0 * r6) / 225.0},
                            {(16.0 - r6) / 36.0, (16.0 + r6) / 36.0, 1.0 / 9.0}};
    std::map<double, Eigen::PartialPivLU<Eigen::MatrixXd>> lus;
    auto lu_for = [&](double hh) -> const Eigen::PartialPivLU<Eigen::MatrixXd>& {
        auto it = lus.find(hh);
        if (it != lus.end()) return it->second;
        Eigen::MatrixXd S = Eigen::MatrixXd::Identity(3 * N, 3 * N);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) S.block(i * N, j * N, N, N) -= hh * a[i][j] * sd.A;
        return lus.emplace(hh, Eigen::PartialPivLU<Eigen::MatrixXd>(S)).first->second;
    };
    HeatSeries out;
    Eigen::VectorXd fI = Eigen::VectorXd::Zero(N), rhs(3 * N);
    double t = 0.0;
    std::size_t ib = 0;
    for (double T : times) {
        while (t < T) {
            while (ib < f.breaks.size() && f.breaks[ib] <= t) ++ib;
            const double stop = std::min(T, ib < f.breaks.size() ? f.breaks[ib] : INFINITY);
            const long n = std::max(1L, static_cast<long>(std::ceil((stop - t) / h - 1e-9)));
            const double hh = (stop - t) / static_cast<double>(n);
            const auto& lu = lu_for(hh);
            const Eigen::VectorXd Af = sd.A * fI;
            for (long s = 0; s < n; ++s) {
                const double ts = t + s * hh;
                const Eigen::VectorXd Afs = (s == 0) ? Af : Eigen::VectorXd(sd.A * fI);
                for (int i = 0; i < 3; ++i) {
                    // c_3 = 1 is the step's end: take Q's left limit there (a break may follow).
                    const double tq = (i == 2) ? std::nextafter(ts + hh, ts) : ts + c[i] * hh;
                    rhs.segment(i * N, N) = Afs + sd.b * f.Q(tq);
                }
                const Eigen::VectorXd K = lu.solve(rhs);
                fI += hh * (a[2][0] * K.segment(0, N) + a[2][1] * K.segment(N, N) + a[2][2] * K.segment(2 * N, N));
                out.work += 3;
            }
            t = stop;
        }
        const double Q = f.Q(T);
        const double f0 = sd.beta * Q + sd.rho.dot(fI);
        out.tau.push_back(T);
        out.theta.push_back(f0);
        out.p.push_back(sd.w0 * f0 + sd.wI.dot(fI));
    }
    return out;
}

}  // namespace tribomc::solver::heat
