#include "tribomc/ensemble/events.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>  // crc32: zlib comes with HDF5 (its deflate filter), so no new dependency

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace tribomc::ensemble {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kMagic = 0x31564554u;  // "TEV1" in little-endian byte order
constexpr std::size_t kHeaderBytes = 32, kTrailerBytes = 8, kBytesPerEvent = 26;
constexpr std::size_t kFlushBytes = 4u << 20;
// Events per write while assembling, samples per block of offsets and dropped counts.
constexpr std::int64_t kEventChunk = 1 << 16;
constexpr std::int64_t kSampleBlock = 1 << 16;

std::string errno_text() { return std::strerror(errno); }

void put(std::vector<unsigned char>& b, const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    b.insert(b.end(), c, c + n);
}

std::uint32_t crc(const unsigned char* p, std::size_t n) {
    uLong c = crc32(0L, Z_NULL, 0);
    // crc32 takes a uInt length: feed large records in pieces.
    while (n > 0) {
        const auto m = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
        c = crc32(c, p, m);
        p += m;
        n -= m;
    }
    return static_cast<std::uint32_t>(c);
}

struct Header {
    std::uint32_t magic = 0, zero = 0;
    std::int64_t sample = 0, stored = 0, dropped = 0;
};
static_assert(sizeof(Header) == kHeaderBytes);

/// Read exactly n bytes at offset (false at end of file or on a short read).
bool pread_all(int fd, void* buf, std::size_t n, std::int64_t off) {
    auto* p = static_cast<unsigned char*>(buf);
    while (n > 0) {
        const ssize_t r = ::pread(fd, p, n, static_cast<off_t>(off));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) throw std::runtime_error("reading an event staging file: " + errno_text());
        if (r == 0) return false;
        p += r;
        n -= static_cast<std::size_t>(r);
        off += r;
    }
    return true;
}

struct Fd {
    int fd = -1;
    explicit Fd(const std::string& path) : fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
        if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + errno_text());
    }
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
    Fd(Fd&& o) noexcept : fd(o.fd) { o.fd = -1; }
    Fd(const Fd&) = delete;
};

/// Read access to every staging file during assembly. Records of consecutive samples sit in
/// different files, so all of them are kept open when the descriptor limit allows (the soft limit
/// is raised to the hard one for runs on thousands of ranks); beyond that a file is opened per
/// record, which is slower but still correct.
class StagingReader {
public:
    StagingReader(const std::vector<std::string>& files, std::size_t max_open) : files_(files) {
        rlimit rl{};
        std::size_t limit = 1024;
        if (::getrlimit(RLIMIT_NOFILE, &rl) == 0) {
            if (rl.rlim_cur < rl.rlim_max && rl.rlim_cur < files.size() + 64) {
                rlimit want = rl;
                want.rlim_cur = std::min<rlim_t>(rl.rlim_max, static_cast<rlim_t>(files.size() + 64));
                if (::setrlimit(RLIMIT_NOFILE, &want) == 0) rl = want;
            }
            limit = rl.rlim_cur == RLIM_INFINITY ? files.size() + 64 : static_cast<std::size_t>(rl.rlim_cur);
        }
        if (max_open > 0) limit = std::min(limit, max_open + 32);
        if (files.size() + 32 <= limit)
            for (const auto& p : files) fds_.emplace_back(p);
    }
    /// Read n bytes at `off` of file `i` (false when the file is shorter).
    bool read(std::size_t i, void* buf, std::size_t n, std::int64_t off) const {
        if (!fds_.empty()) return pread_all(fds_[i].fd, buf, n, off);
        Fd fd(files_[i]);
        return pread_all(fd.fd, buf, n, off);
    }

private:
    const std::vector<std::string>& files_;
    std::vector<Fd> fds_;
};

/// run<k>.rank<r>.tev → (k, r); false for other names.
bool parse_name(const std::string& name, int& run, int& rank) {
    return std::sscanf(name.c_str(), "run%d.rank%d.tev", &run, &rank) == 2 &&
           name == "run" + std::to_string(run) + ".rank" + std::to_string(rank) + ".tev";
}

struct Named {
    int run, rank;
    std::string path;
};
std::vector<Named> staging_files(const std::string& dir) {
    std::vector<Named> v;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return v;
    for (const auto& e : fs::directory_iterator(dir)) {
        int run = 0, rank = 0;
        if (e.is_regular_file() && parse_name(e.path().filename().string(), run, rank))
            v.push_back({run, rank, e.path().string()});
    }
    std::sort(v.begin(), v.end(), [](const Named& a, const Named& b) {
        return a.run != b.run ? a.run < b.run : a.rank < b.rank;
    });
    return v;
}

io::Handle create_events_dataset(hid_t loc, const std::string& path, hid_t type, hsize_t n) {
    // Contiguous and unfiltered: written once, serially, by rank 0. Shuffle + deflate level 1
    // saves 40 % (measured: 787k events, 20.6 MB → 12.3 MB) but made the serial assembly 5× slower
    // (0.30 s → 1.6 s) — at 10^8 events minutes on one rank while the others wait. h5repack can
    // compress a finished file (docs/result-file.md).
    using K = io::Handle::Kind;
    io::Handle sp(H5Screate_simple(1, &n, nullptr), K::Dataspace, "dataspace of " + path);
    io::Handle lcpl(H5Pcreate(H5P_LINK_CREATE), K::Plist, "H5Pcreate");
    io::check(H5Pset_create_intermediate_group(lcpl, 1), "H5Pset_create_intermediate_group");
    return io::Handle(H5Dcreate2(loc, path.c_str(), type, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT), K::Dataset,
                      "creating dataset " + path);
}

}  // namespace

std::string events_staging_dir(const std::string& out) { return out + ".events"; }

io::Handle event_kind_enum_type() {
    io::Handle t(H5Tenum_create(H5T_NATIVE_INT8), io::Handle::Kind::Datatype, "H5Tenum_create");
    for (int i = 0; i <= static_cast<int>(solver::EventKind::Runaway); ++i) {
        const auto v = static_cast<std::int8_t>(i);
        io::check(H5Tenum_insert(t, solver::to_string(static_cast<solver::EventKind>(i)), &v), "H5Tenum_insert");
    }
    return t;
}

// ---- staging ---------------------------------------------------------------------------------

EventStager::EventStager(const std::string& dir, int run_id, int rank, std::int64_t cap)
    : path_((fs::path(dir) / ("run" + std::to_string(run_id) + ".rank" + std::to_string(rank) + ".tev")).string()),
      cap_(cap) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot create " + path_ + ": " + errno_text());
}

EventStager::~EventStager() {
    try {
        flush();
    } catch (...) {
    }
    if (fd_ >= 0) ::close(fd_);
}

void EventStager::add(std::int64_t sample, const std::vector<solver::Event>& ev) {
    const auto total = static_cast<std::int64_t>(ev.size());
    const std::int64_t stored = std::min(total, cap_);
    const std::size_t begin = buf_.size();
    Header h;
    h.magic = kMagic;
    h.sample = sample;
    h.stored = stored;
    h.dropped = total - stored;
    put(buf_, &h, sizeof h);
    const auto n = static_cast<std::size_t>(stored);
    for (std::size_t j = 0; j < n; ++j) put(buf_, &ev[j].tau, 8);
    for (std::size_t j = 0; j < n; ++j) put(buf_, &ev[j].v_before, 8);
    for (std::size_t j = 0; j < n; ++j) put(buf_, &ev[j].v_after, 8);
    for (std::size_t j = 0; j < n; ++j) buf_.push_back(static_cast<unsigned char>(static_cast<std::int8_t>(ev[j].kind)));
    for (std::size_t j = 0; j < n; ++j) buf_.push_back(static_cast<unsigned char>(static_cast<std::int8_t>(ev[j].stop)));
    const std::uint32_t trailer[2] = {crc(buf_.data() + begin, buf_.size() - begin), 0u};
    put(buf_, trailer, sizeof trailer);
    if (buf_.size() >= kFlushBytes) flush();
}

void EventStager::flush() {
    if (buf_.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    const unsigned char* p = buf_.data();
    std::size_t n = buf_.size();
    while (n > 0) {
        const ssize_t w = ::write(fd_, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) throw std::runtime_error("writing " + path_ + ": " + errno_text());
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    bytes_ += static_cast<std::int64_t>(buf_.size());
    buf_.clear();
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int next_run_id(const std::string& dir) {
    int k = 0;
    for (const auto& f : staging_files(dir)) k = std::max(k, f.run);
    return k + 1;
}

StagedIndex scan_staging(const std::string& dir, std::int64_t N) {
    StagedIndex idx;
    idx.by_sample.assign(static_cast<std::size_t>(N), StagedRecord{});
    std::vector<unsigned char> rec;
    for (const auto& f : staging_files(dir)) {
        const auto fi = static_cast<std::int32_t>(idx.files.size());
        idx.files.push_back(f.path);
        Fd fd(f.path);
        struct stat st {};
        if (::fstat(fd.fd, &st) != 0) throw std::runtime_error("cannot stat " + f.path + ": " + errno_text());
        const std::int64_t size = st.st_size;
        std::int64_t off = 0;
        while (off < size) {
            Header h;
            if (size - off < static_cast<std::int64_t>(kHeaderBytes + kTrailerBytes) || !pread_all(fd.fd, &h, sizeof h, off))
                break;
            if (h.magic != kMagic || h.zero != 0 || h.sample < 0 || h.sample >= N || h.stored < 0 || h.dropped < 0 ||
                h.stored > (size - off) / static_cast<std::int64_t>(kBytesPerEvent))
                break;
            const std::size_t len = kHeaderBytes + kBytesPerEvent * static_cast<std::size_t>(h.stored) + kTrailerBytes;
            if (static_cast<std::int64_t>(len) > size - off) break;
            rec.resize(len);
            if (!pread_all(fd.fd, rec.data(), len, off)) break;
            std::uint32_t trailer[2];
            std::memcpy(trailer, rec.data() + len - kTrailerBytes, sizeof trailer);
            if (trailer[0] != crc(rec.data(), len - kTrailerBytes) || trailer[1] != 0) break;
            idx.by_sample[static_cast<std::size_t>(h.sample)] = {fi, static_cast<std::int32_t>(h.stored), off};
            ++idx.records;
            off += static_cast<std::int64_t>(len);
        }
        idx.torn_bytes += size - off;
    }
    return idx;
}

std::vector<std::int64_t> missing_event_rows(const StagedIndex& idx, const std::int8_t* status, std::int64_t row0,
                                             std::int64_t n) {
    std::vector<std::int64_t> out;
    for (std::int64_t j = 0; j < n; ++j)
        if (status[j] >= 0 && !idx.has(row0 + j)) out.push_back(row0 + j);
    return out;
}

// ---- assembly --------------------------------------------------------------------------------

EventsWritten assemble_events(hid_t f, const StagedIndex& idx, std::int64_t cap, std::size_t max_open) {
    const auto N = static_cast<std::int64_t>(idx.by_sample.size());
    std::int64_t E = 0;
    for (std::int64_t i = 0; i < N; ++i) {
        const StagedRecord& r = idx.by_sample[static_cast<std::size_t>(i)];
        if (r.file < 0)
            throw std::runtime_error("events: sample " + std::to_string(i) +
                                     " has a row but no staged event log (rerun with --resume to recompute it)");
        E += r.stored;
    }
    const StagingReader files(idx.files, max_open);

    io::unlink(f, "events");
    io::Handle g = io::create_group(f, "events");
    io::write_attr(g, "cap", cap);  // first: the group is recognised as an events group at once
    io::Handle kt = event_kind_enum_type();
    io::Handle d_off = create_events_dataset(g, "offsets", H5T_STD_I64LE, static_cast<hsize_t>(N + 1));
    io::Handle d_drop = create_events_dataset(g, "dropped", H5T_STD_I64LE, static_cast<hsize_t>(N));
    io::Handle d_tau = create_events_dataset(g, "tau", H5T_IEEE_F64LE, static_cast<hsize_t>(E));
    io::Handle d_kind = create_events_dataset(g, "kind", kt, static_cast<hsize_t>(E));
    io::Handle d_stop = create_events_dataset(g, "stop", H5T_STD_I8LE, static_cast<hsize_t>(E));
    io::Handle d_vb = create_events_dataset(g, "v_before", H5T_IEEE_F64LE, static_cast<hsize_t>(E));
    io::Handle d_va = create_events_dataset(g, "v_after", H5T_IEEE_F64LE, static_cast<hsize_t>(E));

    std::vector<double> tau, vb, va;
    std::vector<std::int8_t> kind, stop;
    std::int64_t written = 0;  // events written to the flat arrays so far
    auto write_events = [&] {
        const auto n = static_cast<std::int64_t>(tau.size());
        io::write_rows(d_tau, H5T_NATIVE_DOUBLE, written, n, tau.data());
        io::write_rows(d_vb, H5T_NATIVE_DOUBLE, written, n, vb.data());
        io::write_rows(d_va, H5T_NATIVE_DOUBLE, written, n, va.data());
        io::write_rows(d_kind, kt, written, n, kind.data());
        io::write_rows(d_stop, H5T_NATIVE_INT8, written, n, stop.data());
        written += n;
        for (auto* v : {&tau, &vb, &va}) v->clear();
        kind.clear();
        stop.clear();
    };

    EventsWritten tot;
    std::vector<std::int64_t> offsets, dropped;
    std::vector<unsigned char> rec;
    std::int64_t next_offset = 0;
    for (std::int64_t b0 = 0; b0 < N; b0 += kSampleBlock) {
        const std::int64_t nb = std::min(kSampleBlock, N - b0);
        offsets.clear();
        dropped.clear();
        for (std::int64_t i = b0; i < b0 + nb; ++i) {
            const StagedRecord& r = idx.by_sample[static_cast<std::size_t>(i)];
            const auto s = static_cast<std::size_t>(r.stored);
            const std::size_t len = kHeaderBytes + kBytesPerEvent * s;
            rec.resize(len);
            if (!files.read(static_cast<std::size_t>(r.file), rec.data(), len, r.offset))
                throw std::runtime_error("events: " + idx.files[static_cast<std::size_t>(r.file)] +
                                         " changed while assembling");
            Header h;
            std::memcpy(&h, rec.data(), sizeof h);
            offsets.push_back(next_offset);
            dropped.push_back(h.dropped);
            next_offset += r.stored;
            tot.dropped += h.dropped;
            const unsigned char* p = rec.data() + kHeaderBytes;
            const std::size_t at = tau.size();
            for (auto* v : {&tau, &vb, &va}) v->resize(at + s);
            std::memcpy(tau.data() + at, p, 8 * s);
            std::memcpy(vb.data() + at, p + 8 * s, 8 * s);
            std::memcpy(va.data() + at, p + 16 * s, 8 * s);
            kind.insert(kind.end(), p + 24 * s, p + 25 * s);
            stop.insert(stop.end(), p + 25 * s, p + 26 * s);
            if (static_cast<std::int64_t>(tau.size()) >= kEventChunk) write_events();
        }
        if (b0 + nb == N) offsets.push_back(next_offset);  // offsets[N] = E
        io::write_rows(d_off, H5T_NATIVE_INT64, b0, static_cast<std::int64_t>(offsets.size()), offsets.data());
        io::write_rows(d_drop, H5T_NATIVE_INT64, b0, nb, dropped.data());
    }
    if (N == 0) {
        const std::int64_t zero = 0;
        io::write_rows(d_off, H5T_NATIVE_INT64, 0, 1, &zero);
    }
    if (!tau.empty()) write_events();
    tot.events = written;
    io::write_attr(g, "n_events", tot.events);
    io::write_attr(g, "n_dropped", tot.dropped);
    return tot;
}

StoredEvents read_sample_events(hid_t f, std::int64_t i) {
    StoredEvents out;
    io::Handle off = io::open_dataset(f, "events/offsets");
    std::int64_t o[2] = {0, 0};
    io::read_rows(off, H5T_NATIVE_INT64, i, 2, o);
    io::Handle drop = io::open_dataset(f, "events/dropped");
    io::read_rows(drop, H5T_NATIVE_INT64, i, 1, &out.dropped);
    const std::int64_t n = o[1] - o[0];
    std::vector<double> tau(static_cast<std::size_t>(n)), vb(tau.size()), va(tau.size());
    std::vector<std::int8_t> kind(tau.size()), stop(tau.size());
    io::Handle kt = event_kind_enum_type();
    io::read_rows(io::open_dataset(f, "events/tau"), H5T_NATIVE_DOUBLE, o[0], n, tau.data());
    io::read_rows(io::open_dataset(f, "events/v_before"), H5T_NATIVE_DOUBLE, o[0], n, vb.data());
    io::read_rows(io::open_dataset(f, "events/v_after"), H5T_NATIVE_DOUBLE, o[0], n, va.data());
    io::read_rows(io::open_dataset(f, "events/kind"), kt, o[0], n, kind.data());
    io::read_rows(io::open_dataset(f, "events/stop"), H5T_NATIVE_INT8, o[0], n, stop.data());
    for (std::size_t j = 0; j < tau.size(); ++j)
        out.events.push_back({tau[j], static_cast<solver::EventKind>(kind[j]), stop[j], vb[j], va[j]});
    return out;
}

}  // namespace tribomc::ensemble
