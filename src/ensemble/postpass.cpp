#include "tribomc/ensemble/postpass.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tribomc/ensemble/motion_summary.hpp"
#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/sensitivity_pass.hpp"
#include "tribomc/ensemble/si_values.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

namespace {
constexpr std::int64_t kRowBlock = 1 << 16;  // rows per read of a 1-D column
// Rows per read of a series block. HDF5 builds a selection for every chunk a read touches (about
// 6.6 kB each, kept in its free lists afterwards): one read of all N rows of a {16, T}-chunked
// series would hold N/16 of them at once (416 MB at N = 10^6, measured with heaptrack). In
// pieces of 16384 rows it is 1024 chunks, ~7 MB (counted by the pre-flight, preflight_memory.cpp).
constexpr std::int64_t kSeriesReadRows = 1 << 14;

// The values of scalar `name` in SI of the rows with status 0 (the rows /summary counts), each
// with its own scales (si_values.hpp).
std::vector<double> counted_si_values(hid_t f, const std::string& name, const std::vector<std::int8_t>& status) {
    const io::Scene scene = io::parse_scene(io::read_attr_string(f, "scene"), "the result file's scene attribute");
    const std::vector<double> all = scalar_si_column(f, scene, name, static_cast<std::int64_t>(status.size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (status[i] == 0) v.push_back(all[i]);
    return v;
}

// The mean's interval from R independent replicates (PostpassOptions::replicates): the Student-t
// interval over the replicate means (NaN values skipped), R − 1 degrees of freedom. A replicate
// without a value is left out (with fewer than 2 left, the interval is NaN).
std::vector<double> replicate_mean_ci(const std::vector<uq::Moments>& replicates, double level) {
    uq::Moments means;
    for (const auto& m : replicates)
        if (m.count > 0) means.add(m.mean);
    const uq::Interval ci = uq::mean_ci(means, level);
    return {ci.lo, ci.hi};
}

}  // namespace

std::vector<std::int8_t> read_int8_column(hid_t f, const std::string& path, std::int64_t n) {
    io::Handle ds = io::open_dataset(f, path);
    std::vector<std::int8_t> s(static_cast<std::size_t>(n));
    for (std::int64_t r = 0; r < n; r += kRowBlock)
        io::read_rows(ds, H5T_NATIVE_INT8, r, std::min(kRowBlock, n - r), s.data() + r);
    return s;
}

std::vector<double> read_double_column(hid_t f, const std::string& path, std::int64_t n) {
    io::Handle ds = io::open_dataset(f, path);
    std::vector<double> s(static_cast<std::size_t>(n));
    for (std::int64_t r = 0; r < n; r += kRowBlock)
        io::read_rows(ds, H5T_NATIVE_DOUBLE, r, std::min(kRowBlock, n - r), s.data() + r);
    return s;
}

SummaryEntry SummaryEntry::doubles(std::string path, std::vector<double> d, std::vector<hsize_t> shape) {
    SummaryEntry e;
    e.path = std::move(path);
    e.d = std::move(d);
    e.shape = std::move(shape);
    return e;
}

SummaryEntry SummaryEntry::ints(std::string path, std::vector<std::int64_t> i, std::vector<hsize_t> shape) {
    SummaryEntry e;
    e.path = std::move(path);
    e.i = std::move(i);
    e.shape = std::move(shape);
    e.is_int = true;
    return e;
}

SummaryEntry SummaryEntry::strings(std::string path, std::vector<std::string> s) {
    SummaryEntry e;
    e.path = std::move(path);
    e.s = std::move(s);
    e.is_string = true;
    return e;
}

bool SummaryEntry::finite() const {
    if (is_int || is_string) return true;
    return std::all_of(d.begin(), d.end(), [](double x) { return std::isfinite(x); });
}

std::vector<SummaryEntry> postpass(hid_t f, const Layout& L, const std::vector<int>& scalars,
                                   const std::vector<int>& series, const PostpassOptions& o) {
    std::vector<SummaryEntry> out;
    if (scalars.empty() && series.empty()) return out;
    const std::vector<double> levels =
        o.quantile_levels.empty() ? uq::default_quantile_levels() : o.quantile_levels;
    const std::int64_t N = L.n;
    std::vector<std::int8_t> status = read_int8_column(f, "samples/status", N);
    if (o.counts)  // rows that are not draws of the input distribution are left out like failed ones
        for (std::int64_t i = 0; i < N; ++i)
            if (!o.counts(i)) status[static_cast<std::size_t>(i)] = 2;

    for (int c : scalars) {
        const std::string& name = L.scalars[static_cast<std::size_t>(c)];
        const std::string base = "summary/" + name + "/";
        io::Handle ds = io::open_dataset(f, "samples/" + name);
        // Only the ok rows' values: one column of at most N doubles in memory.
        std::vector<double> v;
        std::vector<uq::Moments> reps(static_cast<std::size_t>(o.replicates > 1 ? o.replicates : 0));
        std::vector<double> buf(static_cast<std::size_t>(std::min(kRowBlock, std::max<std::int64_t>(N, 1))));
        for (std::int64_t r = 0; r < N; r += kRowBlock) {
            const std::int64_t n = std::min(kRowBlock, N - r);
            io::read_rows(ds, H5T_NATIVE_DOUBLE, r, n, buf.data());
            for (std::int64_t j = 0; j < n; ++j) {
                if (status[static_cast<std::size_t>(r + j)] != 0) continue;
                const double x = buf[static_cast<std::size_t>(j)];
                v.push_back(x);
                if (!reps.empty() && !std::isnan(x)) reps.at(static_cast<std::size_t>(o.replicate_of(r + j))).add(x);
            }
        }
        // Replaces the iid interval of the final phase (run.cpp finish_file), written before these.
        if (!reps.empty()) out.push_back(SummaryEntry::doubles(base + "mean_ci", replicate_mean_ci(reps, o.level)));
        const std::vector<double> sorted = uq::sorted_without_nan(v);
        // Quantiles and histograms exist only with data (an empty column has none: left out, and
        // n_valid = 0 says why).
        if (!sorted.empty()) {
            out.push_back(SummaryEntry::doubles(base + "quantile_levels", levels));
            out.push_back(SummaryEntry::doubles(base + "quantiles", uq::quantiles_sorted(sorted, levels)));
            const uq::Histogram h = uq::histogram(sorted);
            out.push_back(SummaryEntry::doubles(base + "histogram_edges", h.edges));
            out.push_back(SummaryEntry::ints(base + "histogram_counts", h.counts));
        }
        const auto it = o.exceed.find(name);
        if (it != o.exceed.end() && !sorted.empty()) {
            std::vector<double> si;  // the counted rows' values in SI, for limits with a unit
            for (const solver::ExceedLimit& lim : it->second) {
                if (lim.physical() && si.empty()) si = counted_si_values(f, name, status);
                const uq::Exceedance x = uq::exceedance(lim.physical() ? si : sorted, lim.value, o.level);
                const std::string eb = base + "exceed/" + lim.text + "/";
                out.push_back(SummaryEntry::doubles(eb + "probability", {x.probability}, {0}));
                out.push_back(SummaryEntry::doubles(eb + "ci", {x.ci.lo, x.ci.hi}));
                out.push_back(SummaryEntry::ints(eb + "n", {x.n}));
                out.push_back(SummaryEntry::ints(eb + "exceed", {x.exceed}));
                out.push_back(SummaryEntry::doubles(eb + "limit", {lim.value}, {0}));
                if (lim.physical()) out.push_back(SummaryEntry::strings(eb + "unit", {model::result_unit(name, {}).unit}));
            }
        }
    }

    const std::int64_t T = L.T();
    for (int s : series) {
        const std::string& name = L.series[static_cast<std::size_t>(s)];
        io::Handle ds = io::open_dataset(f, "series/" + name);
        std::vector<double> mean(static_cast<std::size_t>(T)), sd(static_cast<std::size_t>(T));
        std::vector<double> q(levels.size() * static_cast<std::size_t>(T));
        // A block of tb time columns for all N rows: N·tb doubles ≤ block_bytes.
        const std::int64_t tb = std::clamp<std::int64_t>(o.block_bytes / (8 * std::max<std::int64_t>(N, 1)), 1, T);
        std::vector<double> blk(static_cast<std::size_t>(N * tb));
        std::vector<double> col;
        for (std::int64_t t0 = 0; t0 < T; t0 += tb) {
            const std::int64_t nt = std::min(tb, T - t0);
            for (std::int64_t r0 = 0; r0 < N; r0 += kSeriesReadRows)
                io::read_block(ds, H5T_NATIVE_DOUBLE, r0, std::min(kSeriesReadRows, N - r0), t0, nt, blk.data() + r0 * nt);
            for (std::int64_t t = 0; t < nt; ++t) {
                col.clear();
                for (std::int64_t r = 0; r < N; ++r)
                    if (status[static_cast<std::size_t>(r)] == 0) col.push_back(blk[static_cast<std::size_t>(r * nt + t)]);
                const uq::Moments m = uq::moments(col);
                mean[static_cast<std::size_t>(t0 + t)] = m.count > 0 ? m.mean : NAN;
                sd[static_cast<std::size_t>(t0 + t)] = m.stddev();
                const std::vector<double> qs = uq::quantiles(col, levels);
                for (std::size_t k = 0; k < levels.size(); ++k)
                    q[k * static_cast<std::size_t>(T) + static_cast<std::size_t>(t0 + t)] = qs[k];
            }
        }
        const std::string base = "summary/series/" + name + "/";
        out.push_back(SummaryEntry::doubles(base + "mean", std::move(mean)));
        out.push_back(SummaryEntry::doubles(base + "std", std::move(sd)));
        out.push_back(SummaryEntry::doubles(base + "quantile_levels", levels));
        out.push_back(SummaryEntry::doubles(base + "quantiles", std::move(q), {levels.size(), static_cast<hsize_t>(T)}));
    }

    // The motion statistics (motion_summary.hpp): one item, with scalar column 0.
    const bool first = std::find(scalars.begin(), scalars.end(), 0) != scalars.end();
    if (first && L.timeline > 0 && io::has_attr(f, "scene")) {
        const io::Scene scene = io::parse_scene(io::read_attr_string(f, "scene"), "the result file's scene attribute");
        MotionSummaryOptions mo;
        mo.horizon = scene.problem.solver.horizon;
        mo.survival_tau = survival_grid(scene.problem.outputs.grid(), mo.horizon);
        mo.level = o.level;
        mo.counts = o.counts;
        auto e = motion_summary(f, L, mo);
        out.insert(out.end(), std::make_move_iterator(e.begin()), std::make_move_iterator(e.end()));
    }

    // Sensitivity, regime map, bifurcation: the items go with the scalar columns.
    if (o.analysis && !scalars.empty() && io::has_attr(f, "scene")) {
        const io::Scene scene = io::parse_scene(io::read_attr_string(f, "scene"), "the result file's scene attribute");
        const Sampler sampler(run_scene(scene));  // a target run's file holds the budget's rows
        const std::vector<AnalysisItem> all = analysis_items(f, L, scene);
        const std::size_t nS = L.scalars.size();
        std::vector<AnalysisItem> mine;
        for (std::size_t j = 0; j < all.size(); ++j)
            if (std::find(scalars.begin(), scalars.end(), static_cast<int>(j % nS)) != scalars.end()) mine.push_back(all[j]);
        auto e = analysis_pass(f, L, scene, sampler.design(), mine);
        out.insert(out.end(), std::make_move_iterator(e.begin()), std::make_move_iterator(e.end()));
    }
    return out;
}

namespace {
template <class T>
void put(std::vector<char>& b, const T& x) {
    // resize + memcpy rather than insert(): g++ 12 gives a false -Wstringop-overflow for insert.
    const std::size_t at = b.size();
    b.resize(at + sizeof(T));
    std::memcpy(b.data() + at, &x, sizeof(T));
}
template <class T>
T get(std::span<const char> b, std::size_t& pos) {
    if (pos + sizeof(T) > b.size()) throw std::runtime_error("postpass: truncated message");
    T x;
    std::memcpy(&x, b.data() + pos, sizeof(T));
    pos += sizeof(T);
    return x;
}
}  // namespace

std::vector<char> pack(const std::vector<SummaryEntry>& es) {
    // Sized first: growing by doubling would hold up to three times the entries at once (long
    // series bands are the largest thing a rank holds after its rows, preflight.hpp).
    std::size_t bytes = 8;
    for (const auto& e : es) {
        bytes += 8 + e.path.size() + 1 + 8 + 8 * e.shape.size() + 8 + 8 * (e.d.size() + e.i.size());
        for (const auto& x : e.s) bytes += 8 + x.size();
    }
    std::vector<char> b;
    b.reserve(bytes);
    put<std::uint64_t>(b, es.size());
    for (const auto& e : es) {
        put<std::uint64_t>(b, e.path.size());
        const std::size_t at = b.size();
        b.resize(at + e.path.size());
        if (!e.path.empty()) std::memcpy(b.data() + at, e.path.data(), e.path.size());
        put<std::uint8_t>(b, e.is_string ? 2 : e.is_int ? 1 : 0);
        put<std::uint64_t>(b, e.shape.size());
        for (hsize_t s : e.shape) put<std::uint64_t>(b, s);
        if (e.is_string) {
            put<std::uint64_t>(b, e.s.size());
            for (const auto& x : e.s) {
                put<std::uint64_t>(b, x.size());
                const std::size_t p = b.size();
                b.resize(p + x.size());
                if (!x.empty()) std::memcpy(b.data() + p, x.data(), x.size());
            }
        } else if (e.is_int) {
            put<std::uint64_t>(b, e.i.size());
            for (auto x : e.i) put(b, x);
        } else {
            put<std::uint64_t>(b, e.d.size());
            for (auto x : e.d) put(b, x);
        }
    }
    return b;
}

std::vector<SummaryEntry> unpack(std::span<const char> b) {
    std::size_t pos = 0;
    std::vector<SummaryEntry> es(get<std::uint64_t>(b, pos));
    for (auto& e : es) {
        const auto n = get<std::uint64_t>(b, pos);
        if (pos + n > b.size()) throw std::runtime_error("postpass: truncated message");
        e.path.assign(b.data() + pos, n);
        pos += n;
        const auto kind = get<std::uint8_t>(b, pos);
        e.is_int = kind == 1;
        e.is_string = kind == 2;
        e.shape.resize(get<std::uint64_t>(b, pos));
        for (auto& s : e.shape) s = get<std::uint64_t>(b, pos);
        const auto m = get<std::uint64_t>(b, pos);
        if (e.is_string) {
            e.s.resize(m);
            for (auto& x : e.s) {
                const auto len = get<std::uint64_t>(b, pos);
                if (pos + len > b.size()) throw std::runtime_error("postpass: truncated message");
                x.assign(b.data() + pos, len);
                pos += len;
            }
        } else if (e.is_int) {
            e.i.resize(m);
            for (auto& x : e.i) x = get<std::int64_t>(b, pos);
        } else {
            e.d.resize(m);
            for (auto& x : e.d) x = get<double>(b, pos);
        }
    }
    return es;
}

std::size_t write_entries(hid_t f, const std::vector<SummaryEntry>& es) {
    std::size_t skipped = 0;
    for (const auto& e : es) {
        if (!e.finite()) {  // an undefined statistic is not stored (see the header)
            ++skipped;
            continue;
        }
        if (e.is_string) {
            io::write_strings(f, e.path, e.s);
            continue;
        }
        const bool scalar = e.shape.size() == 1 && e.shape[0] == 0;
        if (scalar) {
            if (e.is_int) io::write_scalar(f, e.path, e.i.at(0));
            else io::write_scalar(f, e.path, e.d.at(0));
        } else if (e.is_int) {
            io::write_vector(f, e.path, e.i, e.shape);
        } else {
            io::write_vector(f, e.path, e.d, e.shape);
        }
    }
    return skipped;
}

}  // namespace tribomc::ensemble
