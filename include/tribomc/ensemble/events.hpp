// Per-sample event logs in the result file (DESIGN.md "/events/* (ragged, where outputs.events is
// on)"; docs/result-file.md has the layout as written).
//
// Why staging files: the number of events of a sample is known only after it ran, rows are handed
// out dynamically, parallel HDF5 1.10 cannot allocate space while ranks write independently (every
// dataset must exist before the row phase), and it refuses variable-length data through MPI-IO.
// So during the row phase each rank appends its samples' logs to a private binary file
//     OUT.events/run<k>.rank<r>.tev      (k: the k-th run on this file, r: the rank)
// with write(2), *before* the rows' status reaches the result file: a row whose status is ≥ 0 has
// its events in some staging file, which survives a SIGKILL (the data is in the kernel). In the
// final serial phase rank 0 copies them, in sample order, into flat datasets of the result file:
//     /events/offsets (N+1, int64)   sample i's events are rows offsets[i] .. offsets[i+1]−1
//     /events/tau, /events/v_before, /events/v_after (E, float64; NaN where not applicable)
//     /events/kind (E, HDF5 enum event_kind: impact, stick_begin, …), /events/stop (E, int8)
//     /events/dropped (N, int64)     events beyond the per-sample cap, not stored
// and removes OUT.events once the file is complete.
//
// Record format of a staging file (host byte order; the file is private to one machine's run):
//     header  u32 magic 'TEV1', u32 0, i64 sample, i64 stored, i64 dropped          (32 bytes)
//     payload f64 tau[stored], f64 v_before[stored], f64 v_after[stored],
//             i8 kind[stored], i8 stop[stored]                                     (26·stored)
//     trailer u32 CRC-32 (zlib) of header and payload, u32 0                        (8 bytes)
// A reader stops at the first record that is short, has a bad magic or checksum, or names a
// sample outside [0, N): under SIGKILL only the last record of a file can be torn. The same
// sample may appear twice (computed, killed before its status was written, computed again on
// resume); its records are identical because a sample is a pure function of (scene, seed, i),
// and the last one read is used.
//
// Resume: rows with status ≥ 0 but no valid staged record (a torn tail, a lost staging file)
// are reset to status −1 before the row phase and computed again (missing_event_rows).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

#include "tribomc/io/h5.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::ensemble {

/// Default per-sample cap on stored events (`tribomc run --events-cap`): the first cap events of
/// each sample are stored, the rest only counted in /events/dropped. 1000 events are 26 kB.
constexpr std::int64_t kDefaultEventsCap = 1000;

/// The staging directory of a result file: OUT + ".events".
std::string events_staging_dir(const std::string& out);

/// The HDF5 enum of event kinds (values 0..6 as solver::EventKind, names as solver::to_string).
io::Handle event_kind_enum_type();

/// One rank's append-only staging file for one run. Not thread-safe; one per rank.
class EventStager {
public:
    /// Creates `dir`/run<run_id>.rank<rank>.tev (the directory must exist; the file must not).
    EventStager(const std::string& dir, int run_id, int rank, std::int64_t cap);
    ~EventStager();
    EventStager(const EventStager&) = delete;
    EventStager& operator=(const EventStager&) = delete;
    /// Buffer sample `sample`'s log (the first cap events; the rest counted as dropped). Flushes
    /// by itself when the buffer passes a few MB (earlier is always safe).
    void add(std::int64_t sample, const std::vector<solver::Event>& events);
    /// Hand every buffered record to the kernel (write(2)); call before the rows' status is written.
    void flush();
    const std::string& path() const { return path_; }
    std::int64_t bytes_written() const { return bytes_; }
    double write_seconds() const { return seconds_; }

private:
    std::string path_;
    int fd_ = -1;
    std::int64_t cap_;
    std::vector<unsigned char> buf_;
    std::int64_t bytes_ = 0;
    double seconds_ = 0.0;
};

/// Where sample i's valid staged record is (file < 0: none).
struct StagedRecord {
    std::int32_t file = -1;    // index into StagedIndex::files
    std::int32_t stored = 0;   // events in the record
    std::int64_t offset = 0;   // byte offset of the record's header in its file
};

/// Every valid record of a staging directory, by sample (last one wins). Memory: 16 bytes × N.
struct StagedIndex {
    std::vector<std::string> files;       // sorted by run, then rank
    std::vector<StagedRecord> by_sample;  // N entries
    std::int64_t records = 0;             // valid records read (duplicates included)
    std::int64_t torn_bytes = 0;          // bytes after the last valid record of each file, summed
    bool has(std::int64_t i) const { return by_sample[static_cast<std::size_t>(i)].file >= 0; }
};

/// Scan `dir` (a missing directory gives an empty index). Throws std::runtime_error on I/O errors.
StagedIndex scan_staging(const std::string& dir, std::int64_t n_samples);

/// The run id for a new run on `dir`: 1 + the largest run<k> present (1 when none).
int next_run_id(const std::string& dir);

/// Rows i with status[i] ≥ 0 but no staged record (status is one block of rows from row0).
std::vector<std::int64_t> missing_event_rows(const StagedIndex& idx, const std::int8_t* status,
                                             std::int64_t row0, std::int64_t n);

/// Totals of an assembly.
struct EventsWritten {
    std::int64_t events = 0, dropped = 0;
};

/// Rank 0, serial, file open for writing: replace /events/* by the flat arrays assembled from the
/// staging index (every sample must have a record; throws std::runtime_error naming the first
/// sample without one). Writes the /events attributes cap, n_events, n_dropped. Keeps every
/// staging file open (raising the descriptor soft limit if needed) unless there are more than
/// `max_open` (0: the process limit), then opens a file per record.
EventsWritten assemble_events(hid_t file, const StagedIndex& idx, std::int64_t cap, std::size_t max_open = 0);

/// One sample's stored events read back from /events (for tests and replay checks).
struct StoredEvents {
    std::vector<solver::Event> events;
    std::int64_t dropped = 0;
};
StoredEvents read_sample_events(hid_t file, std::int64_t sample);

}  // namespace tribomc::ensemble
