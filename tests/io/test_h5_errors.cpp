// HDF5 failures are reported on one line naming the operation, the file (and object) and the
// cause from HDF5's error stack (issue 6; src/io/h5.cpp fail()); a path given as a result file
// that is missing, a directory or not HDF5 is a ConfigError naming it (src/io/h5_read.cpp).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/model/errors.hpp"

using namespace tribomc;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// A fresh scratch folder per test case (each runs as its own process under CTest).
fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("tribomc-h5err-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// The H5Error a call throws (the test fails when it throws nothing or something else).
template <class F>
io::H5Error h5_error_of(F&& f) {
    try {
        f();
    } catch (const io::H5Error& e) {
        return e;
    }
    FAIL("no H5Error thrown");
    return io::H5Error("", "");
}

template <class F>
ConfigError config_error_of(F&& f) {
    try {
        f();
    } catch (const ConfigError& e) {
        return e;
    }
    FAIL("no ConfigError thrown");
    return ConfigError("", "", "");
}

bool one_line(const std::string& s) { return s.find('\n') == std::string::npos && s.find('\r') == std::string::npos; }

}  // namespace

TEST_CASE("Opening a file that does not exist names the file and the system's cause", "[io][h5][errors]") {
    const fs::path d = scratch("missing");
    const std::string path = (d / "no-such.h5").string();
    const io::H5Error e = h5_error_of([&] { io::open_file(path, false); });
    const std::string m = e.what();
    CHECK(m == "HDF5: opening file " + path + " failed: No such file or directory");
    CHECK(e.cause() == std::strerror(ENOENT));
    CHECK(one_line(m));
    fs::remove_all(d);
}

TEST_CASE("Opening a file that is not HDF5 says so, with the file", "[io][h5][errors]") {
    const fs::path d = scratch("nothdf5");
    const std::string path = (d / "scene.toml").string();
    std::ofstream(path) << "[model]\nk = 0.9\n";
    const io::H5Error e = h5_error_of([&] { io::open_file(path, true); });
    const std::string m = e.what();
    CHECK_THAT(m, StartsWith("HDF5: opening file for writing " + path + " failed: "));
    CHECK_THAT(e.cause(), Contains("Not an HDF5 file"));
    CHECK_THAT(e.cause(), Contains("signature not found"));
    CHECK(one_line(m));
    fs::remove_all(d);
}

TEST_CASE("Creating a file in a folder that cannot be written gives the system's cause", "[io][h5][errors]") {
    const fs::path d = scratch("readonly");
    const fs::path ro = d / "ro";
    fs::create_directories(ro);
    ::chmod(ro.c_str(), 0555);
    std::string path = (ro / "out.h5").string();
    // root (CAP_DAC_OVERRIDE) writes into a 0555 folder; then use /sys, which root cannot write either.
    auto probe = [](const std::string& p) {
        const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
        if (fd >= 0) {
            ::close(fd);
            ::unlink(p.c_str());
            return 0;
        }
        return errno;
    };
    int err = probe(path);
    if (err == 0) {
        path = "/sys/tribomc-h5err-" + std::to_string(::getpid()) + ".h5";
        err = probe(path);
    }
    if (err == 0) {
        WARN("no unwritable folder available to this user (root with a writable /sys): case not run");
        fs::remove_all(d);
        return;
    }
    const io::H5Error e = h5_error_of([&] { io::create_file(path); });
    CHECK(std::string(e.what()) == "HDF5: creating file " + path + " failed: " + std::strerror(err));
    CHECK(e.cause() == std::strerror(err));
    CHECK(!fs::exists(path));
    ::chmod(ro.c_str(), 0755);
    fs::remove_all(d);
}

TEST_CASE("Creating a file in a folder that does not exist gives 'No such file or directory'", "[io][h5][errors]") {
    const fs::path d = scratch("nodir");
    const std::string path = (d / "no-dir" / "r.h5.tmp").string();
    const io::H5Error e = h5_error_of([&] { io::create_file(path); });
    CHECK(std::string(e.what()) == "HDF5: creating file " + path + " failed: No such file or directory");
    fs::remove_all(d);
}

TEST_CASE("A missing object is named by its full path and its file", "[io][h5][errors]") {
    const fs::path d = scratch("object");
    const std::string path = (d / "r.h5").string();
    io::Handle f = io::create_file(path);
    io::Handle g = io::create_group(f, "samples");
    SECTION("dataset under the file") {
        const io::H5Error e = h5_error_of([&] { io::open_dataset(f, "samples/orbit"); });
        CHECK(std::string(e.what()) ==
              "HDF5: opening dataset /samples/orbit in " + path + " failed: Object not found (object 'orbit' doesn't exist)");
    }
    SECTION("dataset under a group: the path is joined to the group's") {
        const io::H5Error e = h5_error_of([&] { io::open_dataset(g, "orbit"); });
        CHECK_THAT(std::string(e.what()), StartsWith("HDF5: opening dataset /samples/orbit in " + path + " failed: "));
    }
    SECTION("a group that exists already") {
        const io::H5Error e = h5_error_of([&] { io::Handle x(H5Gcreate2(f, "samples", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                                             io::Handle::Kind::Group, "creating group", f, "samples"); });
        CHECK(std::string(e.what()) == "HDF5: creating group /samples in " + path +
                                           " failed: Object already exists (name already exists)");
    }
    SECTION("an attribute that is absent") {
        const io::H5Error e = h5_error_of([&] { io::read_attr_int(g, "n_samples"); });
        CHECK_THAT(std::string(e.what()), StartsWith("HDF5: opening attribute n_samples of /samples in " + path + " failed: "));
        CHECK(one_line(e.what()));
    }
    SECTION("rows past the end of a dataset") {
        io::write_vector(f, "samples/x", std::vector<double>{1.0, 2.0, 3.0});
        io::Handle ds = io::open_dataset(f, "samples/x");
        std::vector<double> buf(5);
        const io::H5Error e = h5_error_of([&] { io::read_rows(ds, H5T_NATIVE_DOUBLE, 1, 5, buf.data()); });
        CHECK(std::string(e.what()) ==
              "HDF5: rows 1 to 5 of /samples/x in " + path + " are out of range (it has 3 rows)");
    }
    g.close();
    f.close();
    fs::remove_all(d);
}

TEST_CASE("A write past the file size limit (a full disk) says 'File too large' and names the dataset", "[io][h5][errors]") {
    const fs::path d = scratch("efbig");
    const std::string path = (d / "full.h5").string();
    // RLIMIT_FSIZE with SIGXFSZ ignored: writes past the limit fail with EFBIG, as on a full disk.
    rlimit old{};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim = old;
    lim.rlim_cur = 64 * 1024;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &lim) == 0);
    std::string msg, cause;
    {
        io::Handle f = io::create_file(path);
        try {
            io::write_vector(f, "samples/big", std::vector<double>(100000, 1.5));  // 800 kB
        } catch (const io::H5Error& e) {
            msg = e.what();
            cause = e.cause();
        }
        // Space freed before the file is closed (HDF5 would otherwise meet the failed flush again
        // when the library shuts down).
        ::setrlimit(RLIMIT_FSIZE, &old);
        std::signal(SIGXFSZ, old_handler);
    }
    CHECK(cause == std::strerror(EFBIG));
    CHECK(msg == "HDF5: writing dataset /samples/big in " + path + " failed: " + std::strerror(EFBIG));
    fs::remove_all(d);
}

TEST_CASE("A failure without an object still reports the cause and the file from HDF5's stack", "[io][h5][errors]") {
    const fs::path d = scratch("noloc");
    const std::string path = (d / "no-dir" / "x.h5").string();
    // As run.cpp does with io::check(H5F..., "WHAT"): no location given.
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(id < 0);
    const io::H5Error e = h5_error_of([&] { io::check(static_cast<herr_t>(id), "H5Fcreate"); });
    CHECK(std::string(e.what()) == "HDF5: H5Fcreate in " + path + " failed: No such file or directory");
    fs::remove_all(d);
}

TEST_CASE("error_stack_cause is empty when no HDF5 call failed", "[io][h5][errors]") {
    io::silence_errors();
    H5Eclear2(H5E_DEFAULT);
    CHECK(io::error_stack_cause().empty());
    CHECK(H5Fopen("/nonexistent-tribomc/x.h5", H5F_ACC_RDONLY, H5P_DEFAULT) < 0);
    CHECK(io::error_stack_cause() == std::strerror(ENOENT));
}

TEST_CASE("A result file path that is missing, a folder or not HDF5 is a ConfigError naming it", "[io][h5][errors]") {
    const fs::path d = scratch("require");
    SECTION("missing") {
        const auto e = config_error_of([&] { io::require_hdf5_file((d / "no.h5").string()); });
        CHECK(std::string(e.what()) ==
              "FILE = " + (d / "no.h5").string() + ": no such file (allowed: an HDF5 result file of tribomc run)");
    }
    SECTION("a directory") {
        const auto e = config_error_of([&] { io::require_hdf5_file(d.string()); });
        CHECK(e.key() == "FILE");
        CHECK_THAT(std::string(e.what()), Contains(": is a directory (allowed: "));
    }
    SECTION("not HDF5") {
        std::ofstream((d / "x.h5").string()) << "not hdf5";
        const auto e = config_error_of([&] { io::require_hdf5_file((d / "x.h5").string(), "a result file"); });
        CHECK(std::string(e.what()) == "FILE = " + (d / "x.h5").string() + ": not an HDF5 file (allowed: a result file)");
    }
    SECTION("an HDF5 file passes") {
        { io::Handle f = io::create_file((d / "ok.h5").string()); }
        CHECK_NOTHROW(io::require_hdf5_file((d / "ok.h5").string()));
    }
    fs::remove_all(d);
}
