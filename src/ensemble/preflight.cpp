// The pre-flight estimate: sizes by part, peak disk use, free space (preflight.hpp;
// docs/preflight.md §1, §2). Memory is in preflight_memory.cpp, the wall time in
// preflight_time.cpp, the final phase's datasets in preflight_finish.cpp, the text and JSON views
// in preflight_report.cpp.
#include "tribomc/ensemble/preflight.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "tribomc/ensemble/dataset_docs.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::ensemble {

namespace {

// HDF5's overhead per object, measured with h5stat on result files of this version (HDF5 1.10,
// the default file format): a dataset's object header (272 B, contiguous or chunked), a group's
// B-tree node, local heap and header (1136 B), a chunk's entry in the v1 B-tree index (84 B), and
// the superblock, root group and root attributes besides the scene text (8 KiB).
constexpr std::int64_t kDatasetHeaderBytes = 272;
constexpr std::int64_t kGroupBytes = 1136;
constexpr std::int64_t kChunkIndexBytes = 84;
constexpr std::int64_t kFileFixedBytes = 8192;
// A dataset's `units` and `description` (dataset_docs.hpp): their messages in its object header
// (66 B for the two, measured), and each string in the global heap (heap_text).
constexpr std::int64_t kDescribedHeaderBytes = 66, kAttributeBytes = 33;
// Staging record of one sample: header 32 B, trailer 8 B, 26 B per event (events.hpp).
constexpr std::int64_t kStagingRecordBytes = 40, kStagingEventBytes = 26;

std::int64_t element_count(const std::vector<hsize_t>& dims) {
    std::int64_t n = 1;
    for (hsize_t x : dims) n *= static_cast<std::int64_t>(x);
    return n;
}

std::int64_t heap_text(std::size_t length) { return 16 + (static_cast<std::int64_t>(length) + 7) / 8 * 8; }

// The attributes describe_datasets() writes on a dataset (none for a path its table lacks):
// /inputs/values has one unit per column, a per-sample scale keeps a `unit` alias.
std::int64_t attribute_bytes(const std::string& path, const Layout& L) {
    const auto doc = dataset_doc("/" + path);
    if (!doc) return 0;
    std::int64_t b = kDescribedHeaderBytes + heap_text(doc->description.size());
    if (path == "inputs/values" || path == "inputs_dimensionless/values") {
        for (const auto& u : input_units(L.inputs)) b += heap_text(u.size());
    } else {
        b += heap_text(doc->units.size());
    }
    if (path.rfind("physical/scales/", 0) == 0) b += kAttributeBytes + heap_text(doc->units.size());
    return b;
}

// Every folder of a dataset path ("summary/p_max/mean" → "summary", "summary/p_max").
void add_groups(const std::string& path, std::set<std::string>& groups) {
    for (std::size_t i = path.find('/'); i != std::string::npos; i = path.find('/', i + 1)) groups.insert(path.substr(0, i));
}

struct Sizes {
    std::array<std::int64_t, kPartCount> parts{};
    std::int64_t created = 0;  // phase 1 alone
    std::int64_t entries = 0, entry_bytes = 0;  // what the final phase writes
    std::vector<DatasetSize> datasets;
};

Sizes file_sizes(const io::Scene& s, const Layout& L, const Pilot* p, bool at_cap) {
    Sizes z;
    std::set<std::string> groups;
    // A dataset's bytes and those of every folder it is the first to need.
    auto add = [&](const std::string& path, Part q, std::int64_t bytes, bool phase1) {
        const std::size_t before = groups.size();
        add_groups(path, groups);
        bytes += kGroupBytes * static_cast<std::int64_t>(groups.size() - before);
        z.parts[static_cast<std::size_t>(q)] += bytes;
        if (phase1) z.created += bytes;
    };
    // Root: superblock, root group, attributes; the scene text is a string in the global heap.
    add("", Part::Rows, kFileFixedBytes + heap_text(s.text.size()), true);
    if (L.events) add("events/", Part::Events, 0, true);  // the group and its cap, made in phase 1
    for (const DatasetSpec& d : row_datasets(L)) {
        const std::int64_t b = stored_bytes(d) + attribute_bytes(d.path, L);
        add(d.path, d.part, b, true);
        z.datasets.push_back({d.path, d.part, d.dims, b, false});
    }
    for (const FinishDataset& f : finish_datasets(s, L, p, at_cap)) {
        const std::int64_t b = f.new_dataset ? stored_bytes(f.spec) + attribute_bytes(f.spec.path, L) + f.heap_bytes
                                             : f.heap_bytes;
        add(f.spec.path, f.spec.part, b, f.phase1);
        if (!f.new_dataset) continue;
        z.datasets.push_back({f.spec.path, f.spec.part, f.spec.dims, b, !f.phase1});
        if (f.phase1) continue;
        ++z.entries;
        z.entry_bytes += element_count(f.spec.dims) * static_cast<std::int64_t>(element_bytes(f.spec));
    }
    return z;
}

std::int64_t sum(const std::array<std::int64_t, kPartCount>& a) {
    std::int64_t s = 0;
    for (std::int64_t x : a) s += x;
    return s;
}

std::int64_t staging(const Layout& L, const Pilot* p, bool at_cap) {
    if (!L.events) return 0;
    double per = static_cast<double>(L.events_cap);
    if (!at_cap && p && !p->events.empty()) {
        per = 0;
        for (std::int64_t e : p->events) per += static_cast<double>(std::min(e, L.events_cap));
        per /= static_cast<double>(p->events.size());
    }
    return static_cast<std::int64_t>(static_cast<double>(L.n) * (kStagingRecordBytes + kStagingEventBytes * per));
}

// Peak disk use: OUT as phase 1 made it, OUT.finishing (a copy of OUT, the reserve past its end,
// or the final file if larger), and the event staging files, all present at the end.
std::int64_t peak_disk(const Sizes& z, std::int64_t final_bytes, std::int64_t staged, std::int64_t reserve) {
    return z.created + std::max(final_bytes, z.created + reserve) + staged;
}

// The scene key that drives the size most, as "KEY = VALUE".
std::string driver_key(const io::Scene& s, const Layout& L, const std::array<std::int64_t, kPartCount>& parts) {
    std::size_t big = 0;
    for (std::size_t i = 1; i < parts.size(); ++i)
        if (parts[i] > parts[big]) big = i;
    const auto& o = s.problem.outputs;
    const std::string grid = !o.times.empty() ? fmt::format("outputs.times = [{} times]", o.times.size())
                                              : fmt::format("outputs.grid.points = {}", o.grid_points);
    switch (static_cast<Part>(big)) {
        case Part::Series: return grid;
        case Part::Events: return "--events-cap = " + std::to_string(L.events_cap);
        case Part::Summary: return L.series.empty() ? "design.samples = " + std::to_string(s.design.samples) : grid;
        default: return "design.samples = " + std::to_string(s.design.samples);
    }
}

}  // namespace

std::int64_t stored_bytes(const DatasetSpec& d) {
    std::int64_t b = kDatasetHeaderBytes + element_count(d.dims) * static_cast<std::int64_t>(element_bytes(d));
    if (!d.chunk.empty()) {
        // Chunked: whole chunks are allocated (40 rows in chunks of 16 take 48), each indexed.
        std::int64_t chunks = 1;
        for (std::size_t i = 0; i < d.dims.size(); ++i) {
            const auto c = static_cast<std::int64_t>(std::max<hsize_t>(d.chunk[i], 1));
            chunks *= (static_cast<std::int64_t>(d.dims[i]) + c - 1) / c;
        }
        b = kDatasetHeaderBytes + (element_count(d.chunk) * static_cast<std::int64_t>(element_bytes(d)) + kChunkIndexBytes) * chunks;
    }
    if (d.strings)
        for (const auto& x : *d.strings) b += 16 + (static_cast<std::int64_t>(x.size()) + 7) / 8 * 8;
    return b;
}

std::int64_t finish_reserve_bytes(const Layout& L, std::int64_t staged_bytes, std::int64_t entries,
                                  std::int64_t entry_data_bytes) {
    constexpr int kClasses = solver::kOrbitClassCount;
    const std::int64_t objects = 16 + static_cast<std::int64_t>(L.scalars.size()) * (4 + 3 * kClasses) + 4 * kClasses;
    return L.n * (static_cast<std::int64_t>(kReasonLength) + 48) + 2 * staged_bytes + 4096 * entries + entry_data_bytes +
           objects * 4096 + (4 << 20);
}

std::int64_t free_space(const std::string& path) {
    namespace fs = std::filesystem;
    fs::path dir = fs::absolute(fs::path(path)).parent_path();
    // A folder that does not exist yet (check --out new/x.h5): the filesystem it would be made on.
    struct statvfs st {};
    while (::statvfs(dir.c_str(), &st) != 0) {
        if (!dir.has_parent_path() || dir.parent_path() == dir) return -1;
        dir = dir.parent_path();
    }
    return static_cast<std::int64_t>(st.f_bavail) * static_cast<std::int64_t>(st.f_frsize);
}

Preflight preflight(const io::Scene& s, const Layout& L, const Pilot* p, const PreflightOptions& o) {
    Preflight r;
    r.n = L.n;
    r.events = L.events;
    r.events_cap = L.events_cap;
    r.ranks = std::max(1, o.ranks);
    const Sizes z = file_sizes(s, L, p, false), zmax = file_sizes(s, L, p, true);
    r.parts = z.parts;
    r.datasets = z.datasets;
    r.file_bytes = sum(z.parts);
    r.file_bytes_max = sum(zmax.parts);
    r.created_bytes = z.created;
    r.staging_bytes = staging(L, p, false);
    r.reserve_bytes = finish_reserve_bytes(L, r.staging_bytes, z.entries, z.entry_bytes);
    r.peak_disk_bytes = peak_disk(z, r.file_bytes, r.staging_bytes, r.reserve_bytes);
    const std::int64_t staged_max = staging(L, p, true);
    r.peak_disk_bytes_max =
        peak_disk(zmax, r.file_bytes_max, staged_max, finish_reserve_bytes(L, staged_max, zmax.entries, zmax.entry_bytes));
    r.free_path = o.out;
    r.free_bytes = free_space(o.out);
    r.max_output = o.max_output;
    r.allowed_bytes = r.free_bytes >= 0 ? static_cast<std::int64_t>(0.9 * static_cast<double>(r.free_bytes))
                                        : std::numeric_limits<std::int64_t>::max();
    if (o.max_output > 0) r.allowed_bytes = std::min(r.allowed_bytes, o.max_output);
    r.driver = driver_key(s, L, r.parts);
    if (p) {
        r.pilot_samples = p->samples;
        r.pilot_seconds = p->wall_seconds;
        if (L.events && !p->events.empty()) {
            double e = 0;
            for (std::int64_t x : p->events) e += static_cast<double>(std::min(x, L.events_cap));
            r.events_per_sample = e / static_cast<double>(p->events.size());
        }
    }
    const std::int64_t limit = o.max_memory > 0 ? o.max_memory : default_max_memory(o.ranks_on_node);
    try {
        r.memory = plan_memory(s, L, p, limit, o.max_chunk);
    } catch (const ConfigError& e) {
        r.memory_error = e.what();
        r.memory = plan_memory(s, L, p, 0, o.max_chunk);
        r.memory.limit = limit;
    }
    if (o.time && p) estimate_time(s, L, *p, r);
    return r;
}

void check_disk(const Preflight& p, std::int64_t on_disk) {
    const std::int64_t need = std::max<std::int64_t>(0, p.peak_disk_bytes - on_disk);
    const bool over_free = p.free_bytes >= 0 && static_cast<double>(need) > 0.9 * static_cast<double>(p.free_bytes);
    const bool over_max = p.max_output > 0 && p.peak_disk_bytes > p.max_output;
    if (!over_free && !over_max) return;
    const std::size_t big = static_cast<std::size_t>(
        std::max_element(p.parts.begin(), p.parts.end()) - p.parts.begin());
    const auto eq = p.driver.find(" = ");
    std::string detail = fmt::format(
        "the result file would take {} ({} {}) and the run {} of disk at its peak (the final phase works on a copy{})",
        format_bytes(static_cast<double>(p.file_bytes)), to_string(static_cast<Part>(big)),
        format_bytes(static_cast<double>(p.parts[big])), format_bytes(static_cast<double>(p.peak_disk_bytes)),
        p.events ? ", events are staged beside it" : "");
    if (on_disk > 0) detail += fmt::format(", {} of it already on disk", format_bytes(static_cast<double>(on_disk)));
    if (p.free_bytes >= 0)
        detail += fmt::format("; {} are free on the filesystem of {}", format_bytes(static_cast<double>(p.free_bytes)),
                              p.free_path);
    if (over_max) detail += fmt::format("; --max-output = {}", format_bytes(static_cast<double>(p.max_output)));
    const std::string allowed = fmt::format(
        "a peak disk use within min(--max-output, 0.9 x free space) = {}: fewer design.samples, outputs.grid.points or "
        "outputs.series{}, a larger --max-output, or --allow-large",
        format_bytes(static_cast<double>(p.allowed_bytes)), p.events ? ", a smaller --events-cap" : "");
    throw ConfigError(p.driver.substr(0, eq), p.driver.substr(eq + 3), allowed, detail);
}

std::string format_bytes(double b) {
    if (!std::isfinite(b)) return "?";
    static const char* const unit[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
    int u = 0;
    while (std::fabs(b) >= 1000 && u < 6) {
        b /= 1000;
        ++u;
    }
    if (u == 0) return fmt::format("{:.0f} B", b);
    const int digits = std::fabs(b) >= 100 ? 0 : std::fabs(b) >= 10 ? 1 : 2;  // three significant
    return fmt::format("{:.{}f} {}", b, digits, unit[u]);
}

std::int64_t parse_size(const std::string& text, const std::string& option) {
    const std::string allowed = "a size > 0: bytes, or a number with a suffix kB, MB, GB, TB, PB (powers of 1000) or "
                                "KiB, MiB, GiB, TiB (powers of 1024), e.g. 500GB";
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    std::string suffix(end ? end : "");
    suffix.erase(0, suffix.find_first_not_of(' '));
    for (char& c : suffix) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (end == text.c_str() || errno == ERANGE || !std::isfinite(x) || x <= 0)
        throw ConfigError(option, text, allowed, "not a size");
    static const std::pair<const char*, double> units[] = {
        {"", 1}, {"b", 1}, {"k", 1e3}, {"kb", 1e3}, {"m", 1e6}, {"mb", 1e6}, {"g", 1e9}, {"gb", 1e9}, {"t", 1e12},
        {"tb", 1e12}, {"p", 1e15}, {"pb", 1e15}, {"kib", 1024.0}, {"mib", 1048576.0}, {"gib", 1073741824.0},
        {"tib", 1099511627776.0}};
    for (const auto& [name, factor] : units)
        if (suffix == name) {
            const double bytes = x * factor;
            if (bytes >= 9.2e18) throw ConfigError(option, text, allowed, "larger than 9.2 EB");
            if (bytes < 1) throw ConfigError(option, text, allowed, "less than one byte");
            return static_cast<std::int64_t>(bytes);
        }
    throw ConfigError(option, text, allowed, "unknown unit '" + suffix + "'");
}

}  // namespace tribomc::ensemble
