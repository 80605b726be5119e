// The reduced solver of one sample (MODEL.md; issue 2 item 4). One event-driven state machine
// (slip on a friction branch, stick, rest at a stop) with two propagators behind it:
//  - the closed-form path (p constant): each branch is a linear ODE solved exactly (LinearFlow);
//    events are roots of the closed form, bracketed by the closed-form zeros of v and a;
//  - the Runge–Kutta path (p(τ) from load history, wear and heat): DOP853 with dense output over
//    (Δφ, v, ∫p, coupling states); events located on the dense output, then the step is redone
//    exactly to the event, so the state at an event has the integrator's accuracy.
// Displacements are integrated relative to the position at the start of each segment (Δφ), so a
// rebound of 1e-8 from a stop keeps full relative precision (chatter).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "colloc.hpp"
#include "roots.hpp"
#include "runaway.hpp"
#include "tribomc/model/friction.hpp"
#include "tribomc/model/thermal_gain.hpp"
#include "tribomc/solver/classify.hpp"
#include "tribomc/solver/closed_form.hpp"
#include "tribomc/solver/coupling.hpp"
#include "tribomc/solver/dop853.hpp"
#include "tribomc/solver/solve.hpp"

namespace tribomc::solver {

namespace {

using model::Branch;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSub = 8;  // sub-samples per RK step for sign changes of event functions
// A flux jump larger than this many flux tolerances starts the segment with a step in √(τ − τ_s).
constexpr double kSqrtJump = 1e3;

enum class Mode { Slip, Stick, Rest };

enum class HitKind { None, StopPlus, StopMinus, Level, Release, RestRelease, ContactOpen, ContactClose, Runaway };

struct Hit {
    HitKind kind = HitKind::None;
    double level = 0.0;  // for Level: the velocity reached
    int dir = 0;         // for Level: +1 reached from below, −1 from above
};

// Dense output of the current step, as offsets from its start: the DOP853 continuous extension
// or the collocation polynomial. Event location and the grid outputs read it.
struct DenseOut {
    virtual ~DenseOut() = default;
    virtual double off(int i, double dt, double* dydt = nullptr) const = 0;
    virtual void all_off(double dt, double* out) const = 0;
    virtual double t0() const = 0;
};

struct DopDense final : DenseOut {
    const Dop853* rk = nullptr;
    double off(int i, double dt, double* dydt) const override { return rk->dense_off(i, dt, dydt); }
    void all_off(double dt, double* out) const override { rk->dense_all_off(dt, out); }
    double t0() const override { return rk->t0(); }
};

// One Gauss–Lobatto collocation step of the heat-coupled system (colloc.hpp) and its dense output:
// u_c(σ) = y0_c + Σ_m G[c][m]·σ^{m+1}/(m+1), G[c][m] = h·Σ_k w_k·f_k[c]·L_km, with σ = (τ − ta)/h
// and w_k = 1, or (sq: the step in s) σ = √((τ − ta)/h) and w_k = 2σ_k (dy/dσ = 2σh·f).
struct ColStep final : DenseOut {
    const detail::LobattoTable* T = nullptr;
    int n = 0, nc = 0;
    double ta = 0.0, h = 0.0;
    bool sq = false;
    double sig(double dt) const { return sq ? std::sqrt(std::max(dt, 0.0) / h) : dt / h; }
    /// Node i's offset from ta.
    double node_dt(int i) const { return h * (sq ? T->sigma2 : T->sigma)[static_cast<std::size_t>(i)]; }
    std::vector<double> y0, Y, F, Q, G, Gi, free, coef, qc;  // Gi = G/(m+1)
    void resize(const detail::LobattoTable& tab, int ncomp) {
        T = &tab;
        n = tab.n;
        nc = ncomp;
        for (auto* v : {&Y, &F}) v->assign(static_cast<std::size_t>(n * nc), 0.0);
        for (auto* v : {&Q, &free, &coef, &qc}) v->assign(static_cast<std::size_t>(n), 0.0);
        G.assign(static_cast<std::size_t>(n * nc), 0.0);
        Gi.assign(static_cast<std::size_t>(n * nc), 0.0);
        y0.assign(static_cast<std::size_t>(nc), 0.0);
    }
    const double* y(int i) const { return Y.data() + static_cast<std::size_t>(i * nc); }
    void build_dense() {
        // Σ_k over the nodes in order for every coefficient, the coefficients m innermost
        // (contiguous rows of L: vectorised)
        std::fill(G.begin(), G.end(), 0.0);
        std::fill(qc.begin(), qc.end(), 0.0);
        for (int k = 0; k < n; ++k) {
            const double* Lk = T->L.data() + static_cast<std::size_t>(k * n);
            const double wk = sq ? T->w2[static_cast<std::size_t>(k)] : 1.0;
            for (int c = 0; c < nc; ++c) {
                const double f = wk * F[static_cast<std::size_t>(k * nc + c)];
                double* g = G.data() + static_cast<std::size_t>(c * n);
                for (int m = 0; m < n; ++m) g[m] += f * Lk[m];
            }
            const double q = Q[static_cast<std::size_t>(k)];
            for (int m = 0; m < n; ++m) qc[static_cast<std::size_t>(m)] += q * Lk[m];
        }
        for (int c = 0; c < nc; ++c)
            for (int m = 0; m < n; ++m) {
                const double a = G[static_cast<std::size_t>(c * n + m)];
                G[static_cast<std::size_t>(c * n + m)] = h * a;
                Gi[static_cast<std::size_t>(c * n + m)] = h * a / (m + 1);
            }
    }
    // Component i at the basis variable s (off() without σ's division or square root).
    double at(int i, double s) const {
        const double* gi = Gi.data() + static_cast<std::size_t>(i * n);
        double u = 0.0;
        for (int m = n; m-- > 0;) u = u * s + gi[m];
        return y0[static_cast<std::size_t>(i)] + u * s;
    }
    double off(int i, double dt, double* dydt) const override {
        const double s = sig(dt);
        if (dydt) {
            const double* g = G.data() + static_cast<std::size_t>(i * n);
            double d = 0.0;
            if (sq) {  // dy/dτ = (dy/dσ)/(2σh), and G[c][0] = 0 (w_0 = 0): Σ_{m≥1} G_m·σ^{m−1}/(2h)
                for (int m = n; m-- > 1;) d = d * s + g[m];
                *dydt = d / (2.0 * h);
            } else {
                for (int m = n; m-- > 0;) d = d * s + g[m];
                *dydt = d / h;
            }
        }
        return at(i, s);
    }
    void all_off(double dt, double* out) const override {
        // every component with σ computed once (a division, and a square root in s)
        const double s = sig(dt);
        for (int i = 0; i < nc; ++i) out[i] = at(i, s);
    }
    double t0() const override { return ta; }
    /// The flux interpolant through the node fluxes at τ (in the step).
    double flux(double tau) const {
        const double s = sig(tau - ta);
        double r = 0.0;
        for (int m = n; m-- > 0;) r = r * s + qc[static_cast<std::size_t>(m)];
        return r;
    }
};

std::string fmtd(double x) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
}

class Driver {
public:
    explicit Driver(const Problem& pr)
        : pr_(pr), m_(pr.params), o_(pr.solver), fr_(pr.params), w2_(pr.params.omega0_sq), T_(pr.solver.horizon) {}

    SampleResult run();

private:
    // ---- set-up and bookkeeping ----
    void init();
    void fail(const std::string& reason) {
        if (failed_) return;
        failed_ = true;
        trace_.fail_tau = t_;
        R_.status = Status::Failed;
        R_.reason = reason;
    }
    /// A root finder hit its iteration cap (roots.hpp) on the bracket [l, r]: the sample fails.
    void root_cap(double l, double r) {
        fail("root_cap: event root not closed within " + std::to_string(detail::kRootMaxIter) +
             " iterations on [" + fmtd(l) + ", " + fmtd(r) + "]");
    }
    void count_event();
    void note_state(EventKind k);  // state changes and first-passage times, whether events are kept or not
    void log(EventKind k, int stop = 0, double vb = NAN, double va = NAN) {
        count_event();
        note_state(k);
        if (pr_.effects.events) R_.events.push_back({t_, k, stop, vb, va});
    }
    double slide_factor(double v) const;  // g = Ψ(v)·|ω1 − v| on the current branch (slip)
    double pressure_at(double t, const double* z, double g) const;
    double cur_pressure(double g) const { return pressure_at(t_, z_.data(), g); }
    double g_of_mode(double v) const {
        if (mode_ == Mode::Stick) return 0.0;
        if (mode_ == Mode::Rest) return fr_.Psi(0.0) * m_.omega1;
        return slide_factor(v);
    }
    void record(double t, double phi, double v, double p, double theta, double wear);
    void sample_extrema(double p, double theta) {
        p_max_ = std::max(p_max_, p);
        theta_max_ = std::max(theta_max_, theta);
    }
    Branch branch_for(double v, double a) const { return fr_.branch(v, a > 0 ? +1 : (a < 0 ? -1 : 0)); }
    /// The velocity levels that end slip on the current branch (kinks of eq. 17 and v = ω1), with
    /// the direction they are reached from (+1 from below). Returns how many (1 or 2).
    struct Level {
        double level;
        int dir;
    };
    int branch_levels(Level* out) const {
        switch (br_) {
            case Branch::A: out[0] = {fr_.v_low(), +1}; return 1;
            case Branch::B: out[0] = {m_.omega1, +1}; out[1] = {fr_.v_low(), -1}; return 2;
            case Branch::C: out[0] = {m_.omega1, -1}; out[1] = {fr_.v_high(), +1}; return 2;
            case Branch::D: out[0] = {fr_.v_high(), -1}; return 1;
        }
        return 0;
    }

    // ---- event consequences (shared by both paths) ----
    void handle(const Hit& h);
    void impact(int stop);
    void at_level(double level, int dir);
    void begin_stick();
    void enter_rest_or_slip_at_plus_stop();

    // ---- closed-form path ----
    Hit cf_slip(double tmax);
    Hit cf_stick(double tmax);
    Hit cf_rest(double tmax);

    // ---- Runge–Kutta path ----
    Hit rk_advance(double tmax, bool events_on = true);
    /// The state at tn of a segment that started at t_start (Δφ relative to phiref), and the
    /// stick and rest time it added.
    void commit_segment(double tn, const double* y, double phiref, double t_start);
    /// The next step from t: the controller's h_ (within hmax, rounded down to the coupling's
    /// ladder, or the fixed step), cut at tend = the next breakpoint or tmax (last = true then).
    double propose_step(double t, double tmax, double hmax, double ladder, double& tend, bool& last) const;
    /// After the step from t whose state at tb is yb: fails the sample on a non-finite state; at an
    /// event commits the state at te, puts φ or v exactly on the event's value and keeps the step
    /// size. True when the advance ends here (failed_ tells which).
    bool end_of_step(const Hit& hit, double t, double tb, double te, const double* yb, int n, double phiref,
                     double t_start, bool last, double h);
    void rhs(double t, const double* y, double* dy, double phiref) const;
    /// The right-hand side with the pressure given (p already clamped in the open contact).
    void rhs_p(double t, const double* y, double* dy, double phiref, double p) const;

    // ---- collocation path (heat coupling, solver.heat_step = "collocation") ----
    Hit col_advance(double tmax, bool events_on);
    /// One collocation step of size h from (t, y0) with f0 = y'(t) and the flux Q0 at t, in
    /// σ = (τ − t)/h or (sq) in σ = √((τ − t)/h); false if the fixed-point iteration does not
    /// converge. err: the embedded error norm.
    bool col_step(double t, const double* y0, const double* f0, double Q0, double h, bool sq, double phiref, double& err);
    Hit rk_find_event(double ta, double tb, double phiref, double& te);
    /// Grid outputs on (ta, tb] and extrema at kSub sub-samples, or at the fractions `sub` of the
    /// step (the collocation nodes, whose kernel sums the step has already computed).
    void rk_record(double ta, double tb, double phiref, bool include_end, const std::vector<double>* sub = nullptr);
    double next_breakpoint(double t) const;

    const Problem& pr_;
    const model::Params& m_;
    const SolverOptions& o_;
    model::Friction fr_;
    double w2_, T_;
    bool cf_ = true;
    std::unique_ptr<Coupling> cpl_;
    double pconst_ = 1.0;
    int nz_ = 0;

    // state
    double t_ = 0.0, phi_ = 0.0, v_ = 0.0;
    Mode mode_ = Mode::Slip;
    Branch br_ = Branch::B;
    bool open_ = false;
    std::vector<double> z_;

    // RK workspace
    Dop853 rk_;
    DopDense dop_dense_;
    struct WEntry {
        double h = -1.0;
        bool sq = false;
        std::vector<double> W;
    };
    std::array<WEntry, 64> wcache_;  // the collocation's thermal weights per step size
    // the step being taken, the last accepted one (its predictor), and a step while it is redone
    // to end at an event
    ColStep col_, col_prev_, col_keep_;
    bool col_prev_ok_ = false;
    bool colloc_ = false;
    double crtol_ = 1e-7, catol_ = 1e-9;  // the collocation step's tolerances (solver.colloc_rtol)
    double q_last_ = 0.0;               // the flux at the end of the last collocation step (0 before τ = 0)
    std::array<double, 16> node_dt_{};  // the node offsets of the step col_ holds (for the coupling)
    std::array<double, 16> cut_c_{};
    std::vector<double> cut_s_;
    const DenseOut* dn_ = nullptr;
    std::vector<double> y_, f0_, y1_, f1_, ye_, buf_;
    double h_ = 0.0;
    // Step at the start of a segment (right after an event): where the flux jumps (impacts with
    // heat on), the previous step size is far too large (the thermal pressure has a τ^{3/2} term
    // there) and ~10 attempts were rejected per event. The first accepted step of the previous
    // segment, when that segment's first attempt was rejected, is the next segment's first try.
    double h_evt_ = 0.0;
    double h_acc_ = 0.0, err_acc_ = 0.0;
    std::vector<double> bps_;

    // closed-form workspace: critical points
    std::vector<double> zv_, za_;
    std::vector<std::pair<double, double>> marks_pending_;

    // accumulators
    double int_p_ = 0.0, p_max_ = -kInf, theta_max_ = 0.0;
    double stick_time_ = 0.0, rest_time_ = 0.0, energy_ = 0.0, vimp_max_ = 0.0;
    long impacts_ = 0;
    Trace trace_;  // the classifier's input: marks, state changes, failure (docs/classes.md §5)
    std::vector<double> grid_;
    std::size_t gi_ = 0;
    bool want_[5] = {false, false, false, false, false};  // phi v p theta wear
    long bucket_ = -1, bucket_count_ = 0;
    double last_event_t_ = -1.0;
    long same_t_ = 0;
    bool failed_ = false;
    bool runaway_ = false;          // p passed solver.p_runaway while rising: the sample ended (docs/runaway.md §4)
    detail::RunawayWatch watch_;    // ... the last e-folding and the window's thermal gain
    SampleResult R_;
};

// ------------------------------------------------------------------------------------------------

double Driver::slide_factor(double v) const {
    // On the current branch, continued analytically beyond its kinks (events stop at the kinks).
    double c0, c1;
    fr_.linear_coeffs(br_, c0, c1);
    const double sgn = (br_ == Branch::A || br_ == Branch::B) ? 1.0 : -1.0;
    return sgn * (c0 + c1 * v) * sgn * (m_.omega1 - v);  // Ψ·|ω1 − v|
}

double Driver::pressure_at(double t, const double* z, double g) const {
    if (open_) return 0.0;
    if (cf_) return pconst_;
    return cpl_->contact(t, z, g);
}

void Driver::count_event() {
    ++R_.work.events;
    if (R_.work.events > o_.max_events) {
        fail("event_cap: more than " + std::to_string(o_.max_events) + " events by tau = " + fmtd(t_));
        return;
    }
    const long b = static_cast<long>(std::floor(t_));
    if (b != bucket_) {
        bucket_ = b;
        bucket_count_ = 0;
    }
    if (++bucket_count_ > o_.max_event_rate) {
        fail("event_rate: more than " + fmtd(o_.max_event_rate) + " events in one unit of tau at tau = " + fmtd(t_));
        return;
    }
    if (t_ == last_event_t_) {
        if (++same_t_ > 1000) fail("zeno: events do not advance time at tau = " + fmtd(t_));
    } else {
        same_t_ = 0;
        last_event_t_ = t_;
    }
}

void Driver::note_state(EventKind k) {
    using C = StateChange::Kind;
    auto first = [&](double& tau) {
        if (std::isnan(tau)) tau = t_;
    };
    auto& s = R_.scalars;
    switch (k) {
        case EventKind::ContactLost:
            trace_.changes.push_back({t_, C::ContactOpen});
            first(s.tau_contact_lost);
            break;
        case EventKind::ContactRegained: trace_.changes.push_back({t_, C::ContactClose}); break;
        case EventKind::RestBegin:
            trace_.changes.push_back({t_, C::RestBegin});
            first(s.tau_rest);
            break;
        case EventKind::RestEnd: trace_.changes.push_back({t_, C::RestEnd}); break;
        case EventKind::StickBegin: first(s.tau_first_stick); break;
        default: break;
    }
}

void Driver::record(double t, double phi, double v, double p, double theta, double wear) {
    const double vals[5] = {phi, v, p, theta, wear};
    std::vector<double>* dst[5] = {&R_.series.phi, &R_.series.v, &R_.series.p, &R_.series.theta, &R_.series.wear};
    (void)t;
    for (int i = 0; i < 5; ++i)
        if (want_[i]) dst[i]->push_back(vals[i]);
}

// ------------------------------------------------------------------------------------------------

void Driver::init() {
    const auto& e = pr_.effects;
    const bool constant_p = !e.heat && !e.wear && m_.h_U.is_constant();
    switch (o_.path) {
        case MechanicsPath::Auto: cf_ = constant_p; break;
        case MechanicsPath::ClosedForm:
            cf_ = true;
            if (!constant_p) fail("closed_form_needs_constant_pressure: heat, wear or a time-varying h_U is on");
            break;
        case MechanicsPath::RK: cf_ = false; break;
    }
    cpl_ = make_coupling(m_, e, o_);
    nz_ = cpl_->size();
    // Thermal runaway is watched with heat on (docs/runaway.md §4): p_runaway, default 100·max h_U.
    if (e.heat && !cf_) watch_.level = std::isnan(o_.p_runaway) ? 100.0 * m_.h_U.max_value() : o_.p_runaway;
    watch_.window_start = T_ - classify_window(T_, pr_.classify);
    z_.assign(static_cast<std::size_t>(nz_), 0.0);
    cpl_->initial(z_.data());
    R_.work.modes = cpl_->modes();
    if (cf_) pconst_ = m_.h_U(0.0);
    if (!cf_) {
        const int n = 3 + nz_;
        rk_.resize(n);
        dop_dense_.rk = &rk_;
        dn_ = &dop_dense_;
        colloc_ = cpl_->collocation();
        if (colloc_) {
            col_.resize(detail::lobatto(o_.colloc_nodes), n);
            crtol_ = o_.colloc_rtol;
            catol_ = 1e-2 * o_.colloc_rtol;
        }
        for (auto* v : {&y_, &f0_, &y1_, &f1_, &ye_, &buf_}) v->assign(static_cast<std::size_t>(n), 0.0);
        bps_ = cpl_->breakpoints();
        for (double b : m_.h_U.breakpoints()) bps_.push_back(b);
        std::sort(bps_.begin(), bps_.end());
        bps_.erase(std::unique(bps_.begin(), bps_.end()), bps_.end());
    }
    grid_ = pr_.outputs.grid();
    grid_.erase(std::remove_if(grid_.begin(), grid_.end(), [&](double g) { return g < 0.0 || g > T_; }), grid_.end());
    static const char* names[5] = {"phi", "v", "p", "theta", "wear"};
    for (const auto& s : pr_.outputs.series)
        for (int i = 0; i < 5; ++i)
            if (s == names[i]) want_[i] = true;
    if (!grid_.empty() && (want_[0] || want_[1] || want_[2] || want_[3] || want_[4])) R_.series.tau = grid_;
    else grid_.clear();

    // Start rules (MODEL.md "Motion").
    t_ = 0.0;
    phi_ = m_.x0;
    v_ = m_.v0;
    const double gs = fr_.Psi(m_.v0) * std::fabs(m_.omega1 - m_.v0);
    const double e0 = cf_ ? pconst_ : cpl_->contact(0.0, z_.data(), gs);
    open_ = e0 < 0.0 || (e0 == 0.0 && m_.h_U.slope(0.0) <= 0.0);
    if (open_) log(EventKind::ContactLost);
    const double p0 = open_ ? 0.0 : e0;
    p_max_ = p0;
    // p and θ at τ = 0 for the output grid
    while (gi_ < grid_.size() && grid_[gi_] <= 0.0) {
        record(0.0, phi_, v_, p0, 0.0, cpl_->wear(z_.data()));
        ++gi_;
    }
    const bool imp = e.impacts;
    if (imp && std::fabs(m_.x0) == 1.0 && m_.v0 * m_.x0 > 0.0) {
        impact(m_.x0 > 0 ? +1 : -1);
        return;
    }
    if (imp && m_.x0 == 1.0 && m_.v0 == 0.0) {
        enter_rest_or_slip_at_plus_stop();
        return;
    }
    if (m_.v0 == m_.omega1) {
        const double cap = m_.static_capacity() * p0;
        const double am = -w2_ * phi_ + cap, ap = -w2_ * phi_ - cap;
        if (am > 0.0 && ap < 0.0) {
            begin_stick();
            return;
        }
        mode_ = Mode::Slip;
        br_ = ap >= 0.0 ? Branch::C : Branch::B;
        return;
    }
    mode_ = Mode::Slip;
    double c0, c1;
    fr_.linear_coeffs(fr_.branch(v_), c0, c1);
    br_ = branch_for(v_, -w2_ * phi_ + (c0 + c1 * v_) * p0);
}

void Driver::enter_rest_or_slip_at_plus_stop() {
    // At φ = +1 with v = 0 the slip velocity is ω1: kinetic friction Ψ(0)·p pushes into the stop.
    phi_ = 1.0;
    v_ = 0.0;
    mode_ = Mode::Rest;  // for the pressure's sliding factor
    const double p = cur_pressure(fr_.Psi(0.0) * m_.omega1);
    const double F = -w2_ + fr_.Psi(0.0) * p;
    if (F >= 0.0) {  // pressing into the stop, or in equilibrium against it
        log(EventKind::RestBegin, +1, 0.0, 0.0);
        trace_.marks.push_back({t_, 'r', 1.0});
        return;
    }
    mode_ = Mode::Slip;
    br_ = fr_.branch(0.0, -1);
}

void Driver::begin_stick() {
    if (!pr_.effects.stick) {
        fail("stick_disabled: the trajectory reaches a stick phase at tau = " + fmtd(t_) + " but effects.stick = false");
        return;
    }
    mode_ = Mode::Stick;
    v_ = m_.omega1;
    log(EventKind::StickBegin, 0, m_.omega1, m_.omega1);
    trace_.marks.push_back({t_, 's', phi_});
}

void Driver::impact(int stop) {
    const double vminus = v_;
    if (mode_ == Mode::Stick) {
        log(EventKind::StickEnd);
        mode_ = Mode::Slip;
    }
    const double vplus = -m_.k * vminus;
    phi_ = stop;
    v_ = vplus;
    log(EventKind::Impact, stop, vminus, vplus);
    ++impacts_;
    energy_ += 0.5 * (1.0 - m_.k * m_.k) * vminus * vminus;
    vimp_max_ = std::max(vimp_max_, std::fabs(vminus));
    trace_.marks.push_back({t_, stop > 0 ? '+' : '-', vminus});
    if (failed_) return;
    mode_ = Mode::Slip;
    if (stop > 0 && std::fabs(vplus) < o_.chatter_speed) {
        // Chatter: rebounds shrink geometrically while the net force presses into the stop.
        const double psi0 = fr_.Psi(0.0);
        mode_ = Mode::Rest;
        const double p = cur_pressure(psi0 * m_.omega1);
        mode_ = Mode::Slip;
        const double F = -w2_ + psi0 * p;
        // F = 0 with v⁺ = 0: the bush is in equilibrium against the stop, which is a rest too.
        if ((F > 0.0 && (vplus == 0.0 || m_.k < 1.0)) || (F == 0.0 && vplus == 0.0)) {
            double dt = 0.0;
            const double u = std::fabs(vplus);
            if (u > 0.0) {
                // Near the stop, δ = 1 − φ obeys δ̈ = −F + β·δ̇ − ω0²δ with β = c1·p of the branch at v = 0.
                // Flight time T(u) = (2u/F)(1 + cu/2) and return speed u(1 + cu), c = 2β/(3F), to O(u²);
                // summing the rebounds u_{n+1} = k·u_n(1 + c·u_n) gives the accumulation time below
                // (error O(u³/(1−k)³), far below round-off at the default chatter_speed).
                double c0, c1;
                fr_.linear_coeffs(fr_.branch(0.0, -1), c0, c1);
                const double beta = c1 * p, c = 2.0 * beta / (3.0 * F), k = m_.k;
                dt = (2.0 / F) * (u / (1.0 - k) + c * u * u * (k / ((1.0 - k) * (1.0 - k * k)) + 0.5 / (1.0 - k * k)));
                ++impacts_;              // the accumulation counts once more
                energy_ += 0.5 * u * u;  // all remaining kinetic energy is dissipated by the rebounds
            }
            mode_ = Mode::Rest;
            v_ = 0.0;
            const double t_acc = t_ + dt;
            if (dt > 0.0) {
                // The bush stays within u²/F of the stop: heating and wear proceed as at rest.
                if (cf_) {
                    Hit h = cf_rest(std::min(t_acc, T_));
                    (void)h;
                } else {
                    rk_advance(std::min(t_acc, T_), /*events_on=*/false);
                }
                if (failed_) return;
            }
            if (t_acc < T_) {  // the rest begins at the accumulation time (t_ is there now)
                log(EventKind::RestBegin, +1, u, 0.0);
                trace_.marks.push_back({t_, 'r', 1.0});
            }
            return;
        }
    }
    // The rebound direction decides the branch at a kink (v⁺ pointing away from the stop).
    br_ = fr_.branch(v_, v_ < 0 ? -1 : +1);
    if (vplus == 0.0) {
        // k = 0 at −1 (or at +1 with the force pulling away): leave with v = 0 in the direction of the force.
        double c0, c1;
        fr_.linear_coeffs(fr_.branch(0.0), c0, c1);
        const double p = cur_pressure(fr_.Psi(0.0) * m_.omega1);
        br_ = branch_for(0.0, -w2_ * phi_ + c0 * p);
    }
}

void Driver::at_level(double level, int dir) {
    if (level != m_.omega1) {
        // A kink of the friction law: continue on the adjacent branch.
        br_ = fr_.branch(level, dir);
        v_ = level;
        return;
    }
    v_ = m_.omega1;
    const double p = cur_pressure(0.0);
    const double cap = m_.static_capacity() * p;
    const double am = -w2_ * phi_ + cap, ap = -w2_ * phi_ - cap;
    if (am > 0.0 && ap < 0.0) {  // Filippov sliding mode: the forces on both sides point to v = ω1
        begin_stick();
        return;
    }
    if (dir > 0)
        br_ = ap >= 0.0 ? Branch::C : Branch::B;
    else
        br_ = am <= 0.0 ? Branch::B : Branch::C;
}

void Driver::handle(const Hit& h) {
    switch (h.kind) {
        case HitKind::None: return;
        case HitKind::StopPlus: impact(+1); return;
        case HitKind::StopMinus: impact(-1); return;
        case HitKind::Level: at_level(h.level, h.dir); return;
        case HitKind::Release: {
            log(EventKind::StickEnd, 0, m_.omega1, m_.omega1);
            mode_ = Mode::Slip;
            v_ = m_.omega1;
            br_ = w2_ * phi_ > 0.0 ? Branch::B : Branch::C;
            return;
        }
        case HitKind::RestRelease: {
            log(EventKind::RestEnd, +1, 0.0, 0.0);
            mode_ = Mode::Slip;
            phi_ = 1.0;
            v_ = 0.0;
            br_ = fr_.branch(0.0, -1);
            return;
        }
        case HitKind::ContactOpen: {
            open_ = true;
            log(EventKind::ContactLost);
            if (mode_ == Mode::Stick) {
                log(EventKind::StickEnd, 0, m_.omega1, m_.omega1);
                mode_ = Mode::Slip;
                br_ = phi_ > 0.0 ? Branch::B : Branch::C;
            } else if (mode_ == Mode::Rest) {
                log(EventKind::RestEnd, +1, 0.0, 0.0);
                mode_ = Mode::Slip;
                br_ = fr_.branch(0.0, -1);
            }
            return;
        }
        case HitKind::ContactClose: {
            open_ = false;
            log(EventKind::ContactRegained);
            return;
        }
        case HitKind::Runaway: {  // docs/runaway.md §4: the sample ends here
            runaway_ = true;
            trace_.runaway_tau = t_;
            log(EventKind::Runaway);
            return;
        }
    }
}

// ---- closed-form path ---------------------------------------------------------------------------

namespace {
// A turning point within this distance of a stop (or of a velocity level) is a touch: the event
// is placed at the turning point itself. Root finding there is ill-conditioned (a round-off change
// δ in φ moves the crossing by √δ), while the touch is the stable answer: the impact has v ≈ 0.
constexpr double kGraze = 1e-14;

}  // namespace

Hit Driver::cf_slip(double tmax) {
    const double p = pressure_at(t_, nullptr, 0.0);
    double c0, c1;
    fr_.linear_coeffs(br_, c0, c1);
    const LinearFlow L(w2_, c1 * p, c0 * p, phi_, v_);
    const double H = std::min(tmax - t_, L.max_segment());
    L.zeros_velocity(H, zv_);
    L.zeros_acceleration(H, za_);
    long ev = 0;
    double best = kInf;
    Hit hit;
    // The event functions: φ − 1 and −1 − φ (monotone between zeros of v), ±(v − level) for the
    // branch's velocity levels (monotone between zeros of a). Walk the merged critical points in
    // time order, one closed-form evaluation per point serving every function, and stop at the
    // first interval where one of them changes sign: the work is proportional to the distance to
    // the next event, not to the segment length. Only the bracket(s) of that interval are polished.
    struct Fn {
        HitKind kind;
        double level;
        int dir;   // for levels: +1 reaching from below, −1 from above
        bool phi;  // a stop function (touch only at zeros of v) or a level (at zeros of a)
    } fn[4];
    int nf = 0;
    if (pr_.effects.impacts) {
        fn[nf++] = {HitKind::StopPlus, 1.0, +1, true};
        fn[nf++] = {HitKind::StopMinus, -1.0, -1, true};
    }
    Level lv[2];
    const int nl = branch_levels(lv);
    for (int i = 0; i < nl; ++i) fn[nf++] = {HitKind::Level, lv[i].level, lv[i].dir, false};
    const double phi0 = phi_;
    auto value = [&](const Fn& f, double d, double v) {
        if (f.phi) return f.dir > 0 ? (phi0 - 1.0) + d : (-1.0 - phi0) - d;
        return f.dir * (v - f.level);
    };
    double gprev[4];
    for (int k = 0; k < nf; ++k) gprev[k] = value(fn[k], 0.0, v_);
    std::size_t iv = 0, ia = 0;
    double xprev = 0.0;
    while (best == kInf) {
        // next merged point: a zero of v, a zero of a, or the end of the segment
        const double zvn = iv < zv_.size() ? zv_[iv] : kInf, zan = ia < za_.size() ? za_[ia] : kInf;
        const double x = std::min({zvn, zan, H});
        const bool at_zv = x == zvn && x < H, at_za = x == zan && x < H;
        if (x == zvn) ++iv;
        if (x == zan) ++ia;
        double d, v, a;
        L.eval(x, d, v, a);
        ++ev;
        if (at_zv && a < 0.0) marks_pending_.push_back({x, phi_ + d});  // maxima of φ, for the classifier
        for (int k = 0; k < nf; ++k) {
            const double gl = gprev[k], gr = value(fn[k], d, v);
            gprev[k] = gr;
            if (!(gl < 0.0)) continue;
            double root = kInf;
            if (((fn[k].phi && at_zv) || (!fn[k].phi && at_za)) && std::fabs(gr) <= kGraze) {
                root = x;  // a touch at a turning point
            } else if (gr >= 0.0) {
                const Fn f = fn[k];
                auto gd = [&](double t, double& dg) {
                    double dd, vv, aa;
                    L.eval(t, dd, vv, aa);
                    dg = f.phi ? f.dir * vv : f.dir * aa;
                    return value(f, dd, vv);
                };
                int it = 0;
                bool capped = false;
                root = detail::bracket_root_newton(gd, xprev, gl, x, gr, it, detail::kRootNewtonMaxIter, &capped);
                ev += it;
                if (capped) root_cap(t_ + xprev, t_ + x);
            }
            if (root < best) {
                best = root;
                hit = {fn[k].kind, fn[k].phi ? 0.0 : fn[k].level, fn[k].phi ? 0 : fn[k].dir};
            }
        }
        if (x >= H) break;
        xprev = x;
    }
    const double s = best < kInf ? best : H;
    // outputs on (t, t + s]
    const double wear = 0.0;
    while (gi_ < grid_.size() && grid_[gi_] <= t_ + s) {
        double d, vv, a;
        L.eval(grid_[gi_] - t_, d, vv, a);
        record(grid_[gi_], phi_ + d, vv, p, 0.0, wear);
        ++gi_;
    }
    for (const auto& mk : marks_pending_)
        if (mk.first < s) trace_.marks.push_back({t_ + mk.first, 'm', mk.second});
    marks_pending_.clear();
    double d, vv, a;
    L.eval(s, d, vv, a);
    ev += 1;
    R_.work.rhs_evals += ev;
    ++R_.work.steps;
    int_p_ += p * s;
    sample_extrema(p, 0.0);
    t_ = (s == H && H == tmax - t_) ? tmax : t_ + s;
    phi_ += d;
    v_ = vv;
    switch (hit.kind) {
        case HitKind::StopPlus: phi_ = 1.0; break;
        case HitKind::StopMinus: phi_ = -1.0; break;
        case HitKind::Level: v_ = hit.level; break;
        default: break;
    }
    if (!std::isfinite(phi_) || !std::isfinite(v_)) fail("non_finite: state at tau = " + fmtd(t_));
    return hit;
}

Hit Driver::cf_stick(double tmax) {
    const double p = pressure_at(t_, nullptr, 0.0);
    const double cap = m_.static_capacity() * p;
    double s_rel = kInf, s_stop = kInf;
    if (w2_ > 0.0) s_rel = std::max(0.0, (cap / w2_ - phi_) / m_.omega1);
    if (pr_.effects.impacts) s_stop = std::max(0.0, (1.0 - phi_) / m_.omega1);
    const double s = std::min({tmax - t_, s_rel, s_stop});
    while (gi_ < grid_.size() && grid_[gi_] <= t_ + s) {
        record(grid_[gi_], phi_ + m_.omega1 * (grid_[gi_] - t_), m_.omega1, p, 0.0, 0.0);
        ++gi_;
    }
    stick_time_ += s;
    int_p_ += p * s;
    sample_extrema(p, 0.0);
    ++R_.work.steps;
    ++R_.work.rhs_evals;
    t_ = s == tmax - t_ ? tmax : t_ + s;
    phi_ += m_.omega1 * s;
    Hit hit;
    if (s == s_stop && s_stop <= s_rel) {
        phi_ = 1.0;
        hit = {HitKind::StopPlus};
    } else if (s == s_rel) {
        phi_ = cap / w2_;
        hit = {HitKind::Release};
    }
    return hit;
}

Hit Driver::cf_rest(double tmax) {
    const double p = pressure_at(t_, nullptr, 0.0);
    const double s = tmax - t_;
    while (gi_ < grid_.size() && grid_[gi_] <= tmax) {
        record(grid_[gi_], 1.0, 0.0, p, 0.0, 0.0);
        ++gi_;
    }
    rest_time_ += s;
    int_p_ += p * s;
    sample_extrema(p, 0.0);
    ++R_.work.steps;
    t_ = tmax;
    return {};
}

// ---- Runge–Kutta path ---------------------------------------------------------------------------

void Driver::rhs_p(double t, const double* y, double* dy, double phiref, double p) const {
    const double* z = y + 3;
    double* dz = dy + 3;
    const double phi = phiref + y[0];
    const double v = y[1];
    switch (mode_) {
        case Mode::Slip: {
            double c0, c1;
            fr_.linear_coeffs(br_, c0, c1);
            const double ff = c0 + c1 * v;
            const double sgn = (br_ == Branch::A || br_ == Branch::B) ? 1.0 : -1.0;
            const double slip = sgn * (m_.omega1 - v);
            dy[0] = v;
            dy[1] = -w2_ * phi + ff * p;
            dy[2] = p;
            if (nz_) cpl_->rhs(t, z, sgn * ff * slip, p, slip, dz);
            return;
        }
        case Mode::Stick:
            dy[0] = m_.omega1;
            dy[1] = 0.0;
            dy[2] = p;
            if (nz_) cpl_->rhs(t, z, 0.0, p, 0.0, dz);
            return;
        case Mode::Rest:
            dy[0] = 0.0;
            dy[1] = 0.0;
            dy[2] = p;
            if (nz_) cpl_->rhs(t, z, fr_.Psi(0.0) * m_.omega1, p, m_.omega1, dz);
            return;
    }
}

void Driver::rhs(double t, const double* y, double* dy, double phiref) const {
    // g = Ψ(v)·|ω1 − v| of the mode (0 in stick) feeds the coupling's pressure; the rest is rhs_p.
    const double p = open_ ? 0.0 : cpl_->contact(t, y + 3, g_of_mode(y[1]));
    rhs_p(t, y, dy, phiref, p);
}

double Driver::next_breakpoint(double t) const {
    auto it = std::upper_bound(bps_.begin(), bps_.end(), t);
    return it == bps_.end() ? kInf : *it;
}

void Driver::rk_record(double ta, double tb, double phiref, bool include_end, const std::vector<double>* sub) {
    // Grid outputs on (ta, tb] and extrema sampled at the sub-sample points.
    double* b = buf_.data();
    double g_at = 0.0;  // the sliding factor Ψ(v)·|ω1 − v| at the last state_at (docs/runaway.md §3)
    auto state_at = [&](double t, double& phi, double& v, double& p, double& th) {
        dn_->all_off(t - dn_->t0(), b);
        phi = phiref + b[0];
        v = b[1];
        const double g = g_of_mode(v);
        g_at = g;
        p = open_ ? 0.0 : std::max(0.0, cpl_->contact(t, b + 3, g));
        th = cpl_->theta(t, b + 3, g, p);
    };
    auto p_at = [&](double t) {
        double phi, v, p, th;
        state_at(t, phi, v, p, th);
        return p;
    };
    double phi, v, p, th;
    while (gi_ < grid_.size() && (grid_[gi_] < tb || (include_end && grid_[gi_] <= tb))) {
        state_at(grid_[gi_], phi, v, p, th);
        record(grid_[gi_], phi, v, p, th, cpl_->wear(b + 3));
        ++gi_;
    }
    if (sub) {
        // Extrema at the nodes, and where a node beats the running maximum from inside the step, at
        // the vertex of the parabola through it and its neighbours (twice): p and θ are smooth
        // within a step, so the sampled maximum is then exact to ~(h/7)^6 instead of ~(h/7)^2.
        const std::size_t m = sub->size();
        double ts[16], ps[16], ths[16], gs[16];
        const std::size_t mm = std::min<std::size_t>(m, 16);
        ts[0] = ta;
        state_at(ta, phi, v, ps[0], ths[0]);
        gs[0] = g_at;
        for (std::size_t j = 1; j < mm; ++j) {
            ts[j] = j + 1 == m ? tb : ta + (tb - ta) * (*sub)[j];
            state_at(ts[j], phi, v, ps[j], ths[j]);
            gs[j] = g_at;
            watch_.add(ts[j - 1], ts[j], ps[j - 1], ps[j], gs[j - 1], gs[j]);
        }
        watch_.rise(ta, ts[mm - 1], ps[0], ps[mm - 1], p_at);

        auto refine = [&](const double* y, bool theta) {
            std::size_t k = 0;
            for (std::size_t j = 1; j < mm; ++j)
                if (y[j] > y[k]) k = j;
            double best = y[k];
            if (mm < 3) return best;
            // the three points around the best (at an end of the step: its two neighbours inside)
            const std::size_t kc = std::clamp<std::size_t>(k, 1, mm - 2);
            double x0 = ts[kc - 1], x1 = ts[kc], x2 = ts[kc + 1], f0 = y[kc - 1], f1 = y[kc], f2 = y[kc + 1];
            // Refined where the best node, or the vertex of the parabola through it and its
            // neighbours (nodes of a long step are up to ~0.2·h apart), beats the running maximum.
            double vertex = best;
            {
                const double d1 = (f1 - f0) / (x1 - x0), d2 = (f2 - f1) / (x2 - x1), c = (d2 - d1) / (x2 - x0);
                if (c < 0.0) {
                    const double xv = std::clamp(0.5 * (x0 + x1) - d1 / (2.0 * c), x0, x2);
                    vertex = f1 + (xv - x1) * (d1 + c * (xv - x0));
                }
            }
            if (std::max(best, vertex) >= (theta ? theta_max_ : p_max_)) {
                for (int it = 0; it < 4; ++it) {
                    const double d1 = (f1 - f0) / (x1 - x0), d2 = (f2 - f1) / (x2 - x1), c = (d2 - d1) / (x2 - x0);
                    if (!(c < 0.0)) break;
                    const double xv = std::clamp(0.5 * (x0 + x1) - d1 / (2.0 * c), x0, x2);
                    if (std::fabs(xv - x1) <= 1e-12 * (tb - ta) || xv == x0 || xv == x2) break;
                    double pv, tv;
                    state_at(xv, phi, v, pv, tv);
                    const double fv = theta ? tv : pv;
                    best = std::max(best, fv);
                    // keep the three points around the larger of x1, xv
                    if (fv >= f1) {
                        if (xv < x1) { x2 = x1; f2 = f1; } else { x0 = x1; f0 = f1; }
                        x1 = xv;
                        f1 = fv;
                    } else if (xv < x1) {
                        x0 = xv;
                        f0 = fv;
                    } else {
                        x2 = xv;
                        f2 = fv;
                    }
                }
            }
            return best;
        };
        const double pb = refine(ps, false), tb_ = refine(ths, true);
        sample_extrema(pb, tb_);
        return;
    }
    state_at(ta, phi, v, p, th);
    double t0 = ta, p0 = p, g0 = g_at;
    const double pa = p;
    for (int j = 1; j <= kSub; ++j) {
        const double t = ta + (tb - ta) * j / kSub;
        state_at(t, phi, v, p, th);
        sample_extrema(p, th);
        watch_.add(t0, t, p0, p, g0, g_at);
        t0 = t, p0 = p, g0 = g_at;
    }
    watch_.rise(ta, tb, pa, p, p_at);
}

Hit Driver::rk_find_event(double ta, double tb, double phiref, double& te) {
    // All times below are offsets from ta (the start of the step), te too.
    te = kInf;
    Hit hit;
    double* b = buf_.data();
    long& ev = R_.work.rhs_evals;
    // On the dense output the touch tolerance is the integration tolerance: the state is only
    // known to about atol + rtol.
    const double graze = std::max(kGraze, 10.0 * (o_.atol + o_.rtol));
    const double H = tb - ta, hs = H / kSub;
    double ts[kSub + 1];
    for (int j = 0; j <= kSub; ++j) ts[j] = hs * j;
    ts[kSub] = H;

    // φ, v and v' at the sub-samples, once for all the scans of a slip step (the same values the
    // dense output gives there: a scan's sub-sample values are unchanged).
    double phs[kSub + 1], vs[kSub + 1], as[kSub + 1];
    const bool subs = mode_ == Mode::Slip;
    if (subs)
        for (int j = 0; j <= kSub; ++j) {
            phs[j] = dn_->off(0, ts[j]);
            vs[j] = dn_->off(1, ts[j], &as[j]);
        }
    // Candidate function g with g(l) < 0 ≤ g(r) at the event; crit: extra points (extrema) to
    // insert; gs(j): g at sub-sample j (or null: g(ts[j])).
    auto scan = [&](auto&& g, const std::vector<double>& crit, HitKind kind, double level, int dir,
                    auto&& gs) {
        // merge sub-sample points and critical points
        double pts[80];
        int sub[80];  // the sub-sample index, or −1 for a critical point
        int n = 0;
        std::size_t ci = 0;
        for (int j = 0; j <= kSub; ++j) {
            while (ci < crit.size() && crit[ci] < ts[j] && n < 60) {
                sub[n] = -1;
                pts[n++] = crit[ci++];
            }
            sub[n] = j;
            pts[n++] = ts[j];
        }
        auto gat = [&](int k) {
            if constexpr (std::is_same_v<std::decay_t<decltype(gs)>, std::nullptr_t>) return g(pts[k]);
            else return sub[k] >= 0 ? gs(sub[k]) : g(pts[k]);
        };
        double l = pts[0], gl = gat(0);
        for (int j = 1; j < n; ++j) {
            const double r = pts[j];
            if (r <= l) continue;
            if (l >= te) return;
            const double gr = gat(j);
            if (gl < 0.0 && sub[j] < 0 && std::fabs(gr) <= graze) {  // a touch at a turning point
                if (r < te) {
                    te = r;
                    hit = {kind, level, dir};
                }
                return;
            }
            if (gl < 0.0 && gr >= 0.0) {
                int it = 0;
                bool capped = false;
                const double root = detail::bracket_root(g, l, gl, r, gr, it, detail::kRootMaxIter, &capped);
                ev += it;
                if (capped) root_cap(ta + l, ta + r);
                if (root < te) {
                    te = root;
                    hit = {kind, level, dir};
                }
                return;
            }
            l = r;
            gl = gr;
        }
    };
    // zeros of a component's value (comp 1: v) or derivative inside the step, from sign changes
    auto zeros = [&](bool derivative, std::vector<double>& out) {
        out.clear();
        auto f = [&](double t) {
            double d;
            const double v = dn_->off(1, t, &d);
            return derivative ? d : v;
        };
        const double* fs = derivative ? as : vs;  // (slip steps only)
        double l = ts[0], fl = fs[0];
        for (int j = 1; j <= kSub; ++j) {
            const double r = ts[j], fr = fs[j];
            if ((fl < 0.0 && fr >= 0.0) || (fl > 0.0 && fr <= 0.0)) {
                const double s = fl < 0.0 ? 1.0 : -1.0;
                int it = 0;
                bool capped = false;
                out.push_back(detail::bracket_root([&](double t) { return s * f(t); }, l, s * fl, r, s * fr, it,
                                                   detail::kRootMaxIter, &capped));
                ev += it;
                if (capped) root_cap(ta + l, ta + r);
            }
            l = r;
            fl = fr;
        }
    };

    auto contact_g = [&](double t) {
        dn_->all_off(t, b);
        const double e = cpl_->contact(ta + t, b + 3, g_of_mode(b[1]));
        return open_ ? e : -e;  // closed: event when e ≤ 0; open: when e ≥ 0
    };
    bool contact_varies = !(nz_ == 0 && m_.h_U.is_constant());
    if (contact_varies && !open_) {
        // While closed, e = h_U − u^w + (thermal part ≥ 0 for a flux Q ≥ 0), and u^w only grows: if
        // the smallest h_U on the step minus the wear at its end stays positive, the contact cannot
        // open within the step and the scan is skipped (it costs ~9 pressure evaluations a step).
        double hmin = std::min(m_.h_U(ta), m_.h_U(tb));
        for (double bp : m_.h_U.breakpoints())
            if (bp > ta && bp < tb) hmin = std::min(hmin, m_.h_U(bp));
        dn_->all_off(H, b);
        if (hmin - cpl_->wear(b + 3) > 1e-9) contact_varies = false;
    }

    if (mode_ == Mode::Slip) {
        zeros(false, zv_);
        zeros(true, za_);
        if (pr_.effects.impacts) {
            scan([&](double t) { return (phiref - 1.0) + dn_->off(0, t); }, zv_, HitKind::StopPlus, 0, 0,
                 [&](int j) { return (phiref - 1.0) + phs[j]; });
            scan([&](double t) { return (-1.0 - phiref) - dn_->off(0, t); }, zv_, HitKind::StopMinus, 0, 0,
                 [&](int j) { return (-1.0 - phiref) - phs[j]; });
        }
        Level lv[2];
        const int nl = branch_levels(lv);
        for (int i = 0; i < nl; ++i) {
            const double lev = lv[i].level;
            const int d = lv[i].dir;
            scan([&](double t) { return d * (dn_->off(1, t) - lev); }, za_, HitKind::Level, lev, d,
                 [&](int j) { return d * (vs[j] - lev); });
        }
        if (contact_varies) scan(contact_g, {}, open_ ? HitKind::ContactClose : HitKind::ContactOpen, 0, 0, nullptr);
        // turning points (maxima of φ) before the event, for the classifier
        for (double zt : zv_) {
            double d;
            dn_->off(1, zt, &d);
            if (zt < te && zt > 0.0 && d < 0.0) trace_.marks.push_back({ta + zt, 'm', phiref + dn_->off(0, zt)});
        }
    } else if (mode_ == Mode::Stick) {
        if (pr_.effects.impacts)
            scan([&](double t) { return (phiref - 1.0) + dn_->off(0, t); }, {}, HitKind::StopPlus, 0, 0, nullptr);
        if (!open_)
            scan(
                [&](double t) {
                    dn_->all_off(t, b);
                    const double p = cpl_->contact(ta + t, b + 3, 0.0);
                    return std::fabs(w2_ * (phiref + b[0])) - m_.static_capacity() * std::max(p, 0.0);
                },
                {}, HitKind::Release, 0, 0, nullptr);
        if (contact_varies) scan(contact_g, {}, open_ ? HitKind::ContactClose : HitKind::ContactOpen, 0, 0, nullptr);
    } else {
        if (!open_)
            scan(
                [&](double t) {
                    dn_->all_off(t, b);
                    const double g = fr_.Psi(0.0) * m_.omega1;
                    const double p = cpl_->contact(ta + t, b + 3, g);
                    return w2_ - fr_.Psi(0.0) * std::max(p, 0.0);
                },
                {}, HitKind::RestRelease, 0, 0, nullptr);
        if (contact_varies) scan(contact_g, {}, open_ ? HitKind::ContactClose : HitKind::ContactOpen, 0, 0, nullptr);
    }
    // Thermal runaway (docs/runaway.md §4): p rising through solver.p_runaway, scanned only on a
    // step that ends near or above it. The gate is the dense output's p = d(∫p)/dτ at the step end
    // (a polynomial, no heat-mode sum), with a margin for its error.
    if (watch_.watched() && !open_) {
        double p_end = 0.0;
        dn_->off(2, H, &p_end);
        if (p_end >= 0.99 * watch_.level)
            scan(
                [&](double t) {
                    dn_->all_off(t, b);
                    return cpl_->contact(ta + t, b + 3, g_of_mode(b[1])) - watch_.level;
                },
                {}, HitKind::Runaway, 0, 0, nullptr);
    }
    return hit;
}

void Driver::commit_segment(double tn, const double* y, double phiref, double t_start) {
    t_ = tn;
    phi_ = phiref + y[0];
    v_ = y[1];
    int_p_ += y[2];
    for (int i = 0; i < nz_; ++i) z_[static_cast<std::size_t>(i)] = y[3 + i];
    if (mode_ == Mode::Stick) {
        stick_time_ += tn - t_start;
        v_ = m_.omega1;
    } else if (mode_ == Mode::Rest) {
        rest_time_ += tn - t_start;
        phi_ = 1.0;
        v_ = 0.0;
    }
}

bool Driver::end_of_step(const Hit& hit, double t, double tb, double te, const double* yb, int n, double phiref,
                         double t_start, bool last, double h) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(yb[i])) {
            fail("non_finite: state component " + std::to_string(i) + " at tau = " + fmtd(tb));
            commit_segment(t, y_.data(), phiref, t_start);
            return true;
        }
    if (hit.kind == HitKind::None) return false;
    commit_segment(te, yb, phiref, t_start);
    if (!last) h_ = h;
    switch (hit.kind) {
        case HitKind::StopPlus: phi_ = 1.0; break;
        case HitKind::StopMinus: phi_ = -1.0; break;
        case HitKind::Level: v_ = hit.level; break;
        default: break;
    }
    return true;
}

double Driver::propose_step(double t, double tmax, double hmax, double ladder, double& tend, bool& last) const {
    tend = std::min(tmax, next_breakpoint(t));
    double h = o_.fixed_step > 0.0 ? o_.fixed_step : std::min(h_, hmax);
    if (ladder > 0.0 && o_.fixed_step <= 0.0) h = std::exp2(std::floor(std::log2(h) * ladder) / ladder);
    last = false;
    if (t + h >= tend || t + 1.01 * h > tend) {  // the step ends at tend (a breakpoint or tmax)
        h = tend - t;
        last = true;
    }
    return h;
}

Hit Driver::rk_advance(double tmax, bool events_on) {
    if (colloc_) return col_advance(tmax, events_on);
    dn_ = &dop_dense_;
    const double phiref = phi_;
    const int n = 3 + nz_;
    y_[0] = 0.0;
    y_[1] = v_;
    y_[2] = 0.0;
    for (int i = 0; i < nz_; ++i) y_[static_cast<std::size_t>(3 + i)] = z_[static_cast<std::size_t>(i)];
    auto f = [&](double t, const double* y, double* dy) { rhs(t, y, dy, phiref); };
    f(t_, y_.data(), f0_.data());
    ++R_.work.rhs_evals;
    const double hmax = std::min(o_.h_max, cpl_->max_step());
    const double ladder = cpl_->step_ladder();
    if (!(h_ > 0.0)) h_ = std::min(hmax, 1e-3);
    const double h_seg = h_;  // the step carried over from the last segment
    if (h_evt_ > 0.0) h_ = std::min(h_, h_evt_);
    bool first_try = true, first_rejected = false;
    h_acc_ = 0.0;
    double t = t_;
    const double t_start = t_;
    bool rejected = false;
    Hit hit;
    auto commit = [&](double tn, const double* y) { commit_segment(tn, y, phiref, t_start); };
    for (;;) {
        if (R_.work.steps >= o_.max_steps) {
            fail("step_cap: more than " + std::to_string(o_.max_steps) + " steps by tau = " + fmtd(t));
            commit(t, y_.data());
            return {};
        }
        double tend;
        bool last;
        const double h = propose_step(t, tmax, hmax, ladder, tend, last);
        if (!(h > 0.0)) {  // already at tend
            t = tend;
            if (t >= tmax) {
                commit(t, y_.data());
                return {};
            }
            f(t, y_.data(), f0_.data());
            continue;
        }
        double err = rk_.step(f, t, y_.data(), f0_.data(), h, o_.rtol, o_.atol, y1_.data());
        if (o_.fixed_step > 0.0 && std::isfinite(err)) err = 0.0;  // fixed steps: accept every finite step
        if (!(err <= 1.0)) {
            ++R_.work.rejected_steps;
            if (!std::isfinite(err)) {
                h_ = 0.25 * h;
            } else {
                h_ = h * Dop853::factor(err, true);
            }
            rejected = true;
            if (first_try) first_rejected = true;
            first_try = false;
            if (h_ < 1e-14 * std::max(1.0, std::fabs(t))) {
                fail("step_size_underflow: h = " + fmtd(h_) + " at tau = " + fmtd(t));
                commit(t, y_.data());
                return {};
            }
            continue;
        }
        ++R_.work.steps;
        if (t == t_start && t_start > 0.0) {  // the first accepted step after an event
            // rejected before: start there next time; accepted at once: let the start grow as a
            // step would (or forget it once it no longer restricts the step)
            h_evt_ = first_rejected ? h : (h_evt_ > 0.0 && h_evt_ < h_seg ? h * Dop853::factor(err, false) : 0.0);
        }
        first_try = false;
        f(t + h, y1_.data(), f1_.data());
        rk_.prepare_dense(f, t, y_.data(), f0_.data(), h, y1_.data(), f1_.data());
        double se = kInf;  // offset of the event from t
        if (events_on) hit = rk_find_event(t, t + h, phiref, se);
        if (failed_) {  // root_cap
            commit(t, y_.data());
            return {};
        }
        const double te = hit.kind != HitKind::None ? t + se : kInf;
        const double tb = hit.kind != HitKind::None ? te : t + h;
        const double* yb = y1_.data();
        if (hit.kind != HitKind::None) {
            // Redo the step exactly to the event, so its state has the integrator's accuracy.
            const double he = se;
            double e2 = 0.0;
            if (he > 0.0) {
                e2 = rk_.step(f, t, y_.data(), f0_.data(), he, o_.rtol, o_.atol, ye_.data());
                if (o_.fixed_step > 0.0) e2 = 0.0;
                ++R_.work.steps;
            }
            if (!(he > 0.0)) {
                for (int i = 0; i < n; ++i) ye_[static_cast<std::size_t>(i)] = y_[static_cast<std::size_t>(i)];
            } else if (!(e2 <= 1.0)) {
                rk_.dense_all_off(se, ye_.data());
            }
            yb = ye_.data();
        }
        if (cpl_) {
            // The flux g·p on the step for the coupling's exact update. p is the derivative of the
            // dense output of ∫p (state 2), the polynomial through the stages' p that the step
            // integrated; evaluating contact() on the dense output instead costs one in-step
            // heat evaluation per flux node (as much as the step's stages together).
            auto Q = [&](double tau) {
                double dp = 0.0;
                const double v = rk_.dense(1, tau);
                rk_.dense(2, tau, &dp);
                return open_ ? 0.0 : g_of_mode(v) * std::max(0.0, dp);
            };
            cpl_->accept_step(t, tb, Q, yb + 3);
        }
        // after accept_step: the coupling then knows the step's flux, so θ on the grid is exact
        rk_record(t, tb, phiref, true);
        if (end_of_step(hit, t, tb, te, yb, n, phiref, t_start, last, h)) return failed_ ? Hit{} : hit;
        t = last ? tend : t + h;
        std::swap(y_, y1_);
        std::swap(f0_, f1_);
        if (!last) {  // a step cut short at tend keeps the old h
            double g = Dop853::factor(err, rejected);
            // With the heat coupling's fast modes (ladder > 0) the thermal pressure has a τ^{3/2}
            // term after every flux jump, and the local error grows far slower than h^8 in the
            // steps after an impact: the order-8 controller then grows the step by only ~1.6× per
            // step at errors ≪ 1. Grow by the error's observed exponent q (from the last two
            // accepted steps, 3 ≤ q < 8), at most 2× per step; a smooth solution (q ≥ 8) keeps
            // Hairer's controller. (Fig. 3: 652 + 30 → 603 + 42 steps, errors 10× smaller.)
            if (ladder > 0.0 && !rejected && h_acc_ > 0.0 && h > 1.1 * h_acc_ && err > 1e-300 && err_acc_ > 1e-300 &&
                err < 1.0) {
                const double q = std::clamp(std::log(err / err_acc_) / std::log(h / h_acc_), 3.0, 8.0);
                if (q < 8.0) g = std::max(g, std::min(2.0, 0.9 * std::pow(err, -1.0 / q)));
            }
            h_acc_ = h;
            err_acc_ = err;
            h_ = h * g;
        }
        rejected = false;
        if (t >= tmax) {
            commit(tmax, y_.data());
            return {};
        }
        if (last) f(t, y_.data(), f0_.data());  // a breakpoint: the right-hand side has a kink here
    }
}

// ---- collocation path ---------------------------------------------------------------------------
//
// With the heat coupling's collocation step (solver.heat_step = "collocation") every heat state is
// outside the ODE. On a step [t, t + h] the unknowns are the states y_i and pressures p_i at the n
// Gauss–Lobatto nodes t_i = t + σ_i·h (colloc.hpp). The flux Q̂ on the step is the interpolant
// through Q_k = g(v_k)·p_k, and the contact expression at t_i is affine in the Q_k with weights from
// the kernel's exact response to the Lagrange basis (Coupling::thermal_affine):
//     p_i = h_U(t_i) − u^w_i + free_i + Σ_k W_ik·Q_k,     y_i = y0 + h·Σ_k A_ik·f(t_k, y_k, p_k).
// A fixed-point iteration solves both: the mechanics is non-stiff (the φ–v coupling ω0² is
// small) and the thermal feedback W·g is ≪ 1, so it contracts fast. No RK stage ever needs an
// in-step model of the fast modes: the modes see the same polynomial flux that the step's p was
// solved with, and accept_step advances them exactly with it. The error estimate is the
// difference to the interpolatory quadrature without node n − 2 (order n − 1 against 2n − 2 at
// the nodes), a conservative measure that also sees a flux the polynomial cannot represent
// (the τ^{3/2} term of p right after an impact).

bool Driver::col_step(double t, const double* y0, const double* f0, double Q0, double h, bool sq, double phiref,
                      double& err) {
    ColStep& C = col_;
    // The first step after a flux jump (in √τ) has its own node count (solver.colloc_sqrt_nodes):
    // its polynomial in s = √(τ − t) of degree n − 1 holds the τ-smooth part to degree (n − 1)/2
    // only, so with more nodes it spans a large part of a flight (11 nodes: steps ~0.35–0.5
    // against ~0.06 with 8 on Figure 3), and the steps after it, at h/a ≲ 2.5, need not grade.
    const detail::LobattoTable& tab = detail::lobatto(sq ? o_.colloc_sqrt_nodes : o_.colloc_nodes);
    if (C.T != &tab) C.resize(tab, C.nc);
    const detail::LobattoTable& T = *C.T;
    const int n = C.n, nc = C.nc, deg = n - 1;
    C.ta = t;
    C.h = h;
    C.sq = sq;
    for (int c = 0; c < nc; ++c) C.y0[static_cast<std::size_t>(c)] = y0[c];
    // W depends on h and the basis alone: cached per step size (the ladder's sizes recur)
    WEntry& we = wcache_[static_cast<std::size_t>(((std::hash<double>{}(h) + sq) * 0x9E3779B97F4A7C15ull) >> 58)];
    const bool w_hit = we.h == h && we.sq == sq;
    if (!w_hit) {
        we.h = h;
        we.sq = sq;
        we.W.assign(static_cast<std::size_t>(n * n), 0.0);
    }
    for (int i = 1; i < n; ++i) {
        const double d = C.node_dt(i);
        C.free[static_cast<std::size_t>(i)] = cpl_->thermal_affine(d, h, deg, w_hit ? nullptr : C.coef.data(), sq) + m_.h_U(t + d);
        if (w_hit) continue;
        for (int k = 0; k < n; ++k) {
            double a = 0.0;
            for (int m = 0; m <= deg; ++m) a += C.coef[static_cast<std::size_t>(m)] * T.L[static_cast<std::size_t>(k * n + m)];
            we.W[static_cast<std::size_t>(i * n + k)] = a;
        }
    }
    const double* W = we.W.data();
    // Start: the previous step's polynomials continued (a step of the same segment, at most 3× as
    // long: ~2 iterations fewer), else the Euler predictor with the start flux at every node.
    const bool extrap = col_prev_ok_ && h <= 3.0 * col_prev_.h && t == col_prev_.ta + col_prev_.h;
    for (int i = 0; i < n; ++i) {
        const double d = C.node_dt(i);
        if (extrap && i > 0) {
            const double dd = t + d - col_prev_.ta;
            col_prev_.all_off(dd, C.Y.data() + static_cast<std::size_t>(i * nc));
            C.Q[static_cast<std::size_t>(i)] = col_prev_.flux(t + d);
        } else {
            for (int c = 0; c < nc; ++c) C.Y[static_cast<std::size_t>(i * nc + c)] = y0[c] + d * f0[c];
            C.Q[static_cast<std::size_t>(i)] = Q0;
        }
    }
    for (int c = 0; c < nc; ++c) C.F[static_cast<std::size_t>(c)] = f0[c];
    C.Q[0] = Q0;
    const double qs = catol_ + crtol_ * std::fabs(Q0);
    long& ev = R_.work.rhs_evals;
    constexpr int kMaxIter = 60;
    bool converged = false;
    double dprev = kInf;
    // The mode and branch are fixed on a step: rhs_p's cases inline, with the branch coefficients
    // hoisted out of the node loop (and g and the sliding speed kept for the fluxes).
    double c0 = 0.0, c1 = 0.0, sg = 1.0;
    if (mode_ == Mode::Slip) {
        fr_.linear_coeffs(br_, c0, c1);
        sg = (br_ == Branch::A || br_ == Branch::B) ? 1.0 : -1.0;
    }
    const double g_rest = fr_.Psi(0.0) * m_.omega1, w1 = m_.omega1;
    double inv[16];  // 1/(atol + rtol·|y_c|) at the step end of the last iterate
    for (int it = 0; it < kMaxIter && !converged; ++it) {
        double dq = 0.0;
        for (int i = 1; i < n; ++i) {
            const double* yi = C.Y.data() + static_cast<std::size_t>(i * nc);
            double* fi = C.F.data() + static_cast<std::size_t>(i * nc);
            const double* wi = W + static_cast<std::size_t>(i * n);
            double e = C.free[static_cast<std::size_t>(i)];
            if (nz_) e -= cpl_->wear(yi + 3);
            for (int k = 0; k < n; ++k) e += wi[k] * C.Q[static_cast<std::size_t>(k)];
            const double p = open_ ? 0.0 : e;
            const double v = yi[1];
            double g, slip;
            switch (mode_) {
                case Mode::Slip: {
                    const double ff = c0 + c1 * v;
                    g = ff * (w1 - v);
                    slip = sg * (w1 - v);
                    fi[0] = v;
                    fi[1] = -w2_ * (phiref + yi[0]) + ff * p;
                    break;
                }
                case Mode::Stick:
                    g = 0.0;
                    slip = 0.0;
                    fi[0] = w1;
                    fi[1] = 0.0;
                    break;
                default:  // rest at the stop
                    g = g_rest;
                    slip = w1;
                    fi[0] = 0.0;
                    fi[1] = 0.0;
                    break;
            }
            fi[2] = p;
            if (nz_) cpl_->rhs(t + C.node_dt(i), yi + 3, g, p, slip, fi + 3);
            // Unclamped, like the RK path's right-hand side: a contact that opens within the step is
            // an event there, and the flux polynomial cut at it must be the smooth continuation (the
            // kink of max(p, 0) beyond the event would spoil it on the part that is kept).
            const double q = open_ ? 0.0 : g * p;
            dq = std::max(dq, std::fabs(q - C.Q[static_cast<std::size_t>(i)]));
            C.Q[static_cast<std::size_t>(i)] = q;
        }
        ev += n - 1;
        double d = dq / (catol_ + crtol_ * std::fabs(C.Q[static_cast<std::size_t>(n - 1)]) + qs);
        for (int c = 0; c < nc; ++c) inv[c] = 1.0 / (catol_ + crtol_ * std::fabs(C.Y[static_cast<std::size_t>((n - 1) * nc + c)]));
        const double* Fp = C.F.data();
        const double* At = (sq ? T.Asqt : T.At).data();
        // Y_i = y0 + h·Σ_k A_ik·F_k, accumulated over k in order for every (i, c), with the nodes i
        // innermost over A's transpose (contiguous: vectorised), and the component and node counts
        // constants for the common cases (mechanics and ∫p, with or without wear; 8 nodes, and 11
        // on the first step after an event).
        auto update = [&](auto ncc, auto nnc) {
            constexpr int NC = decltype(ncc)::value, NN = decltype(nnc)::value;
            const int m = NC > 0 ? NC : nc, nn = NN > 0 ? NN : n;
            double acc[16 * 16];  // acc[c·nn + i]
            for (int c = 0; c < m * nn; ++c) acc[c] = 0.0;
            for (int k = 0; k < nn; ++k) {
                const double* atk = At + static_cast<std::size_t>(k * nn);
                const double* fk = Fp + k * m;
                for (int c = 0; c < m; ++c) {
                    const double f = fk[c];
                    double* ac = acc + c * nn;
                    for (int i = 0; i < nn; ++i) ac[i] += atk[i] * f;
                }
            }
            for (int i = 1; i < nn; ++i) {
                double* yi = C.Y.data() + static_cast<std::size_t>(i * nc);
                for (int c = 0; c < m; ++c) {
                    const double yn = y0[c] + h * acc[c * nn + i];
                    d = std::max(d, std::fabs(yn - yi[c]) * inv[c]);
                    yi[c] = yn;
                }
            }
        };
        using I0 = std::integral_constant<int, 0>;
        using I3 = std::integral_constant<int, 3>;
        using I4 = std::integral_constant<int, 4>;
        using I8 = std::integral_constant<int, 8>;
        using I11 = std::integral_constant<int, 11>;  // the first step after an event (colloc_sqrt_nodes)
        if (nc == 3 && n == 8) update(I3{}, I8{});
        else if (nc == 4 && n == 8) update(I4{}, I8{});
        else if (nc == 3 && n == 11) update(I3{}, I11{});
        else if (nc == 4 && n == 11) update(I4{}, I11{});
        else update(I0{}, I0{});
        if (!std::isfinite(d)) return false;
        converged = d <= 1e-3 || (it > 4 && d >= dprev && d <= 1e-1);  // the iteration's round-off floor
        if (it > 8 && d > 1e3 && d >= 0.5 * dprev) return false;          // not contracting: a smaller step
        dprev = d;
    }
    if (!converged) return false;
    // Embedded estimate (Hairer's RMS norm).
    const double* y1 = C.y(n - 1);
    const std::vector<double>& bh = sq ? T.bhatsq : T.bhat;
    double s2 = 0.0;
    for (int c = 0; c < nc; ++c) {
        double a = 0.0;
        for (int k = 0; k < n; ++k) a += bh[static_cast<std::size_t>(k)] * C.F[static_cast<std::size_t>(k * nc + c)];
        const double yh = y0[c] + h * a;
        // ∫p (component 2) accumulates over the segment: its error is measured against the step's
        // own increment, i.e. relative to p itself (near a contact loss p → 0 and the event time
        // error is δp/|ṗ|).
        const double sk = catol_ + crtol_ * (c == 2 ? std::fabs(y1[c] - y0[c]) : std::max(std::fabs(y0[c]), std::fabs(y1[c])));
        const double r = (y1[c] - yh) / sk;
        s2 += r * r;
    }
    {
        // The flux polynomial's error: node n − 2's flux against the interpolant through the
        // others. θ is the kernel's response to that polynomial alone, so where p hardly feels θ
        // (a large Biot number: θ small, p ≈ h_U) its error shows only here; and the first step
        // in √τ represents a flux smooth in τ to a cubic only.
        double qo = 0.0, qm = 0.0;
        for (int k = 0; k < n; ++k) {
            qo += T.lomit[static_cast<std::size_t>(k)] * C.Q[static_cast<std::size_t>(k)];
            qm = std::max(qm, std::fabs(C.Q[static_cast<std::size_t>(k)]));
        }
        const double r = (C.Q[static_cast<std::size_t>(n - 2)] - qo) / (catol_ + crtol_ * qm);
        s2 += r * r;
    }
    err = std::sqrt(s2 / (nc + 1));
    C.build_dense();
    return true;
}

Hit Driver::col_advance(double tmax, bool events_on) {
    dn_ = &col_;
    col_prev_ok_ = false;  // a new segment: the state jumped, or the right-hand side changed
    const double phiref = phi_;
    const int n = 3 + nz_;
    y_[0] = 0.0;
    y_[1] = v_;
    y_[2] = 0.0;
    for (int i = 0; i < nz_; ++i) y_[static_cast<std::size_t>(3 + i)] = z_[static_cast<std::size_t>(i)];
    double t = t_;
    const double t_start = t_;
    double Q0 = 0.0;
    // p, Q and y' at a step start (the coupling's state is there: contact() is exact at t_cur_)
    auto start = [&]() {
        const double g = g_of_mode(y_[1]);
        const double p = open_ ? 0.0 : cpl_->contact(t, y_.data() + 3, g);
        Q0 = open_ ? 0.0 : g * std::max(p, 0.0);
        rhs_p(t, y_.data(), f0_.data(), phiref, p);
        ++R_.work.rhs_evals;
    };
    start();
    const double hmax = std::min(o_.h_max, cpl_->max_step());
    const double ladder = cpl_->step_ladder();
    if (!(h_ > 0.0)) h_ = std::min(hmax, 1e-3);
    if (h_evt_ > 0.0) h_ = std::min(h_, h_evt_);
    bool rejected = false, first_try = true, first_rejected = false;
    Hit hit;
    auto commit = [&](double tn, const double* y) { commit_segment(tn, y, phiref, t_start); };
    for (;;) {
        if (R_.work.steps >= o_.max_steps) {
            fail("step_cap: more than " + std::to_string(o_.max_steps) + " steps by tau = " + fmtd(t));
            commit(t, y_.data());
            return {};
        }
        double tend;
        bool last;
        const double h = propose_step(t, tmax, hmax, ladder, tend, last);
        if (!(h > 0.0)) {
            t = tend;
            if (t >= tmax) {
                commit(t, y_.data());
                return {};
            }
            start();
            continue;
        }
        double err = kInf;
        // The first step of a segment in s = √(τ − t) where the flux jumped at t (an impact, or the
        // load and heating switched on at τ = 0): p and θ then have terms (τ − t)^{k+1/2} with
        // coefficients ∝ the jump. Not after a jump within the tolerance's reach (the micro-impacts
        // of chatter): there the plain step is the more accurate at an event early in the step
        // (its error grows like Δ/h from the start, the step in s like √(Δ/h)).
        const bool sq = o_.colloc_sqrt_start && t == t_start &&
                        std::fabs(Q0 - q_last_) > kSqrtJump * (catol_ + crtol_ * std::fabs(Q0));
        const bool ok = col_step(t, y_.data(), f0_.data(), Q0, h, sq, phiref, err);
        if (ok && o_.fixed_step > 0.0 && std::isfinite(err)) err = 0.0;
        if (!(ok && err <= 1.0)) {
            ++R_.work.rejected_steps;
            // The error of a too-long first step after a flux jump grows like h^{3/2} (the τ^{3/2}
            // term), not h^n: shrink by that exponent, or the cascade takes ~10 rejections.
            h_ = (ok && std::isfinite(err)) ? h * std::clamp(0.9 * std::pow(err, -1.0 / 1.5), 0.02, 0.9) : 0.25 * h;
            rejected = true;
            if (first_try) first_rejected = true;
            first_try = false;
            if (h_ < 1e-14 * std::max(1.0, std::fabs(t))) {
                fail("step_size_underflow: h = " + fmtd(h_) + " at tau = " + fmtd(t));
                commit(t, y_.data());
                return {};
            }
            continue;
        }
        ++R_.work.steps;
        // The first accepted step of a segment is the next segment's first try (most segments
        // start at an impact, where the flux jumps).
        // It grows by what its error allows: the first step's error grows like h^{2.75} with 8
        // nodes and h^{3.6} with 11 (measured on Figure 3 for the step in √τ: ×2.6 and ×3.45 per
        // √2 in h), so ×0.9·err^{−1/3}, at most 4× (was a fixed 1.5× per event: the first
        // impacts' steps took ~6 events to grow into their size, and a step grown past it was
        // rejected every few impacts).
        if (t == t_start && t_start > 0.0)
            h_evt_ = first_rejected ? h : h * std::clamp(0.9 * std::pow(std::max(err, 1e-300), -1.0 / 3.0), 1.0, 4.0);
        first_try = false;
        const int nodes = col_.n;  // the step's (sq: solver.colloc_sqrt_nodes)
        for (int i = 0; i < n; ++i) y1_[static_cast<std::size_t>(i)] = col_.y(nodes - 1)[i];
        auto Qf = [&](double tau) { return col_.flux(tau); };
        // The coupling answers in-step pressures and temperatures for the flux polynomial c of the
        // step col_ holds, over length len, with that step's node offsets.
        auto hand_flux = [&](double len, const double* c) {
            for (int i = 0; i < nodes; ++i) node_dt_[static_cast<std::size_t>(i)] = col_.node_dt(i);
            cpl_->set_step_flux(len, nodes - 1, c, sq, node_dt_.data(), nodes);
        };
        hand_flux(h, col_.qc.data());
        double se = kInf;
        const std::size_t nmarks = trace_.marks.size();
        if (events_on) hit = rk_find_event(t, t + h, phiref, se);
        if (failed_) {
            commit(t, y_.data());
            return {};
        }
        if (hit.kind != HitKind::None && se > 0.0 && se < h && !(o_.fixed_step > 0.0)) {
            // The step is redone to end at the event: on the dense output (stage order n) inside a
            // long step the state at the event, and through the impact map everything after it,
            // errs far more than at a node (order 2n − 2); the event is then located again on the
            // new step (up to 0.1 % past its end). Without this, event times erred by up to 9e-9 at
            // colloc_rtol 5e-8 on Figure 3 (θ just after impacts by 3.4e-6), with it by 9.5e-10.
            // (Not with solver.fixed_step: there the steps stay the uniform ones asked for.)
            col_keep_ = col_;
            double err2 = kInf;
            bool redone = false;
            ++R_.work.steps;
            if (col_step(t, y_.data(), f0_.data(), Q0, se, sq, phiref, err2) && err2 <= 1.0) {
                trace_.marks.resize(nmarks);
                hand_flux(se, col_.qc.data());
                double se2 = kInf;
                const Hit hit2 = rk_find_event(t, t + 1.001 * se, phiref, se2);
                if (failed_) {
                    commit(t, y_.data());
                    return {};
                }
                if (hit2.kind != HitKind::None) {
                    hit = hit2;
                    se = se2;
                    redone = true;
                }
            }
            if (!redone) {  // the original step and its event (found again, with its marks)
                col_ = col_keep_;
                trace_.marks.resize(nmarks);
                hand_flux(h, col_.qc.data());
                hit = rk_find_event(t, t + h, phiref, se);
            }
        }
        const double te = hit.kind != HitKind::None ? t + se : kInf;
        const double tb = hit.kind != HitKind::None ? te : t + h;
        const double* yb = y1_.data();
        const std::vector<double>* subs = sq ? &col_.T->sigma2 : &col_.T->sigma;
        if (hit.kind != HitKind::None) {
            // The state at the event from the collocation polynomial (stage order n: its error is
            // below the step's estimated local error, which is of order n − 1), and the step cut
            // there: the heat states see the same flux polynomial on [t, te], re-expanded in
            // (u − t)/se. Extrema are sampled at the nodes before the event (their kernel sums
            // are the step's) and at the event.
            col_.all_off(se, ye_.data());
            yb = ye_.data();
            if (se > 0.0) {
                const double r = col_.sig(se);  // the basis variable of the held step at the event
                double f = 1.0;
                for (int m = 0; m < nodes; ++m, f *= r) cut_c_[static_cast<std::size_t>(m)] = col_.qc[static_cast<std::size_t>(m)] * f;
                cpl_->set_step_flux(se, nodes - 1, cut_c_.data(), sq, node_dt_.data(), nodes);  // the held step's nodes
                cut_s_.assign(1, 0.0);
                for (int i = 1; i < nodes && col_.node_dt(i) < se; ++i) cut_s_.push_back(col_.node_dt(i) / se);
                cut_s_.push_back(1.0);
                subs = &cut_s_;
            }
        }
        if (tb > t) {
            rk_record(t, tb, phiref, true, subs);
            q_last_ = col_.flux(tb);
            cpl_->accept_step(t, tb, Qf, yb + 3);
        }
        if (end_of_step(hit, t, tb, te, yb, n, phiref, t_start, last, h)) return failed_ ? Hit{} : hit;
        col_prev_ = col_;
        col_prev_ok_ = !last;  // a breakpoint ends the step: the right-hand side may kink there
        t = last ? tend : t + h;
        std::swap(y_, y1_);
        if (!last) {
            double g = std::clamp(0.9 * std::pow(std::max(err, 1e-300), -1.0 / nodes), 0.2, rejected ? 1.0 : 4.0);
            // After an event the solution has terms (τ − τ_s)^{k+1/2} (a flux jump at an impact, a kink
            // at a friction kink), and the error of a step of length h at a distance a from the
            // segment start τ_s depends on h/a, not on h: the controller acts on that ratio, so the
            // step may also grow with the distance, (a + h)/a, at most 6× per step.
            const double a = t - t_start;
            if (!rejected && a > 0.0 && (a - h) > 0.0) g = std::min(6.0, g * a / (a - h) );
            // The step after a segment's first: its error depends on h/a with a = the first step's
            // length, and more than ~3a was rejected (4.6a–5.7a on Figure 3: errors 2–14).
            else if (!rejected && a > 0.0) g = std::min(g, 2.5);
            h_ = h * g;
        }
        rejected = false;
        if (t >= tmax) {
            commit(tmax, y_.data());
            return {};
        }
        start();
    }
}

// ------------------------------------------------------------------------------------------------

SampleResult Driver::run() {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string bad = model::check_sample(m_);
    if (!bad.empty()) {
        fail(bad);
    } else if (!(T_ > 0.0) || !std::isfinite(T_)) {
        fail("invalid_horizon: " + fmtd(T_));
    } else {
        init();
    }
    while (!failed_ && !runaway_ && t_ < T_) {
        if (R_.work.steps >= o_.max_steps) {  // the closed-form path's bound (the RK loop checks its own)
            fail("step_cap: more than " + std::to_string(o_.max_steps) + " steps by tau = " + fmtd(t_));
            break;
        }
        Hit h;
        if (cf_) {
            switch (mode_) {
                case Mode::Slip: h = cf_slip(T_); break;
                case Mode::Stick: h = cf_stick(T_); break;
                case Mode::Rest: h = cf_rest(T_); break;
            }
        } else {
            h = rk_advance(T_);
        }
        if (failed_) break;
        handle(h);
    }
    // Fill any grid points not reached (a failed sample): NaN.
    while (gi_ < grid_.size()) {
        record(grid_[gi_], NAN, NAN, NAN, NAN, NAN);
        ++gi_;
    }
    auto& s = R_.scalars;
    if (cpl_) {
        const double g = g_of_mode(v_);
        const double pf = pressure_at(std::min(t_, T_), z_.data(), g);
        s.p_final = open_ ? 0.0 : std::max(0.0, pf);
        s.theta_final = cpl_->theta(t_, z_.data(), g, s.p_final);
        s.wear_final = cpl_->wear(z_.data());
        sample_extrema(s.p_final, s.theta_final);
    }
    // A sample that ran away ended at tau_runaway: its averages are over [0, tau_runaway].
    const double T_run = runaway_ ? t_ : T_;
    s.p_max = p_max_;
    s.p_mean = int_p_ / T_run;
    s.theta_max = theta_max_;
    s.impacts = static_cast<double>(impacts_);
    s.v_impact_max = vimp_max_;
    s.impact_energy = energy_;
    s.stick_fraction = stick_time_ / T_run;
    s.rest_fraction = rest_time_ / T_run;
    s.thermal_gain_rest = pr_.effects.heat ? model::thermal_gain_rest(m_) : 0.0;  // docs/runaway.md §1
    s.thermal_gain = pr_.effects.heat ? watch_.gain(m_) : 0.0;                     // docs/runaway.md §3
    if (runaway_) {
        s.tau_runaway = t_;
        s.runaway_rate = watch_.rate(t_);
    }
    trace_.end.runaway = runaway_;
    trace_.end.failed = failed_;
    trace_.end.contact_open = open_;
    trace_.end.resting = mode_ == Mode::Rest;
    R_.orbit = classify(trace_, T_, pr_.classify);
    s.period = R_.orbit.period;
    s.cycle_drift = R_.orbit.cycle_drift;
    R_.trace = std::move(trace_);
    s.cost = static_cast<double>(R_.work.steps + R_.work.events);
    R_.work.rhs_evals += rk_.evals() + (cpl_ ? cpl_->work() : 0);
    R_.work.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(R_);
}

}  // namespace

SampleResult solve(const Problem& problem) {
    try {
        Driver d(problem);
        return d.run();
    } catch (const std::exception& e) {
        // Configuration problems that slipped past validation (e.g. heat options): never throw per sample.
        SampleResult r;
        r.status = Status::Failed;
        r.reason = std::string("exception: ") + e.what();
        r.orbit.cls = OrbitClass::failed;
        r.orbit.timeline.assign(static_cast<std::size_t>(problem.classify.timeline), OrbitClass::failed);
        return r;
    }
}

}  // namespace tribomc::solver
