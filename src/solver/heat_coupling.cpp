// The heat couplings (issue 3): modal (Bessel modes, eqs. 22–25) and PDE (method of lines), both in
// the kernel form of heat.hpp, coupled to the mechanics RK path through coupling.hpp.
//
// Split of the kernel states by rate:
//  - slow states (λ ≤ ode_rate) are extra ODE states z integrated by the RK (DOP853) with the
//    mechanics: a' = −λa + g·p. max_step() keeps λ·h inside DOP853's real stability interval.
//  - fast states (λ > ode_rate: the higher modes, the memory-tail pseudo-modes, or the PDE's stiff
//    eigenmodes) live outside the ODE and are advanced EXACTLY in accept_step, from the step's
//    flux Q(τ) (the dense output) interpolated at Chebyshev points (φ-functions).
//
// Inside a step (RK stages, event location) the fast states at t = t0 + Δ are the exact response
// to a model Q̂ of the flux on (t0, t): a polynomial in σ = (u − t0)/Δ through Q(t0) and the
// current flux Q(t) = g·p(t), whose remaining K coefficients match K probe moments
// ∫ e^{−ρ_i(t−u)}·Q(u) du that the RK integrates as extra states (y_i' = −ρ_i·y_i + Q, ρ_i =
// 0.5·(i+1)), to its own order. The RK then integrates an ODE that the true trajectory satisfies
// up to O(Q^{(K+2)}·Δ^{K+2}) in the fast part of p (K = solver.heat_predictor, default 2), instead
// of a linear interpolation whose O(Q''Δ³) error the error control cannot see. Q(t) enters
// linearly (also through the quasi-static feed-through qp), so p = P0 + T·g·p is solved exactly:
// p = P0/(1 − T·g). Q(t0) after an event is the post-event flux: the RK evaluates its right-hand
// side at the step start with the post-event state, and contact() at t = t0 records it.
//
// Cost per contact() call (issue 3 item 8): the fast states' response is Σ_j w_j·e^{−λ_jΔ}a_j(t0)
// plus Σ_k ĉ_k·Σ_j w_j·k!·φ_{k+1}(−λ_jΔ). Modes with λΔ < 1 enter through Taylor series in Δ over
// prefix power sums (O(19·K) per call, however many they are), modes with λΔ ≥ 40 through the
// algebraic asymptotics of φ summed with suffix sums of w/λ^m (O(K²)); only the modes in between
// cost an exponential each (≈ 20 at the default 60 modes + memory tail).
// The Δ-only parts (the φ-sums and e^{−λΔ} of the middle modes) are cached per Δ rounded to 36
// bits (kernel_sums); the coupling asks the RK path for steps from a ladder 2^(k/8)
// (step_ladder()), so the stage offsets c_i·h recur from step to step and ~3/4 of the calls find
// their sums; what is left per call is the state's part (Σ w·a·e^{−λΔ}, a dot product) and the
// probe system. The middle modes' exponentials and φ recurrences run mode-parallel (Eigen).
// After accept_step the step's own (exact) flux polynomial serves outputs on the step (θ on the
// grid, p_max, θ_max): there a_j(Δ) = e^{−λ_jΔ}·d_j + s_j(Δ) with the particular solution
// s_j = Σ_m (−1)^m Q̂^{(m)}/λ_j^{m+1}, summed over the modes as one polynomial (StepCache); p and θ
// come from one pass, and e^{−λΔ} at the output offsets is cached like the kernel sums (decays).
// The flux polynomial of accept_step interpolates g·p with p the derivative of the dense output
// of ∫p (no in-step heat evaluation per flux node).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "tribomc/model/errors.hpp"
#include "tribomc/solver/coupling.hpp"
#include "tribomc/solver/heat.hpp"
#include "tribomc/solver/heat_coupling.hpp"
#include "tribomc/solver/heat_direct.hpp"
#include "tribomc/solver/option_ranges.hpp"
#include "psi.hpp"

namespace tribomc::solver {

namespace {

using heat::Kernel;
using detail::kPsiAsym;
using detail::kPsiMax;
using detail::PsiTables;
using detail::psi_columns;
using detail::psi_mode;
using detail::psi_tables;

constexpr int kMaxDeg = 20;       // flux polynomials have at most 20 coefficients (flux_nodes ≤ 20)
constexpr double kDead = 40.0;    // e^{−40} ≈ 4e-18: a transient with λΔ beyond this is gone
constexpr double kNegligible = 1e-17;  // |w·d| below this: the transient cannot change p or θ

constexpr int kFactN = 32;
constexpr std::array<double, kFactN> kFact = [] {
    std::array<double, kFactN> a{};
    a[0] = 1.0;
    for (int i = 1; i < kFactN; ++i) a[static_cast<std::size_t>(i)] = a[static_cast<std::size_t>(i - 1)] * i;
    return a;
}();
inline double fact(int k) { return kFact[static_cast<std::size_t>(k)]; }
constexpr std::array<double, kFactN> kInvFact = [] {
    std::array<double, kFactN> a{};
    for (int i = 0; i < kFactN; ++i) a[static_cast<std::size_t>(i)] = 1.0 / kFact[static_cast<std::size_t>(i)];
    return a;
}();
constexpr std::array<double, 32> kInv = [] {
    std::array<double, 32> a{};
    for (int i = 1; i < 32; ++i) a[static_cast<std::size_t>(i)] = 1.0 / i;
    return a;
}();

// φ_0..φ_kmax at −x (x ≥ 0, kmax ≤ 6) for the in-step sums, cheaper than heat::phi_functions
// (which serves any order): for x ≥ 1 the forward recurrence φ_{k+1} = (1/k! − φ_k)/x (relative
// error growth Π k/x ≤ 6! = 720 ulps at worst, ≤ 24 for kmax ≤ 4), below that the Taylor series
// of φ_kmax (terms fall by x/(kmax+1+i) ≤ 1/(kmax+1); the term count is chosen so the first
// dropped term is below 1e-17 relative) and the backward recurrence φ_k = 1/k! − x·φ_{k+1},
// which contracts.
inline void phi_small(double x, int kmax, double* out) {
    if (x >= 1.0) {
        const double r = 1.0 / x;
        out[0] = x < 745.0 ? std::exp(-x) : 0.0;
        for (int k = 0; k < kmax; ++k) out[k + 1] = (kInvFact[static_cast<std::size_t>(k)] - out[k]) * r;
        return;
    }
    const int n = x < 0.01 ? 5 : x < 0.1 ? 8 : x < 0.3 ? 11 : 16;
    // φ_kmax(−x) = Σ_i (−x)^i/(i + kmax)!, Horner from the top.
    double s = 0.0;
    for (int i = n; i >= 0; --i) s = s * (-x) * kInv[static_cast<std::size_t>(i + kmax + 1)] + 1.0;
    out[kmax] = s * kInvFact[static_cast<std::size_t>(kmax)];
    for (int k = kmax; k-- > 0;) out[k] = kInvFact[static_cast<std::size_t>(k)] - x * out[k + 1];
}

// The fast states sorted by λ, with scaled suffix sums Ŝ_m[J] = Σ_{j≥J} w_j·(λ_J/λ_j)^m, so that
// Σ_{j≥J} w_j/λ_j^m = Ŝ_m[J]/λ_J^m without overflow.
struct FastModes {
    int n = 0;
    std::vector<double> lam, wp, wt;
    std::vector<double> Sp, St;  // (kMaxDeg + 2) × (n + 1), row m
    double sp(int m, int J) const { return Sp[static_cast<std::size_t>(m * (n + 1) + J)]; }
    double st(int m, int J) const { return St[static_cast<std::size_t>(m * (n + 1) + J)]; }

    void build() {
        n = static_cast<int>(lam.size());
        const std::size_t stride = static_cast<std::size_t>(n + 1);
        Sp.assign((kMaxDeg + 2) * stride, 0.0);
        St.assign((kMaxDeg + 2) * stride, 0.0);
        // Ŝ_m[J] = w_J + (λ_J/λ_{J+1})^m·Ŝ_m[J+1]: O(n·m), every factor ≤ 1.
        // (λ_J/λ_{J+1})^m by one multiplication per row (not std::pow: set-up cost per sample)
        std::vector<double> q(stride, 1.0), qm(stride, 1.0);
        for (int J = 0; J + 1 < n; ++J) q[static_cast<std::size_t>(J)] = lam[static_cast<std::size_t>(J)] / lam[static_cast<std::size_t>(J + 1)];
        for (int m = 0; m < kMaxDeg + 2; ++m) {
            double a = 0.0, b = 0.0;
            for (int J = n; J-- > 0;) {
                if (J + 1 < n) {
                    const double r = qm[static_cast<std::size_t>(J)];
                    qm[static_cast<std::size_t>(J)] *= q[static_cast<std::size_t>(J)];
                    a *= r;
                    b *= r;
                }
                a += wp[static_cast<std::size_t>(J)];
                b += wt[static_cast<std::size_t>(J)];
                Sp[static_cast<std::size_t>(m) * stride + static_cast<std::size_t>(J)] = a;
                St[static_cast<std::size_t>(m) * stride + static_cast<std::size_t>(J)] = b;
            }
        }
    }
    // First index with λ_j ≥ x.
    int first_at_least(double x) const {
        return static_cast<int>(std::lower_bound(lam.begin(), lam.end(), x) - lam.begin());
    }
};

// The fast states' response on (t0, t0 + Δ] to a flux polynomial Q̂(Δ) = Σ_k c_k·(Δ/hs)^k.
struct StepCache {
    double t0 = 0.0, hs = 1.0;
    int deg = 0;
    std::array<double, kMaxDeg + 1> c{};   // Q̂ in σ = Δ/hs
    int jx = 0;                            // j < jx: φ-function path; j ≥ jx: transient + particular
    int jhi = 0;                           // transients alive for j ∈ [jx, jhi)
    int dn = 0;                            // d_j is set for j ∈ [jx, dn)
    std::vector<double> d;                 // d_j = a_j(t0) − s_j(0), j ≥ jx
    std::array<double, kMaxDeg + 1> Pp{}, Pt{};  // Σ_j w_j s_j as a polynomial in σ
    double sum_p0 = 0.0, sum_t0 = 0.0;     // Σ w_j a_j(t0)
    double Q0 = 0.0;
    bool valid = false;
    mutable Eigen::ArrayXd u_;  // work array over the modes

    double qhat(double sigma) const {
        double r = 0.0;
        for (int k = deg; k >= 0; --k) r = r * sigma + c[static_cast<std::size_t>(k)];
        return r;
    }

    void build(const FastModes& F, const std::vector<double>& a0, double t0_, double hs_, int deg_, const double* coef) {
        build_poly(F, t0_, hs_, deg_, coef);
        sum_p0 = sum_t0 = 0.0;
        for (int j = F.n; j-- > 0;) {
            sum_p0 += F.wp[static_cast<std::size_t>(j)] * a0[static_cast<std::size_t>(j)];
            sum_t0 += F.wt[static_cast<std::size_t>(j)] * a0[static_cast<std::size_t>(j)];
        }
        ensure_d(F, a0, F.n);
        jhi = jx;
        for (int j = F.n; j-- > jx;) {
            const double w = std::max(std::fabs(F.wp[static_cast<std::size_t>(j)]), std::fabs(F.wt[static_cast<std::size_t>(j)]));
            if (w * std::fabs(d[static_cast<std::size_t>(j)]) > kNegligible) {
                jhi = j + 1;
                break;
            }
        }
    }

    // The step's flux, the split jx and the particular solutions' sum Pp, Pt; no transient yet
    // (ensure_d), jhi = all modes. The collocation path's outputs need the transients only of
    // the modes alive at their offsets, a few of the ~140.
    void build_poly(const FastModes& F, double t0_, double hs_, int deg_, const double* coef) {
        t0 = t0_;
        hs = hs_ > 0.0 ? hs_ : 1.0;
        deg = deg_;
        for (int k = 0; k <= kMaxDeg; ++k) c[static_cast<std::size_t>(k)] = k <= deg ? coef[k] : 0.0;
        Q0 = c[0];
        // The particular form sums Σ_m (−1)^m m!·c_m·u^m/λ (u = 1/(λ·hs)); its round-off is
        // ε·Σ|terms|. Use it from the first mode where the derivative terms stay within 10× the
        // polynomial's size (u falls with λ, so the test is monotone); φ-functions below that.
        double cmax = 0.0;
        for (int k = 0; k <= deg; ++k) cmax = std::max(cmax, std::fabs(c[static_cast<std::size_t>(k)]));
        jx = 0;
        while (jx < F.n) {
            const double u = 1.0 / (F.lam[static_cast<std::size_t>(jx)] * hs);
            double sz = 0.0, um = 1.0;
            for (int m = 1; m <= deg; ++m) {
                um *= u;
                sz += fact(m) * std::fabs(c[static_cast<std::size_t>(m)]) * um;
            }
            if (sz <= 10.0 * cmax) break;
            ++jx;
        }
        if (d.size() < static_cast<std::size_t>(F.n)) d.assign(static_cast<std::size_t>(F.n), 0.0);
        dn = jx;
        jhi = F.n;
        // Σ_{j≥jx} w_j s_j(σ) = Σ_m (−1)^m G_m·d^mQ̂/dσ^m, G_m = Ŝ_{m+1}[jx]/(λ_jx·(λ_jx·hs)^m).
        Pp.fill(0.0);
        Pt.fill(0.0);
        if (jx < F.n) {
            const double lJ = F.lam[static_cast<std::size_t>(jx)], r = 1.0 / (lJ * hs);
            double sg = 1.0 / lJ;  // (−r)^m/λ_jx
            for (int m = 0; m <= deg; ++m, sg *= -r) {
                const double gp = sg * F.sp(m + 1, jx), gt = sg * F.st(m + 1, jx);
                for (int i = 0; i + m <= deg; ++i) {
                    const double f = c[static_cast<std::size_t>(i + m)] * fact(i + m) / fact(i);
                    Pp[static_cast<std::size_t>(i)] += gp * f;
                    Pt[static_cast<std::size_t>(i)] += gt * f;
                }
            }
        }
        valid = true;
    }

    // d_j = a_j(t0) − s_j(0) for jx ≤ j < jend, s_j(0) = Σ_m (−1)^m m!·c_m·u^m / λ (Horner in
    // u = 1/(λ·hs)), mode-parallel, for the modes not yet done.
    void ensure_d(const FastModes& F, const std::vector<double>& a0, int jend) {
        if (jend <= dn) return;
        const int n = jend - dn;
        const Eigen::Map<const Eigen::ArrayXd> lam(F.lam.data() + dn, n), a(a0.data() + dn, n);
        Eigen::Map<Eigen::ArrayXd> dv(d.data() + dn, n);
        if (u_.size() < F.n) u_.resize(F.n);
        auto u = u_.head(n);
        u = (lam * hs).inverse();
        dv.setConstant(fact(deg) * c[static_cast<std::size_t>(deg)]);
        for (int m = deg; m-- > 0;) dv = dv * (-u) + fact(m) * c[static_cast<std::size_t>(m)];
        dv = a - dv / lam;
        dn = jend;
    }

    // Σ_j wp_j·a_j(t0 + Δ) and Σ_j wt_j·a_j(t0 + Δ) in one pass (the outputs ask for p and θ at
    // the same times: one a_j(Δ) serves both), Δ > 0.
    // `ex` (if non-null) holds e^{−λ_jΔ} for j < first_at_least(kDead/Δ) (KernelCoupling::decays).
    void eval2(const FastModes& F, const std::vector<double>& a0, double delta, double& rp, double& rt,
               double* work, const double* ex = nullptr) const {
        const double sigma = delta / hs;
        double sp = 0.0, stt = 0.0;
        for (int k = deg; k >= 0; --k) {
            sp = sp * sigma + Pp[static_cast<std::size_t>(k)];
            stt = stt * sigma + Pt[static_cast<std::size_t>(k)];
        }
        if (jx > 0) {
            std::array<double, kMaxDeg + 1> q{};
            double f = 1.0;
            for (int k = 0; k <= deg; ++k, f *= sigma) q[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)] * f;
            for (int j = 0; j < jx; ++j) {
                const double a = heat::advance_mode(a0[static_cast<std::size_t>(j)], F.lam[static_cast<std::size_t>(j)], delta,
                                                    q.data(), deg + 1, work);
                sp += F.wp[static_cast<std::size_t>(j)] * a;
                stt += F.wt[static_cast<std::size_t>(j)] * a;
            }
        }
        const int jend = std::min(std::max(jx, F.first_at_least(kDead / delta)), jhi);
        for (int j = jx; j < jend; ++j) {
            const double e = d[static_cast<std::size_t>(j)] *
                             (ex ? ex[j] : std::exp(-F.lam[static_cast<std::size_t>(j)] * delta));
            sp += F.wp[static_cast<std::size_t>(j)] * e;
            stt += F.wt[static_cast<std::size_t>(j)] * e;
        }
        rp = sp;
        rt = stt;
    }
};

constexpr int kMaxBk = 13;  // kernel sums Bk_m, m ≤ 12 (collocation: nodes − 1 ≤ 11)

// The Δ-only part of the fast states' response (KernelCoupling::kernel_sums).
struct KernelSums {
    double delta = -1.0;
    int deg = -1;
    bool half = false;  // the basis (u/hs)^{m/2} (thermal_affine)
    int j1 = 0, jdead = 0;
    std::array<double, kMaxBk> Bp{}, Bt{};  // p and θ weights, deg < kMaxBk
    const std::array<double, kMaxBk>& B(bool theta) const { return theta ? Bt : Bp; }
    std::vector<double> e;  // e^{−λ_jΔ}, j ∈ [j1, jdead)
    std::vector<double> elow;  // collocation: e^{−λ_jΔ}, j < j1 (the free response without power sums)
};
// A per-mode propagator over a step (KernelCoupling::propagator).
struct Prop {
    double h = -1.0;
    int deg = -1;
    bool half = false;
    std::vector<double> e, M;
    // The modes j ≥ jd have λh ≥ kDead (e_j below the last bit): after the step their states are
    // the particular response Σ_m c_m·M[m·n + j] alone, and Σ_{j≥jd} w_j·M[m·n + j] = Sp[m], St[m].
    int jd = 0;
    std::array<double, kMaxBk> Sp{}, St{};
};
// e^{−λΔ} at an output offset (KernelCoupling::decays).
struct Decays {
    double delta = -1.0;
    std::vector<double> e;
};

// What a heat coupling derives from its kernel alone: the modes (slow ones for the DOP853 step, fast
// ones sorted), the prefix power sums, and the caches of kernel sums, propagators and decays per Δ
// (pure functions of the canonical Δ: a sample's results do not depend on which samples filled
// them). The samples of an ensemble with the same heat parameters share one (make_heat_coupling's
// cache): the Bessel roots, the modal weights and most kernel sums are then computed once per rank.
struct KernelShared {
    bool built = false;
    double qp = 0.0, qt = 0.0;
    int modes = 0;
    std::vector<double> slam, swp, swt;  // RK states (slow modes)
    FastModes F;
    int jpow = 0;                        // prefix power sums over the fast modes j < jpow
    std::vector<double> Wp, Wt;          // Σ_{j<J} w·λ^i (row i, column J)
    std::vector<std::unique_ptr<KernelSums>> sums;  // 2^sums_bits() slots, allocated when first used
    std::vector<Prop> props = std::vector<Prop>(128);  // filled when first used
    std::vector<Decays> decays;          // the DOP853 step's output decays (256 slots)
};

class KernelCoupling final : public Coupling {
    // (declared first: the references below are bound to its parts)
    std::shared_ptr<KernelShared> S_;
    std::vector<double>& slam_;
    std::vector<double>& swp_;
    std::vector<double>& swt_;
    FastModes& F_;
    int& jpow_;
    std::vector<double>& Wp_;
    std::vector<double>& Wt_;
    std::vector<std::unique_ptr<KernelSums>>& sums_;
    std::vector<Prop>& props_;
    std::vector<Decays>& decays_;

public:
    // S: the kernel's shared part, built here from k if it is not yet (k may then be null).
    KernelCoupling(const model::Params& p, bool wear, std::shared_ptr<KernelShared> S, const Kernel* k,
                   const HeatCouplingKnobs& kn, bool colloc)
        : S_(std::move(S)), slam_(S_->slam), swp_(S_->swp), swt_(S_->swt), F_(S_->F), jpow_(S_->jpow), Wp_(S_->Wp),
          Wt_(S_->Wt), sums_(S_->sums), props_(S_->props), decays_(S_->decays), h_(p.h_U), kw_(p.kw), wear_(wear),
          colloc_(colloc), nodes_(kn.flux_nodes), K_(colloc ? 0 : kn.predictor) {
        if (!S_->built) {
            if (!k) throw std::logic_error("KernelCoupling: an unbuilt shared kernel without its kernel");
            build_shared(*k, kn);
        }
        qp_ = S_->qp;
        qt_ = S_->qt;
        modes_ = S_->modes;
        if (F_.n == 0) K_ = 0;  // no fast states: nothing to predict
        for (int i = 0; i < K_; ++i) plam_[static_cast<std::size_t>(i)] = kProbeRate * (i + 1);
        double lmax = 0.0;
        for (double l : slam_) lmax = std::max(lmax, l);
        for (int i = 0; i < K_; ++i) lmax = std::max(lmax, plam_[static_cast<std::size_t>(i)]);
        max_step_ = lmax > 0.0 ? kn.stability / lmax : std::numeric_limits<double>::infinity();
        a_.assign(static_cast<std::size_t>(F_.n), 0.0);
        a_prev_ = a_;
        a_ok_ = F_.n;
        for (auto* v : {&xs_, &rs_, &ps_, &hs_, &es_, &us_}) v->setZero(F_.n);
        work_.assign(static_cast<std::size_t>(kMaxDeg + 3), 0.0);
        ns_ = static_cast<int>(slam_.size());
        if (!colloc_) {  // the collocation step's free response uses the decays (KernelSums::elow)
            const std::size_t st = static_cast<std::size_t>(jpow_ + 1);
            Ap_.assign(kTerms * st, 0.0);
            At_.assign(kTerms * st, 0.0);
        }
    }

    void build_shared(const Kernel& k, const HeatCouplingKnobs& kn) {
        S_->qp = k.qp;
        S_->qt = k.qt;
        S_->modes = k.eigen_modes;
        std::vector<int> fast;
        for (int j = 0; j < k.size(); ++j) {
            if (!colloc_ && k.lambda[static_cast<std::size_t>(j)] <= kn.ode_rate) {
                slam_.push_back(k.lambda[static_cast<std::size_t>(j)]);
                swp_.push_back(k.wp[static_cast<std::size_t>(j)]);
                swt_.push_back(k.wt[static_cast<std::size_t>(j)]);
            } else {
                fast.push_back(j);
            }
        }
        std::sort(fast.begin(), fast.end(), [&](int a, int b) { return k.lambda[static_cast<std::size_t>(a)] < k.lambda[static_cast<std::size_t>(b)]; });
        for (int j : fast) {
            F_.lam.push_back(k.lambda[static_cast<std::size_t>(j)]);
            F_.wp.push_back(k.wp[static_cast<std::size_t>(j)]);
            F_.wt.push_back(k.wt[static_cast<std::size_t>(j)]);
        }
        F_.build();
        sums_.resize(std::size_t{1} << sums_bits());
        if (!colloc_) decays_.resize(256);
        // Prefix power sums for the modes with λΔ < 1 (see in_step); only over λ ≤ 1e15 so that
        // λ^19 stays finite.
        jpow_ = F_.first_at_least(1e15);
        const std::size_t st = static_cast<std::size_t>(jpow_ + 1);
        Wp_.assign(kTerms * st, 0.0);
        Wt_.assign(kTerms * st, 0.0);
        std::vector<double> lp(static_cast<std::size_t>(jpow_), 1.0);  // λ_J^i, one multiplication per row
        for (int i = 0; i < kTerms; ++i) {
            double a = 0.0, b = 0.0;
            for (int J = 0; J < jpow_; ++J) {
                const double li = lp[static_cast<std::size_t>(J)];
                lp[static_cast<std::size_t>(J)] *= F_.lam[static_cast<std::size_t>(J)];
                a += F_.wp[static_cast<std::size_t>(J)] * li;
                b += F_.wt[static_cast<std::size_t>(J)] * li;
                Wp_[static_cast<std::size_t>(i) * st + static_cast<std::size_t>(J + 1)] = a;
                Wt_[static_cast<std::size_t>(i) * st + static_cast<std::size_t>(J + 1)] = b;
            }
        }
        S_->built = true;
    }

    int size() const override { return ns_ + K_ + (wear_ ? 1 : 0); }
    void initial(double* z) const override { std::fill(z, z + size(), 0.0); }

    double contact(double t, const double* z, double g) const override {
        if (colloc_ && col_in_step(t)) return h_(t) - (wear_ ? z[0] : 0.0) + col_eval(t - t_cur_, false);
        double P0 = h_(t) - (wear_ ? z[ns_ + K_] : 0.0), T = qp_;
        for (int i = ns_; i-- > 0;) P0 += swp_[static_cast<std::size_t>(i)] * z[i];
        const bool at_start = !(t - t_cur_ > 0.0) && !in_post(t);
        P0 += fast_part(t, z, false, T);
        double e = P0;
        if (P0 > 0.0) {
            const double d = 1.0 - T * g;
            // d ≤ 0 would mean a thermal runaway within one step (T·g ≥ 1): not reachable for the
            // model's ranges (T ≤ qp + Σ w/λ over the fast modes ≪ 1); keep e finite and large.
            e = d > 0.0 ? P0 / d : P0 / std::numeric_limits<double>::epsilon();
        }
        if (at_start && t == t_cur_) Q0_ = g * std::max(e, 0.0);
        return e;
    }

    void rhs(double, const double* z, double g, double p, double s, double* dz) const override {
        const double Q = g * p;
        for (int i = 0; i < ns_; ++i) dz[i] = -slam_[static_cast<std::size_t>(i)] * z[i] + Q;
        for (int i = 0; i < K_; ++i) dz[ns_ + i] = -plam_[static_cast<std::size_t>(i)] * z[ns_ + i] + Q;
        if (wear_) dz[ns_ + K_] = kw_ * s * p;  // Archard, eq. 12
    }

    double theta(double t, const double* z, double g, double p) const override {
        if (colloc_ && col_in_step(t)) return col_eval(t - t_cur_, true);
        const double Q = g * p;
        double th = 0.0, T = qt_;
        for (int i = ns_; i-- > 0;) th += swt_[static_cast<std::size_t>(i)] * z[i];
        th += fast_part(t, z, true, T);
        return th + T * Q;
    }

    double wear(const double* z) const override { return wear_ ? z[ns_ + K_] : 0.0; }

    void accept_step(double t0, double t1, const std::function<double(double)>& Q, const double* z1) override {
        const double h = t1 - t0;
        if (!(h > 0.0)) return;
        if (colloc_) {
            col_accept(t0, t1);
            return;
        }
        // Sample Q first: it calls contact(), which must still see the state at t0.
        const heat::StepPoly poly = heat::fit_step(Q, t0, h, nodes_);
        const int deg = nodes_ - 1;
        // The step's exact flux polynomial for outputs on [t0, t1).
        a_prev_ = a_;
        post_.build(F_, a_prev_, t0, h, deg, poly.c.data());
        post_hit_ = false;
        std::array<double, kMaxDeg + 1> D{};  // d^mQ̂/dσ^m at σ = 1
        for (int m = 0; m <= deg; ++m) {
            double s = 0.0;
            for (int k = deg; k >= m; --k) s += poly.c[static_cast<std::size_t>(k)] * fact(k) / fact(k - m);
            D[static_cast<std::size_t>(m)] = s;
        }
        for (int j = 0; j < post_.jx; ++j)
            a_[static_cast<std::size_t>(j)] = heat::advance_mode(a_prev_[static_cast<std::size_t>(j)], F_.lam[static_cast<std::size_t>(j)],
                                                                 h, poly.c.data(), nodes_, work_.data());
        if (post_.jx < F_.n) {
            // a_j(h) = e^{−λh}·d_j + s_j(1), s_j(1) = Σ_m (−1)^m D_m·u^m / λ (u = 1/(λh)), mode-parallel;
            // e^{−λh} only while λh < kDead (e^{−40} ≈ 4e-18: below the last bit of a_j)
            const int j0 = post_.jx, n = F_.n - j0;
            const Eigen::Map<const Eigen::ArrayXd> lam(F_.lam.data() + j0, n), dv(post_.d.data() + j0, n);
            Eigen::Map<Eigen::ArrayXd> av(a_.data() + j0, n);
            auto u = rs_.head(n);
            auto sv = ps_.head(n);
            u = (lam * h).inverse();
            sv.setConstant(D[static_cast<std::size_t>(deg)]);
            for (int m = deg; m-- > 0;) sv = sv * (-u) + D[static_cast<std::size_t>(m)];
            av = sv / lam;
            const int nl = std::max(0, std::min(F_.n, F_.first_at_least(kDead / h)) - j0);
            if (nl > 0) av.head(nl) += (-(lam.head(nl) * h)).exp() * dv.head(nl);
        }
        updates_ += F_.n;
        t_prev_ = t0;
        t_cur_ = t1;
        has_post_ = true;
        sum_p_ = sum_t_ = 0.0;
        for (int j = F_.n; j-- > 0;) {
            sum_p_ += F_.wp[static_cast<std::size_t>(j)] * a_[static_cast<std::size_t>(j)];
            sum_t_ += F_.wt[static_cast<std::size_t>(j)] * a_[static_cast<std::size_t>(j)];
        }
        for (int i = 0; i < K_; ++i) zp0_[static_cast<std::size_t>(i)] = z1[ns_ + i];
        pow_ok_ = 0;  // the prefix sums over w·a·λ^i are rebuilt lazily, as far as in_step needs them
        Q0_ = D[0];  // replaced by the post-event flux when the next step starts after an event
    }

    bool collocation() const override { return colloc_; }

    double thermal_affine(double delta, double hs, int deg, double* coef, bool half) const override {
        // Fast states at Δ: the free decay plus the exact response to Q̂(u) = Σ_m c_m·(u/hs)^{α_m},
        // ∫₀^Δ e^{−λ(Δ−u)}(u/hs)^α du = Δ·(Δ/hs)^α·ψ_α(λΔ), summed over the modes (Bk_m);
        // the quasi-static tail adds qp·Q̂(Δ).
        if (deg >= kMaxBk) throw std::invalid_argument("thermal_affine: degree " + std::to_string(deg));
        double r = 1.0;
        const double x = detail::basis_x(half, delta / hs);
        if (F_.n == 0 || !(delta > 0.0)) {
            if (coef)
                for (int m = 0; m <= deg; ++m, r *= x) coef[m] = qp_ * r;
            return F_.n == 0 ? 0.0 : sum_p_;
        }
        const KernelSums& S = kernel_sums(delta, deg, half);
        if (coef)
            for (int m = 0; m <= deg; ++m, r *= x) coef[m] = (delta * S.Bp[static_cast<std::size_t>(m)] + qp_) * r;
        if (!colloc_) return free_response(S, false);
        double fp, ft;
        col_free(S, fp, ft);
        return fp;
    }

    void set_step_flux(double h, int deg, const double* c, bool half, const double* nodes, int nn) override {
        if (deg >= kMaxBk) throw std::invalid_argument("set_step_flux: degree " + std::to_string(deg));
        if (nn > kMaxBk) throw std::invalid_argument("set_step_flux: nodes " + std::to_string(nn));
        col_nn_ = nodes ? nn : 0;
        for (int i = 0; i < col_nn_; ++i) col_nodes_[static_cast<std::size_t>(i)] = canonical_delta(nodes[i]);
        col_h_ = h;
        col_deg_ = deg;
        col_half_ = half;
        for (int m = 0; m <= deg; ++m) col_c_[static_cast<std::size_t>(m)] = c[m];
        col_set_ = true;
        col_memo_ok_ = false;
        col_pc_ok_ = false;
    }

    double max_step() const override { return max_step_; }
    double step_ladder() const override { return F_.n > 0 ? (colloc_ ? kColLadder : kLadder) : 0.0; }
    std::vector<double> breakpoints() const override { return h_.breakpoints(); }
    int modes() const override { return modes_; }
    long work() const override { return updates_; }

private:
    static constexpr int kMaxProbes = 4;
    static constexpr int kTerms = 19;  // Taylor terms for λΔ < 1: 1/19! ≈ 8e-18
    static_assert(kTerms == detail::kPsiTaylor && detail::kPsiAsym <= kMaxDeg + 1 && kMaxBk <= kPsiMax,
                  "psi.hpp's tables serve the prefix and suffix power sums");
    // Step sizes 2^(k/8): 8 rungs per octave (steps at most 9 % below what the error control
    // allows), so that kernel_sums' entries serve the stages of many steps.
    static constexpr double kLadder = 8.0;
    // The collocation step: 2 rungs per octave (its node weights, kernel sums and propagators are
    // cached per step size; fewer distinct sizes cost less than the ≤ 29 % shorter steps, measured
    // 14.7 M against 16.1 M instructions with 8 rungs on the Figure 3 scene).
    static constexpr double kColLadder = 2.0;
    // Probe i decays at rate (i + 1)·kProbeRate: bounded states (|y| ≤ max Q/ρ), distinct over a step.
    static constexpr double kProbeRate = 0.5;

    // ---- collocation (solver.heat_step = "collocation") ----
    // The step's flux polynomial Q̂(u) = Σ_m col_c_[m]·(u/col_h_)^m from t_cur_ (set_step_flux):
    // contact() and theta() inside the step are the exact response to it, from the same kernel
    // sums as thermal_affine (so an output at a node is the collocation's own p), and accept_step
    // advances every mode exactly with it (col_accept).
    // (up to 1 % past the step's end: the driver locates an event that closes a step it redid to
    // that event on the polynomial's continuation, up to 0.1 % past the end)
    bool col_in_step(double t) const { return col_set_ && t > t_cur_ && t <= t_cur_ + col_h_ * (1.0 + 1e-2); }
    double col_eval(double delta, bool theta) const {
        // p and θ are asked at the same times (outputs): both from one pass, the second from the memo
        if (!(col_memo_ok_ && delta == col_memo_d_)) {
            // At a node of the step: from its kernel sums (the collocation's own values); elsewhere
            // (grid outputs, event functions, refined maxima) directly over the modes, not cached.
            // Which of the two is decided by the offset alone, never by what a cache happens to
            // hold: the samples of an ensemble share the caches, and a sample's results must not
            // depend on the samples before it.
            if (!col_is_node(delta)) {
                col_direct(delta);
                return theta ? col_memo_t_ : col_memo_p_;
            }
            const KernelSums& S = kernel_sums(delta, col_deg_, col_half_);
            double vp = 0.0, vt = 0.0;
            col_free(S, vp, vt);
            const double x = detail::basis_x(col_half_, delta / col_h_);
            double r = 1.0;
            for (int m = 0; m <= col_deg_; ++m, r *= x) {
                const double c = r * col_c_[static_cast<std::size_t>(m)];
                vp += (delta * S.Bp[static_cast<std::size_t>(m)] + qp_) * c;
                vt += (delta * S.Bt[static_cast<std::size_t>(m)] + qt_) * c;
            }
            col_memo_ok_ = true;
            col_memo_d_ = delta;
            col_memo_p_ = vp;
            col_memo_t_ = vt;
        }
        return theta ? col_memo_t_ : col_memo_p_;
    }
    mutable bool col_memo_ok_ = false;
    mutable double col_memo_d_ = 0.0, col_memo_p_ = 0.0, col_memo_t_ = 0.0;
    // The particular form of the step's response (integer basis), built at the first in-step
    // output after set_step_flux.
    const StepCache& col_particular() const {
        if (!col_pc_ok_) {
            col_pc_.build_poly(F_, t_cur_, col_h_, col_deg_, col_c_.data());
            col_pc_ok_ = true;
        }
        return col_pc_;
    }
    mutable StepCache col_pc_;
    mutable bool col_pc_ok_ = false;
    // The free responses (p and θ) at the node offsets of the steps from t_cur_ (a step, its
    // redo, the cut at an event): each is asked by every node weight of a step and again by the
    // outputs at the nodes. Valid until col_accept moves the states.
    static constexpr int kFreeMemo = 32;
    mutable std::array<double, kFreeMemo> fm_d_{}, fm_p_{}, fm_t_{};
    mutable int fm_n_ = 0;
    void col_free(const KernelSums& S, double& fp, double& ft) const {
        for (int i = 0; i < fm_n_; ++i)
            if (fm_d_[static_cast<std::size_t>(i)] == S.delta) {
                fp = fm_p_[static_cast<std::size_t>(i)];
                ft = fm_t_[static_cast<std::size_t>(i)];
                return;
            }
        free_response2(S, fp, ft);
        if (fm_n_ < kFreeMemo) {
            fm_d_[static_cast<std::size_t>(fm_n_)] = S.delta;
            fm_p_[static_cast<std::size_t>(fm_n_)] = fp;
            fm_t_[static_cast<std::size_t>(fm_n_)] = ft;
            ++fm_n_;
        }
    }
    // p's and θ's thermal parts at Δ for the step's flux polynomial in one pass over the modes,
    // without the per-power kernel sums: per mode the response u_j = e^{−λΔ}a_j + Δ·Σ_m ĉ_m·m!·φ_{m+1}
    // (ĉ_m = c_m·(Δ/h)^m), then two dot products (the same quantities as kernel_sums +
    // free_response2 + col_eval, with the same three regimes of λΔ).
    void col_direct(double delta) const {
        const int deg = col_deg_, n = F_.n;
        const bool half = col_half_;
        std::array<double, kMaxBk> ch{};
        const double x = detail::basis_x(half, delta / col_h_);
        double r = 1.0, qsum = 0.0;
        for (int m = 0; m <= deg; ++m, r *= x) {
            ch[static_cast<std::size_t>(m)] = col_c_[static_cast<std::size_t>(m)] * r;
            qsum += ch[static_cast<std::size_t>(m)];
        }
        double vp = qp_ * qsum, vt = qt_ * qsum;  // quasi-static feed-through of Q̂(Δ)
        // The modes j ≥ jx (λ·h large enough, see StepCache::build; the flux a polynomial in u/h):
        // the transient e^{−λΔ}·d_j plus the particular solution, summed over the modes once per
        // step as a polynomial in Δ/h (col_particular). ~4× fewer operations than the
        // recurrences per output, and exact for the same polynomial flux.
        const StepCache* pc = half ? nullptr : &col_particular();
        const int jx = pc ? pc->jx : n;
        const int jalive = F_.first_at_least(kDead / delta);  // λΔ < 40 below it
        const int jdead = pc ? jx : jalive;
        const int j1 = std::min({jpow_, F_.first_at_least(1.0 / delta), jx});
        // the states read below: every mode before jdead (the recurrences' range), and with the
        // particular form the transients alive at Δ
        const int jend = std::max(jx, jalive);
        ensure_a(pc ? jend : jdead);
        if (j1 > 0) {
            // λΔ < 1: the polynomial part from the static prefix power sums, the decay directly;
            // as many Taylor terms as the largest λΔ among them needs
            const std::size_t st = static_cast<std::size_t>(jpow_ + 1), J = static_cast<std::size_t>(j1);
            double di = 1.0;
            const auto& tay = psi_tables().taylor[half];
            const int nterms = taylor_terms(F_.lam[static_cast<std::size_t>(j1 - 1)] * delta);
            // f_i = Σ_k ĉ_k·Γ(α_k+1)/Γ(α_k+i+2), summed over k in order for every i, the terms i
            // innermost (independent accumulators, contiguous rows of the table: vectorised)
            double fs[kTerms] = {};
            for (int k = 0; k <= deg; ++k) {
                const double c = ch[static_cast<std::size_t>(k)];
                const double* t = tay[k];
                for (int i = 0; i < nterms; ++i) fs[i] += c * t[i];
            }
            for (int i = 0; i < nterms; ++i, di *= -delta) {
                const double f = fs[i] * (di * delta);
                vp += f * Wp_[static_cast<std::size_t>(i) * st + J];
                vt += f * Wt_[static_cast<std::size_t>(i) * st + J];
            }
            const Eigen::Map<const Eigen::ArrayXd> lam(F_.lam.data(), j1), av(a_.data(), j1), wp(F_.wp.data(), j1),
                wt(F_.wt.data(), j1);
            auto u = rs_.head(j1);
            u = av * (-(lam * delta)).exp();
            vp += (wp * u).sum();
            vt += (wt * u).sum();
        }
        const int nm = jdead - j1;
        if (nm > 0) {
            // 1 ≤ λΔ < 40 (or the modes past the power sums): exponential and forward recurrence
            const Eigen::Map<const Eigen::ArrayXd> lam(F_.lam.data() + j1, nm), av(a_.data() + j1, nm),
                wp(F_.wp.data() + j1, nm), wt(F_.wt.data() + j1, nm);
            auto xv = xs_.head(nm);
            auto rr = rs_.head(nm);
            auto ee = es_.head(nm);
            auto u = us_.head(nm);
            xv = lam * delta;
            rr = xv.inverse();
            ee = (-xv).exp();
            u = av * ee;
            psi_columns(nm, xv.data(), rr.data(), ee.data(), half, deg, ps_.data(), hs_.data(),
                        [&](int m, const auto& psi) { u += (delta * ch[static_cast<std::size_t>(m)]) * psi; });
            vp += (wp * u).sum();
            vt += (wt * u).sum();
        }
        if (pc) {
            const double sigma = delta / col_h_;
            double sp = 0.0, stt = 0.0;
            for (int k = deg; k >= 0; --k) {
                sp = sp * sigma + pc->Pp[static_cast<std::size_t>(k)];
                stt = stt * sigma + pc->Pt[static_cast<std::size_t>(k)];
            }
            vp += sp;
            vt += stt;
            if (jend > jx) {
                col_pc_.ensure_d(F_, a_, jend);
                const int nt = jend - jx;
                const Eigen::Map<const Eigen::ArrayXd> lam(F_.lam.data() + jx, nt), dv(pc->d.data() + jx, nt),
                    wp(F_.wp.data() + jx, nt), wt(F_.wt.data() + jx, nt);
                auto u = us_.head(nt);
                u = dv * (-(lam * delta)).exp();
                vp += (wp * u).sum();
                vt += (wt * u).sum();
            }
        } else if (jdead < n) {  // λΔ ≥ 40
            std::array<double, kMaxBk> sp{}, stt{};
            dead_sums(jdead, delta, deg, half, sp, stt);
            for (int k = 0; k <= deg; ++k) {
                vp += delta * ch[static_cast<std::size_t>(k)] * sp[static_cast<std::size_t>(k)];
                vt += delta * ch[static_cast<std::size_t>(k)] * stt[static_cast<std::size_t>(k)];
            }
        }
        col_memo_ok_ = true;
        col_memo_d_ = delta;
        col_memo_p_ = vp;
        col_memo_t_ = vt;
    }
    // Terms of the x < 1 Taylor series of ψ_α(x) = Σ_i (−x)^i·Γ(α+1)/Γ(α+i+2) that reach the last
    // bit for every x ≤ xmax: the i-th term is at most x^i/(i+1)!, and ψ_α(x) ≥ e^{−1}/(α+1) > 0.02
    // for x < 1, α ≤ 12, so the first dropped term must be below 2e-19 (kTerms = 19 at x → 1).
    static int taylor_terms(double xmax) {
        static const std::array<double, kTerms + 1> lim = [] {
            std::array<double, kTerms + 1> a{};
            for (int N = 1; N <= kTerms; ++N) a[static_cast<std::size_t>(N)] = std::pow(2e-19 * std::tgamma(N + 2.0), 1.0 / N);
            return a;
        }();
        for (int N = 1; N < kTerms; ++N)
            if (xmax <= lim[static_cast<std::size_t>(N)]) return N;
        return kTerms;
    }

    // Per-mode propagator over a step h for the monomial flux basis: a_j(h) = e_j·a_j(0) +
    // Σ_m M[m·n + j]·c_m with M = h·m!·φ_{m+1}(−λ_j h) (column m over the modes); cached per
    // canonical h (steps come from the ladder, so most steps find theirs).
    const Prop& propagator(double h_in, int deg, bool half) const {
        const double h = canonical_delta(h_in);
        std::uint64_t b;
        std::memcpy(&b, &h, sizeof b);
        Prop& P = props_[static_cast<std::size_t>((((b >> 16) + half) * 0x9E3779B97F4A7C15ull) >> 57)];
        if (P.h == h && P.deg == deg && P.half == half) return P;
        P.h = h;
        P.deg = deg;
        P.half = half;
        const int w = deg + 1, n = F_.n;
        P.e.resize(static_cast<std::size_t>(n));
        P.M.resize(static_cast<std::size_t>(n * w));
        // λh < 1: the Taylor series, mode by mode
        const int j1 = F_.first_at_least(1.0 / h);
        double ph[kPsiMax];
        for (int j = 0; j < j1; ++j) {
            psi_mode(F_.lam[static_cast<std::size_t>(j)] * h, half, deg, ph, &P.e[static_cast<std::size_t>(j)]);
            for (int m = 0; m < w; ++m) P.M[static_cast<std::size_t>(m * n + j)] = h * ph[m];
        }
        if (j1 < n) {
            // λh ≥ 1: the forward recurrences (stable there), mode-parallel
            const int nm = n - j1;
            const Eigen::Map<const Eigen::ArrayXd> lam(F_.lam.data() + j1, nm);
            Eigen::Map<Eigen::ArrayXd> e(P.e.data() + j1, nm);
            auto x = xs_.head(nm);
            auto r = rs_.head(nm);
            x = lam * h;
            e = (-x.min(745.0)).exp();
            r = x.inverse();
            psi_columns(nm, x.data(), r.data(), P.e.data() + j1, half, deg, ps_.data(), hs_.data(), [&](int m, const auto& psi) {
                Eigen::Map<Eigen::ArrayXd>(P.M.data() + static_cast<std::size_t>(m * n + j1), nm) = h * psi;
            });
        }
        P.jd = first_dead(h);
        const int nd = n - P.jd;
        for (int m = 0; m < w; ++m) {
            const Eigen::Map<const Eigen::ArrayXd> Mm(P.M.data() + static_cast<std::size_t>(m * n + P.jd), nd);
            P.Sp[static_cast<std::size_t>(m)] = nd > 0 ? (Eigen::Map<const Eigen::ArrayXd>(F_.wp.data() + P.jd, nd) * Mm).sum() : 0.0;
            P.St[static_cast<std::size_t>(m)] = nd > 0 ? (Eigen::Map<const Eigen::ArrayXd>(F_.wt.data() + P.jd, nd) * Mm).sum() : 0.0;
        }
        return P;
    }
    // The first mode dead over a step of (canonical) length h: λh ≥ kDead from it on.
    int first_dead(double h) const { return F_.first_at_least(kDead / h); }
    // The collocation path keeps explicit states only for the modes alive over the last step
    // (j < a_ok_); the others are that step's particular response, Σ_m lc_[m]·M[m·n + j] of its
    // propagator (their e^{−λh}·a_j(t0) ≤ e^{−40}·a_j(t0) dropped), and are formed when a
    // reader needs them (an output or node offset short enough for them to be alive): most of
    // the ~140 fast states (the high modes and the memory tail's pseudo-modes) never are.
    void ensure_a(int J) const {
        if (J <= a_ok_) return;
        J = std::min(J, F_.n);
        const Prop* P = last_prop();
        const int n = F_.n, w = lc_deg_ + 1;
        for (int j = a_ok_; j < J; ++j) {
            double s = 0.0;
            for (int m = 0; m < w; ++m) s += lc_[static_cast<std::size_t>(m)] * P->M[static_cast<std::size_t>(m * n + j)];
            a_[static_cast<std::size_t>(j)] = s;
        }
        updates_ += J - a_ok_;
        a_ok_ = J;
    }
    // The last accepted step's propagator (its slot, unless a later step's size took it over:
    // then rebuilt, the same numbers).
    const Prop* last_prop() const {
        if (lp_ && lp_->h == lh_ && lp_->deg == lc_deg_ && lp_->half == lc_half_) return lp_;
        lp_ = &propagator(lh_, lc_deg_, lc_half_);
        return lp_;
    }
    mutable int a_ok_ = 0;
    mutable const Prop* lp_ = nullptr;
    double lh_ = 0.0;
    int lc_deg_ = 0;
    bool lc_half_ = false;
    std::array<double, kMaxBk> lc_{};
    void col_accept(double t0, double t1) {
        const double h = t1 - t0;
        if (!col_set_ || std::fabs(h - col_h_) > 1e-12 * std::max(1.0, std::fabs(t1)))
            throw std::logic_error("collocation accept_step without its step flux");
        // The modes alive over this step need their states at t0 (ensure_a, from the last step's
        // propagator, before this step's may take its cache slot).
        const int jd = first_dead(canonical_delta(h));  // = the propagator's P.jd
        ensure_a(jd);
        const Prop& P = propagator(h, col_deg_, col_half_);
        const int w = col_deg_ + 1, nl = P.jd;  // the modes alive over the step
        // a_j ← e_j·a_j + Σ_m c_m·M[m·F_.n + j] for j < nl, summed in that order, in blocks of 8
        // modes held in registers (one pass over a_ instead of one per coefficient).
        {
            const int nfull = F_.n;
            double* a = a_.data();
            const double* e = P.e.data();
            const double* M = P.M.data();
            constexpr int B = 8;
            int j0 = 0;
            for (; j0 + B <= nl; j0 += B) {
                double s[B];
                for (int i = 0; i < B; ++i) s[i] = a[j0 + i] * e[j0 + i];
                for (int m = 0; m < w; ++m) {
                    const double c = col_c_[static_cast<std::size_t>(m)];
                    const double* Mm = M + static_cast<std::size_t>(m * nfull + j0);
                    for (int i = 0; i < B; ++i) s[i] += c * Mm[i];
                }
                for (int i = 0; i < B; ++i) a[j0 + i] = s[i];
            }
            for (int j = j0; j < nl; ++j) {
                double s = a[j] * e[j];
                for (int m = 0; m < w; ++m) s += col_c_[static_cast<std::size_t>(m)] * M[static_cast<std::size_t>(m * nfull + j)];
                a[j] = s;
            }
        }
        const Eigen::Map<const Eigen::ArrayXd> av(a_.data(), nl);
        updates_ += nl;
        a_ok_ = nl;
        lp_ = &P;
        lh_ = P.h;
        lc_deg_ = col_deg_;
        lc_half_ = col_half_;
        lc_ = col_c_;
        t_prev_ = t0;
        t_cur_ = t1;
        has_post_ = false;
        col_set_ = false;
        col_memo_ok_ = false;
        col_pc_ok_ = false;
        fm_n_ = 0;
        sum_p_ = (Eigen::Map<const Eigen::ArrayXd>(F_.wp.data(), nl) * av).sum();
        sum_t_ = (Eigen::Map<const Eigen::ArrayXd>(F_.wt.data(), nl) * av).sum();
        for (int m = 0; m < w; ++m) {
            sum_p_ += col_c_[static_cast<std::size_t>(m)] * P.Sp[static_cast<std::size_t>(m)];
            sum_t_ += col_c_[static_cast<std::size_t>(m)] * P.St[static_cast<std::size_t>(m)];
        }
        pow_ok_ = 0;
    }
    bool col_set_ = false;
    double col_h_ = 0.0;
    int col_deg_ = 0;
    bool col_half_ = false;
    int col_nn_ = 0;
    std::array<double, kMaxBk> col_nodes_{};  // the step's node offsets, canonical
    bool col_is_node(double delta) const {
        const double d = canonical_delta(delta);
        for (int i = 0; i < col_nn_; ++i)
            if (col_nodes_[static_cast<std::size_t>(i)] == d) return true;
        return false;
    }  // the step's flux is a polynomial in √(u/col_h_)
    std::array<double, kMaxBk> col_c_{};

    bool in_post(double t) const { return has_post_ && t >= t_prev_ && t < t_cur_; }

    // Fast states' contribution at t to p (theta = false) or θ(1, ·), adding the coefficient of
    // the current flux Q(t) to T. z: the coupling's ODE states at t (for the probes).
    double fast_part(double t, const double* z, bool theta, double& T) const {
        if (F_.n == 0) return 0.0;
        if (in_post(t)) {
            // Within the last accepted step (outputs evaluated after accept_step): exact.
            const double dd = t - t_prev_;
            if (!(dd > 0.0)) return theta ? post_.sum_t0 : post_.sum_p0;
            if (!(post_hit_ && dd == post_dd_)) {
                const Decays& E = decays(dd);
                post_.eval2(F_, a_prev_, E.delta, post_p_, post_t_, work_.data(), E.e.data());
                post_dd_ = dd;
                post_hit_ = true;
            }
            return theta ? post_t_ : post_p_;
        }
        const double d = t - t_cur_;
        if (!(d > 0.0)) return theta ? sum_t_ : sum_p_;  // at (or before) the step start
        return in_step(d, z, theta, T);
    }

    // In-step value at Δ = t − t_cur_ > 0. The flux on (0, Δ) is modelled in σ = u/Δ as
    //     Q̂(σ) = Q0·(1 − σ) + Q1·σ + σ(1 − σ)·Σ_{k<K} b_k σ^k,
    // with Q1 = Q(t) the current flux (unknown until p is solved: everything is linear in it) and
    // the b_k fixed by the K probe moments ∫₀^Δ e^{−ρ_i(Δ−u)}·Q(u) du, which the RK integrates
    // (probe states y_i' = −ρ_i·y_i + Q) to its own order. The fast states' response to the
    // polynomial Q̂ is exact: a_j(Δ) = e^{−λ_jΔ}a_j(0) + Δ·Σ_k ĉ_k·k!·φ_{k+1}(−λ_jΔ), ĉ the
    // monomial coefficients of Q̂; for λ_jΔ ≥ 40 the φ's are their algebraic asymptotics, summed
    // with the suffix sums of w/λ^m.
    double in_step(double delta, const double* z, bool theta, double& T) const {
        // Probe moments lose relative precision ε/(ρΔ) to cancellation (y − e^{−ρΔ}y0), and the
        // K×K system is conditioned like (ρΔ)^{1−K}: at small Δ use fewer of them. The higher
        // terms they would add are O(Q^{(K+2)}Δ^{K+2}) there anyway.
        static constexpr double kMinDelta[kMaxProbes] = {0.0, 1e-5, 1e-3, 1e-2};
        int K = 0;
        while (K < K_ && delta >= kMinDelta[K]) ++K;
        // basis functions: 1 − σ, σ, σ^{k+1}(1 − σ), k < K
        const int deg = K + 1;
        // Monomial coefficients of the basis (row b, column power).
        std::array<std::array<double, kMaxProbes + 3>, kMaxProbes + 2> B{};
        B[0][0] = 1.0;
        B[0][1] = -1.0;
        B[1][1] = 1.0;
        for (int k = 0; k < K; ++k) {
            B[static_cast<std::size_t>(2 + k)][static_cast<std::size_t>(k + 1)] = 1.0;
            B[static_cast<std::size_t>(2 + k)][static_cast<std::size_t>(k + 2)] = -1.0;
        }
        // ĉ = c0 + c1·Q1 (monomials in σ).
        std::array<double, kMaxProbes + 3> c0{}, c1{};
        for (int i = 0; i <= deg; ++i) {
            c0[static_cast<std::size_t>(i)] = Q0_ * B[0][static_cast<std::size_t>(i)];
            c1[static_cast<std::size_t>(i)] = B[1][static_cast<std::size_t>(i)];
        }
        if (K > 0) {
            // Moments of the basis: ∫₀¹ e^{−x(1−σ)} σ^k dσ = k!·φ_{k+1}(−x), x = ρ_iΔ.
            std::array<std::array<double, kMaxProbes + 2>, kMaxProbes> A{};
            std::array<double, kMaxProbes> r0{}, r1{};
            double ph[kMaxDeg + 3];
            for (int i = 0; i < K; ++i) {
                const double x = plam_[static_cast<std::size_t>(i)] * delta;
                phi_small(x, deg + 1, ph);
                // Moments of the basis 1 − σ, σ, σ^{k+1}(1 − σ) from M_k = k!·φ_{k+1} (B's rows have
                // the two entries ±1: the same sums as Σ_k B[b][k]·M_k, without the zeros).
                double Mk[kMaxProbes + 3], mb[kMaxProbes + 2];
                for (int k = 0; k <= deg; ++k) Mk[k] = fact(k) * ph[k + 1];
                mb[0] = Mk[0] - Mk[1];
                mb[1] = Mk[1];
                for (int k = 0; k < K; ++k) mb[2 + k] = Mk[k + 1] - Mk[k + 2];
                const double y = z[ns_ + i], y0 = zp0_[static_cast<std::size_t>(i)];
                const double m = (y - ph[0] * y0) / delta;  // (1/Δ)∫₀^Δ e^{−ρ(Δ−u)}Q du
                for (int k = 0; k < K; ++k) A[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = mb[2 + k];
                r0[static_cast<std::size_t>(i)] = m - Q0_ * mb[0];
                r1[static_cast<std::size_t>(i)] = -mb[1];
            }
            // Solve A·b = r (K ≤ 4; Gaussian elimination with partial pivoting).
            int piv[kMaxProbes];
            for (int i = 0; i < K; ++i) piv[i] = i;
            for (int col = 0; col < K; ++col) {
                int best = col;
                for (int i = col + 1; i < K; ++i)
                    if (std::fabs(A[static_cast<std::size_t>(piv[i])][static_cast<std::size_t>(col)]) >
                        std::fabs(A[static_cast<std::size_t>(piv[best])][static_cast<std::size_t>(col)]))
                        best = i;
                std::swap(piv[col], piv[best]);
                const auto pc = static_cast<std::size_t>(piv[col]);
                const double dg = A[pc][static_cast<std::size_t>(col)];
                if (dg == 0.0) break;  // degenerate (Δ → 0): keep the linear interpolant
                for (int i = col + 1; i < K; ++i) {
                    const auto pi = static_cast<std::size_t>(piv[i]);
                    const double f = A[pi][static_cast<std::size_t>(col)] / dg;
                    for (int k = col; k < K; ++k) A[pi][static_cast<std::size_t>(k)] -= f * A[pc][static_cast<std::size_t>(k)];
                    r0[pi] -= f * r0[pc];
                    r1[pi] -= f * r1[pc];
                }
            }
            std::array<double, kMaxProbes> b0{}, b1{};
            bool ok = true;
            for (int col = K; col-- > 0;) {
                const auto pc = static_cast<std::size_t>(piv[col]);
                double s0 = r0[pc], s1 = r1[pc];
                for (int k = col + 1; k < K; ++k) {
                    s0 -= A[pc][static_cast<std::size_t>(k)] * b0[static_cast<std::size_t>(k)];
                    s1 -= A[pc][static_cast<std::size_t>(k)] * b1[static_cast<std::size_t>(k)];
                }
                const double dg = A[pc][static_cast<std::size_t>(col)];
                if (dg == 0.0 || !std::isfinite(s0 / dg) || !std::isfinite(s1 / dg)) {
                    ok = false;
                    break;
                }
                b0[static_cast<std::size_t>(col)] = s0 / dg;
                b1[static_cast<std::size_t>(col)] = s1 / dg;
            }
            if (ok)
                for (int k = 0; k < K; ++k)
                    for (int i = 0; i <= deg; ++i) {
                        const double bk = B[static_cast<std::size_t>(2 + k)][static_cast<std::size_t>(i)];
                        c0[static_cast<std::size_t>(i)] += b0[static_cast<std::size_t>(k)] * bk;
                        c1[static_cast<std::size_t>(i)] += b1[static_cast<std::size_t>(k)] * bk;
                    }
        }
        // Kernel sums over the fast modes: Afree = Σ w e^{−λΔ} a0 (the state's part) and
        // Bk = Σ w·k!·φ_{k+1}(−λΔ), which depend on Δ only and are cached (kernel_sums).
        const KernelSums& S = kernel_sums(delta, deg, false);
        const auto& Bk = S.B(theta);
        const double Afree = free_response(S, theta);
        double F0 = 0.0, F1 = 0.0;
        for (int k = 0; k <= deg; ++k) {
            F0 += c0[static_cast<std::size_t>(k)] * Bk[static_cast<std::size_t>(k)];
            F1 += c1[static_cast<std::size_t>(k)] * Bk[static_cast<std::size_t>(k)];
        }
        T += delta * F1;
        return Afree + delta * F0;
    }

    // The Δ-only part of in_step: the φ-sums Bk and the factors e^{−λΔ} of the modes with
    // 1 ≤ λΔ < 40. Δ is first rounded to 36 significant bits (a relative 1.5e-11, far below any
    // time resolution the RK has), so that the same stage offset c_i·h of steps of one size h
    // (solver steps come from a ladder of sizes, step_ladder()) finds its entry again: the
    // exponentials are then not recomputed for every stage of every step.
    // Slots of the kernel-sum cache: a Figure 3 sample meets ~500 distinct Δ (the node offsets of
    // ~30 step sizes, in both bases, and of the steps redone to events), and the samples of an
    // ensemble share the cache (KernelShared). 2048 slots: 14.3 M instructions per warm sample
    // against 15.7 M with 512. A slot is allocated when first used: memory touched for the first
    // time costs ~10 µs per 4 kB page on the VMs measured, and a cold sample touches only its own.
    int sums_bits() const { return 11; }
    static double canonical_delta(double d) {
        std::uint64_t b;
        std::memcpy(&b, &d, sizeof b);
        b = (b + (std::uint64_t{1} << 15)) & ~((std::uint64_t{1} << 16) - 1);
        std::memcpy(&d, &b, sizeof b);
        return d;
    }
    // The cache slot of a canonical Δ.
    std::unique_ptr<KernelSums>& sums_ptr(double delta, bool half) const {
        std::uint64_t b;
        std::memcpy(&b, &delta, sizeof b);
        return sums_[static_cast<std::size_t>((((b >> 16) + half) * 0x9E3779B97F4A7C15ull) >> (64 - sums_bits()))];
    }
    KernelSums& sums_slot(double delta, bool half) const {
        auto& q = sums_ptr(delta, half);
        if (!q) q = std::make_unique<KernelSums>();
        return *q;
    }
    // The sums for p and θ (both are kept) in the basis α_m = m or m/2 (half).
    const KernelSums& kernel_sums(double delta_in, int deg, bool half) const {
        const double delta = canonical_delta(delta_in);
        KernelSums& S = sums_slot(delta, half);
        if (S.delta == delta && S.deg == deg && S.half == half) return S;
        S.delta = delta;
        S.deg = deg;
        S.half = half;
        S.Bp.fill(0.0);
        S.Bt.fill(0.0);
        S.jdead = F_.first_at_least(kDead / delta);
        // Modes with λΔ < 1 by their Taylor series in Δ over prefix power sums (kTerms terms:
        // (λΔ)^i/i! < 1e-17 beyond), instead of one exponential each:
        //   Σ w·ψ_α(λΔ) = Σ_i (−Δ)^i·Γ(α+1)/Γ(α+i+2)·Σ w·λ^i.
        S.j1 = std::min(jpow_, F_.first_at_least(1.0 / delta));
        if (S.j1 > 0) {
            const std::size_t st = static_cast<std::size_t>(jpow_ + 1), J = static_cast<std::size_t>(S.j1);
            const auto& tay = psi_tables().taylor[half];
            double di = 1.0;  // (−Δ)^i
            const int nterms = taylor_terms(F_.lam[static_cast<std::size_t>(S.j1 - 1)] * delta);
            for (int i = 0; i < nterms; ++i, di *= -delta) {
                const double Wpi = Wp_[static_cast<std::size_t>(i) * st + J], Wti = Wt_[static_cast<std::size_t>(i) * st + J];
                for (int k = 0; k <= deg; ++k) {
                    const double f = di * tay[k][i];
                    S.Bp[static_cast<std::size_t>(k)] += f * Wpi;
                    S.Bt[static_cast<std::size_t>(k)] += f * Wti;
                }
            }
        }
        const int nm = S.jdead - S.j1;
        S.e.resize(static_cast<std::size_t>(std::max(nm, 0)));
        if (colloc_ && S.j1 > 0) {
            S.elow.resize(static_cast<std::size_t>(S.j1));
            Eigen::Map<Eigen::ArrayXd>(S.elow.data(), S.j1) = (-(Eigen::Map<const Eigen::ArrayXd>(F_.lam.data(), S.j1) * delta)).exp();
        }
        if (nm > 0 && F_.lam[static_cast<std::size_t>(S.j1)] * delta >= 1.0) {
            // 1 ≤ λΔ < 40: one exponential per mode, vectorised (Eigen's packet exp), then the
            // forward recurrences of ψ, mode-parallel.
            using Arr = Eigen::ArrayXd;
            const Eigen::Map<const Arr> lam(F_.lam.data() + S.j1, nm), wp(F_.wp.data() + S.j1, nm),
                wt(F_.wt.data() + S.j1, nm);
            Eigen::Map<Arr> e(S.e.data(), nm);
            auto x = xs_.head(nm);
            auto r = rs_.head(nm);
            x = lam * delta;
            e = (-x).exp();
            r = x.inverse();
            psi_columns(nm, x.data(), r.data(), S.e.data(), half, deg, ps_.data(), hs_.data(), [&](int k, const auto& psi) {
                S.Bp[static_cast<std::size_t>(k)] += (wp * psi).sum();
                S.Bt[static_cast<std::size_t>(k)] += (wt * psi).sum();
            });
        } else {
            double ph[kPsiMax];
            for (int j = S.j1; j < S.jdead; ++j) {
                psi_mode(F_.lam[static_cast<std::size_t>(j)] * delta, half, deg, ph, &S.e[static_cast<std::size_t>(j - S.j1)]);
                for (int k = 0; k <= deg; ++k) {
                    S.Bp[static_cast<std::size_t>(k)] += F_.wp[static_cast<std::size_t>(j)] * ph[k];
                    S.Bt[static_cast<std::size_t>(k)] += F_.wt[static_cast<std::size_t>(j)] * ph[k];
                }
            }
        }
        if (S.jdead < F_.n) {
            std::array<double, kMaxBk> sp{}, stt{};
            dead_sums(S.jdead, delta, deg, half, sp, stt);
            for (int k = 0; k <= deg; ++k) {
                S.Bp[static_cast<std::size_t>(k)] += sp[static_cast<std::size_t>(k)];
                S.Bt[static_cast<std::size_t>(k)] += stt[static_cast<std::size_t>(k)];
            }
        }
        return S;
    }

    // The modes j ≥ J with λΔ ≥ 40 (e^{−x} ≈ 0), whose ψ_α(x) ~ Σ_i (−1)^i·α(α−1)…(α−i+1)/x^{i+1}
    // (psi_tables): sp[k] = Σ_j wp_j·ψ_{α_k}(λ_jΔ), st[k] the same with wt, k ≤ deg, from the
    // suffix sums (Σ w/(λΔ)^m = r^m·Ŝ_m).
    void dead_sums(int J, double delta, int deg, bool half, std::array<double, kMaxBk>& sp,
                   std::array<double, kMaxBk>& st) const {
        const PsiTables& T = psi_tables();
        int mmax = 0;
        for (int k = 0; k <= deg; ++k) mmax = std::max(mmax, T.nasym[half][k]);
        const double lJ = F_.lam[static_cast<std::size_t>(J)], r = 1.0 / (lJ * delta);
        double rSp[kPsiAsym + 1], rSt[kPsiAsym + 1];  // r^m·Ŝ_m, m = 1..mmax
        double rm = 1.0;
        for (int m = 1; m <= mmax; ++m) {
            rm *= r;
            rSp[m] = rm * F_.sp(m, J);
            rSt[m] = rm * F_.st(m, J);
        }
        for (int k = 0; k <= deg; ++k) {
            double a = 0.0, b = 0.0;
            const double* c = T.asym[half][k];
            for (int i = T.nasym[half][k]; i-- > 0;) {  // smallest terms first
                a += c[i] * rSp[i + 1];
                b += c[i] * rSt[i + 1];
            }
            sp[static_cast<std::size_t>(k)] = a;
            st[static_cast<std::size_t>(k)] = b;
        }
    }

    // free_response for p and θ in one pass.
    void free_response2(const KernelSums& S, double& fp, double& ft) const {
        fp = ft = 0.0;
        if (colloc_) ensure_a(S.jdead);
        if (colloc_) {  // the decays of all live modes (no prefix power sums to rebuild every step)
            if (S.j1 > 0) {
                const int nl = S.j1;
                const Eigen::Map<const Eigen::ArrayXd> wp(F_.wp.data(), nl), wt(F_.wt.data(), nl), av(a_.data(), nl),
                    ev(S.elow.data(), nl);
                auto ae = rs_.head(nl);
                ae = av * ev;
                fp += (wp * ae).sum();
                ft += (wt * ae).sum();
            }
        } else if (S.j1 > 0) {
            ensure_pow(S.j1);
            const double* Ap = Ap_.data() + static_cast<std::size_t>(S.j1) * kTerms;
            const double* At = At_.data() + static_cast<std::size_t>(S.j1) * kTerms;
            double di = 1.0;
            for (int i = 0; i < kTerms; ++i, di *= -S.delta) {
                const double f = di * kInvFact[static_cast<std::size_t>(i)];
                fp += f * Ap[i];
                ft += f * At[i];
            }
        }
        if (S.jdead > S.j1) {
            const int nm = S.jdead - S.j1;
            const Eigen::Map<const Eigen::ArrayXd> wp(F_.wp.data() + S.j1, nm), wt(F_.wt.data() + S.j1, nm),
                av(a_.data() + S.j1, nm), ev(S.e.data(), nm);
            auto ae = xs_.head(nm);
            ae = av * ev;
            fp += (wp * ae).sum();
            ft += (wt * ae).sum();
        }
    }

    // Σ_j w_j·e^{−λ_jΔ}·a_j(t_cur_): the fast states' free decay (no flux on the step) at the Δ of S.
    double free_response(const KernelSums& S, bool theta) const {
        double Afree = 0.0;
        if (S.j1 > 0) {
            // modes with λΔ < 1: Σ w·a·e^{−λΔ} = Σ_i (−Δ)^i/i!·Σ w·a·λ^i over the prefix power sums
            ensure_pow(S.j1);
            const double* Av = (theta ? At_ : Ap_).data() + static_cast<std::size_t>(S.j1) * kTerms;
            double di = 1.0;  // (−Δ)^i
            for (int i = 0; i < kTerms; ++i, di *= -S.delta) Afree += di * kInvFact[static_cast<std::size_t>(i)] * Av[i];
        }
        if (S.jdead > S.j1) {
            const int nm = S.jdead - S.j1;
            const std::vector<double>& w = theta ? F_.wt : F_.wp;
            const Eigen::Map<const Eigen::ArrayXd> wv(w.data() + S.j1, nm), av(a_.data() + S.j1, nm), ev(S.e.data(), nm);
            Afree += (wv * av * ev).sum();
        }
        return Afree;
    }

    // e^{−λ_jΔ} for the modes with λΔ < 40 at the output offsets Δ of a step (the grid points
    // and the 8 sub-samples of rk_record): like the kernel sums, cached per canonical Δ, so the
    // sub-samples j/8 of steps of one size share them.
    const Decays& decays(double delta_in) const {
        const double delta = canonical_delta(delta_in);
        std::uint64_t b;
        std::memcpy(&b, &delta, sizeof b);
        Decays& D = decays_[static_cast<std::size_t>(((b >> 16) * 0x9E3779B97F4A7C15ull) >> 56)];
        if (D.delta == delta) return D;
        D.delta = delta;
        const int n = F_.first_at_least(kDead / delta);
        D.e.resize(static_cast<std::size_t>(n));
        if (n > 0) {
            const Eigen::Map<const Eigen::ArrayXd> lam(F_.lam.data(), n);
            Eigen::Map<Eigen::ArrayXd>(D.e.data(), n) = (-(lam * delta)).exp();
        }
        return D;
    }

    model::LoadHistory h_;
    double kw_;
    bool wear_;
    bool colloc_;  // every kernel state outside the ODE, in-step values by thermal_affine
    int nodes_, K_;
    double qp_ = 0.0, qt_ = 0.0;
    int modes_ = 0;
    int ns_ = 0;
    std::array<double, kMaxProbes> plam_{}, zp0_{};  // probe rates, probe states at t_cur_
    double max_step_ = 0.0;
    mutable std::vector<double> a_;  // fast states at t_cur_ (collocation: j < a_ok_, see ensure_a)
    std::vector<double> a_prev_;     // and at t_prev_ (the DOP853 step)
    double sum_p_ = 0.0, sum_t_ = 0.0;  // Σ w·a at t_cur_
    double t_cur_ = 0.0, t_prev_ = 0.0;
    bool has_post_ = false;
    StepCache post_;
    mutable bool post_hit_ = false;  // post_p_, post_t_: both sums at Δ = post_dd_ on the last step
    mutable double post_dd_ = 0.0, post_p_ = 0.0, post_t_ = 0.0;
    mutable double Q0_ = 0.0;  // flux at the current step's start (post-event after an event)
    // Σ_{j<J} w·a·λ^i at the current step start (J·kTerms + i), valid for J ≤ pow_ok_: a step's
    // in_step calls need them only up to the modes with λΔ < 1 for their smallest Δ, far fewer
    // than all jpow_ modes, so they are extended on demand instead of rebuilt in accept_step.
    mutable std::vector<double> Ap_, At_;
    mutable int pow_ok_ = 0;
    mutable Eigen::ArrayXd xs_, rs_, ps_, hs_, es_, us_;  // work arrays over the fast modes

    void ensure_pow(int J) const {
        for (; pow_ok_ < J; ++pow_ok_) {
            const auto j = static_cast<std::size_t>(pow_ok_);
            const double l = F_.lam[j], a = a_[j];
            double vp = F_.wp[j] * a, vt = F_.wt[j] * a;
            const double* pp = Ap_.data() + j * kTerms;
            const double* pt = At_.data() + j * kTerms;
            double* np = Ap_.data() + (j + 1) * kTerms;
            double* nt = At_.data() + (j + 1) * kTerms;
            for (int i = 0; i < kTerms; ++i, vp *= l, vt *= l) {
                np[i] = pp[i] + vp;
                nt[i] = pt[i] + vt;
            }
        }
    }
    mutable long updates_ = 0;
    mutable std::vector<double> work_;
};

}  // namespace

HeatCouplingKnobs knobs(const SolverOptions& o) {
    HeatCouplingKnobs k;
    k.ode_rate = o.heat_ode_rate;
    k.stability = o.heat_stability;
    k.flux_nodes = o.heat_flux_nodes;
    k.predictor = o.heat_predictor;
    k.tail_tmin = o.tail_tmin;
    k.tail_ratio = o.tail_ratio;
    k.tail_nodes = o.tail_nodes;
    return k;
}

std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o) {
    return make_heat_coupling(p, e, o, knobs(o));
}

std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o,
                                             const HeatCouplingKnobs& kn) {
    validate(kn);
    const heat::HeatParams hp{p.Bi, p.omega_t, p.gamma1};
    const bool colloc = o.heat_step == HeatStep::Collocation;
    // The ranges are option_ranges.cpp's, the same the scene parser and `check` apply.
    if (o.heat == HeatMethod::Modal) check_option("modes", o.modes);
    if (o.heat == HeatMethod::PDE) check_option("pde_points", o.pde_points);
    if (o.heat == HeatMethod::Direct) return make_direct_coupling(p, e, o);  // heat_direct.cpp: O(N²) product integration
    // Everything the shared kernel part depends on, exactly (%a).
    char key[512];
    std::snprintf(key, sizeof key, "%d %a %a %a %d %d %a %a %d %d %a %d", static_cast<int>(o.heat), hp.Bi, hp.omega_t,
                  hp.gamma1, o.modes, static_cast<int>(o.tail), kn.tail_tmin, kn.tail_ratio, kn.tail_nodes, o.pde_points,
                  kn.ode_rate, colloc ? 1 : 0);
    // A few per thread (each holds ~1 MB of caches); the most recently used first.
    thread_local std::vector<std::pair<std::string, std::shared_ptr<KernelShared>>> cache;
    for (std::size_t i = 0; i < cache.size(); ++i)
        if (cache[i].first == key) {
            std::rotate(cache.begin(), cache.begin() + static_cast<std::ptrdiff_t>(i), cache.begin() + static_cast<std::ptrdiff_t>(i) + 1);
            return std::make_unique<KernelCoupling>(p, e.wear, cache.front().second, nullptr, kn, colloc);
        }
    Kernel k;
    if (o.heat == HeatMethod::Modal) {
        heat::ModalOptions mo;
        mo.modes = o.modes;
        mo.tail = o.tail == HeatTail::None ? heat::Tail::None
                  : o.tail == HeatTail::QuasiStatic ? heat::Tail::QuasiStatic
                                                    : heat::Tail::Memory;
        mo.tail_tmin = kn.tail_tmin;
        mo.tail_ratio = kn.tail_ratio;
        mo.tail_nodes = kn.tail_nodes;
        k = heat::modal_kernel(hp, mo);
    } else {
        k = heat::pde_kernel(hp, o.pde_points);
    }
    auto shared = std::make_shared<KernelShared>();
    auto c = std::make_unique<KernelCoupling>(p, e.wear, shared, &k, kn, colloc);
    constexpr std::size_t kKeep = 4;
    if (cache.size() >= kKeep) cache.pop_back();
    cache.insert(cache.begin(), {key, std::move(shared)});
    return c;
}

void validate(const HeatCouplingKnobs& kn) {
    check_option("heat_ode_rate", kn.ode_rate);
    check_option("heat_flux_nodes", kn.flux_nodes);
    check_option("heat_predictor", kn.predictor);
    check_option("heat_stability", kn.stability);
    check_option("tail_tmin", kn.tail_tmin);
    check_option("tail_ratio", kn.tail_ratio);
    check_option("tail_nodes", kn.tail_nodes);
}

}  // namespace tribomc::solver
