// The ensemble result file (DESIGN.md "The result file": names are the contract).
//
// How it is written safely (DESIGN.md "Writing it safely"), in three phases:
//  1. create (rank 0 alone, serial sec2 driver, to OUT.tmp then renamed): every dataset of the
//     contract allocated early with its fill value (status −1, NaN scalars), all root attributes,
//     /inputs/names. A kill here leaves no OUT at all.
//  2. rows (every rank, MPI-IO driver): rows are buffered per chunk and written with INDEPENDENT
//     MPI-IO at their sample indices (ranks do different numbers of writes, so collective calls
//     would hang). Data first, status last. Only raw data changes (space was allocated in phase 1),
//     so no metadata is dirty and a SIGKILL leaves a readable file whose finished rows are intact.
//     Each chunk's rows reach the operating system with pwrite when the chunk ends (this survives a
//     killed process; H5Fflush/MPI_File_sync are collective and so cannot be called per chunk).
//  3. finish (rank 0 alone, serial, after every rank closed the parallel file), on a copy
//     OUT.finishing renamed over OUT at the end (run.cpp): /samples/reason as variable-length
//     strings, /events (from the ranks' staging files, events.hpp), /summary, root attributes
//     complete, n_ranks, wall_seconds.
//
// Why reasons go through a staging dataset: HDF5 1.10 refuses to write variable-length data through
// an MPI-IO file driver ("Parallel IO does not support writing VL datatypes yet"), collective or not.
// During phase 2 each reason is stored in /run/reason_text (N fixed-length strings of
// kReasonLength bytes, NUL-padded; longer reasons are cut at a UTF-8 boundary), and phase 3 copies
// them into the contract's vlen /samples/reason. A killed file therefore has its finished rows'
// reasons in /run/reason_text, and a resumed run rebuilds /samples/reason from it.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tribomc/io/h5.hpp"

namespace tribomc::uq {
class Design;
}

namespace tribomc::ensemble {

constexpr std::size_t kReasonLength = 96;
/// Bytes of /samples/pattern (a cycle has at most 32 symbols, docs/classes.md §2; NUL-padded).
constexpr std::size_t kPatternLength = 32;

/// The shape of a result file: what its datasets hold.
struct Layout {
    std::int64_t n = 0;                  // samples N
    std::vector<std::string> inputs;     // d input names (/inputs/names)
    std::vector<std::string> scalars;    // /samples/<scalar> columns, in order
    std::vector<double> series_tau;      // /series/tau (empty: no series)
    std::vector<std::string> series;     // /series/<name>, N × T
    /// outputs.events: per-sample event logs, staged during the run and assembled into /events
    /// at the end (events.hpp); events_cap is the per-sample cap on stored events.
    bool events = false;
    std::int64_t events_cap = 0;
    /// Bush models: the motion datasets /samples/settled, /samples/pattern and
    /// /samples/orbit_timeline (N × timeline windows); 0 for test models and for files written
    /// before the motion types (docs/classes.md).
    std::int64_t timeline = 0;
    std::int64_t d() const { return static_cast<std::int64_t>(inputs.size()); }
    std::int64_t T() const { return static_cast<std::int64_t>(series_tau.size()); }
};

/// The parts of a result file, as the pre-flight estimate splits its size (docs/preflight.md):
/// per-sample rows (/inputs, /samples, /timing, /run), series (/series), event logs (/events),
/// statistics (/summary, /convergence) and the analysis (/sensitivity, /regime, /bifurcation).
enum class Part { Rows, Series, Events, Summary, Sensitivity };
constexpr int kPartCount = 5;
const char* to_string(Part p);

/// One dataset of the result file: its path, element type, shape and part. Phase 1 creates the
/// file from this list (row_datasets) and the pre-flight estimate (preflight.hpp) sums the same
/// list, so a dataset added here is created and counted alike. Float64 datasets are filled with
/// NaN, integer ones with `fill`, strings are empty; `values` / `strings` (when set) are written
/// at creation instead (they point into the Layout, which outlives the list).
struct DatasetSpec {
    enum class Type { F64, I8, I32, I64, OrbitEnum, VlenString, FixedString };  // FixedString: string_length bytes
    std::string path;
    Type type = Type::F64;
    std::vector<hsize_t> dims;
    Part part = Part::Rows;
    std::vector<hsize_t> chunk{};                       // empty: contiguous
    std::int64_t fill = 0;                              // integer types
    const std::vector<double>* values = nullptr;        // F64 written at creation (e.g. /series/tau)
    const std::vector<std::string>* strings = nullptr;  // VlenString written at creation
    std::size_t string_length = 0;                      // FixedString: bytes per element, NUL-padded
};

/// Bytes per element on disk (a variable-length string: its 16-byte reference; the text lives in
/// the file's global heap).
std::size_t element_bytes(const DatasetSpec& d);

/// Every dataset phase 1 creates for `layout`, in creation order.
std::vector<DatasetSpec> row_datasets(const Layout& layout);

/// Root attributes set at creation (complete = 0, wall_seconds = 0).
struct FileMeta {
    std::string scene;   // the scene text as run, with --set applied
    std::int64_t seed = 0;
    std::string design;  // e.g. "mc", "sobol"
    std::int64_t n_ranks = 1;
    /// The run's design: its saltelli or morris row structure goes to /design (design_h5.hpp).
    const uq::Design* design_rows = nullptr;
};

/// Phase 1: create `path` (serial; call on one rank). Writes to path + ".tmp" and renames. The
/// root attributes (the scene among them) reach the disk first, so that `tribomc run FILE.h5
/// --resume` can read the scene from a FILE.h5.tmp that a kill left behind. Every dataset gets
/// its `units` and `description` (dataset_docs.hpp).
void create_result_file(const std::string& path, const Layout& layout, const FileMeta& meta);

/// Read the layout back from an open file.
Layout read_layout(hid_t file);

/// One chunk of rows [begin, begin + count), buffered in memory before it is written.
struct RowBlock {
    std::int64_t begin = 0, count = 0;
    std::vector<double> inputs;                 // count × d
    std::vector<std::vector<double>> scalars;   // per scalar column: count
    std::vector<std::int8_t> status, orbit;     // count
    std::vector<std::int8_t> settled;           // count (layout.timeline > 0)
    std::vector<char> pattern;                  // count × kPatternLength (layout.timeline > 0)
    std::vector<std::int8_t> timeline;          // count × layout.timeline
    std::vector<char> reason;                   // count × kReasonLength
    std::vector<double> seconds;                // count
    std::vector<std::vector<double>> series;    // per series: count × T
    void reset(const Layout& L, std::int64_t begin, std::int64_t capacity);
    /// Store reason text of local row j (truncated to kReasonLength − 1 bytes at a UTF-8 boundary).
    void set_reason(std::int64_t j, const std::string& r);
    /// Store the pattern of local row j (at most kPatternLength bytes, NUL-padded).
    void set_pattern(std::int64_t j, const std::string& p);
};

/// Phase 2: the file opened on every rank with the MPI-IO driver. Construct and destroy
/// collectively (H5Fopen/H5Fclose and the dataset opens are collective in parallel HDF5: every rank
/// opens and closes the same objects at the same points); write() and the reads are independent.
class ParallelFile {
public:
    ParallelFile(MPI_Comm comm, const std::string& path);
    ~ParallelFile();
    const Layout& layout() const { return layout_; }
    /// Write a block: inputs, scalars, orbit (and the motion datasets), reason text, timing,
    /// series, then status.
    void write(const RowBlock& b);
    void read_status(std::int64_t row0, std::int64_t n, std::int8_t* out) const;
    void read_orbit(std::int64_t row0, std::int64_t n, std::int8_t* out) const;
    void read_scalar(int column, std::int64_t row0, std::int64_t n, double* out) const;
    /// Seconds spent inside write() on this rank (the I/O share).
    double write_seconds() const { return write_seconds_; }
    /// Collective: every rank's written rows are in the file for any rank to read (H5Fflush, i.e.
    /// MPI_File_sync; at a point all ranks reach together, such as the end of a target batch).
    void sync();
    /// Collective close (also done by the destructor).
    void close();

private:
    io::Handle file_, fapl_, dxpl_;
    io::Handle inputs_, status_, orbit_, reason_, seconds_;
    io::Handle settled_, pattern_, timeline_;  // layout.timeline > 0
    std::vector<io::Handle> scalars_, series_;
    io::Handle reason_type_, orbit_type_, pattern_type_;
    Layout layout_;
    double write_seconds_ = 0.0;
};

/// The HDF5 enum of orbit classes (MODEL.md names, values 0..14 as solver::OrbitClass).
io::Handle orbit_enum_type();

/// Root attributes of an existing file (for --resume checks and summary).
struct FileInfo {
    FileMeta meta;
    std::int64_t n_samples = 0;
    bool complete = false;
    double wall_seconds = 0.0;
    std::string tribomc_version, git_commit, build_flags;
};
FileInfo read_file_info(hid_t file);

}  // namespace tribomc::ensemble
