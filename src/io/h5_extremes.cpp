#include "tribomc/io/h5_extremes.hpp"

#include <algorithm>
#include <cmath>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::io {

namespace {

constexpr std::int64_t kBlock = 1 << 16;

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

// The n best of the candidates (value, index): larger (or smaller) values first, then lower index.
void keep_best(std::vector<ExtremeRow>& c, std::int64_t n, bool largest) {
    auto better = [largest](const ExtremeRow& a, const ExtremeRow& b) {
        if (a.value != b.value) return largest ? a.value > b.value : a.value < b.value;
        return a.index < b.index;
    };
    const auto keep = static_cast<std::size_t>(std::min<std::int64_t>(n, static_cast<std::int64_t>(c.size())));
    std::partial_sort(c.begin(), c.begin() + static_cast<long>(keep), c.end(), better);
    c.resize(keep);
}

std::string orbit_name(hid_t f, std::int64_t index) {
    if (!exists(f, "samples/orbit")) return "";
    Handle ds = open_dataset(f, "samples/orbit");
    Handle t(H5Dget_type(ds), Handle::Kind::Datatype, "H5Dget_type");
    Handle nt(H5Tget_native_type(t, H5T_DIR_ASCEND), Handle::Kind::Datatype, "H5Tget_native_type");
    std::int8_t v = 0;
    read_rows(ds, nt, index, 1, &v);
    char name[64] = {0};
    return H5Tenum_nameof(nt, &v, name, sizeof name) >= 0 ? std::string(name) : std::string();
}

Extremes read_extremes(const std::string& path, const std::string& output, std::int64_t n, bool largest,
                       const std::string& key, const std::string& shown) {
    Handle f = open_file(path, false);
    if (!exists(f, "samples/status") || !exists(f, "run/scalars"))
        throw ConfigError("FILE", path, "an HDF5 result file of tribomc run", "no /samples/status or /run/scalars");
    const std::vector<std::string> scalars = read_strings(f, "run/scalars");
    if (std::find(scalars.begin(), scalars.end(), output) == scalars.end())
        throw ConfigError(key, shown.empty() ? output : shown, "a scalar of " + path + ": " + joined(scalars), "not a column of /samples");
    Extremes e;
    e.output = output;
    e.input_names = read_strings(f, "inputs/names");
    const std::int64_t N = read_attr_int(f, "n_samples");
    Handle st = open_dataset(f, "samples/status"), col = open_dataset(f, "samples/" + output);
    std::vector<std::int8_t> s(static_cast<std::size_t>(std::min(kBlock, std::max<std::int64_t>(N, 1))));
    std::vector<double> y(s.size());
    for (std::int64_t r = 0; r < N; r += kBlock) {
        const std::int64_t m = std::min(kBlock, N - r);
        read_rows(st, H5T_NATIVE_INT8, r, m, s.data());
        read_rows(col, H5T_NATIVE_DOUBLE, r, m, y.data());
        for (std::int64_t j = 0; j < m; ++j) {
            const auto u = static_cast<std::size_t>(j);
            if (s[u] != 0 || std::isnan(y[u])) continue;
            ++e.candidates;
            e.rows.push_back({r + j, y[u], {}, {}});
        }
        if (static_cast<std::int64_t>(e.rows.size()) > 2 * n + kBlock) keep_best(e.rows, n, largest);
    }
    keep_best(e.rows, n, largest);
    Handle in = open_dataset(f, "inputs/values");
    for (ExtremeRow& row : e.rows) {
        row.inputs.assign(e.input_names.size(), NAN);
        if (!row.inputs.empty()) read_rows(in, H5T_NATIVE_DOUBLE, row.index, 1, row.inputs.data());
        row.orbit = orbit_name(f, row.index);
    }
    return e;
}

}  // namespace

Extremes extreme_rows(const std::string& path, const std::string& output, std::int64_t n, bool largest,
                      const std::string& key, const std::string& shown) {
    require_hdf5_file(path);
    try {
        return read_extremes(path, output, n, largest, key, shown);
    } catch (const H5Error& e) {
        throw ConfigError("FILE", path, "an HDF5 result file of tribomc run", e.what());
    }
}

}  // namespace tribomc::io
