// Pre-flight pieces without MPI (issue 19; docs/preflight.md): the size syntax, the byte format,
// the dataset list that creates the file against what HDF5 reports of the created file, the
// memory plan, and the disk check's refusal. Whole runs: tests/ensemble/check_preflight.py.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <filesystem>
#include <map>
#include <string>

#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

using namespace tribomc;
using namespace tribomc::ensemble;

namespace {

std::string temp_path(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("tribomc_test_") + name)).string();
}

// Every dataset of an open file, as HDF5 sees it: path -> (dims, element size, storage bytes).
struct Seen {
    std::vector<hsize_t> dims;
    std::size_t element = 0;
    hsize_t storage = 0;
};
herr_t visit(hid_t obj, const char* name, const H5O_info_t* info, void* data) {
    if (info->type != H5O_TYPE_DATASET) return 0;
    hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
    hid_t sp = H5Dget_space(d), t = H5Dget_type(d);
    Seen s;
    s.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(sp)));
    H5Sget_simple_extent_dims(sp, s.dims.data(), nullptr);
    s.element = H5Tis_variable_str(t) > 0 ? 16 : H5Tget_size(t);  // a vlen string: its 16-byte reference
    s.storage = H5Dget_storage_size(d);
    (*static_cast<std::map<std::string, Seen>*>(data))[name] = s;
    H5Tclose(t);
    H5Sclose(sp);
    H5Dclose(d);
    return 0;
}

const char* kScene = R"([model]
k = 0.987
eps = 0.01
[solver]
horizon = 100.0
[uncertain.k]
distribution = "uniform"
lower = 0.9
upper = 1.0
[outputs]
grid = { start = 0.0, stop = 100.0, points = 20001 }
series = ["phi", "v"]
[design]
kind = "lhs"
samples = 64
)";

Layout layout_of(const io::Scene& s) {
    Layout L;
    L.n = s.design.samples;
    L.inputs = s.input_names();
    L.scalars = io::output_names(s.problem.params.kind);
    L.series = s.problem.outputs.series;
    L.series_tau = s.problem.outputs.grid();
    L.timeline = s.problem.classify.timeline;
    return L;
}

// The bytes of one row as a RowBlock holds it (its buffers after reset to one row).
std::int64_t row_block_bytes(const Layout& L) {
    RowBlock b;
    b.reset(L, 0, 1);
    std::size_t n = 8 * b.inputs.size() + b.status.size() + b.orbit.size() + b.reason.size() + 8 * b.seconds.size();
    for (const auto& c : b.scalars) n += 8 * c.size();
    for (const auto& c : b.series) n += 8 * c.size();
    n += b.settled.size() + b.pattern.size() + b.timeline.size();
    return static_cast<std::int64_t>(n);
}

}  // namespace

TEST_CASE("parse_size reads bytes with SI and binary suffixes and names the option when it cannot", "[preflight]") {
    CHECK(parse_size("123", "--max-output") == 123);
    CHECK(parse_size("1MB", "--max-output") == 1000000);
    CHECK(parse_size("1.5GiB", "--max-output") == 1610612736);
    CHECK(parse_size("500 gb", "--max-output") == 500000000000);
    CHECK(parse_size("20TB", "--max-output") == 20000000000000);
    CHECK(parse_size("4k", "--max-memory") == 4000);
    for (const char* bad : {"abc", "0", "-1", "5XB", "1e30TB", "nan", "inf", "", "0.1"}) {
        INFO(bad);
        try {
            parse_size(bad, "--max-memory");
            FAIL("accepted");
        } catch (const ConfigError& e) {
            CHECK(e.key() == "--max-memory");
            CHECK(e.value() == bad);
            CHECK(e.allowed().find("KiB") != std::string::npos);
        }
    }
}

TEST_CASE("format_bytes gives three significant digits in powers of 1000", "[preflight]") {
    CHECK(format_bytes(0) == "0 B");
    CHECK(format_bytes(999) == "999 B");
    CHECK(format_bytes(1000) == "1.00 kB");
    CHECK(format_bytes(5.674912e6) == "5.67 MB");
    CHECK(format_bytes(66e9) == "66.0 GB");
    CHECK(format_bytes(2.0000002e13) == "20.0 TB");
    CHECK(format_bytes(123.4e15) == "123 PB");
}

TEST_CASE("row_datasets lists exactly the datasets create_result_file makes, with HDF5's shapes and sizes", "[preflight]") {
    const io::Scene s = io::parse_scene(kScene, "<test>");
    Layout L = layout_of(s);
    L.events = true;
    L.events_cap = 50;
    const std::string path = temp_path("preflight_rows.h5");
    std::filesystem::remove(path);
    FileMeta meta;
    meta.scene = s.text;
    create_result_file(path, L, meta);
    std::map<std::string, Seen> seen;
    {
        io::Handle f = io::open_file(path, false);
        REQUIRE(H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &seen) >= 0);
    }
    const std::vector<DatasetSpec> list = row_datasets(L);
    CHECK(list.size() == seen.size());
    std::int64_t listed = 0;
    for (const DatasetSpec& d : list) {
        INFO(d.path);
        REQUIRE(seen.count(d.path) == 1);
        const Seen& h = seen[d.path];
        CHECK(h.dims == d.dims);
        CHECK(h.element == element_bytes(d));
        // Allocated at creation (fill values) or written: HDF5's storage is the spec's data.
        std::int64_t data = static_cast<std::int64_t>(element_bytes(d));
        for (hsize_t x : d.dims) data *= static_cast<std::int64_t>(x);
        CHECK(static_cast<std::int64_t>(h.storage) == data);
        listed += stored_bytes(d);
    }
    // The object overhead: the listed bytes (data, headers, chunk index, strings) account for the
    // file within 2 % (the root's attributes and groups are the rest).
    const auto file = static_cast<double>(std::filesystem::file_size(path));
    CHECK(static_cast<double>(listed) / file == Approx(1.0).margin(0.02));
    std::filesystem::remove(path);
}

TEST_CASE("plan_memory keeps the row buffer and the post-pass block within --max-memory, or refuses with the numbers", "[preflight]") {
    const io::Scene s = io::parse_scene(kScene, "<test>");
    const Layout L = layout_of(s);
    const MemoryEstimate free = plan_memory(s, L, nullptr, 0, 65536);
    const std::int64_t row = row_block_bytes(L);
    CHECK(free.buffer_rows == (8 << 20) / row);  // 8 MB of rows when memory allows
    CHECK(free.total >= free.minimum);
    // A bound between the minimum and the unbounded peak: smaller buffers, total within it.
    const std::int64_t limit = (free.minimum + free.total) / 2;
    const MemoryEstimate bound = plan_memory(s, L, nullptr, limit, 65536);
    CHECK(bound.total <= limit);
    CHECK(bound.buffer_rows >= 1);
    CHECK(bound.buffer_rows * row + bound.sample + bound.baseline <= limit);
    // Below the minimum: refused, naming the series length and the bound.
    try {
        plan_memory(s, L, nullptr, free.minimum - 1, 65536);
        FAIL("not refused");
    } catch (const ConfigError& e) {
        const std::string m = e.what();
        CHECK(m.find("more than --max-memory") != std::string::npos);
        CHECK(e.allowed().find("--max-memory") != std::string::npos);
    }
    CHECK(default_max_memory(4) > 0);
    CHECK(default_max_memory(1) >= 4 * default_max_memory(4) - 4);
}

TEST_CASE("check_disk refuses a run whose peak disk use passes --max-output, naming the driving key and the sizes", "[preflight]") {
    const io::Scene s = io::parse_scene(kScene, "<test>");
    const Layout L = layout_of(s);
    PreflightOptions o;
    o.out = temp_path("preflight_disk.h5");
    o.max_output = 1000000;
    const Preflight p = preflight(s, L, nullptr, o);
    // 64 rows x 2 series x 20001 points x 8 bytes = 20.5 MB of series: the series drive the size.
    CHECK(p.parts[static_cast<std::size_t>(Part::Series)] > 20480000);
    CHECK(p.peak_disk_bytes > 2 * p.file_bytes - 1);
    try {
        check_disk(p, 0);
        FAIL("not refused");
    } catch (const ConfigError& e) {
        CHECK(e.key() == "outputs.grid.points");
        CHECK(e.value() == "20001");
        const std::string m = e.what();
        CHECK(m.find("series 20.") != std::string::npos);
        CHECK(m.find("--max-output = 1.00 MB") != std::string::npos);
        CHECK(e.allowed().find("--allow-large") != std::string::npos);
    }
    // Bytes already on disk (a --resume) count against the free space, not against --max-output.
    PreflightOptions big = o;
    big.max_output = 0;
    CHECK_NOTHROW(check_disk(preflight(s, L, nullptr, big), 0));
}
