// Result-file helpers for scenes in physical units (issue 7): scales as root attributes with
// units, /inputs_dimensionless mapped row by row from /inputs/values.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/io/scene.hpp"

using namespace tribomc;
using Catch::Matchers::WithinRel;

TEST_CASE("Scales and /inputs_dimensionless are written from the scene and read back", "[io][physical][h5]") {
    const io::Scene s = io::load_scene(TRIBOMC_SOURCE_DIR "/ensembles/bronze-bush.toml");
    const std::string path = "test_physical_h5.h5";
    const std::vector<std::string> names = s.input_names();  // Omega, K_w
    REQUIRE(names.size() == 2);
    // Three rows: a valid one, one outside the map's domain (Omega above V_min/R1), one not run.
    const double nan = std::nan("");
    const std::vector<double> rows = {44.0, 3e-15, 150.0, 1e-15, nan, nan};
    {
        io::Handle f = io::create_file(path);
        io::write_attr(f, "n_samples", std::int64_t{3});
        io::write_strings(f, "inputs/names", names);
        io::Handle in = io::create_dataset(f, "inputs/values", H5T_IEEE_F64LE, {3, 2}, &nan);
        io::write_rows(in, H5T_NATIVE_DOUBLE, 0, 3, rows.data());
        in.close();
        io::write_scales_h5(f, s);
        io::write_inputs_dimensionless_h5(f, s);
    }
    io::Handle f = io::open_file(path, false);
    const auto sc = io::read_scales_h5(f);
    REQUIRE(sc);
    CHECK_THAT(sc->P_star, WithinRel(42000.0 / 0.0104, 1e-14));
    CHECK_THAT(sc->t_star, WithinRel(io::nominal_scales(s)->t_star, 1e-15));
    CHECK(io::read_attr_string(f, "P_star_unit") == "Pa");
    CHECK(io::read_attr_string(f, "T_star_unit") == "K");
    const auto out = io::read_strings(f, "inputs_dimensionless/names");
    CHECK(out == io::dimensionless_input_names(s));
    const auto v = io::read_doubles(f, "inputs_dimensionless/values");
    const auto m = out.size();
    REQUIRE(v.size() == 3 * m);
    model::Params q;
    REQUIRE(io::sample_params(s, names, rows.data(), q).empty());
    for (std::size_t c = 0; c < m; ++c) CHECK(v[c] == model::get_param(q, out[c]));
    for (std::size_t c = 0; c < m; ++c) CHECK(std::isnan(v[m + c]));      // map failed
    for (std::size_t c = 0; c < m; ++c) CHECK(std::isnan(v[2 * m + c]));  // not run
    // Per-sample t* differs from the nominal one when Omega (through f0) varies.
    const auto ts = io::read_doubles(f, "inputs_dimensionless/t_star");
    REQUIRE(ts.size() == 3);
    model::Physical ph = *s.physical;
    ph.Omega = 44.0;
    CHECK_THAT(ts[0], WithinRel(model::scales(ph).t_star, 1e-15));
    CHECK(ts[0] != sc->t_star);
    CHECK(std::isnan(ts[1]));
    f.close();
    std::remove(path.c_str());
    // A dimensionless scene stores no scales.
    {
        io::Handle g = io::create_file(path);
        io::write_scales_h5(g, io::parse_scene("[model]\nk = 0.9\n", "<t>"));
        CHECK_FALSE(io::read_scales_h5(g));
    }
    std::remove(path.c_str());
}
