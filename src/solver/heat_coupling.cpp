// The heat couplings (issue 3): modal (Bessel modes, eqs. 22–25) and PDE (method of lines), both in
// the kernel form of heat.hpp, coupled to the mechanics RK path through coupling.hpp.
//
// Split of the kernel states by rate:
//  - slow states (λ ≤ ode_rate) are extra ODE states z integrated by the RK (DOP853) with the
//    mechanics: a' = −λa + g·p. max_step() keeps λ·h inside DOP853's real stability interval.
//  - fast states (λ > ode_rate: the higher modes, the memory-tail pseudo-modes, or the PDE's stiff
//    eigenmodes) live outside the ODE and are advanced EXACTLY in accept_step, from the step's
//    flux Q(τ) (the dense output) interpolated at Chebyshev points (advance_mode, φ-functions).
//    Inside a step (RK stages, event location, dense output) their value at t = t0 + Δ is
//    approximated with Q linear between its value Q0 at the step start and the current Q(t):
//        a(t) ≈ e^{−λΔ}·a(t0) + Δ·[(φ1 − φ2)(−λΔ)·Q0 + φ2(−λΔ)·Q(t)],
//    error ≈ Q''·min(Δ³/12, 1/λ³) per mode, and the step's end state is then replaced by the exact one.
// With the current flux Q(t) = g·p(t) entering linearly (also through the quasi-static feed-through
// qp), p = P0 + T·g·p is solved exactly: p = P0/(1 − T·g).
// Q0 after an event (impact, stick end, contact change) is the flux with the post-event sliding
// factor: the RK evaluates its right-hand side at the step start with the post-event state, and
// contact() at t = t0 records it (the only state contact() keeps; it does not depend on Q0 at Δ = 0).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "tribomc/model/errors.hpp"
#include "tribomc/solver/coupling.hpp"
#include "tribomc/solver/heat.hpp"
#include "tribomc/solver/heat_direct.hpp"
#include "tribomc/solver/heat_coupling.hpp"

namespace tribomc::solver {

namespace {

using heat::Kernel;

class KernelCoupling final : public Coupling {
public:
    KernelCoupling(const model::Params& p, bool wear, Kernel k, const HeatCouplingKnobs& kn)
        : h_(p.h_U), kw_(p.kw), wear_(wear), nodes_(kn.flux_nodes), k_(std::move(k)) {
        for (int j = 0; j < k_.size(); ++j) (k_.lambda[j] <= kn.ode_rate ? slow_ : fast_).push_back(j);
        double lmax = 0.0;
        for (int j : slow_) lmax = std::max(lmax, k_.lambda[j]);
        max_step_ = lmax > 0.0 ? kn.stability / lmax : std::numeric_limits<double>::infinity();
        a_.assign(fast_.size(), 0.0);
        a_prev_.assign(fast_.size(), 0.0);
        work_.assign(static_cast<std::size_t>(nodes_ + 2), 0.0);
        q_.assign(static_cast<std::size_t>(nodes_), 0.0);
    }

    int size() const override { return static_cast<int>(slow_.size()) + (wear_ ? 1 : 0); }
    void initial(double* z) const override { std::fill(z, z + size(), 0.0); }

    double contact(double t, const double* z, double g) const override {
        double P0 = h_(t) - (wear_ ? z[slow_.size()] : 0.0), T = k_.qp;
        for (std::size_t i = slow_.size(); i-- > 0;) P0 += k_.wp[slow_[i]] * z[i];
        fast_part(t, k_.wp, P0, T);
        double e = P0;
        if (P0 > 0.0) {
            const double d = 1.0 - T * g;
            // d ≤ 0 would mean a thermal runaway within one step (T·g ≥ 1): not reachable for the
            // model's ranges (T ≤ qp + Σ w/λ over the fast modes ≪ 1); keep e finite and large.
            e = d > 0.0 ? P0 / d : P0 / std::numeric_limits<double>::epsilon();
        }
        if (t == t_cur_) Q0_ = g * std::max(e, 0.0);
        return e;
    }

    void rhs(double, const double* z, double g, double p, double s, double* dz) const override {
        const double Q = g * p;
        for (std::size_t i = 0; i < slow_.size(); ++i) dz[i] = -k_.lambda[slow_[i]] * z[i] + Q;
        if (wear_) dz[slow_.size()] = kw_ * s * p;  // Archard, eq. 12
    }

    double theta(double t, const double* z, double g, double p) const override {
        const double Q = g * p;
        double th = k_.qt * Q;
        for (std::size_t i = slow_.size(); i-- > 0;) th += k_.wt[slow_[i]] * z[i];
        double T = 0.0;
        fast_part(t, k_.wt, th, T);
        return th + T * Q;
    }

    double wear(const double* z) const override { return wear_ ? z[slow_.size()] : 0.0; }

    void accept_step(double t0, double t1, const std::function<double(double)>& Q, const double*) override {
        const double h = t1 - t0;
        if (!(h > 0.0)) return;
        // Sample Q first: it calls contact(), which must still see the state at t0.
        poly_ = heat::fit_step(Q, t0, h, nodes_);
        const double Qend = Q(t1);
        const double* c = poly_.c.data();
        a_prev_ = a_;
        for (std::size_t i = 0; i < fast_.size(); ++i) {
            const int j = fast_[i];
            a_[i] = heat::advance_mode(a_[i], k_.lambda[j], h, c, nodes_, work_.data());
        }
        updates_ += static_cast<long>(fast_.size());
        t_prev_ = t0;
        t_cur_ = t1;
        has_poly_ = true;
        Q0_ = Qend;  // replaced by the post-event flux when the next step starts after an event
    }

    double max_step() const override { return max_step_; }
    std::vector<double> breakpoints() const override { return h_.breakpoints(); }
    int modes() const override { return k_.eigen_modes; }
    long work() const override { return updates_; }

private:
    // Adds the fast states' in-step approximation at t to `acc` (weights w), and the coefficient of
    // the current flux Q(t) to `T`.
    void fast_part(double t, const std::vector<double>& w, double& acc, double& T) const {
        if (has_poly_ && t >= t_prev_ && t < t_cur_) {
            // Within the last accepted step (outputs evaluated after accept_step): exact.
            const double dd = t - t_prev_;
            poly_.rescale(dd, q_.data());
            for (std::size_t i = fast_.size(); i-- > 0;) {
                const int j = fast_[i];
                acc += w[j] * heat::advance_mode(a_prev_[i], k_.lambda[j], dd, q_.data(), nodes_, work_.data());
            }
            return;
        }
        const double d = t - t_cur_;
        if (!(d > 0.0)) {  // at (or, for a rejected sub-step query, before) the step start
            for (std::size_t i = fast_.size(); i-- > 0;) acc += w[fast_[i]] * a_[i];
            return;
        }
        for (std::size_t i = fast_.size(); i-- > 0;) {
            const int j = fast_[i];
            const double x = k_.lambda[j] * d;
            double E, p1, p2;
            if (x > 40.0) {  // e^{−x} below round-off relative to φ1
                E = 0.0;
                p1 = 1.0 / x;
                p2 = (1.0 - p1) / x;
            } else {
                E = std::exp(-x);
                p1 = -std::expm1(-x) / x;
                p2 = x > 1e-3 ? (1.0 - p1) / x : 0.5 - x / 6.0 + x * x / 24.0;
            }
            acc += w[j] * (E * a_[i] + d * (p1 - p2) * Q0_);
            T += w[j] * d * p2;
        }
    }

    model::LoadHistory h_;
    double kw_;
    bool wear_;
    int nodes_;
    Kernel k_;
    std::vector<int> slow_, fast_;
    double max_step_ = 0.0;
    std::vector<double> a_, a_prev_;  // fast states at t_cur_ and t_prev_
    double t_cur_ = 0.0, t_prev_ = 0.0;
    mutable double Q0_ = 0.0;  // flux at the current step's start (see the top of the file)
    heat::StepPoly poly_;
    bool has_poly_ = false;
    long updates_ = 0;
    mutable std::vector<double> work_, q_;
};

}  // namespace

std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o) {
    return make_heat_coupling(p, e, o, HeatCouplingKnobs{});
}

std::unique_ptr<Coupling> make_heat_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o,
                                             const HeatCouplingKnobs& kn) {
    validate(kn);
    const heat::HeatParams hp{p.Bi, p.omega_t, p.gamma1};
    Kernel k;
    switch (o.heat) {
        case HeatMethod::Modal: {
            if (o.modes < 1 || o.modes > 100000)
                throw ConfigError("solver.modes", std::to_string(o.modes), "1 <= modes <= 100000");
            heat::ModalOptions mo;
            mo.modes = o.modes;
            mo.tail = o.tail == HeatTail::None ? heat::Tail::None
                      : o.tail == HeatTail::QuasiStatic ? heat::Tail::QuasiStatic
                                                        : heat::Tail::Memory;
            mo.tail_tmin = kn.tail_tmin;
            mo.tail_ratio = kn.tail_ratio;
            mo.tail_nodes = kn.tail_nodes;
            k = heat::modal_kernel(hp, mo);
            break;
        }
        case HeatMethod::PDE:
            if (o.pde_points < 4 || o.pde_points > 400)
                throw ConfigError("solver.pde_points", std::to_string(o.pde_points), "4 <= pde_points <= 400");
            k = heat::pde_kernel(hp, o.pde_points);
            break;
        case HeatMethod::Direct:
            return make_direct_coupling(p, e, o);  // heat_direct.cpp: O(N²) product integration
    }
    return std::make_unique<KernelCoupling>(p, e.wear, std::move(k), kn);
}

void validate(const HeatCouplingKnobs& kn) {
    if (!(kn.ode_rate > 0.0)) throw ConfigError("solver.heat_ode_rate", format_number(kn.ode_rate), "> 0");
    if (kn.flux_nodes < 2 || kn.flux_nodes > 20)
        throw ConfigError("solver.heat_flux_nodes", std::to_string(kn.flux_nodes), "2 <= heat_flux_nodes <= 20");
    if (!(kn.stability > 0.0) || kn.stability > 6.0)
        throw ConfigError("solver.heat_stability", format_number(kn.stability), "0 < heat_stability <= 6");
    if (!(kn.tail_tmin > 0.0) || kn.tail_tmin > 1.0)
        throw ConfigError("solver.tail_tmin", format_number(kn.tail_tmin), "0 < tail_tmin <= 1");
    if (!(kn.tail_ratio > 1.0)) throw ConfigError("solver.tail_ratio", format_number(kn.tail_ratio), "> 1");
    if (kn.tail_nodes < 1 || kn.tail_nodes > 20)
        throw ConfigError("solver.tail_nodes", std::to_string(kn.tail_nodes), "1 <= tail_nodes <= 20");
}

}  // namespace tribomc::solver
