#include "tribomc/solver/classify.hpp"

#include <algorithm>
#include <cmath>

namespace tribomc::solver {

double classify_window(double horizon, const ClassifyOptions& opt) {
    return opt.window > 0.0 ? std::min(opt.window, horizon) : 0.3 * horizon;
}

namespace {

std::string raw_pattern(const std::vector<Mark>& s, std::size_t from, std::size_t to) {
    std::string p;
    for (std::size_t i = from; i < to; ++i)
        if (s[i].sym != 'm') p += s[i].sym;
    return p;
}

// One cycle's pattern in a canonical rotation (from its first impact at +1, else at −1, else as
// is), so that samples of the same orbit report the same pattern whatever their phase.
std::string cycle_pattern(const std::vector<Mark>& s, std::size_t from, std::size_t to) {
    std::string p = raw_pattern(s, from, to);
    std::size_t k = p.find('+');
    if (k == std::string::npos) k = p.find('-');
    if (k != std::string::npos && k > 0) std::rotate(p.begin(), p.begin() + static_cast<long>(k), p.end());
    return p;
}

// Smallest q for which the symbol sequence repeats with period q (times ignored); 0 if none.
std::size_t symbol_period(const std::vector<Mark>& s, std::size_t max_q) {
    const std::size_t n = s.size();
    for (std::size_t q = 1; q <= max_q && 2 * q + 1 <= n; ++q) {
        bool ok = true;
        for (std::size_t i = 0; i + q < n && ok; ++i) ok = s[i].sym == s[i + q].sym;
        if (ok) return q;
    }
    return 0;
}

}  // namespace

Orbit classify(const std::vector<Mark>& marks, double horizon, const ClassifyOptions& opt, const EndState& end) {
    Orbit o;
    const double ws = horizon - classify_window(horizon, opt);
    std::vector<Mark> s;
    for (const auto& m : marks)
        if (m.tau >= ws) s.push_back(m);
    const std::size_t n = s.size();
    const std::size_t max_q = std::min<std::size_t>(32, n / 2);

    // The impact pattern of the last cycle is recorded whatever the class.
    const std::size_t qs = symbol_period(s, max_q);
    if (qs > 0) {
        o.pattern = cycle_pattern(s, n - qs, n);
    } else {
        o.pattern = raw_pattern(s, n > 8 ? n - 8 : 0, n);  // no repeating cycle: the last marks as they came
    }

    if (end.failed) {
        o.cls = OrbitClass::failed;
        return o;
    }
    if (end.contact_open) {
        o.cls = OrbitClass::contact_lost;
        return o;
    }
    if (end.resting) {
        o.cls = OrbitClass::rest_at_stop;
        return o;
    }

    for (std::size_t q = 1; q <= max_q && 2 * q + 1 <= n; ++q) {
        bool ok = true;
        for (std::size_t i = 0; i + q < n && ok; ++i) ok = s[i].sym == s[i + q].sym;
        if (!ok) continue;
        const double T = s[n - 1].tau - s[n - 1 - q].tau;
        if (!(T > 0.0)) continue;
        for (std::size_t i = 0; i + q < n && ok; ++i) {
            const double d = s[i + q].tau - s[i].tau;
            ok = std::fabs(d - T) <= opt.rtol * T;
            const double scale = std::max(std::fabs(s[i].value), 1e-3);
            ok = ok && std::fabs(s[i + q].value - s[i].value) <= opt.rtol * scale;
        }
        if (!ok) continue;
        // Periodic with q marks per cycle.
        int np = 0, nm = 0;
        bool st = false;
        for (std::size_t i = n - q; i < n; ++i) {
            np += s[i].sym == '+';
            nm += s[i].sym == '-';
            st = st || s[i].sym == 's';
        }
        const bool rest_in_cycle =
            std::any_of(s.begin() + static_cast<long>(n - q), s.end(), [](const Mark& m) { return m.sym == 'r'; });
        o.period = T;
        o.pattern = cycle_pattern(s, n - q, n);
        if (rest_in_cycle)
            o.cls = OrbitClass::periodic_other;
        else if (np + nm == 0)
            o.cls = st ? OrbitClass::P0_stick : OrbitClass::P0_slip;
        else if (np + nm == 1)
            o.cls = st ? OrbitClass::P1_stick : OrbitClass::P1_slip;
        else if (np == 1 && nm == 1)
            o.cls = st ? OrbitClass::P2_stick : OrbitClass::P2_slip;
        else
            o.cls = OrbitClass::periodic_other;
        return o;
    }
    o.cls = OrbitClass::drifting;
    return o;
}

}  // namespace tribomc::solver
