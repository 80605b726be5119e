#include "tribomc/io/physical_h5.hpp"

#include <cmath>
#include <limits>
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
    unlink(file, "inputs_dimensionless");
    Handle g = create_group(file, "inputs_dimensionless");
    write_strings(g, "names", out_names);
    Handle vals = create_dataset(g, "values", H5T_IEEE_F64LE, {static_cast<hsize_t>(N), static_cast<hsize_t>(m)}, &kNaN);
    Handle ts = create_dataset(g, "t_star", H5T_IEEE_F64LE, {static_cast<hsize_t>(N)}, &kNaN);
    Handle ps = create_dataset(g, "P_star", H5T_IEEE_F64LE, {static_cast<hsize_t>(N)}, &kNaN);
    write_attr(ts, "unit", std::string("s"));
    write_attr(ps, "unit", std::string("Pa"));
    Handle in;
    if (d > 0) in = open_dataset(file, "inputs/values");
    const std::int64_t B = 4096;
    std::vector<double> x, y, t, p;
    for (std::int64_t r0 = 0; r0 < N; r0 += B) {
        const std::int64_t n = std::min(B, N - r0);
        x.assign(static_cast<std::size_t>(n * d), kNaN);
        y.assign(static_cast<std::size_t>(n * m), kNaN);
        t.assign(static_cast<std::size_t>(n), kNaN);
        p.assign(static_cast<std::size_t>(n), kNaN);
        if (d > 0) read_rows(in, H5T_NATIVE_DOUBLE, r0, n, x.data());
        for (std::int64_t j = 0; j < n; ++j) {
            const double* row = x.data() + j * d;
            bool run = d == 0;
            for (std::int64_t k = 0; k < d; ++k) run = run || !std::isnan(row[k]);
            if (!run) continue;
            model::Params q;
            if (!sample_params(s, in_names, row, q).empty()) continue;
            model::Physical ph = *s.physical;
            for (std::int64_t k = 0; k < d; ++k)
                if (model::is_physical_name(in_names[static_cast<std::size_t>(k)]))
                    model::set_physical(ph, in_names[static_cast<std::size_t>(k)], row[k]);
            const model::Scales sc = model::scales(ph);
            t[static_cast<std::size_t>(j)] = sc.t_star;
            p[static_cast<std::size_t>(j)] = sc.P_star;
            for (std::int64_t c = 0; c < m; ++c)
                y[static_cast<std::size_t>(j * m + c)] = model::get_param(q, out_names[static_cast<std::size_t>(c)]);
        }
        if (m > 0) write_rows(vals, H5T_NATIVE_DOUBLE, r0, n, y.data());
        write_rows(ts, H5T_NATIVE_DOUBLE, r0, n, t.data());
        write_rows(ps, H5T_NATIVE_DOUBLE, r0, n, p.data());
    }
}

}  // namespace tribomc::io
