#include "tribomc/solver/closed_form.hpp"

#include <algorithm>
#include <cmath>

namespace tribomc::solver {

LinearFlow::LinearFlow(double omega0_sq, double beta, double f, double phi0, double v0)
    : w2_(omega0_sq), beta_(beta), f_(f), phi0_(phi0), v0_(v0) {
    a0_ = -w2_ * phi0_ + beta_ * v0_ + f_;
    alpha_ = 0.5 * beta_;
    Om2_ = w2_ - alpha_ * alpha_;
    w_ = std::sqrt(std::fabs(Om2_));
    qv_ = a0_ - alpha_ * v0_;
    qa_ = alpha_ * qv_ - Om2_ * v0_;
}

void LinearFlow::cs(double t, double& E, double& C, double& S) const {
    E = std::exp(alpha_ * t);
    if (Om2_ > 0.0) {
        C = std::cos(w_ * t);
        S = std::sin(w_ * t) / w_;
    } else if (Om2_ < 0.0) {
        C = std::cosh(w_ * t);
        S = std::sinh(w_ * t) / w_;
    } else {
        C = 1.0;
        S = t;
    }
}

double LinearFlow::J(double t, double E, double C, double S) const {
    const double x = w2_ * t * t;
    // Closed form where its cancellation costs at most ~10 ulp (ω0²t² ≥ 0.1), series below.
    if (x >= 0.1) return (1.0 - E * (C - alpha_ * S)) / w2_;
    // Taylor series of J(t): b_n = J_n t^n, b_2 = t²/2, b_{n+2} = (2αt(n+1)b_{n+1} − ω0²t² b_n)/((n+2)(n+1)).
    // α ≥ 0 on every branch (β = εp ≥ 0) and ω0²t² < 1, so the terms do not cancel badly.
    double bm1 = 0.0, b = 0.5 * t * t, sum = b;
    const double at = 2.0 * alpha_ * t;
    for (int n = 2; n < 400; ++n) {
        // b is b_n, bm1 is b_{n-1}; next = b_{n+1}
        const double next = (at * n * b - x * bm1) / ((n + 1.0) * n);
        sum += next;
        if (std::fabs(next) <= 1e-17 * std::fabs(sum) && std::fabs(b) <= 1e-17 * std::fabs(sum)) break;
        bm1 = b;
        b = next;
    }
    return sum;
}

void LinearFlow::eval(double t, double& dphi, double& v, double& a) const {
    double E, C, S;
    cs(t, E, C, S);
    v = E * (v0_ * C + qv_ * S);
    a = E * (a0_ * C + qa_ * S);
    dphi = v0_ * E * S + (f_ - w2_ * phi0_) * J(t, E, C, S);
}

double LinearFlow::dphi(double t) const {
    double d, v, a;
    eval(t, d, v, a);
    return d;
}
double LinearFlow::velocity(double t) const {
    double E, C, S;
    cs(t, E, C, S);
    return E * (v0_ * C + qv_ * S);
}
double LinearFlow::acceleration(double t) const {
    double E, C, S;
    cs(t, E, C, S);
    return E * (a0_ * C + qa_ * S);
}

void LinearFlow::zeros_PQ(double P, double Q, double Om2, double H, std::vector<double>& out) {
    out.clear();
    if (P == 0.0 && Q == 0.0) return;  // identically zero: no isolated zeros
    if (Om2 > 0.0) {
        const double w = std::sqrt(Om2);
        // P cos(wt) + (Q/w) sin(wt) = R sin(wt + θ), θ = atan2(P, Q/w); zeros at wt = kπ − θ.
        const double th = std::atan2(P, Q / w);
        double k = std::floor(th / M_PI) + 1.0;
        for (int guard = 0; guard < 100000; ++guard, k += 1.0) {
            const double t = (k * M_PI - th) / w;
            if (t > H) break;
            if (t > 0.0) out.push_back(t);
        }
    } else if (Om2 < 0.0) {
        const double kap = std::sqrt(-Om2);
        // P cosh(κt) + (Q/κ) sinh(κt) = 0  ⇔  tanh(κt) = −Pκ/Q.
        if (Q != 0.0) {
            const double r = -P * kap / Q;
            if (r > 0.0 && r < 1.0) {
                const double t = std::atanh(r) / kap;
                if (t > 0.0 && t <= H) out.push_back(t);
            }
        }
    } else if (Q != 0.0) {
        const double t = -P / Q;
        if (t > 0.0 && t <= H) out.push_back(t);
    }
}

void LinearFlow::zeros_velocity(double H, std::vector<double>& out) const { zeros_PQ(v0_, qv_, Om2_, H, out); }
void LinearFlow::zeros_acceleration(double H, std::vector<double>& out) const { zeros_PQ(a0_, qa_, Om2_, H, out); }

double LinearFlow::max_segment() const {
    // Keep αt and κt ≤ 30 (no overflow, bounded growth of round-off) and at most a few oscillations.
    double h = 50.0;
    if (alpha_ > 0.0) h = std::min(h, 30.0 / alpha_);
    if (Om2_ < 0.0) h = std::min(h, 30.0 / w_);
    if (Om2_ > 0.0) h = std::min(h, 4.0 * M_PI / w_);
    return h;
}

}  // namespace tribomc::solver
