// Pre-flight: the disk, memory and time a run will take, known before it starts (issue 19;
// docs/preflight.md gives every formula and constant, and how they were measured).
//
// Sizes: every dataset phase 1 creates (row_datasets, result_file.hpp: the same list that creates
// the file) and every dataset the final phase adds (finish_datasets below: /samples/reason's text,
// /events, /summary, /sensitivity, ...), each costed as its data plus HDF5's per-object overhead.
// What only the samples can tell — the events a sample logs, the orbit classes that occur, which
// statistics are defined, what a sample costs — comes from a pilot of a few samples (run_pilot).
// Peak disk use is the file, plus the copy the final phase works on (with the space it reserves),
// plus the event staging files. Memory per rank is the baseline, one sample's solve and row
// buffer, or the post-pass, whichever is larger.
//
// Used by `tribomc check` (the pre-flight block) and by `tribomc run` (the refusal before anything
// is written, and the memory bound that sizes the row buffers and the post-pass blocks).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"

namespace tribomc::ensemble {

/// What a pilot of a few design rows measured, evaluated exactly as the run evaluates them.
struct Pilot {
    std::int64_t samples = 0;                 // rows evaluated
    std::vector<double> seconds;              // CPU seconds of each (the thread's: busy machines do not inflate it)
    double wall_seconds = 0;                  // the whole pilot
    std::int64_t failed = 0;
    double reason_bytes = 0;                  // mean length of a failed row's reason
    std::vector<std::int64_t> class_counts;   // ok rows per orbit class
    std::vector<std::vector<double>> values;  // per scalar column (layout order): the ok rows' values
    std::vector<std::int64_t> events;         // events logged per sample (outputs.events on)
    /// Impacts in the classify window per sample, at most kBifurcationMaxImpacts (the settled
    /// impact speeds a bifurcation diagram keeps; outputs.events on).
    std::vector<std::int64_t> settled_impacts;
};

struct PilotOptions {
    std::int64_t samples = 20;  // at most this many rows, spread evenly over the design
    double max_seconds = 2.0;   // no new sample once this much time has passed (<= 0: no limit)
};

/// Run a pilot of the scene (serial, no MPI, nothing written). At least one sample runs.
/// Defined in run.cpp, beside the evaluator the run itself uses.
Pilot run_pilot(const io::Scene& scene, const PilotOptions& o);

/// The layout `tribomc run` creates for the scene (defined in run.cpp).
Layout scene_layout(const io::Scene& scene, std::int64_t events_cap);

/// A dataset written by its own writer rather than from row_datasets, for the estimate.
/// `heap_bytes`: what its strings add to the file's global heap; `new_dataset` false: only heap
/// bytes of a dataset phase 1 created; `phase1`: written while the file is created (/design).
struct FinishDataset {
    DatasetSpec spec;
    std::int64_t heap_bytes = 0;
    bool new_dataset = true;
    bool phase1 = false;
};

/// The datasets the other writers add, mirroring what they write: /design at creation
/// (design_h5.cpp), then the final phase (run.cpp finish_file, postpass.cpp, sensitivity_pass.cpp,
/// events.cpp, physical_h5.cpp); tests/ensemble/check_preflight.py checks that every dataset of
/// real files is listed by row_datasets or here. Without a pilot every class counts as present and
/// varying and every statistic as defined (an upper estimate). `events_at_cap`: every sample
/// stores events_cap events (the largest /events can be).
std::vector<FinishDataset> finish_datasets(const io::Scene& scene, const Layout& L, const Pilot* pilot,
                                           bool events_at_cap);

/// Bytes one dataset takes in the file: data, object header, chunk index, strings' heap text.
std::int64_t stored_bytes(const DatasetSpec& d);

/// Bytes the final phase reserves past the end of its copy before writing (run.cpp
/// reserve_for_finish), generously: the reasons' text, twice the staged events, every entry with
/// a 4 KiB header, and slack for B-trees and heaps. One formula for the run and the estimate.
std::int64_t finish_reserve_bytes(const Layout& L, std::int64_t staged_bytes, std::int64_t entries,
                                  std::int64_t entry_data_bytes);

/// Memory per rank, bytes (docs/preflight.md §3).
struct MemoryEstimate {
    std::int64_t baseline = 0;     // the program, MPI, the scene and its design
    std::int64_t sample = 0;       // one solve: the solver's own series and event log, the grids
    std::int64_t row_buffer = 0;   // buffer_rows rows waiting to be written
    std::int64_t postpass = 0;     // the post-pass and the final phase (the larger, on rank 0)
    std::int64_t total = 0;        // baseline + max(sample + row_buffer, postpass)
    std::int64_t buffer_rows = 1;  // rows buffered per write
    std::int64_t postpass_block_bytes = 0;  // series block the post-pass reads at once
    std::int64_t limit = 0;        // --max-memory (or its default)
    std::int64_t minimum = 0;      // total with one buffered row and the smallest post-pass block
};

/// The machine's memory (the smaller of physical memory and a cgroup limit) / 4 / ranks_on_node.
std::int64_t default_max_memory(int ranks_on_node);

/// The row buffer and post-pass block that keep a rank within `limit` (0: no limit), and the
/// peak they give. Throws ConfigError (with the numbers and the keys that drive them) when even
/// one buffered row and the smallest post-pass block do not fit.
MemoryEstimate plan_memory(const io::Scene& scene, const Layout& L, const Pilot* pilot, std::int64_t limit,
                           std::int64_t max_chunk);

struct PreflightOptions {
    std::string out;                 // the result file (its folder's filesystem is asked for space)
    int ranks = 1;                   // memory per rank and time on this many ranks
    int ranks_on_node = 1;           // for the default --max-memory
    std::int64_t max_memory = 0;     // per rank; 0: default_max_memory(ranks_on_node)
    std::int64_t max_output = 0;     // --max-output; 0: none
    std::int64_t max_chunk = 65536;  // --max-chunk
    bool time = false;               // estimate the wall time from the pilot
};

/// One dataset of the estimate (check --datasets): where, its part, its shape, its bytes.
struct DatasetSize {
    std::string path;
    Part part = Part::Rows;
    std::vector<hsize_t> dims;
    std::int64_t bytes = 0;
    bool final_phase = false;  // written by the final phase (else created in phase 1)
};

struct Preflight {
    std::array<std::int64_t, kPartCount> parts{};  // the expected final file, by part
    std::int64_t file_bytes = 0;       // expected final size
    std::int64_t file_bytes_max = 0;   // ... with every sample's events at the cap
    std::int64_t created_bytes = 0;    // the file as phase 1 creates it (rows written in place)
    std::int64_t staging_bytes = 0;    // event staging files (OUT.events)
    std::int64_t reserve_bytes = 0;    // reserved by the final phase past its copy
    std::int64_t peak_disk_bytes = 0;  // file + the final phase's copy and reserve + staging
    std::int64_t peak_disk_bytes_max = 0;
    std::int64_t free_bytes = -1;      // free space on the output's filesystem (-1: unknown)
    std::string free_path;             // the folder asked
    std::int64_t max_output = 0;       // --max-output (0: none)
    std::int64_t allowed_bytes = 0;    // min(--max-output, 0.9 × free)
    MemoryEstimate memory;
    std::string memory_error;          // plan_memory's message when even the minimum does not fit
    std::int64_t n = 0, pilot_samples = 0;
    double pilot_seconds = NAN;        // the pilot's wall time
    bool events = false;
    double events_per_sample = NAN;    // pilot mean (stored, i.e. at most the cap)
    std::int64_t events_cap = 0;
    int ranks = 1;
    double seconds = NAN;              // estimated wall time on `ranks` ranks (with time)
    double seconds_lo = NAN, seconds_hi = NAN;  // from the pilot mean's 95 % interval
    double sample_seconds = NAN;       // pilot mean per sample
    double seconds_compute = NAN, seconds_io = NAN, seconds_postpass = NAN;  // the parts of `seconds`
    std::string driver;                // "KEY = VALUE" of the key that drives the size most
    std::vector<DatasetSize> datasets; // every dataset of the expected file
};

/// The whole estimate. `pilot` may be null (sizes then take the upper estimates above).
Preflight preflight(const io::Scene& scene, const Layout& L, const Pilot* pilot, const PreflightOptions& o);

/// The wall time on p.ranks ranks (docs/preflight.md §4): start-up, the samples at the pilot's
/// mean cost, the file's writes and reads at an assumed disk speed, and the post-pass's sorts and
/// bootstrap timed on this machine. Fills p.seconds and its parts (preflight_time.cpp).
void estimate_time(const io::Scene& scene, const Layout& L, const Pilot& pilot, Preflight& p);

/// Throws ConfigError (exit 2) when peak_disk_bytes exceeds min(--max-output, 0.9 × free space);
/// the message names the keys that drive the size and the numbers. `on_disk`: bytes the result
/// file and its staging already take (a --resume needs only the rest to be free).
void check_disk(const Preflight& p, std::int64_t on_disk);

/// Free bytes (for an unprivileged user) on the filesystem of `path`'s folder; -1 when unknown.
std::int64_t free_space(const std::string& path);

/// "20.0 TB", "66 GB", "5.7 MB", "512 B" (powers of 1000).
std::string format_bytes(double bytes);
/// A size given on the command line: bytes, or a number with a suffix k, M, G, T, P (powers of
/// 1000, optional B) or KiB, MiB, GiB, TiB (powers of 1024). Throws ConfigError naming `option`.
std::int64_t parse_size(const std::string& text, const std::string& option);

/// The pre-flight block as `#` comment lines (check's text output stays valid TOML).
std::string preflight_text(const Preflight& p);
/// Every dataset of the estimate, one line each: part, path, shape, bytes (check --datasets).
std::string datasets_text(const Preflight& p);
/// The block as the members of a JSON object (the caller opens and closes it).
void write_preflight_json(io::JsonWriter& w, const Preflight& p);

}  // namespace tribomc::ensemble
