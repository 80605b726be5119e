// The wall-time estimate of a run (preflight.hpp estimate_time; docs/preflight.md §4).
//
//   seconds = start-up + N · (pilot's mean seconds per sample) / R
//           + bytes written and read / assumed disk speed
//           + (post-pass sorts · one sort of N values timed here + bootstrap) / R
//
// The samples dominate most runs; the post-pass dominates cheap samples at large N (a 10^6-row
// file of 35 µs samples: 21 s of samples, 60 s of post-pass on 2 ranks, measured), where it is
// sorting: one sort per scalar column and per series output time (quantiles), and per analysis
// output the ranks of every input and of the output, for Spearman and again for PRCC.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/uq/sensitivity.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

namespace {

constexpr double kStartupSeconds = 0.5;           // mpiexec, MPI_Init, the scene and its design
constexpr double kDiskBytesPerSecond = 500e6;     // assumed, not measured: writes and reads of the file
constexpr double kBootstrapSecondsPerValue = 6e-9;  // Sobol bootstrap, per resample and row (measured: Ishigami, 81920 rows, 500 resamples, 0.24 s)
constexpr std::int64_t kSortProbe = 1 << 20;      // values sorted here to time a sort
// Measured on a 10^6-row file with two 41-point series (one rank): a read of one 16-row chunk by
// the series pass (which reads every chunk once per block of time columns), and rank 0's final
// phase per row (the variable-length reasons, the copy).
constexpr double kChunkReadSeconds = 4.5e-6, kFinishSecondsPerRow = 4e-6;
constexpr std::int64_t kPostpassBlockBytes = 32 << 20, kSeriesChunkRows = 16;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// Seconds of the post-pass's two sorts of n values on this machine — the quantiles'
/// (uq::sorted_without_nan) and the ranks' (uq::average_ranks) — timed on up to 2^20
/// pseudo-random values and scaled by n log n.
struct SortCost {
    double values = 0, ranks = 0;
};
SortCost sort_cost(std::int64_t n) {
    const std::int64_t m = std::clamp<std::int64_t>(n, 1024, kSortProbe);
    std::vector<double> v(static_cast<std::size_t>(m));
    std::uint64_t x = 0x9E3779B97F4A7C15ull;
    for (double& e : v) {  // xorshift64: any spread of distinct values sorts alike
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        e = static_cast<double>(x >> 11);
    }
    const double scale = static_cast<double>(n) * std::log2(std::max<double>(static_cast<double>(n), 2)) /
                         (static_cast<double>(m) * std::log2(static_cast<double>(m)));
    SortCost c;
    double t0 = now();
    const std::vector<double> sorted = uq::sorted_without_nan(v);
    c.values = (now() - t0) * scale;
    t0 = now();
    const std::vector<double> ranks = uq::average_ranks(v);
    c.ranks = (now() - t0) * scale;
    return c;
}

/// The analysis outputs of the estimate (one /sensitivity/<output>/names each) and the inputs
/// each ranks (its names' length).
struct Outputs {
    std::int64_t count = 0, inputs = 0;
};
Outputs analysis_outputs(const Preflight& p) {
    Outputs o;
    for (const DatasetSize& d : p.datasets)
        if (d.path.rfind("sensitivity/", 0) == 0 && d.path.size() > 6 && d.path.compare(d.path.size() - 6, 6, "/names") == 0) {
            ++o.count;
            o.inputs = d.dims.empty() ? 0 : static_cast<std::int64_t>(d.dims[0]);
        }
    return o;
}

}  // namespace

void estimate_time(const io::Scene& s, const Layout& L, const Pilot& pilot, Preflight& p) {
    const auto n = static_cast<double>(pilot.seconds.size());
    if (n < 1) return;
    double m = 0, v = 0;
    for (double x : pilot.seconds) m += x;
    m /= n;
    for (double x : pilot.seconds) v += (x - m) * (x - m);
    const double se = n > 1 ? std::sqrt(v / (n - 1) / n) : m;  // one sample: ±100 %
    const double lo = std::max(*std::min_element(pilot.seconds.begin(), pilot.seconds.end()), m - 1.96 * se);
    const double hi = m + 1.96 * se;
    const double R = std::max(1, p.ranks), N = static_cast<double>(L.n);
    p.sample_seconds = m;
    p.seconds_compute = N * m / R;
    // The fill at creation, the rows, the post-pass's read, the final phase's copy (read + write).
    p.seconds_io = 5.0 * static_cast<double>(p.file_bytes) / kDiskBytesPerSecond;
    const SortCost c = sort_cost(L.n);
    const Outputs out = analysis_outputs(p);
    const double value_sorts = static_cast<double>(L.scalars.size()) + static_cast<double>(L.series.size() * static_cast<std::size_t>(L.T()));
    const double rank_sorts = static_cast<double>(out.count) * 2.0 * static_cast<double>(out.inputs + 1);
    // The series pass reads every chunk of a series once per block of time columns it holds.
    const double col_bytes = 8.0 * std::max(N, 1.0);
    const double block_cols = std::clamp(std::floor(static_cast<double>(std::min<std::int64_t>(
                                             p.memory.postpass_block_bytes > 0 ? p.memory.postpass_block_bytes : kPostpassBlockBytes,
                                             kPostpassBlockBytes)) / col_bytes),
                                         1.0, std::max(1.0, static_cast<double>(L.T())));
    const double chunk_reads = static_cast<double>(L.series.size()) * std::ceil(static_cast<double>(L.T()) / block_cols) *
                               std::ceil(N / kSeriesChunkRows);
    double post = value_sorts * c.values + rank_sorts * c.ranks + chunk_reads * kChunkReadSeconds;
    if (s.design.kind == uq::DesignKind::Saltelli)
        post += static_cast<double>(out.count) * std::max(1, s.sensitivity.bootstrap) * N * kBootstrapSecondsPerValue;
    // Columns and analysis items are shared out among the ranks; the final phase is rank 0's.
    p.seconds_postpass = post / R + N * kFinishSecondsPerRow;
    const double fixed = kStartupSeconds + p.seconds_io + p.seconds_postpass;
    p.seconds = fixed + p.seconds_compute;
    p.seconds_lo = fixed + N * lo / R;
    p.seconds_hi = fixed + N * hi / R;
}

}  // namespace tribomc::ensemble
