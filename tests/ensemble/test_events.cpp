// Event logs (events.hpp): staging records, torn and corrupt tails, duplicates, the per-sample
// cap, and the assembly into the flat /events arrays with offsets (no MPI).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "tribomc/ensemble/events.hpp"
#include "tribomc/ensemble/result_file.hpp"

using namespace tribomc;
using namespace tribomc::ensemble;
using solver::Event;
using solver::EventKind;

namespace {
namespace fs = std::filesystem;

std::string fresh_dir(const char* name) {
    // Per process: other build directories may run these tests at the same time.
    const fs::path p = fs::temp_directory_path() /
                       (std::string("tribomc_events_") + name + "_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

/// n events of sample s: impacts with velocities, then a stick_begin (NaN velocities).
std::vector<Event> log_of(int s, int n) {
    std::vector<Event> v;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int j = 0; j < n; ++j) {
        if (j % 2 == 0)
            v.push_back({s + 0.25 * j, EventKind::Impact, j % 4 == 0 ? 1 : -1, 0.5 + s, -0.49 - s});
        else
            v.push_back({s + 0.25 * j, EventKind::StickBegin, 0, nan, nan});
    }
    return v;
}

bool same_event(const Event& a, const Event& b) {
    auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
    return a.tau == b.tau && a.kind == b.kind && a.stop == b.stop && same(a.v_before, b.v_before) &&
           same(a.v_after, b.v_after);
}
}  // namespace

TEST_CASE("Staged event logs from two ranks assemble in sample order with offsets, the cap and dropped counts") {
    const std::string dir = fresh_dir("assemble");
    const std::int64_t cap = 3;
    {
        EventStager r0(dir, 1, 0, cap), r1(dir, 1, 1, cap);
        r1.add(3, log_of(3, 1));
        r0.add(0, log_of(0, 2));
        r0.add(2, log_of(2, 5));  // 2 beyond the cap
        r1.add(1, {});            // a sample without events
        r0.flush();
        r1.flush();
        CHECK(r0.bytes_written() == (32 + 8) * 2 + 26 * (2 + 3));
    }
    const StagedIndex idx = scan_staging(dir, 4);
    CHECK(idx.records == 4);
    CHECK(idx.torn_bytes == 0);
    CHECK(idx.files.size() == 2);
    const std::string path = (fs::path(dir) / "e.h5").string();
    {
        io::Handle f = io::create_file(path);
        const EventsWritten w = assemble_events(f, idx, cap);
        CHECK(w.events == 2 + 0 + 3 + 1);
        CHECK(w.dropped == 2);
    }
    {
        // The same with one descriptor at a time (runs on more ranks than open files allow).
        io::Handle g = io::create_file((fs::path(dir) / "e1.h5").string());
        assemble_events(g, idx, cap, 1);
        for (const char* d : {"events/tau", "events/v_before", "events/offsets"}) {
            const auto a = io::read_doubles(g, d);
            io::Handle f0 = io::open_file(path, false);
            const auto b = io::read_doubles(f0, d);
            REQUIRE(a.size() == b.size());
            CHECK(std::memcmp(a.data(), b.data(), 8 * a.size()) == 0);
        }
    }
    io::Handle f = io::open_file(path, false);
    CHECK(io::read_int64s(f, "events/offsets") == std::vector<std::int64_t>{0, 2, 2, 5, 6});
    CHECK(io::read_int64s(f, "events/dropped") == std::vector<std::int64_t>{0, 0, 2, 0});
    io::Handle g = io::open_group(f, "events");
    CHECK(io::read_attr_int(g, "cap") == 3);
    CHECK(io::read_attr_int(g, "n_events") == 6);
    CHECK(io::read_attr_int(g, "n_dropped") == 2);
    for (int s = 0; s < 4; ++s) {
        const int n = s == 0 ? 2 : s == 1 ? 0 : s == 2 ? 5 : 1;
        const auto full = log_of(s, n);
        const StoredEvents e = read_sample_events(f, s);
        REQUIRE(e.events.size() == std::min<std::size_t>(full.size(), 3));
        for (std::size_t j = 0; j < e.events.size(); ++j) CHECK(same_event(e.events[j], full[j]));
        CHECK(e.dropped == static_cast<std::int64_t>(full.size() - e.events.size()));
    }
    // The kind column is an HDF5 enum whose names are the JSON kinds.
    io::Handle kd = io::open_dataset(f, "events/kind");
    io::Handle kt(H5Dget_type(kd), io::Handle::Kind::Datatype, "H5Dget_type");
    CHECK(H5Tget_class(kt) == H5T_ENUM);
    char name[32] = {0};
    const std::int8_t v = 1;
    REQUIRE(H5Tenum_nameof(kt, &v, name, sizeof name) >= 0);
    CHECK(std::string(name) == "stick_begin");
    fs::remove_all(dir);
}

TEST_CASE("A torn last staging record is ignored, and its finished row is reported as missing its events") {
    const std::string dir = fresh_dir("torn");
    std::string file;
    {
        EventStager s(dir, 1, 0, 100);
        s.add(0, log_of(0, 4));
        s.add(1, log_of(1, 6));
        s.flush();
        file = s.path();
    }
    const auto size = fs::file_size(file);
    fs::resize_file(file, size - 5);  // SIGKILL inside the last write(2)
    const StagedIndex idx = scan_staging(dir, 3);
    CHECK(idx.records == 1);
    CHECK(idx.has(0));
    CHECK_FALSE(idx.has(1));
    CHECK(idx.torn_bytes == static_cast<std::int64_t>(32 + 26 * 6 + 8 - 5));
    const std::int8_t status[3] = {0, 1, -1};  // rows 0 and 1 finished, row 2 not run
    CHECK(missing_event_rows(idx, status, 0, 3) == std::vector<std::int64_t>{1});
    CHECK_THROWS_WITH(assemble_events(io::create_file((fs::path(dir) / "e.h5").string()), idx, 100),
                      Catch::Contains("sample 1 has a row but no staged event log"));
    fs::remove_all(dir);
}

TEST_CASE("A staging record with a flipped byte fails its CRC and ends the scan of that file") {
    const std::string dir = fresh_dir("crc");
    std::string file;
    {
        EventStager s(dir, 1, 0, 100);
        s.add(0, log_of(0, 4));
        s.add(1, log_of(1, 2));
        file = s.path();
    }  // the destructor flushes
    {
        std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
        io.seekp(32 + 3);  // inside the first tau
        io.put('\x7f');
    }
    const StagedIndex idx = scan_staging(dir, 2);
    CHECK(idx.records == 0);
    CHECK_FALSE(idx.has(0));
    CHECK_FALSE(idx.has(1));
    CHECK(idx.torn_bytes == static_cast<std::int64_t>(fs::file_size(file)));
    fs::remove_all(dir);
}

TEST_CASE("Duplicate staged records of a sample: the last run's wins, run ids count up, foreign files are ignored") {
    const std::string dir = fresh_dir("dup");
    CHECK(next_run_id(dir) == 1);
    CHECK(next_run_id(dir + "/absent") == 1);
    {
        EventStager a(dir, 1, 0, 100);
        a.add(0, log_of(0, 2));
    }
    CHECK(next_run_id(dir) == 2);
    {
        EventStager b(dir, 2, 3, 100);
        b.add(0, log_of(0, 3));  // (a real rerun gives the same log; a different one shows who wins)
    }
    std::ofstream(fs::path(dir) / "notes.txt") << "not a staging file";
    CHECK_THROWS(EventStager(dir, 2, 3, 100));  // never appends to an existing file
    const StagedIndex idx = scan_staging(dir, 1);
    CHECK(idx.files.size() == 2);
    CHECK(idx.records == 2);
    CHECK(idx.by_sample[0].stored == 3);
    CHECK(idx.files[static_cast<std::size_t>(idx.by_sample[0].file)].find("run2.rank3.tev") != std::string::npos);
    CHECK(next_run_id(dir) == 3);
    fs::remove_all(dir);
}

TEST_CASE("A result file with events on has an /events group carrying the cap from its creation") {
    const std::string dir = fresh_dir("layout");
    const std::string path = (fs::path(dir) / "r.h5").string();
    Layout L;
    L.n = 4;
    L.inputs = {"k"};
    L.scalars = {"p_max"};
    L.events = true;
    L.events_cap = 250;
    create_result_file(path, L, FileMeta{});
    io::Handle f = io::open_file(path, false);
    const Layout R = read_layout(f);
    CHECK(R.events);
    CHECK(R.events_cap == 250);
    CHECK_FALSE(io::exists(f, "events/offsets"));  // the flat arrays come at the end of the run
    Layout off = L;
    off.events = false;
    const std::string p2 = (fs::path(dir) / "r2.h5").string();
    create_result_file(p2, off, FileMeta{});
    io::Handle f2 = io::open_file(p2, false);
    CHECK_FALSE(read_layout(f2).events);
    CHECK_FALSE(io::exists(f2, "events"));
    fs::remove_all(dir);
}
