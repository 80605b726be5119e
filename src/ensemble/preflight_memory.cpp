// Memory per rank of a run, and the row buffer and post-pass block that keep it within
// --max-memory (preflight.hpp; docs/preflight.md §3 gives the model and the measurements).
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::ensemble {

namespace {

// A rank's peak RSS with nothing to hold: the program, its libraries, MPI, HDF5's caches
// (measured: 28-38 MB per rank for a 4-sample run on 1 and 2 ranks).
constexpr std::int64_t kBaselineBytes = 40'000'000;
constexpr std::int64_t kEventBytes = 32;                  // sizeof(solver::Event)
constexpr std::int64_t kRowBufferBytes = 8 << 20;         // rows buffered per write when memory allows
constexpr std::int64_t kPostpassBlockBytes = 32 << 20;    // PostpassOptions::block_bytes
// A series read of the post-pass: 16384 rows at most (postpass.cpp), and HDF5's selection of each
// 16-row chunk it touches, 6.6 kB (heaptrack: 416 MB for a read of 62500 chunks).
constexpr std::int64_t kSeriesReadRows = 1 << 14, kHdf5BytesPerChunkRead = 6700;
// Rank 0's final phase: a block of up to 65536 reasons (fixed text, strings, pointers) and, with
// events, the staging index (16 B per sample) and a chunk of 65536 events in flight.
constexpr std::int64_t kFinishReasonBlock = 1 << 16, kFinishBytesPerReason = 160, kFinishEventsBytes = 4 << 20;

// One row in a RowBlock (result_file.hpp): inputs, scalars, timing, series, status and orbit,
// the reason's text, and the motion datasets' settled flag, pattern and timeline.
std::int64_t row_bytes(const Layout& L) {
    return 8 * (L.d() + static_cast<std::int64_t>(L.scalars.size()) + 1 + L.T() * static_cast<std::int64_t>(L.series.size())) +
           2 + static_cast<std::int64_t>(kReasonLength) +
           (L.timeline > 0 ? 1 + static_cast<std::int64_t>(kPatternLength) + L.timeline : 0);
}

std::int64_t read_limit(const char* path) {
    std::ifstream in(path);
    std::string s;
    if (!(in >> s) || s == "max") return std::numeric_limits<std::int64_t>::max();
    try {
        return std::stoll(s);
    } catch (...) {
        return std::numeric_limits<std::int64_t>::max();
    }
}

/// The pieces of the model that do not depend on the chosen buffer and block.
struct Model {
    std::int64_t N = 0, baseline = 0, sample = 0, row = 0;
    std::int64_t entries_all = 0, entries_own = 0;  // post-pass entries: all ranks', rank 0's own
    std::int64_t analysis = 0, finish = 0;
    std::int64_t hdf5_read = 0;  // HDF5's selections of one series read (postpass.cpp kSeriesReadRows)
    // What the post-pass's scan holds besides its series block: status, a column and its sorted
    // copy, the series column being reduced, this rank's entries.
    std::int64_t scan_fixed() const { return 25 * N + entries_own + hdf5_read; }
    // The post-pass peak (rank 0) with a series block of `block` bytes.
    std::int64_t postpass(std::int64_t block, std::int64_t T) const {
        const std::int64_t col = 8 * std::max<std::int64_t>(N, 1);
        const std::int64_t blk = T > 0 ? col * std::clamp<std::int64_t>(block / col, 1, T) : 0;
        const std::int64_t scan = scan_fixed() + blk;
        return std::max({scan, N + analysis + entries_own, 2 * entries_own, 2 * entries_all, entries_all + finish});
    }
};

Model model(const io::Scene& s, const Layout& L, const Pilot* p) {
    Model m;
    m.N = L.n;
    const std::int64_t T = L.T(), ns = static_cast<std::int64_t>(L.series.size()), d = L.d();
    // The design's cached block of unit rows and the grid held by the layout and the evaluator.
    m.baseline = kBaselineBytes + 16 * m.N * d + 16 * T;
    // The solver's own log holds every event it located (outputs.events): the pilot's largest,
    // or the cap on events per sample.
    std::int64_t events = 0;
    if (L.events) {
        events = s.problem.solver.max_events;
        if (p && !p->events.empty()) events = *std::max_element(p->events.begin(), p->events.end());
    }
    // One solve: the solver's series and its copy of the grid, its event log (vector growth: 2x).
    m.sample = (ns + 2) * T * 8 + 2 * kEventBytes * events;
    m.row = row_bytes(L);
    // The post-pass's entries are what /summary and /sensitivity will hold (finish_datasets: the
    // series bands, the survival curves, ...). A rank holds its own and, packed, a copy; rank 0
    // gathers everyone's: taken as held whole by one rank (the series bands go round-robin, the
    // motion statistics to one rank: an upper estimate for the others).
    for (const FinishDataset& f : finish_datasets(s, L, p, false)) {
        if (!f.new_dataset || (f.spec.part != Part::Summary && f.spec.part != Part::Sensitivity)) continue;
        std::int64_t n = static_cast<std::int64_t>(element_bytes(f.spec));
        for (hsize_t x : f.spec.dims) n *= static_cast<std::int64_t>(x);
        m.entries_all += n + f.heap_bytes;
    }
    m.entries_own = m.entries_all;
    // The analysis pass: the inputs table and its correlation rows, status, orbit, the output;
    // within PRCC the ranked inputs, the regressors and their QR factors, residuals (uq::prcc).
    m.analysis = 8 * m.N * (5 * d + 12);
    if (T > 0) m.hdf5_read = std::min<std::int64_t>(m.N, kSeriesReadRows) / 16 * kHdf5BytesPerChunkRead;
    m.finish = std::min(m.N, kFinishReasonBlock) * kFinishBytesPerReason + (L.events ? 16 * m.N + kFinishEventsBytes : 0);
    return m;
}

std::string why(const Model& m, std::int64_t minimum, std::int64_t post_min) {
    return fmt::format("a rank needs at least {} (baseline {}, one sample's solve {} and its row {}, or the post-pass {})",
                       format_bytes(static_cast<double>(minimum)), format_bytes(static_cast<double>(m.baseline)),
                       format_bytes(static_cast<double>(m.sample)), format_bytes(static_cast<double>(m.row)),
                       format_bytes(static_cast<double>(post_min)));
}

}  // namespace

std::int64_t default_max_memory(int ranks_on_node) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    std::int64_t total = pages > 0 && page > 0 ? static_cast<std::int64_t>(pages) * page : std::int64_t{4} << 30;
    // A batch job's cgroup may allow less than the machine has (v2, then v1).
    total = std::min({total, read_limit("/sys/fs/cgroup/memory.max"), read_limit("/sys/fs/cgroup/memory/memory.limit_in_bytes")});
    return total / 4 / std::max(1, ranks_on_node);
}

MemoryEstimate plan_memory(const io::Scene& s, const Layout& L, const Pilot* p, std::int64_t limit,
                           std::int64_t max_chunk) {
    const Model m = model(s, L, p);
    const std::int64_t T = L.T();
    MemoryEstimate e;
    e.limit = limit;
    e.baseline = m.baseline;
    e.sample = m.sample;
    e.buffer_rows = std::clamp<std::int64_t>(kRowBufferBytes / m.row, 1, std::max<std::int64_t>(1, max_chunk));
    e.postpass_block_bytes = kPostpassBlockBytes;
    const std::int64_t post_min = m.postpass(0, T);
    e.minimum = m.baseline + std::max(m.sample + m.row, post_min);
    if (limit > 0) {
        if (e.minimum > limit) {
            // The key that drives the need: the series length (a sample's series, the bands), else N.
            const bool series = T > 0 && (m.sample + m.row >= post_min || 2 * m.entries_all >= post_min / 2);
            const auto& o = s.problem.outputs;
            const std::string key = !series ? "design.samples" : !o.times.empty() ? "outputs.times" : "outputs.grid.points";
            const std::string value = !series ? std::to_string(s.design.samples)
                                      : !o.times.empty() ? fmt::format("[{} times]", o.times.size())
                                                         : std::to_string(o.grid_points);
            throw ConfigError(key, value,
                              "fewer outputs.grid.points, outputs.series or design.samples, or a larger --max-memory "
                              "(default: a quarter of the machine's memory / ranks on the node)",
                              why(m, e.minimum, post_min) +
                                  fmt::format(", more than --max-memory = {}", format_bytes(static_cast<double>(limit))));
        }
        // Rows buffered: what is left beside the baseline and one solve; the post-pass block:
        // what is left beside everything else the post-pass holds.
        e.buffer_rows = std::clamp<std::int64_t>((limit - m.baseline - m.sample) / m.row, 1, e.buffer_rows);
        const std::int64_t room = limit - m.baseline - m.scan_fixed();
        e.postpass_block_bytes = std::clamp<std::int64_t>(room, 8 * std::max<std::int64_t>(m.N, 1), kPostpassBlockBytes);
    }
    e.row_buffer = e.buffer_rows * m.row;
    e.postpass = m.postpass(e.postpass_block_bytes, T);
    e.total = m.baseline + std::max(e.sample + e.row_buffer, e.postpass);
    return e;
}

}  // namespace tribomc::ensemble
