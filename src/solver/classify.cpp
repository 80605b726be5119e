// The motion-type classifier: docs/classes.md §2–§5 is the algorithm, step by step.
#include "tribomc/solver/classify.hpp"

#include <algorithm>
#include <cmath>

namespace tribomc::solver {

namespace {

constexpr std::size_t kMaxPeriod = 32;   // longest symbol period looked for (§2)
constexpr std::size_t kSparseBelow = 5;  // fewer symbols without a period: sparse, else irregular (§2)
constexpr std::size_t kDriftCycles = 8;  // cycles the drift is fitted over, at most (§3)
constexpr std::size_t kRawPattern = 8;   // symbols shown as the pattern of motion without a period

// Smallest q (1 ≤ q ≤ 32) with which the symbols repeat, needing |S| ≥ 2q + 1; 0 if none (§2).
std::size_t symbol_period(const std::vector<Mark>& s) {
    const std::size_t n = s.size();
    for (std::size_t q = 1; q <= kMaxPeriod && 2 * q + 1 <= n; ++q) {
        bool ok = true;
        for (std::size_t i = 0; i + q < n && ok; ++i) ok = s[i].sym == s[i + q].sym;
        if (ok) return q;
    }
    return 0;
}

// One cycle's symbols in a canonical rotation (from its first impact at +1, else at −1, else as
// is), so that samples of the same motion report the same pattern whatever their phase.
std::string cycle_pattern(const std::vector<Mark>& s, std::size_t q) {
    std::string p;
    for (std::size_t i = s.size() - q; i < s.size(); ++i) p += s[i].sym;
    std::size_t k = p.find('+');
    if (k == std::string::npos) k = p.find('-');
    if (k != std::string::npos && k > 0) std::rotate(p.begin(), p.begin() + static_cast<long>(k), p.end());
    return p;
}

// The type of the last cycle of S from its impacts per stop and its stick and rest marks (§2).
OrbitClass cycle_type(const std::vector<Mark>& s, std::size_t q) {
    int np = 0, nm = 0;
    bool stick = false, rest = false;
    for (std::size_t i = s.size() - q; i < s.size(); ++i) {
        np += s[i].sym == '+';
        nm += s[i].sym == '-';
        stick = stick || s[i].sym == 's';
        rest = rest || s[i].sym == 'r';
    }
    if (rest) return OrbitClass::periodic_other;
    if (np + nm == 0) return stick ? OrbitClass::P0_stick : OrbitClass::periodic_other;
    if (np + nm == 1) return stick ? OrbitClass::P1_stick : OrbitClass::P1_slip;
    if (np == 1 && nm == 1) return stick ? OrbitClass::P2_stick : OrbitClass::P2_slip;
    return OrbitClass::periodic_other;
}

// Times and values repeat with period q to rtol over the whole window: the old periodic test (§3).
bool repeats(const std::vector<Mark>& s, std::size_t q, double rtol) {
    const std::size_t n = s.size();
    const double T = s[n - 1].tau - s[n - 1 - q].tau;
    if (!(T > 0.0)) return false;
    for (std::size_t i = 0; i + q < n; ++i) {
        if (std::fabs((s[i + q].tau - s[i].tau) - T) > rtol * T) return false;
        const double scale = std::max(std::fabs(s[i].value), 1e-3);
        if (std::fabs(s[i + q].value - s[i].value) > rtol * scale) return false;
    }
    return true;
}

// Relative change of the cycle duration per cycle: the least-squares slope of the last (up to 8)
// cycle durations against their index, over their mean; NaN with fewer than three cycles (§3).
double cycle_drift(const std::vector<Mark>& s, std::size_t q) {
    const std::size_t n = s.size(), cycles = std::min((n - 1) / q, kDriftCycles);
    if (cycles < 3) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> c(cycles);  // chronological: c[cycles − 1] is the last cycle
    for (std::size_t j = 0; j < cycles; ++j) {
        const std::size_t end = n - 1 - j * q;
        c[cycles - 1 - j] = s[end].tau - s[end - q].tau;
    }
    double xm = 0.5 * static_cast<double>(cycles - 1), cm = 0.0;
    for (double x : c) cm += x;
    cm /= static_cast<double>(cycles);
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t j = 0; j < cycles; ++j) {
        const double dx = static_cast<double>(j) - xm;
        sxy += dx * (c[j] - cm);
        sxx += dx * dx;
    }
    return (sxy / sxx) / cm;
}

// Settledness, period and drift of a sequence with symbol period q (§3).
void cycle_stats(const std::vector<Mark>& s, std::size_t q, double rtol, WindowMotion& w) {
    const std::size_t n = s.size();
    w.period = 0.5 * (s[n - 1].tau - s[n - 1 - 2 * q].tau);  // the mean of the last two cycles
    w.settled = repeats(s, q, rtol);
    w.cycle_drift = cycle_drift(s, q);
}

// The marks of [t0, t1] (closed: a mark at an edge belongs to both windows), marks in time order.
std::span<const Mark> window(const std::vector<Mark>& m, double t0, double t1) {
    auto lo = std::lower_bound(m.begin(), m.end(), t0, [](const Mark& a, double t) { return a.tau < t; });
    auto hi = std::upper_bound(lo, m.end(), t1, [](double t, const Mark& a) { return t < a.tau; });
    return {lo, hi};
}

}  // namespace

WindowMotion classify_marks(std::span<const Mark> marks, double rtol) {
    std::vector<Mark> S, M;  // the symbols + - s r, and the maxima of φ
    for (const Mark& m : marks) (m.sym == 'm' ? M : S).push_back(m);
    WindowMotion w;
    if (S.empty()) {  // no impact, stick or rest: oscillation between the stops, or none (§2)
        if (M.size() < 3) {
            w.cls = OrbitClass::steady_slip;
            return w;
        }
        w.cls = OrbitClass::P0_slip;
        w.pattern.push_back('m');  // (not = "m": a false -Wrestrict of g++ 12)
        cycle_stats(M, 1, rtol, w);
        return w;
    }
    const std::size_t q = symbol_period(S);
    if (q == 0) {
        w.cls = S.size() < kSparseBelow ? OrbitClass::sparse : OrbitClass::irregular;
        for (std::size_t i = S.size() > kRawPattern ? S.size() - kRawPattern : 0; i < S.size(); ++i) w.pattern += S[i].sym;
        return w;
    }
    w.cls = cycle_type(S, q);
    w.pattern = cycle_pattern(S, q);
    cycle_stats(S, q, rtol, w);
    return w;
}

OrbitClass with_end_state(OrbitClass pattern, const EndState& e) {
    if (e.failed) return OrbitClass::failed;
    if (e.runaway) return OrbitClass::runaway;
    if (e.contact_open) return OrbitClass::contact_lost;
    if (e.resting) return OrbitClass::rest_at_stop;
    return pattern;
}

EndState state_at(const Trace& tr, double t, double horizon) {
    if (t >= horizon) return tr.end;
    EndState e;
    e.failed = tr.fail_tau <= t;  // false for NaN
    e.runaway = tr.runaway_tau <= t;
    for (const StateChange& c : tr.changes) {
        if (c.tau > t) break;
        switch (c.kind) {
            case StateChange::Kind::ContactOpen: e.contact_open = true; break;
            case StateChange::Kind::ContactClose: e.contact_open = false; break;
            case StateChange::Kind::RestBegin: e.resting = true; break;
            case StateChange::Kind::RestEnd: e.resting = false; break;
        }
    }
    return e;
}

double classify_window(double horizon, const ClassifyOptions& opt) {
    return opt.window > 0.0 ? std::min(opt.window, horizon) : 0.3 * horizon;
}

std::vector<double> timeline_edges(double horizon, int K) {
    std::vector<double> e(static_cast<std::size_t>(K) + 1);
    for (int k = 0; k <= K; ++k) e[static_cast<std::size_t>(k)] = horizon * k / K;
    e.back() = horizon;
    return e;
}

Orbit classify(const Trace& tr, double horizon, const ClassifyOptions& opt) {
    // The driver records marks in time order; a trace built elsewhere is sorted here (stable).
    const std::vector<Mark>* marks = &tr.marks;
    std::vector<Mark> sorted;
    auto by_tau = [](const Mark& a, const Mark& b) { return a.tau < b.tau; };
    if (!std::is_sorted(tr.marks.begin(), tr.marks.end(), by_tau)) {
        sorted = tr.marks;
        std::stable_sort(sorted.begin(), sorted.end(), by_tau);
        marks = &sorted;
    }
    Orbit o;
    const WindowMotion w = classify_marks(window(*marks, horizon - classify_window(horizon, opt), horizon), opt.rtol);
    o.cls = with_end_state(w.cls, tr.end);
    o.pattern = w.pattern;
    if (!is_end_state(o.cls)) {  // an end state is no motion: not settled, no period (§4)
        o.settled = w.settled;
        o.period = w.period;
        o.cycle_drift = w.cycle_drift;
    }
    const std::vector<double> edges = timeline_edges(horizon, opt.timeline);
    o.timeline.reserve(static_cast<std::size_t>(opt.timeline));
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        const WindowMotion wk = classify_marks(window(*marks, edges[k], edges[k + 1]), opt.rtol);
        o.timeline.push_back(with_end_state(wk.cls, state_at(tr, edges[k + 1], horizon)));
    }
    return o;
}

}  // namespace tribomc::solver
