// The result file's serial parts: creation with fill values, the layout read back, one stored
// sample read back for replay, reason truncation, the post-pass wire format (no MPI).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tribomc/ensemble/accumulators.hpp"
#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/result.hpp"

using namespace tribomc;
using namespace tribomc::ensemble;

namespace {
std::string temp_path(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("tribomc_test_") + name)).string();
}
Layout small_layout() {
    Layout L;
    L.n = 5;
    L.inputs = {"k", "eps"};
    L.scalars = {"p_max", "impacts"};
    L.series_tau = {0.0, 1.0, 2.0};
    L.series = {"phi"};
    return L;
}
}  // namespace

TEST_CASE("create_result_file allocates every row: status -1, NaN data, attributes, complete = 0") {
    const std::string path = temp_path("create.h5");
    std::filesystem::remove(path);
    FileMeta meta;
    meta.scene = "[model]\nk = 0.95\n";
    meta.seed = 42;
    meta.design = "mc";
    create_result_file(path, small_layout(), meta);
    REQUIRE(std::filesystem::exists(path));
    CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
    io::Handle f = io::open_file(path, false);
    const FileInfo info = read_file_info(f);
    CHECK(info.meta.scene == meta.scene);
    CHECK(info.meta.seed == 42);
    CHECK(info.n_samples == 5);
    CHECK_FALSE(info.complete);
    const Layout L = read_layout(f);
    CHECK(L.inputs == small_layout().inputs);
    CHECK(L.scalars == small_layout().scalars);
    CHECK(L.series == small_layout().series);
    CHECK(L.series_tau == small_layout().series_tau);
    const auto p = io::read_doubles(f, "samples/p_max");
    REQUIRE(p.size() == 5);
    for (double x : p) CHECK(std::isnan(x));
    CHECK(io::read_doubles(f, "inputs/values").size() == 10);
    CHECK(io::read_doubles(f, "series/phi").size() == 15);
    const io::StoredSample s = io::read_stored_sample(path, 3);
    CHECK(s.status == -1);
    CHECK(s.orbit == "failed");
    CHECK(s.names == std::vector<std::string>{"k", "eps"});
    CHECK(std::isnan(s.inputs[0]));
    CHECK_THROWS_AS(io::read_stored_sample(path, 5), ConfigError);
    std::filesystem::remove(path);
}

TEST_CASE("read_stored_sample refuses a file that is not HDF5") {
    const std::string path = temp_path("not_h5.h5");
    std::FILE* fp = std::fopen(path.c_str(), "w");
    std::fputs("not hdf5\n", fp);
    std::fclose(fp);
    CHECK_THROWS_AS(io::read_stored_sample(path, 0), ConfigError);
    std::filesystem::remove(path);
}

TEST_CASE("RowBlock::set_reason cuts long reasons at a UTF-8 boundary") {
    RowBlock b;
    b.reset(small_layout(), 0, 2);
    std::string r(kReasonLength - 2, 'x');
    r += "\xcf\x84\xcf\x84";  // "ττ": the first τ straddles the limit
    b.set_reason(1, r);
    const std::string stored(b.reason.data() + kReasonLength);
    CHECK(stored.size() == kReasonLength - 2);
    CHECK(stored == std::string(kReasonLength - 2, 'x'));
    b.set_reason(0, "event_cap: 12 events by τ = 1");
    CHECK(std::string(b.reason.data()) == "event_cap: 12 events by τ = 1");
}

TEST_CASE("post-pass entries survive pack/unpack unchanged") {
    std::vector<SummaryEntry> e(2);
    e[0].path = "summary/p_max/quantiles";
    e[0].d = {1.0, NAN, -2.5};
    e[1].path = "summary/p_max/histogram_counts";
    e[1].i = {3, 0, 7};
    e[1].is_int = true;
    e[1].shape = {3};
    const auto back = unpack(pack(e));
    REQUIRE(back.size() == 2);
    CHECK(back[0].path == e[0].path);
    CHECK(back[0].d[0] == 1.0);
    CHECK(std::isnan(back[0].d[1]));
    CHECK(back[0].d[2] == -2.5);
    CHECK(back[1].is_int);
    CHECK(back[1].i == e[1].i);
    CHECK(back[1].shape == e[1].shape);
    auto buf = pack(e);
    buf.resize(buf.size() - 3);
    CHECK_THROWS(unpack(buf));
}

TEST_CASE("Accumulators count failed samples as `failed` and skip them in the moments") {
    Accumulators a(2, solver::kOrbitClassCount), b(2, solver::kOrbitClassCount);
    const double v1[2] = {1.0, 10.0}, v2[2] = {3.0, NAN}, v3[2] = {100.0, 100.0};
    a.add(0, static_cast<int>(solver::OrbitClass::P1_slip), v1);
    b.add(0, static_cast<int>(solver::OrbitClass::P1_slip), v2);
    b.add(1, static_cast<int>(solver::OrbitClass::failed), v3);
    b.add(-1, 0, v3);  // not run: ignored
    a.merge(b);
    CHECK(a.ok == 2);
    CHECK(a.failed == 1);
    CHECK(a.all[0].count == 2);
    CHECK(a.all[0].mean == Approx(2.0));
    CHECK(a.all[1].count == 1);  // NaN skipped
    CHECK(a.classes.counts[static_cast<std::size_t>(solver::OrbitClass::failed)] == 1);
    CHECK(a.classes.counts[static_cast<std::size_t>(solver::OrbitClass::P1_slip)] == 2);
    CHECK(a.conditional(static_cast<int>(solver::OrbitClass::P1_slip), 0).count == 2);
}
