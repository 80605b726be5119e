#include "tribomc/io/physical_h5.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/io/scene.hpp"

namespace tribomc::io {

namespace {

struct Attr {
    const char* name;
    double model::Scales::*member;
    const char* unit;
};
const Attr kAttrs[] = {
    {"t_star", &model::Scales::t_star, "s"},   {"P_star", &model::Scales::P_star, "Pa"},
    {"T_star", &model::Scales::T_star, "K"},   {"U0", &model::Scales::U0, "m"},
    {"V_star", &model::Scales::V_star, "m/s"}, {"t_T", &model::Scales::t_T, "s"},
    {"V0", &model::Scales::V0, "m/s"},         {"f0", &model::Scales::f0, "1"},
    {"Delta_phi", &model::Scales::Delta_phi, "rad"}, {"E_star", &model::Scales::E_star, "J/m"},
};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Where the per-sample scales are: /physical/scales (since the scales got a group whose name says
// what they are), or /inputs_dimensionless in files written before.
constexpr const char* kScalesGroup = "physical/scales";
constexpr const char* kOldScalesGroup = "inputs_dimensionless";

std::string scale_column(hid_t file, const char* name) {
    const std::string now = std::string(kScalesGroup) + "/" + name;
    if (exists(file, kScalesGroup)) return now;
    return std::string(kOldScalesGroup) + "/" + name;
}

}  // namespace

void write_scales_h5(hid_t file, const Scene& s) {
    const auto sc = nominal_scales(s);
    if (!sc) return;
    write_attr(file, "units", std::string("physical"));
    for (const auto& a : kAttrs) {
        write_attr(file, a.name, (*sc).*(a.member));
        write_attr(file, std::string(a.name) + "_unit", std::string(a.unit));
    }
}

std::optional<model::Scales> read_scales_h5(hid_t file) {
    if (!has_attr(file, "units") || read_attr_string(file, "units") != "physical") return std::nullopt;
    model::Scales sc;
    for (const auto& a : kAttrs)
        if (has_attr(file, a.name)) sc.*(a.member) = read_attr_double(file, a.name);
    return sc;
}

// The per-sample scale columns: every root scale whose nominal value is defined (T*, t_T need
// the heat group; a scene without it has neither, on any row).
std::vector<const Attr*> sample_scale_columns(const model::Scales& nominal) {
    std::vector<const Attr*> v;
    for (const auto& a : kAttrs)
        if (!std::isnan(nominal.*(a.member))) v.push_back(&a);
    return v;
}

void write_inputs_dimensionless_h5(hid_t file, const Scene& s) {
    if (!s.physical) return;
    const std::vector<std::string> out_names = dimensionless_input_names(s);
    const std::vector<std::string> in_names = s.input_names();
    const auto d = static_cast<std::int64_t>(in_names.size());
    const auto m = static_cast<std::int64_t>(out_names.size());
    std::int64_t N = 0;
    if (d > 0) {
        Handle in = open_dataset(file, "inputs/values");
        N = static_cast<std::int64_t>(dims(in).at(0));
    } else if (has_attr(file, "n_samples")) {
        N = read_attr_int(file, "n_samples");
    }
    const std::vector<const Attr*> cols = sample_scale_columns(*nominal_scales(s));
    const auto nc = cols.size();
    unlink(file, kOldScalesGroup);
    unlink(file, kScalesGroup);
    Handle g = create_group(file, kOldScalesGroup);
    write_strings(g, "names", out_names);
    Handle vals = create_dataset(g, "values", H5T_IEEE_F64LE, {static_cast<hsize_t>(N), static_cast<hsize_t>(m)}, &kNaN);
    Handle sg = create_group(file, kScalesGroup);
    std::vector<Handle> cs;
    for (const Attr* a : cols) {
        cs.push_back(create_dataset(sg, a->name, H5T_IEEE_F64LE, {static_cast<hsize_t>(N)}, &kNaN));
        write_attr(cs.back(), "unit", std::string(a->unit));
    }
    Handle in;
    if (d > 0) in = open_dataset(file, "inputs/values");
    const std::int64_t B = 4096;
    std::vector<double> x, y, c;
    for (std::int64_t r0 = 0; r0 < N; r0 += B) {
        const std::int64_t n = std::min(B, N - r0);
        const auto un = static_cast<std::size_t>(n);
        x.assign(static_cast<std::size_t>(n * d), kNaN);
        y.assign(static_cast<std::size_t>(n * m), kNaN);
        c.assign(nc * un, kNaN);  // column-major: scale k of row j at k*n + j
        if (d > 0) read_rows(in, H5T_NATIVE_DOUBLE, r0, n, x.data());
        for (std::int64_t j = 0; j < n; ++j) {
            const double* row = x.data() + j * d;
            bool run = d == 0;
            for (std::int64_t k = 0; k < d; ++k) run = run || !std::isnan(row[k]);
            if (!run) continue;
            model::Params q;
            if (!sample_params(s, in_names, row, q).empty()) continue;
            const model::Scales sc = model::scales(*sample_physical(s, in_names, row));
            for (std::size_t k = 0; k < nc; ++k) c[k * un + static_cast<std::size_t>(j)] = sc.*(cols[k]->member);
            for (std::int64_t col = 0; col < m; ++col)
                y[static_cast<std::size_t>(j * m + col)] = model::get_param(q, out_names[static_cast<std::size_t>(col)]);
        }
        if (m > 0) write_rows(vals, H5T_NATIVE_DOUBLE, r0, n, y.data());
        for (std::size_t k = 0; k < nc; ++k) write_rows(cs[k], H5T_NATIVE_DOUBLE, r0, n, c.data() + k * un);
    }
}

bool has_sample_scales_h5(hid_t file) {
    const auto nominal = read_scales_h5(file);
    if (!nominal) return false;
    for (const Attr* a : sample_scale_columns(*nominal))
        if (!exists(file, scale_column(file, a->name))) return false;
    return true;
}

std::vector<model::Scales> read_sample_scales_h5(hid_t file, std::int64_t row0, std::int64_t n) {
    const auto nominal = read_scales_h5(file);
    if (!nominal || !has_sample_scales_h5(file))
        throw std::runtime_error("read_sample_scales_h5: the file has no per-sample scales (/physical/scales)");
    std::vector<model::Scales> out(static_cast<std::size_t>(n), *nominal);
    std::vector<double> buf(static_cast<std::size_t>(n));
    for (const Attr* a : sample_scale_columns(*nominal)) {
        Handle ds = open_dataset(file, scale_column(file, a->name));
        if (n > 0) read_rows(ds, H5T_NATIVE_DOUBLE, row0, n, buf.data());
        for (std::size_t j = 0; j < out.size(); ++j) out[j].*(a->member) = buf[j];
    }
    return out;
}

std::vector<model::Scales> sample_scales_h5(hid_t file, const Scene& s, std::int64_t row0, std::int64_t n) {
    if (!s.physical) throw std::invalid_argument("sample_scales_h5: the scene has no [physical] table");
    if (has_sample_scales_h5(file)) return read_sample_scales_h5(file, row0, n);
    const model::Scales nominal = *nominal_scales(s);
    std::vector<model::Scales> out(static_cast<std::size_t>(n), nominal);
    const std::vector<const Attr*> cols = sample_scale_columns(nominal);
    const std::vector<std::string> names = s.input_names();
    const auto d = static_cast<std::int64_t>(names.size());
    if (d == 0) return out;  // nothing uncertain: every row has the nominal scales
    std::vector<double> x(static_cast<std::size_t>(n * d));
    Handle in = open_dataset(file, "inputs/values");
    if (n > 0) read_rows(in, H5T_NATIVE_DOUBLE, row0, n, x.data());
    for (std::int64_t j = 0; j < n; ++j) {
        const double* row = x.data() + j * d;
        model::Scales& o = out[static_cast<std::size_t>(j)];
        bool run = false;
        for (std::int64_t k = 0; k < d; ++k) run = run || !std::isnan(row[k]);
        model::Params q;  // valid exactly where write_inputs_dimensionless_h5 would write the row
        const bool valid = run && sample_params(s, names, row, q).empty();
        const model::Scales sc = valid ? model::scales(*sample_physical(s, names, row)) : model::Scales{};
        for (const Attr* a : cols) o.*(a->member) = valid ? sc.*(a->member) : kNaN;
    }
    return out;
}

}  // namespace tribomc::io
