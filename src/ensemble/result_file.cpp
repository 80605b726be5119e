#include "tribomc/ensemble/result_file.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

#include "tribomc/ensemble/dataset_docs.hpp"
#include "tribomc/ensemble/design_h5.hpp"
#include "tribomc/solver/result.hpp"
#include "tribomc/version.hpp"

namespace tribomc::ensemble {

using io::check;
using io::Handle;
using K = io::Handle::Kind;

io::Handle orbit_enum_type() {
    Handle t(H5Tenum_create(H5T_NATIVE_INT8), K::Datatype, "H5Tenum_create");
    for (int i = 0; i < solver::kOrbitClassCount; ++i) {
        const auto v = static_cast<std::int8_t>(i);
        check(H5Tenum_insert(t, solver::to_string(static_cast<solver::OrbitClass>(i)), &v), "H5Tenum_insert");
    }
    return t;
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Rows per HDF5 chunk of the N × T series datasets (a few rows: a row write touches one chunk).
constexpr hsize_t kSeriesChunkRows = 16;

// Creates one dataset of the list (its fill value, or its content written at creation).
void create(hid_t f, const DatasetSpec& d) {
    using T = DatasetSpec::Type;
    if (d.strings) return io::write_strings(f, d.path, *d.strings);
    if (d.values) return io::write_vector(f, d.path, *d.values);
    const auto i8 = static_cast<std::int8_t>(d.fill);
    const std::vector<char> empty(std::max<std::size_t>(d.string_length, 1), '\0');
    switch (d.type) {
        case T::F64: io::create_dataset(f, d.path, H5T_IEEE_F64LE, d.dims, &kNaN, d.chunk); return;
        case T::I8: io::create_dataset(f, d.path, H5T_STD_I8LE, d.dims, &i8, d.chunk); return;
        case T::I32: {
            const auto i32 = static_cast<std::int32_t>(d.fill);
            io::create_dataset(f, d.path, H5T_STD_I32LE, d.dims, &i32, d.chunk);
            return;
        }
        case T::I64: io::create_dataset(f, d.path, H5T_STD_I64LE, d.dims, &d.fill, d.chunk); return;
        case T::OrbitEnum: io::create_dataset(f, d.path, orbit_enum_type(), d.dims, &i8, d.chunk); return;
        case T::VlenString: io::create_dataset(f, d.path, io::vlen_string_type(), d.dims, nullptr, d.chunk); return;
        case T::FixedString:
            io::create_dataset(f, d.path, io::fixed_string_type(d.string_length), d.dims, empty.data(), d.chunk);
            return;
    }
}
}  // namespace

const char* to_string(Part p) {
    switch (p) {
        case Part::Rows: return "rows";
        case Part::Series: return "series";
        case Part::Events: return "events";
        case Part::Summary: return "summary";
        case Part::Sensitivity: return "sensitivity";
    }
    return "?";
}

std::size_t element_bytes(const DatasetSpec& d) {
    using T = DatasetSpec::Type;
    switch (d.type) {
        case T::F64: case T::I64: return 8;
        case T::I8: case T::OrbitEnum: return 1;
        case T::I32: return 4;
        case T::VlenString: return 16;  // length (4) + global heap id (12)
        case T::FixedString: return d.string_length;
    }
    return 0;
}

std::vector<DatasetSpec> row_datasets(const Layout& L) {
    using T = DatasetSpec::Type;
    const auto N = static_cast<hsize_t>(L.n);
    const auto d = static_cast<hsize_t>(L.inputs.size());
    std::vector<DatasetSpec> v;
    v.push_back({"inputs/names", T::VlenString, {d}, Part::Rows, {}, 0, nullptr, &L.inputs});
    // The column order (HDF5 lists names sorted).
    v.push_back({"run/scalars", T::VlenString, {L.scalars.size()}, Part::Rows, {}, 0, nullptr, &L.scalars});
    v.push_back({"run/series", T::VlenString, {L.series.size()}, Part::Rows, {}, 0, nullptr, &L.series});
    v.push_back({"inputs/values", T::F64, {N, d}, Part::Rows});
    v.push_back({"samples/status", T::I8, {N}, Part::Rows, {}, -1});
    v.push_back({"samples/reason", T::VlenString, {N}, Part::Rows});
    // Filled with `failed`: a row's orbit means something only once its status is 0 or 1.
    v.push_back({"samples/orbit", T::OrbitEnum, {N}, Part::Rows, {}, static_cast<std::int64_t>(solver::OrbitClass::failed)});
    for (const auto& c : L.scalars) v.push_back({"samples/" + c, T::F64, {N}, Part::Rows});
    if (L.timeline > 0) {  // the motion datasets (docs/classes.md §6)
        v.push_back({"samples/settled", T::I8, {N}, Part::Rows});
        DatasetSpec pattern{"samples/pattern", T::FixedString, {N}, Part::Rows};
        pattern.string_length = kPatternLength;
        v.push_back(pattern);
        v.push_back({"samples/orbit_timeline", T::OrbitEnum, {N, static_cast<hsize_t>(L.timeline)}, Part::Rows, {},
                     static_cast<std::int64_t>(solver::OrbitClass::failed)});
    }
    v.push_back({"timing/sample_seconds", T::F64, {N}, Part::Rows});
    DatasetSpec reason{"run/reason_text", T::FixedString, {N}, Part::Rows};
    reason.string_length = kReasonLength;
    v.push_back(reason);
    if (!L.series.empty()) {
        const auto Tn = static_cast<hsize_t>(L.series_tau.size());
        v.push_back({"series/tau", T::F64, {Tn}, Part::Series, {}, 0, &L.series_tau});
        for (const auto& name : L.series)
            v.push_back({"series/" + name, T::F64, {N, Tn}, Part::Series,
                         {std::min<hsize_t>(kSeriesChunkRows, std::max<hsize_t>(N, 1)), Tn}});
    }
    return v;
}

void create_result_file(const std::string& path, const Layout& L, const FileMeta& meta) {
    const std::string tmp = path + ".tmp";
    // A failure while creating (a full disk, a file-size limit) leaves nothing behind: the half-made
    // OUT.tmp is removed (its handles are closed first, by the lambda's unwinding).
    auto build = [&] {
        Handle f = io::create_file(tmp);
        io::write_attr(f, "tribomc_version", std::string(kVersion));
        io::write_attr(f, "git_commit", std::string(kGitCommit));
        io::write_attr(f, "build_flags", std::string(kBuildFlags));
        io::write_attr(f, "scene", meta.scene);
        io::write_attr(f, "seed", meta.seed);
        io::write_attr(f, "design", meta.design);
        io::write_attr(f, "n_samples", L.n);
        io::write_attr(f, "n_ranks", meta.n_ranks);
        io::write_attr(f, "complete", std::int64_t{0});
        io::write_attr(f, "wall_seconds", 0.0);
        if (L.events) {
            // Only the group and its cap while running: the flat arrays are sized and written in
            // the final phase from the staging files (events.hpp).
            Handle g = io::create_group(f, "events");
            io::write_attr(g, "cap", L.events_cap);
        }
        // The scene (and the event cap) on disk before the possibly long allocation of the row
        // datasets: a run killed from here on leaves OUT.tmp with them, which --resume reads.
        check(H5Fflush(f, H5F_SCOPE_GLOBAL), "H5Fflush");
        for (const DatasetSpec& d : row_datasets(L)) create(f, d);
        // Test hook (TRIBOMC_TEST_PAUSE_CREATE=SECONDS): pause with every row dataset allocated but
        // not flushed, so that a test can kill the run while it creates the file
        // (tests/ensemble/resume_from_file.sh).
        if (const char* pause = std::getenv("TRIBOMC_TEST_PAUSE_CREATE"))
            std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(pause)));
        if (meta.design_rows) write_design_h5(f, *meta.design_rows);
        describe_datasets(f);
        check(H5Fflush(f, H5F_SCOPE_GLOBAL), "H5Fflush");
    };
    try {
        build();
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw io::H5Error("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
}

Layout read_layout(hid_t f) {
    Layout L;
    L.n = io::read_attr_int(f, "n_samples");
    L.inputs = io::read_strings(f, "inputs/names");
    // Scalars: every /samples member except the fixed ones, in the order the run defines
    // (stored order is alphabetical, so the run's order is kept in /run/scalars).
    L.scalars = io::read_strings(f, "run/scalars");
    if (io::exists(f, "series/tau")) {
        L.series_tau = io::read_doubles(f, "series/tau");
        L.series = io::read_strings(f, "run/series");
    }
    if (io::exists(f, "samples/orbit_timeline")) {
        Handle t = io::open_dataset(f, "samples/orbit_timeline");
        L.timeline = static_cast<std::int64_t>(io::dims(t).at(1));
    }
    if (io::exists(f, "events")) {
        Handle g = io::open_group(f, "events");
        if (io::has_attr(g, "cap")) {
            L.events = true;
            L.events_cap = io::read_attr_int(g, "cap");
        }
    }
    return L;
}

void RowBlock::reset(const Layout& L, std::int64_t b, std::int64_t cap) {
    begin = b;
    count = 0;
    const auto c = static_cast<std::size_t>(cap);
    inputs.assign(c * static_cast<std::size_t>(L.d()), kNaN);
    scalars.assign(L.scalars.size(), std::vector<double>(c, kNaN));
    status.assign(c, -1);
    orbit.assign(c, static_cast<std::int8_t>(solver::OrbitClass::failed));
    const auto K = static_cast<std::size_t>(L.timeline);
    settled.assign(K > 0 ? c : 0, 0);
    pattern.assign(K > 0 ? c * kPatternLength : 0, '\0');
    timeline.assign(c * K, static_cast<std::int8_t>(solver::OrbitClass::failed));
    reason.assign(c * kReasonLength, '\0');
    seconds.assign(c, kNaN);
    series.assign(L.series.size(), std::vector<double>(c * static_cast<std::size_t>(L.T()), kNaN));
}

void RowBlock::set_reason(std::int64_t j, const std::string& r) {
    std::size_t n = std::min(r.size(), kReasonLength - 1);
    // Do not cut a UTF-8 sequence (reasons may contain τ): back up over continuation bytes.
    if (n < r.size())
        while (n > 0 && (static_cast<unsigned char>(r[n]) & 0xC0) == 0x80) --n;
    char* dst = reason.data() + static_cast<std::size_t>(j) * kReasonLength;
    std::memset(dst, 0, kReasonLength);
    std::memcpy(dst, r.data(), n);
}

void RowBlock::set_pattern(std::int64_t j, const std::string& p) {
    char* dst = pattern.data() + static_cast<std::size_t>(j) * kPatternLength;
    std::memset(dst, 0, kPatternLength);
    std::memcpy(dst, p.data(), std::min(p.size(), kPatternLength));  // ASCII symbols: any cut is clean
}

ParallelFile::ParallelFile(MPI_Comm comm, const std::string& path) {
    io::silence_errors();
    fapl_ = Handle(H5Pcreate(H5P_FILE_ACCESS), K::Plist, "H5Pcreate");
    check(H5Pset_fapl_mpio(fapl_, comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
    file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl_), K::File, "opening " + path + " with MPI-IO");
    dxpl_ = Handle(H5Pcreate(H5P_DATASET_XFER), K::Plist, "H5Pcreate");
    check(H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_INDEPENDENT), "H5Pset_dxpl_mpio");
    layout_ = read_layout(file_);
    inputs_ = io::open_dataset(file_, "inputs/values");
    status_ = io::open_dataset(file_, "samples/status");
    orbit_ = io::open_dataset(file_, "samples/orbit");
    reason_ = io::open_dataset(file_, "run/reason_text");
    seconds_ = io::open_dataset(file_, "timing/sample_seconds");
    for (const auto& c : layout_.scalars) scalars_.push_back(io::open_dataset(file_, "samples/" + c));
    for (const auto& s : layout_.series) series_.push_back(io::open_dataset(file_, "series/" + s));
    if (layout_.timeline > 0) {
        settled_ = io::open_dataset(file_, "samples/settled");
        pattern_ = io::open_dataset(file_, "samples/pattern");
        timeline_ = io::open_dataset(file_, "samples/orbit_timeline");
    }
    reason_type_ = io::fixed_string_type(kReasonLength);
    orbit_type_ = orbit_enum_type();
    pattern_type_ = io::fixed_string_type(kPatternLength);
}

ParallelFile::~ParallelFile() {
    try {
        close();
    } catch (...) {
    }
}

void ParallelFile::sync() { io::check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "H5Fflush"); }

void ParallelFile::close() {
    if (!file_.valid()) return;
    for (auto& h : scalars_) h.close();
    for (auto& h : series_) h.close();
    inputs_.close();
    status_.close();
    orbit_.close();
    settled_.close();
    pattern_.close();
    timeline_.close();
    reason_.close();
    seconds_.close();
    file_.close();
}

void ParallelFile::write(const RowBlock& b) {
    if (b.count == 0) return;
    const double t0 = MPI_Wtime();
    io::write_rows(inputs_, H5T_NATIVE_DOUBLE, b.begin, b.count, b.inputs.data(), dxpl_);
    for (std::size_t c = 0; c < scalars_.size(); ++c)
        io::write_rows(scalars_[c], H5T_NATIVE_DOUBLE, b.begin, b.count, b.scalars[c].data(), dxpl_);
    for (std::size_t s = 0; s < series_.size(); ++s)
        io::write_rows(series_[s], H5T_NATIVE_DOUBLE, b.begin, b.count, b.series[s].data(), dxpl_);
    io::write_rows(orbit_, orbit_type_, b.begin, b.count, b.orbit.data(), dxpl_);
    if (layout_.timeline > 0) {
        io::write_rows(settled_, H5T_NATIVE_INT8, b.begin, b.count, b.settled.data(), dxpl_);
        io::write_rows(pattern_, pattern_type_, b.begin, b.count, b.pattern.data(), dxpl_);
        io::write_rows(timeline_, orbit_type_, b.begin, b.count, b.timeline.data(), dxpl_);
    }
    io::write_rows(reason_, reason_type_, b.begin, b.count, b.reason.data(), dxpl_);
    io::write_rows(seconds_, H5T_NATIVE_DOUBLE, b.begin, b.count, b.seconds.data(), dxpl_);
    // Last: a row counts as done only once everything else of it is on disk.
    io::write_rows(status_, H5T_NATIVE_INT8, b.begin, b.count, b.status.data(), dxpl_);
    write_seconds_ += MPI_Wtime() - t0;
}

void ParallelFile::read_status(std::int64_t row0, std::int64_t n, std::int8_t* out) const {
    io::read_rows(status_, H5T_NATIVE_INT8, row0, n, out, dxpl_);
}

void ParallelFile::read_orbit(std::int64_t row0, std::int64_t n, std::int8_t* out) const {
    io::read_rows(orbit_, orbit_type_, row0, n, out, dxpl_);
}

void ParallelFile::read_scalar(int column, std::int64_t row0, std::int64_t n, double* out) const {
    io::read_rows(scalars_[static_cast<std::size_t>(column)], H5T_NATIVE_DOUBLE, row0, n, out, dxpl_);
}

FileInfo read_file_info(hid_t f) {
    FileInfo i;
    i.meta.scene = io::read_attr_string(f, "scene");
    i.meta.seed = io::read_attr_int(f, "seed");
    i.meta.design = io::read_attr_string(f, "design");
    i.meta.n_ranks = io::read_attr_int(f, "n_ranks");
    i.n_samples = io::read_attr_int(f, "n_samples");
    i.complete = io::read_attr_int(f, "complete") != 0;
    i.wall_seconds = io::read_attr_double(f, "wall_seconds");
    i.tribomc_version = io::read_attr_string(f, "tribomc_version");
    i.git_commit = io::read_attr_string(f, "git_commit");
    i.build_flags = io::read_attr_string(f, "build_flags");
    return i;
}

}  // namespace tribomc::ensemble
