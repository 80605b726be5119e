// The direct method (issue 3 item 2): product integration of eqs. 22–23 on a uniform history grid.
// See heat_direct.hpp for the scheme; the pieces below are
//  - StepResponseFunctions: G_p, H_p = ∫G_p, G_θ, H_θ = ∫G_θ at any τ (short-time series / modal);
//  - DirectHistory: the history (nodes of the continuous part of Q, jumps) and its sums;
//  - direct_solve: the method with a prescribed flux (tests, studies);
//  - DirectCoupling: the same history behind the Coupling interface of the RK path.
#include "tribomc/solver/heat_direct.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tribomc/model/errors.hpp"
#include "tribomc/solver/option_ranges.hpp"

namespace tribomc::solver::heat {

namespace {

constexpr int kSeriesTerms = 24;      // terms of the short-time series
constexpr double kExpCut = 45.0;      // e^{−45} ≈ 3e-20: modes with λτ beyond this are dropped
constexpr int kMaxRoots = 20000;

// Power-series helpers (coefficients of u^0..u^{n−1}).
std::vector<double> series_div(const std::vector<double>& a, const std::vector<double>& b) {
    const std::size_t n = a.size();
    std::vector<double> q(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
        double s = a[k];
        for (std::size_t j = 1; j <= k; ++j) s -= b[j] * q[k - j];
        q[k] = s / b[0];
    }
    return q;
}

// Hankel's large-argument series of e^{−k}√(2πk)·I_ν(k) in u = 1/k: Σ α_j u^j,
// α_j = α_{j−1}·(−1)·(4ν² − (2j−1)²)/(8j).
std::vector<double> bessel_i_series(int nu, int n) {
    std::vector<double> a(static_cast<std::size_t>(n), 0.0);
    a[0] = 1.0;
    for (int j = 1; j < n; ++j) {
        const double m = 4.0 * nu * nu - (2.0 * j - 1.0) * (2.0 * j - 1.0);
        a[static_cast<std::size_t>(j)] = -a[static_cast<std::size_t>(j - 1)] * m / (8.0 * j);
    }
    return a;
}

}  // namespace

StepResponseFunctions::StepResponseFunctions(const HeatParams& hp) : hp_(hp) {
    if (!(hp.Bi > 0.0) || !(hp.omega_t > 0.0) || !std::isfinite(hp.Bi) || !std::isfinite(hp.omega_t))
        throw std::invalid_argument("StepResponseFunctions: Bi and omega_t must be > 0 and finite");
    // Laplace transform of G_θ(1,·): I0(k)/(s·(k·I1(k) + Bi·I0(k))), k = √(s/ω̃). With u = 1/k and
    // r(u) = I1/I0 from Hankel's series, k·I1 + Bi·I0 = k·I0·D(u), D = r + Bi·u, so the transform
    // is u·E(u)/s with E = 1/D = Σ e_j u^j, and u^{j+1}/s inverts to t^{(j+1)/2}/Γ((j+3)/2), t = ω̃τ.
    const auto i0 = bessel_i_series(0, kSeriesTerms), i1 = bessel_i_series(1, kSeriesTerms);
    std::vector<double> D = series_div(i1, i0);
    D[1] += hp.Bi;
    std::vector<double> one(kSeriesTerms, 0.0);
    one[0] = 1.0;
    e_ = series_div(one, D);
    // Switch where the last terms are below round-off: u_sw^j·|e_j| ≤ 1e-17 for the last three j.
    double u = 0.05;
    for (int j = kSeriesTerms - 3; j < kSeriesTerms; ++j) {
        const double ej = std::fabs(e_[static_cast<std::size_t>(j)]);
        if (ej > 0.0) u = std::min(u, std::pow(1e-17 / ej, 1.0 / j));
    }
    const double tsw = u * u;  // ω̃·τ at the switch
    tsw_ = tsw / hp.omega_t;
    // Roots: every mode with μ²·t_sw ≤ kExpCut (the rest is below e^{−45} at and after the switch).
    const double mu_max = std::sqrt(kExpCut / tsw);
    const int M = std::min(kMaxRoots, static_cast<int>(std::ceil(mu_max / M_PI)) + 2);
    mu_ = robin_roots(hp.Bi, M);
    const double Bi = hp.Bi;
    for (double mu : mu_) {
        const double d = Bi * Bi + mu * mu;
        lam_.push_back(mu * mu * hp.omega_t);
        ct_.push_back(2.0 / d);
        cp_.push_back(2.0 * Bi / (mu * mu * d));
    }
    at_sw_ = series(tsw_);
    for (std::size_t m = 0; m < mu_.size(); ++m) {
        const double E = std::exp(-lam_[m] * tsw_);
        sh_t_ += ct_[m] / lam_[m] * E;
        sh_p_ += cp_[m] / lam_[m] * E;
    }
}

StepResponses StepResponseFunctions::series(double tau) const {
    StepResponses r;
    if (!(tau > 0.0)) return r;
    const double w = hp_.omega_t, t = w * tau, st = std::sqrt(t), Bi = hp_.Bi;
    // Σ e_j t^{(j+1)/2}/Γ((j+3)/2), and the two integrated versions (Γ((j+5)/2), Γ((j+7)/2)).
    double g = 0.0, h = 0.0, hh = 0.0, pw = st;  // pw = t^{(j+1)/2}
    for (int j = 0; j < kSeriesTerms; ++j) {
        const double a = 0.5 * (j + 3);
        const double gam = std::tgamma(a);
        const double c = e_[static_cast<std::size_t>(j)] * pw;
        g += c / gam;
        h += c * t / (gam * a);
        hh += c * t * t / (gam * a * (a + 1.0));
        pw *= st;
    }
    r.Gt = g;
    r.Ht = h / w;
    // Ġ_p = ω̃(1 − Bi·G_θ): G_p = ω̃τ − ω̃·Bi·H_θ, H_p = ω̃τ²/2 − ω̃·Bi·∫H_θ.
    r.Gp = t - Bi * h;
    r.Hp = t * tau / 2.0 - Bi * hh / w;
    return r;
}

StepResponses StepResponseFunctions::modal(double tau) const {
    // G from eq. 24 with the closed sums (exact steady values); H anchored at the switch time:
    // H(τ) = H(τsw) + ∫_{τsw}^τ G, so only Σ c/λ·e^{−λτsw} (all modes, precomputed) is needed.
    const double Bi = hp_.Bi;
    double st = 0.0, sp = 0.0, sht = 0.0, shp = 0.0;
    std::size_t m = 0;
    for (; m < lam_.size(); ++m) {
        const double x = lam_[m] * tau;
        if (x > kExpCut) break;
        const double E = std::exp(-x);
        st += ct_[m] * E;
        sp += cp_[m] * E;
        sht += ct_[m] / lam_[m] * E;
        shp += cp_[m] / lam_[m] * E;
    }
    evals_ += static_cast<long>(m);
    StepResponses r;
    r.Gt = 1.0 / Bi - st;
    r.Gp = 0.5 / Bi - sp;
    r.Ht = at_sw_.Ht + (tau - tsw_) / Bi + (sht - sh_t_);
    r.Hp = at_sw_.Hp + 0.5 * (tau - tsw_) / Bi + (shp - sh_p_);
    return r;
}

StepResponses StepResponseFunctions::operator()(double tau) const {
    if (!(tau > 0.0)) return {};
    if (tau < tsw_) {
        evals_ += kSeriesTerms / 4;
        return series(tau);
    }
    return modal(tau);
}

// ---- DirectHistory -------------------------------------------------------------------------------

DirectHistory::DirectHistory(const HeatParams& hp, const DirectOptions& o) : hp_(hp), o_(o), dt_(o.step), kf_(hp) {
    if (!(o.step > 0.0) || !std::isfinite(o.step)) throw std::invalid_argument("DirectHistory: step must be > 0");
    if (o.near < 1 || o.interp < 2) throw std::invalid_argument("DirectHistory: near >= 1 and interp >= 2");
    const int n = o.interp;
    for (int i = 0; i < n; ++i) {
        sig_.push_back(0.5 * (1.0 - std::cos(M_PI * i / (n - 1))));
        bw_.push_back(((i % 2) ? -1.0 : 1.0) * ((i == 0 || i == n - 1) ? 0.5 : 1.0));
    }
    sig_.front() = 0.0;
    sig_.back() = 1.0;
    tab_.resize(static_cast<std::size_t>(n));
    qc_.push_back(0.0);  // Q_c(0) = 0: the flux switched on at τ = 0 is a jump
    cur_.p.assign(static_cast<std::size_t>(n), 0.0);
    cur_.t = cur_.p;
    cur_.cell = 0;
    prev_ = cur_;
    prev_.cell = -1;
}

void DirectHistory::ensure_tables(int jmax) {
    for (std::size_t i = 0; i < tab_.size(); ++i) {
        auto& v = tab_[i];
        for (int j = static_cast<int>(v.size()); j <= jmax; ++j) v.push_back(kf_((j + sig_[i]) * dt_));
    }
}

void DirectHistory::far_sums(int c, Far& f) const {
    // Intervals 0..c−L−1 at τ = cΔ + σ_iΔ; node k enters with index j = c − k of the tables.
    const int L = o_.near, n = o_.interp;
    f.cell = c;
    f.p.assign(static_cast<std::size_t>(n), 0.0);
    f.t.assign(static_cast<std::size_t>(n), 0.0);
    if (c - L - 1 < 0) return;
    const double inv = 1.0 / dt_;
    for (int i = 0; i < n; ++i) {
        const auto& T = tab_[static_cast<std::size_t>(i)];
        auto at = [&](int j) -> const StepResponses& { return T[static_cast<std::size_t>(j)]; };
        // node 0 (j = c): only in interval 0 as its left end
        double sp = qc_[0] * (at(c).Gp - (at(c).Hp - at(c - 1).Hp) * inv);
        double st = qc_[0] * (at(c).Gt - (at(c).Ht - at(c - 1).Ht) * inv);
        // node c−L (j = L): only in interval c−L−1 as its right end
        const double qL = qc_[static_cast<std::size_t>(c - L)];
        sp += qL * (-at(L).Gp + (at(L + 1).Hp - at(L).Hp) * inv);
        st += qL * (-at(L).Gt + (at(L + 1).Ht - at(L).Ht) * inv);
        // interior nodes: second differences of H
        for (int k = 1; k <= c - L - 1; ++k) {
            const int j = c - k;
            const double q = qc_[static_cast<std::size_t>(k)];
            sp += q * (at(j + 1).Hp - 2.0 * at(j).Hp + at(j - 1).Hp) * inv;
            st += q * (at(j + 1).Ht - 2.0 * at(j).Ht + at(j - 1).Ht) * inv;
        }
        f.p[static_cast<std::size_t>(i)] = sp;
        f.t[static_cast<std::size_t>(i)] = st;
    }
    terms_ += 2L * n * (c - L + 1);
}

double DirectHistory::jump_sum(double t) const {
    double s = 0.0;
    for (std::size_t e = 0; e < jt_.size() && jt_[e] <= t; ++e) s += jv_[e];
    return s;
}

Affine DirectHistory::eval(double t) const {
    const int K = static_cast<int>(qc_.size()) - 1, L = o_.near;
    int c = static_cast<int>(std::floor(t / dt_));
    c = std::clamp(c, 0, K);
    const double d = t - c * dt_;
    // Far history, interpolated in the offset (barycentric Lagrange on Chebyshev–Lobatto points).
    Far tmp;
    const Far* F = cur_.cell == c ? &cur_ : prev_.cell == c ? &prev_ : nullptr;
    if (!F) {
        far_sums(c, tmp);  // not on the RK path's way (an earlier cell): O(N) once
        F = &tmp;
    }
    double fp = 0.0, ft = 0.0;
    {
        const double s = d / dt_;
        double num_p = 0.0, num_t = 0.0, den = 0.0;
        int exact = -1;
        for (std::size_t i = 0; i < sig_.size(); ++i) {
            const double x = s - sig_[i];
            if (x == 0.0) {
                exact = static_cast<int>(i);
                break;
            }
            const double w = bw_[i] / x;
            num_p += w * F->p[i];
            num_t += w * F->t[i];
            den += w;
        }
        if (exact >= 0) {
            fp = F->p[static_cast<std::size_t>(exact)];
            ft = F->t[static_cast<std::size_t>(exact)];
        } else {
            fp = num_p / den;
            ft = num_t / den;
        }
    }
    // Near intervals k = max(0, c−L)..c−1 and the partial interval [cΔ, t], exactly.
    const int jn = std::min(L, c);
    StepResponses R[64];
    StepResponses* Rv = R;
    std::vector<StepResponses> big;
    if (jn + 1 > 64) {
        big.resize(static_cast<std::size_t>(jn + 1));
        Rv = big.data();
    }
    for (int j = 0; j <= jn; ++j) Rv[j] = kf_(j * dt_ + d);
    double np = 0.0, nt = 0.0;
    const double inv = 1.0 / dt_;
    for (int k = c - jn; k <= c - 1; ++k) {
        const StepResponses& a = Rv[c - k];
        const StepResponses& b = Rv[c - k - 1];
        const double qa = qc_[static_cast<std::size_t>(k)], qb = qc_[static_cast<std::size_t>(k + 1)];
        const double sl = (qb - qa) * inv;
        np += a.Gp * qa - b.Gp * qb + sl * (a.Hp - b.Hp);
        nt += a.Gt * qa - b.Gt * qb + sl * (a.Ht - b.Ht);
    }
    terms_ += 2L * jn;
    // Jumps (exact step responses) and the partial interval with Q_c linear up to Q_c(t).
    double jp = 0.0, jth = 0.0, jsum = 0.0;
    for (std::size_t e = 0; e < jt_.size() && jt_[e] <= t; ++e) {
        jsum += jv_[e];
        if (jt_[e] < t) {
            const StepResponses r = kf_(t - jt_[e]);
            jp += jv_[e] * r.Gp;
            jth += jv_[e] * r.Gt;
        }
    }
    const bool start = (t == t_start_);
    Affine A;
    const StepResponses& r0 = Rv[0];
    double qct_const;  // Q_c(t) = qct_const + [not start]·Q(t)
    if (start) {
        qct_const = q_end_ - jsum;
    } else {
        double jp_pend = 0.0;
        if (pending_ && t > t_start_) {
            const StepResponses r = kf_(t - t_start_);
            const double J = q0_ - q_end_;
            jp += J * r.Gp;
            jth += J * r.Gt;
            jp_pend = J;
        }
        qct_const = -jsum - jp_pend;
    }
    double pp = 0.0, pt = 0.0, Tp = 0.0, Tt = 0.0;
    if (d > 0.0) {
        const double qcc = qc_[static_cast<std::size_t>(c)];
        const double hp_d = r0.Hp / d, ht_d = r0.Ht / d;
        pp = qcc * (r0.Gp - hp_d) + qct_const * hp_d;
        pt = qcc * (r0.Gt - ht_d) + qct_const * ht_d;
        if (!start) {
            Tp = hp_d;
            Tt = ht_d;
        }
    }
    const double cp = 2.0 * hp_.gamma1 / hp_.omega_t, ct = hp_.gamma1 / hp_.omega_t;
    A.P = cp * (fp + np + jp + pp);
    A.Tp = cp * Tp;
    A.Th = ct * (ft + nt + jth + pt);
    A.Tt = ct * Tt;
    return A;
}

void DirectHistory::begin(double t0, double Q0) {
    if (t0 != t_start_) return;
    pending_ = true;
    q0_ = Q0;
}

void DirectHistory::accept(double t0, double t1, const std::function<double(double)>& Q) {
    if (!(t1 > t0)) return;
    // Sample the flux first: Q may call back into eval(), which must still see the old history.
    const double qs = Q(t0), qe = Q(t1);
    std::vector<std::pair<double, double>> nodes;  // (time, flux) of grid nodes in (t0, t1]
    const int K = static_cast<int>(qc_.size()) - 1;
    for (int k = K + 1;; ++k) {
        const double xi = k * dt_;
        if (xi > t1 + 1e-9 * dt_) break;
        nodes.emplace_back(xi, xi >= t1 - 1e-9 * dt_ ? qe : Q(xi));
    }
    if (t0 == t_start_) {
        const double J = qs - q_end_;
        if (std::fabs(J) > 1e-13 * (std::fabs(qs) + std::fabs(q_end_))) {
            jt_.push_back(t0);
            jv_.push_back(J);
        }
    }
    for (const auto& [xi, q] : nodes) qc_.push_back(q - jump_sum(xi));
    const int Kn = static_cast<int>(qc_.size()) - 1;
    if (Kn != K) {
        ensure_tables(std::max(Kn, o_.near + 1));
        if (cur_.cell == Kn - 1) {
            prev_ = std::move(cur_);
        } else {
            far_sums(Kn - 1, prev_);
        }
        far_sums(Kn, cur_);
    }
    q_end_ = qe;
    t_start_ = t1;
    pending_ = false;
}

HeatSeries direct_solve(const HeatParams& hp, const PrescribedFlux& f, const std::vector<double>& times,
                        const DirectOptions& o) {
    DirectHistory h(hp, o);
    HeatSeries out;
    std::size_t io = 0, ib = 0;
    double t0 = 0.0;
    long k = 0;
    while (io < times.size()) {
        while (ib < f.breaks.size() && f.breaks[ib] <= t0) ++ib;
        while ((k + 1) * o.step <= t0) ++k;
        const double tn = (k + 1) * o.step;
        const bool at_break = ib < f.breaks.size() && f.breaks[ib] <= tn;
        const double t1 = at_break ? f.breaks[ib] : tn;
        h.begin(t0, f.Q(t0));
        while (io < times.size() && times[io] < t1) {
            const double tau = times[io++];
            const Affine A = h.eval(tau);
            const double q = f.Q(tau);
            out.tau.push_back(tau);
            out.p.push_back(A.P + A.Tp * q);
            out.theta.push_back(A.Th + A.Tt * q);
        }
        // Left limit at t1 when it is a break (Q's pieces are smooth up to their ends).
        const double qleft = at_break ? f.Q(std::nextafter(t1, -INFINITY)) : f.Q(t1);
        h.accept(t0, t1, [&](double t) { return t >= t1 ? qleft : f.Q(t); });
        t0 = t1;
    }
    out.work = h.work();
    return out;
}

}  // namespace tribomc::solver::heat

namespace tribomc::solver {

namespace {

class DirectCoupling final : public Coupling {
public:
    DirectCoupling(const model::Params& p, bool wear, const heat::DirectOptions& o, double horizon)
        : h_(p.h_U), kw_(p.kw), wear_(wear), hist_(heat::HeatParams{p.Bi, p.omega_t, p.gamma1}, o) {
        bps_ = h_.breakpoints();
        const long n = static_cast<long>(std::ceil(horizon / o.step));
        for (long k = 1; k <= n; ++k) bps_.push_back(k * o.step);
        std::sort(bps_.begin(), bps_.end());
        bps_.erase(std::unique(bps_.begin(), bps_.end()), bps_.end());
    }
    int size() const override { return wear_ ? 1 : 0; }
    void initial(double* z) const override {
        if (wear_) z[0] = 0.0;
    }
    double contact(double t, const double* z, double g) const override {
        const heat::Affine A = hist_.eval(t);
        const double P0 = h_(t) - (wear_ ? z[0] : 0.0) + A.P;
        double e = P0;
        if (P0 > 0.0 && A.Tp != 0.0) {
            const double d = 1.0 - A.Tp * g;
            e = d > 0.0 ? P0 / d : P0 / std::numeric_limits<double>::epsilon();
        }
        if (t == hist_.step_start()) hist_.begin(t, g * std::max(e, 0.0));
        return e;
    }
    void rhs(double, const double*, double, double p, double s, double* dz) const override {
        if (wear_) dz[0] = kw_ * s * p;
    }
    double theta(double t, const double*, double g, double p) const override {
        const heat::Affine A = hist_.eval(t);
        return A.Th + A.Tt * g * p;
    }
    double wear(const double* z) const override { return wear_ ? z[0] : 0.0; }
    void accept_step(double t0, double t1, const std::function<double(double)>& Q, const double*) override {
        hist_.accept(t0, t1, Q);
    }
    std::vector<double> breakpoints() const override { return bps_; }
    int modes() const override { return hist_.roots(); }
    long work() const override { return hist_.work(); }

private:
    model::LoadHistory h_;
    double kw_;
    bool wear_;
    mutable heat::DirectHistory hist_;  // begin() from contact(): the flux at the step's start
    std::vector<double> bps_;
};

}  // namespace

std::unique_ptr<Coupling> make_direct_coupling(const model::Params& p, const model::Effects& e,
                                               const SolverOptions& o) {
    check_option("direct_step", o.direct_step);  // option_ranges.cpp, as `check` applies them
    check_direct_step(o);
    heat::DirectOptions d;
    d.step = o.direct_step;
    return std::make_unique<DirectCoupling>(p, e.wear, d, o.horizon);
}

}  // namespace tribomc::solver
