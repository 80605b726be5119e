// The ensemble run: `mpirun -n R tribomc run SCENE [--set ...] [--out FILE.h5] [--resume|--force]`
// (DESIGN.md "Data flow", "The result file"; issue 4). The only room that knows MPI.
//
//   scene ──▶ design row i ──▶ solver::solve ──▶ row i of FILE.h5 (independent MPI-IO)
//                                      └──▶ rank-local moments and class counts ──MPI_Reduce──▶ /summary
//   after the last row: a post-pass over the file (columns shared out among the ranks) gives
//   quantiles, histograms, exceedance and series bands ──▶ /summary.
//
// Results do not depend on the number of ranks or on scheduling: row i's inputs are a pure
// function of (seed, design, i) and each row is computed by exactly one rank.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tribomc/ensemble/events.hpp"
#include "tribomc/ensemble/scheduler.hpp"

namespace tribomc::ensemble {

struct RunOptions {
    /// The scene file, or a result file whose stored scene is run (`run FILE.h5 --resume`,
    /// scene_source.hpp; the output is then FILE.h5 unless --out says otherwise).
    std::string scene_path;
    std::vector<std::string> sets;  // --set KEY=VALUE
    /// Output file; empty: the scene's file name with .h5 (in the working directory).
    std::string out;
    /// --resume: continue `out` if it exists (refusing a file made from another scene or seed),
    /// else start it. --force: replace an existing file. Neither: an existing file is an error
    /// (ConfigError, exit 2) and is left untouched.
    bool resume = false;
    bool force = false;
    /// No progress lines on stderr.
    bool quiet = false;
    /// Seconds between progress lines (rank 0, stderr).
    double progress_interval = 1.0;
    ChunkPolicy chunks;
    /// --events-cap: events stored per sample when outputs.events is on (the first ones; the rest
    /// are counted in /events/dropped). A resumed run must use the cap the file was started with.
    std::int64_t events_cap = kDefaultEventsCap;
    /// --events-cap given on the command line; without it a resumed run takes the file's cap.
    bool events_cap_given = false;
    /// Pre-flight (issue 19, preflight.hpp): the run is refused (ConfigError, nothing written) when
    /// its peak disk use exceeds min(max_output, 0.9 × the free space), unless allow_large; and
    /// when one sample cannot fit in max_memory bytes per rank, which otherwise sizes the row
    /// buffers and the post-pass blocks. 0: no --max-output; max_memory 0: a quarter of the
    /// machine's memory divided by the ranks on the node.
    std::int64_t max_output = 0;
    bool allow_large = false;
    std::int64_t max_memory = 0;
};

/// What a run did (significant on rank 0; the per-rank vectors are gathered there).
struct RunReport {
    std::string out;
    std::int64_t n_samples = 0;    // rows in the file
    std::int64_t computed = 0;     // rows computed by this run (all ranks)
    std::int64_t resumed = 0;      // rows already done when the run started
    std::int64_t ok = 0, failed = 0;
    double wall_seconds = 0.0;     // this run, start to the file being complete
    double compute_seconds = 0.0;  // sum over ranks of time in samples
    double io_seconds = 0.0;       // sum over ranks of time writing rows
    double comm_seconds = 0.0;     // sum over ranks of time waiting for chunks + reductions
    double postpass_seconds = 0.0; // the post-pass and the final serial phase
    double rss_rows_mb = 0.0;      // max over ranks of the peak RSS at the end of the row phase
    double rss_final_mb = 0.0;     // max over ranks of the peak RSS after the post-pass
    std::vector<std::int64_t> rank_samples, rank_chunks;
    /// outputs.events: bytes of staging records written by this run (all ranks), events stored in
    /// /events and dropped by the cap (whole file), seconds to assemble /events (rank 0).
    std::int64_t events_staged_bytes = 0, events_stored = 0, events_dropped = 0;
    double events_seconds = 0.0;
    int exit_code = 0;             // 0, or 3 when some samples failed
};

/// Run the ensemble. With the environment variable TRIBOMC_DEBUG_TIMING set, every rank prints its
/// samples, chunks, compute, write and wait seconds to stderr (TRIBOMC_TEST_SLOW_RANK0=SECONDS makes
/// rank 0's first sample sleep, a test hook for the scheduler). Collective over `comm`. Throws ConfigError (the same on every rank) for bad
/// input: the scene, --set, an existing output without --resume/--force, a --resume of a file
/// made from another scene. Needs MPI initialised with MPI_THREAD_MULTIPLE when comm has > 1 rank.
RunReport run_ensemble(MPI_Comm comm, const RunOptions& options);

/// The default output path for a scene path: its stem + ".h5" ("ensembles/default.toml" → "default.h5").
std::string default_output_path(const std::string& scene_path);

}  // namespace tribomc::ensemble
