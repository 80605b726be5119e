#include "tribomc/ensemble/motion_summary.hpp"

#include <algorithm>

#include "tribomc/solver/classify.hpp"
#include "tribomc/solver/result.hpp"
#include "tribomc/uq/stats.hpp"
#include "tribomc/uq/survival.hpp"

namespace tribomc::ensemble {

namespace {

constexpr int kC = solver::kOrbitClassCount;
constexpr std::int64_t kRows = 1 << 14;  // rows of the N × K timeline read at once

// Status per row, 2 where a finished row does not count (as the post-pass marks it).
std::vector<std::int8_t> counted_status(hid_t f, const Layout& L, const MotionSummaryOptions& o) {
    std::vector<std::int8_t> st = read_int8_column(f, "samples/status", L.n);
    if (o.counts)
        for (std::int64_t i = 0; i < L.n; ++i)
            if (st[static_cast<std::size_t>(i)] >= 0 && !o.counts(i)) st[static_cast<std::size_t>(i)] = 2;
    return st;
}

std::vector<SummaryEntry> settled_counts(hid_t f, const Layout& L, const std::vector<std::int8_t>& st) {
    const auto orbit = read_int8_column(f, "samples/orbit", L.n);
    const auto settled = read_int8_column(f, "samples/settled", L.n);
    std::vector<std::int64_t> c(kC, 0);
    for (std::size_t i = 0; i < st.size(); ++i)
        if (st[i] == 0 && settled[i] == 1 && orbit[i] >= 0 && orbit[i] < kC) ++c[static_cast<std::size_t>(orbit[i])];
    return {SummaryEntry::ints("summary/orbit/settled_counts", c)};
}

// Class counts per window over the rows /summary/orbit counts (status 0 or 1).
std::vector<std::int64_t> window_counts(hid_t f, const Layout& L, const std::vector<std::int8_t>& st, std::int64_t& n) {
    const auto K = static_cast<std::size_t>(L.timeline);
    std::vector<std::int64_t> c(K * kC, 0);
    io::Handle ds = io::open_dataset(f, "samples/orbit_timeline");
    std::vector<std::int8_t> buf(static_cast<std::size_t>(std::min(kRows, std::max<std::int64_t>(L.n, 1))) * K);
    n = 0;
    for (std::int64_t r = 0; r < L.n; r += kRows) {
        const std::int64_t m = std::min(kRows, L.n - r);
        io::read_rows(ds, H5T_NATIVE_INT8, r, m, buf.data());
        for (std::int64_t j = 0; j < m; ++j) {
            const int s = st[static_cast<std::size_t>(r + j)];
            if (s != 0 && s != 1) continue;
            ++n;
            for (std::size_t w = 0; w < K; ++w) {
                const int k = buf[static_cast<std::size_t>(j) * K + w];
                if (k >= 0 && k < kC) ++c[w * kC + static_cast<std::size_t>(k)];
            }
        }
    }
    return c;
}

std::vector<SummaryEntry> timeline_entries(hid_t f, const Layout& L, const std::vector<std::int8_t>& st,
                                           const MotionSummaryOptions& o) {
    std::int64_t n = 0;
    const std::vector<std::int64_t> c = window_counts(f, L, st, n);
    std::vector<double> p(c.size()), ci(2 * c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        p[i] = n > 0 ? static_cast<double>(c[i]) / static_cast<double>(n) : NAN;
        const uq::Interval w = uq::wilson_interval(c[i], n, o.level);
        ci[2 * i] = w.lo;
        ci[2 * i + 1] = w.hi;
    }
    const auto K = static_cast<hsize_t>(L.timeline);
    const std::string b = "summary/orbit_timeline/";
    return {SummaryEntry::doubles(b + "window_edges", solver::timeline_edges(o.horizon, static_cast<int>(L.timeline))),
            SummaryEntry::doubles(b + "probability", p, {K, kC}),
            SummaryEntry::doubles(b + "probability_ci", ci, {K, kC, 2}),
            SummaryEntry::ints(b + "counts", c, {K, kC}),
            SummaryEntry::ints(b + "n", {n}, {0})};
}

std::vector<SummaryEntry> survival_entries(hid_t f, const Layout& L, const std::vector<std::int8_t>& st,
                                           const MotionSummaryOptions& o) {
    std::vector<SummaryEntry> e;
    for (const auto& [event, column] : survival_events()) {
        if (std::find(L.scalars.begin(), L.scalars.end(), column) == L.scalars.end()) continue;
        const std::vector<double> all = read_double_column(f, "samples/" + column, L.n);
        std::vector<double> tau;  // the ok rows that count
        for (std::size_t i = 0; i < all.size(); ++i)
            if (st[i] == 0) tau.push_back(all[i]);
        const uq::SurvivalCurve s = uq::survival_curve(tau, o.survival_tau, o.level);
        std::vector<double> pw, band;
        for (std::size_t k = 0; k < s.t.size(); ++k) {
            pw.insert(pw.end(), {s.pointwise[k].lo, s.pointwise[k].hi});
            band.insert(band.end(), {s.band[k].lo, s.band[k].hi});
        }
        const std::string b = "summary/survival/" + event + "/";
        const auto T = static_cast<hsize_t>(s.t.size());
        e.push_back(SummaryEntry::doubles(b + "tau", s.t));
        e.push_back(SummaryEntry::doubles(b + "probability", s.probability));
        e.push_back(SummaryEntry::doubles(b + "probability_ci", pw, {T, 2}));
        e.push_back(SummaryEntry::doubles(b + "band_simultaneous", band, {T, 2}));
        e.push_back(SummaryEntry::ints(b + "n", {s.n}, {0}));
    }
    return e;
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& survival_events() {
    static const std::vector<std::pair<std::string, std::string>> e = {{"contact_lost", "tau_contact_lost"},
                                                                       {"rest", "tau_rest"},
                                                                       {"first_stick", "tau_first_stick"},
                                                                       {"runaway", "tau_runaway"}};
    return e;
}

std::vector<double> survival_grid(const std::vector<double>& output_grid, double horizon) {
    std::vector<double> t;
    for (double x : output_grid)
        if (x >= 0.0 && x <= horizon) t.push_back(x);
    if (!t.empty()) return t;
    for (int i = 0; i <= 100; ++i) t.push_back(i == 100 ? horizon : horizon * i / 100);
    return t;
}

std::vector<SummaryEntry> motion_summary(hid_t f, const Layout& L, const MotionSummaryOptions& o) {
    if (L.timeline <= 0) return {};
    const std::vector<std::int8_t> st = counted_status(f, L, o);
    std::vector<SummaryEntry> e = settled_counts(f, L, st);
    for (auto* part : {&timeline_entries, &survival_entries}) {
        auto x = part(f, L, st, o);
        e.insert(e.end(), std::make_move_iterator(x.begin()), std::make_move_iterator(x.end()));
    }
    return e;
}

}  // namespace tribomc::ensemble
