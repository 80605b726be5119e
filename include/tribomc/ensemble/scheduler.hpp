// Dynamic scheduling of sample indices in chunks (DESIGN.md "Data flow"; issue 4 item 3).
//
// Sample costs differ by orders of magnitude, so indices are handed out on demand, in chunks whose
// size is guided (large while much work remains, small at the end). Rank 0 computes too.
//
// Why a server thread: with Open MPI 4.1 over TCP a one-sided (RMA) counter only progresses when
// its owner enters MPI, so workers would stall while rank 0 sits in a long sample. Here rank 0 runs
// a dedicated thread (MPI_THREAD_MULTIPLE) that answers chunk requests on a private communicator;
// rank 0's own main thread takes chunks from the same dealer under a mutex, without messages.
// The thread polls with a short backoff sleep instead of a blocking MPI_Recv, because Open MPI's
// blocking receive busy-waits and would take a whole core from rank 0's own samples.
//
// Scale: one request/grant pair (two 16-byte messages) per chunk; the server sustains ~1e5 grants/s
// (bench/ensemble_grant_rate). Guided chunks keep the number of chunks near P·f·ln(N/(P·f)) + N/max_chunk,
// so thousands of ranks need ~1e4–1e5 grants over a run. Beyond that, raise ChunkPolicy::min_chunk.
#pragma once

#include <mpi.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace tribomc::ensemble {

/// A half-open range [begin, end) of sample indices; empty means "no more work".
struct Chunk {
    std::int64_t begin = 0, end = 0;
    bool empty() const { return end <= begin; }
    std::int64_t size() const { return end > begin ? end - begin : 0; }
};

/// The sample indices still to compute, as sorted disjoint half-open intervals (a fresh run is one
/// interval; a resumed run a few, one per chunk that was in flight when the run was killed).
/// Memory is O(intervals), not O(N).
class IntervalSet {
public:
    IntervalSet() = default;
    /// [0, n).
    static IntervalSet range(std::int64_t n);
    /// From a status column: the indices where status[i] < 0 (−1: not yet run).
    static IntervalSet pending(const std::int8_t* status, std::int64_t n, std::int64_t offset = 0);
    /// Append [b, e) (must start at or after the current end; merged with it when adjacent).
    void append(std::int64_t b, std::int64_t e);
    void append(const IntervalSet& other);
    std::int64_t count() const { return count_; }
    bool empty() const { return count_ == 0; }
    const std::vector<Chunk>& intervals() const { return iv_; }
    /// Remove and return up to `n` indices from the front, never spanning two intervals.
    Chunk take(std::int64_t n);

private:
    std::vector<Chunk> iv_;  // remaining intervals, from head_
    std::size_t head_ = 0;
    std::int64_t count_ = 0;
};

/// Chunk sizes: guided, ceil(remaining / (factor · ranks)) clamped to [min_chunk, max_chunk], and
/// bounded in time by the requesting rank's measured seconds per sample: at least target_seconds
/// of work (cheap samples come in chunks big enough that a request costs nothing) and at most
/// max_seconds (a slow or overloaded rank never holds a long tail). Before a rank's cost is known
/// its chunk is `probe` samples. max_chunk also bounds the work lost to a kill.
struct ChunkPolicy {
    std::int64_t min_chunk = 1;
    std::int64_t max_chunk = 65536;
    double factor = 4.0;
    double target_seconds = 0.1;
    double max_seconds = 1.0;
    std::int64_t probe = 4;  // 0: no probing (guided from the first chunk)
    /// Workers ask for their next chunk as soon as they receive one, so the round trip to rank 0
    /// overlaps their computation (rank 0's server thread may wait for a core on a busy node).
    /// Costs at most one reserved chunk per worker at the end, which guided sizes keep small.
    bool prefetch = true;
    std::int64_t size(std::int64_t remaining, int ranks, double seconds_per_sample = 0.0) const;
};

/// The pure part of the scheduler (no MPI): hands out chunks from an IntervalSet.
class ChunkDealer {
public:
    ChunkDealer(IntervalSet todo, ChunkPolicy policy, int ranks);
    Chunk next(double seconds_per_sample = 0.0);
    std::int64_t remaining() const { return todo_.count(); }
    std::int64_t granted() const { return granted_; }

private:
    IntervalSet todo_;
    ChunkPolicy policy_;
    int ranks_;
    std::int64_t granted_ = 0;
};

/// Counters of one rank's scheduler use (for tests, benchmarks and the communication share).
struct SchedulerStats {
    std::int64_t chunks = 0;          // chunks this rank received
    std::int64_t samples = 0;         // indices in them
    double wait_seconds = 0.0;        // time spent waiting for grants (communication)
    std::int64_t served = 0;          // rank 0: grants sent by the server thread
    std::vector<double> grant_times;  // steady-clock seconds of each grant (only if record_times)
};

/// MPI scheduler over a communicator. Construct and destroy collectively on every rank.
/// `todo` is significant on rank 0 only. Requires MPI_THREAD_MULTIPLE when the communicator has
/// more than one rank (throws std::runtime_error otherwise: see thread_level_ok()).
class Scheduler {
public:
    Scheduler(MPI_Comm comm, const IntervalSet& todo, ChunkPolicy policy, bool record_times = false);
    ~Scheduler();
    Scheduler(const Scheduler&) = delete;
    Scheduler& operator=(const Scheduler&) = delete;

    /// The next chunk for the calling rank (main thread only); empty when all work is handed out.
    /// `done` and `failed` are the samples this rank finished (and of those, failed) since its
    /// previous call: they travel with the request and feed the progress counters on rank 0.
    /// `seconds` is the compute time of those samples (sizes the next chunks, ChunkPolicy). On
    /// rank 0 the counts only size chunks: rank 0 reports progress with add_local_progress().
    Chunk next(std::int64_t done = 0, std::int64_t failed = 0, double seconds = 0.0);
    /// Rank 0 only: count samples finished by rank 0 itself as they finish (finer than per chunk).
    void add_local_progress(std::int64_t done, std::int64_t failed);
    /// Rank 0 only: called with (done, failed) totals at most every `interval` seconds, from the
    /// server thread or from rank 0's main thread (never concurrently). Set before the first next().
    void on_progress(std::function<void(std::int64_t, std::int64_t)> f, double interval);
    /// Wait until every rank has been told there is no more work and join the server thread.
    /// Collective; called by the destructor if not called before.
    void finish();
    const SchedulerStats& stats() const { return stats_; }

    /// True when MPI was initialised with MPI_THREAD_MULTIPLE (needed for the server thread).
    static bool thread_level_ok();

private:
    void serve();
    void maybe_progress();
    MPI_Comm comm_ = MPI_COMM_NULL;
    int rank_ = 0, size_ = 1;
    bool record_times_ = false;
    bool finished_ = false;
    bool told_done_ = false;
    bool prefetch_ = true;
    bool pending_ = false;              // a worker's request is in flight
    MPI_Request pending_req_ = MPI_REQUEST_NULL;
    std::int64_t grant_[2] = {0, 0};    // where the pending grant lands
    double report_[3] = {0, 0, 0};      // the pending request's payload (must outlive the Isend)
    double carry_[3] = {0, 0, 0};       // done, failed, seconds waiting for the next request
    double sps_ = 0.0;                  // rank 0: its own last seconds per sample
    MPI_Request send_req_ = MPI_REQUEST_NULL;
    void post_request(double done, double failed, double seconds);
    std::unique_ptr<ChunkDealer> dealer_;  // rank 0
    std::mutex mutex_;                     // guards dealer_ between main and server thread
    std::thread server_;
    std::atomic<std::int64_t> served_{0};
    std::atomic<std::int64_t> done_{0}, failed_{0};
    std::function<void(std::int64_t, std::int64_t)> progress_;
    double progress_interval_ = 1.0, progress_last_ = 0.0;
    std::mutex progress_mutex_;
    SchedulerStats stats_;
};

/// Steady-clock seconds (CLOCK_MONOTONIC: comparable between processes on one machine).
double steady_seconds();

}  // namespace tribomc::ensemble
