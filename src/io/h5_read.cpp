#include "tribomc/io/h5_read.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "tribomc/io/h5.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::io {

bool is_result_file(const std::string& path) { return is_hdf5(path); }

void require_hdf5_file(const std::string& path, const std::string& allowed) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st)) throw ConfigError("FILE", path, allowed, ec && ec != std::errc::no_such_file_or_directory
                                                                      ? ec.message() : "no such file");
    if (fs::is_directory(st)) throw ConfigError("FILE", path, allowed, "is a directory");
    if (std::FILE* fp = std::fopen(path.c_str(), "rb")) {
        std::fclose(fp);
    } else {
        throw ConfigError("FILE", path, allowed, std::string("cannot be read: ") + std::strerror(errno));
    }
    if (!is_hdf5(path)) throw ConfigError("FILE", path, allowed, "not an HDF5 file");
}

namespace {
StoredSample read_sample(const std::string& path, std::int64_t index) {
    Handle f = open_file(path, false);
    if (!has_attr(f, "scene") || !exists(f, "inputs/values") || !exists(f, "samples/status"))
        throw ConfigError("FILE", path, "an HDF5 result file of tribomc run", "no scene attribute or /inputs");
    StoredSample s;
    s.scene = read_attr_string(f, "scene");
    s.seed = read_attr_int(f, "seed");
    s.n_samples = read_attr_int(f, "n_samples");
    if (index < 0 || index >= s.n_samples)
        throw ConfigError("--sample", std::to_string(index), "0 <= I < " + std::to_string(s.n_samples),
                          index < 0 ? "negative" : "no such sample in " + path);
    s.index = index;
    s.names = read_strings(f, "inputs/names");
    s.inputs.assign(s.names.size(), 0.0);
    if (!s.names.empty()) {
        Handle ds = open_dataset(f, "inputs/values");
        read_rows(ds, H5T_NATIVE_DOUBLE, index, 1, s.inputs.data());
    }
    {
        Handle ds = open_dataset(f, "samples/status");
        std::int8_t st = -1;
        read_rows(ds, H5T_NATIVE_INT8, index, 1, &st);
        s.status = st;
    }
    {
        Handle ds = open_dataset(f, "samples/orbit");
        Handle t(H5Dget_type(ds), Handle::Kind::Datatype, "H5Dget_type");
        Handle nt(H5Tget_native_type(t, H5T_DIR_ASCEND), Handle::Kind::Datatype, "H5Tget_native_type");
        std::int8_t v = 0;
        read_rows(ds, nt, index, 1, &v);
        char name[64] = {0};
        if (H5Tenum_nameof(nt, &v, name, sizeof name) >= 0) s.orbit = name;
    }
    // The vlen reasons are written when the run finishes; before that the staging text holds them.
    const bool complete = has_attr(f, "complete") && read_attr_int(f, "complete") != 0;
    if (complete) {
        Handle ds = open_dataset(f, "samples/reason");
        Handle vt = vlen_string_type();
        char* p = nullptr;
        read_rows(ds, vt, index, 1, &p);
        s.reason = p ? p : "";
        if (p) H5free_memory(p);
    } else if (exists(f, "run/reason_text")) {
        Handle ds = open_dataset(f, "run/reason_text");
        Handle t(H5Dget_type(ds), Handle::Kind::Datatype, "H5Dget_type");
        std::vector<char> buf(H5Tget_size(t) + 1, '\0');
        read_rows(ds, t, index, 1, buf.data());
        s.reason.assign(buf.data(), strnlen(buf.data(), buf.size() - 1));
    }
    if (exists(f, "run/scalars")) {
        s.scalar_names = read_strings(f, "run/scalars");
        for (const auto& n : s.scalar_names) {
            Handle ds = open_dataset(f, "samples/" + n);
            double v = 0;
            read_rows(ds, H5T_NATIVE_DOUBLE, index, 1, &v);
            s.scalars.push_back(v);
        }
    }
    return s;
}
}  // namespace

StoredSample read_stored_sample(const std::string& path, std::int64_t index) {
    require_hdf5_file(path);
    try {
        return read_sample(path, index);
    } catch (const H5Error& e) {  // a damaged file, or one that is not quite a result file
        throw ConfigError("FILE", path, "an HDF5 result file of tribomc run", e.what());
    }
}

}  // namespace tribomc::io
