// Result-file helpers for scenes in physical units (issue 7): scales as root attributes with
// units, /inputs_dimensionless mapped row by row from /inputs/values, each row's own scales in
// /physical/scales (and still read from /inputs_dimensionless, where older files have them).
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
    const auto ts = io::read_doubles(f, "physical/scales/t_star");
    CHECK_FALSE(io::exists(f, "inputs_dimensionless/t_star"));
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

TEST_CASE("Per-sample scales: every scale a column, read back per row for result conversion", "[io][physical][h5]") {
    // Omega and U0 uncertain: t*, V*, E* (through f0 and P*), P*, T* and U0 all differ per row.
    const std::string scene_text = std::string(R"(
[model]
k = 0.987
[physical]
R1 = 0.02
R2 = 0.028
B2 = 6.285e-3
k2 = 1.0e7
Delta_phi = 2.0e-3
F0 = 0.08
kappa = 2.5e-3
V_min = 2.4
E1 = 210.0e9
nu1 = 0.3
alpha1 = 12.0e-6
lambda1 = 45.0
a1 = 1.2e-5
alpha_T = 22500.0
eta = 0.5
[uncertain.Omega]
distribution = "uniform"
lower = 30.0
upper = 50.0
[uncertain.U0]
distribution = "uniform"
lower = 1.0e-7
upper = 3.0e-7
)");
    const io::Scene s = io::parse_scene(scene_text, "<t>");
    const std::string path = "test_physical_h5_scales.h5";
    const std::vector<std::string> names = s.input_names();
    REQUIRE(names == std::vector<std::string>{"Omega", "U0"});
    const double nan = std::nan("");
    const std::vector<double> rows = {32.0, 1.5e-7, 48.0, 2.8e-7, nan, nan};
    std::vector<model::Scales> recomputed;
    {
        io::Handle f = io::create_file(path);
        io::write_attr(f, "n_samples", std::int64_t{3});
        io::write_strings(f, "inputs/names", names);
        io::Handle in = io::create_dataset(f, "inputs/values", H5T_IEEE_F64LE, {3, 2}, &nan);
        io::write_rows(in, H5T_NATIVE_DOUBLE, 0, 3, rows.data());
        in.close();
        CHECK_FALSE(io::has_sample_scales_h5(f));  // no root scales yet
        io::write_scales_h5(f, s);
        CHECK_FALSE(io::has_sample_scales_h5(f));  // root scales, no columns
        recomputed = io::sample_scales_h5(f, s, 0, 3);  // from /inputs through the scene's map
        io::write_inputs_dimensionless_h5(f, s);
    }
    io::Handle f = io::open_file(path, false);
    REQUIRE(io::has_sample_scales_h5(f));
    for (const char* c : io::kScaleAttrs) {
        INFO(c);
        CHECK(io::exists(f, std::string("physical/scales/") + c));
    }
    {
        io::Handle d = io::open_dataset(f, "physical/scales/T_star");
        CHECK(io::read_attr_string(d, "unit") == "K");
    }
    const auto sc = io::read_sample_scales_h5(f, 0, 3);
    REQUIRE(sc.size() == 3);
    for (int i = 0; i < 2; ++i) {
        model::Physical ph = *s.physical;
        ph.Omega = rows[2 * i];
        ph.U0 = rows[2 * i + 1];
        const model::Scales want = model::scales(ph);
        // Hand values of P* and T* at this row's U0: E1*U0/((1-2nu1)(1+nu1)R1), U0/(alpha1(1+nu1)R1).
        CHECK_THAT(sc[i].P_star, WithinRel(210.0e9 * ph.U0 / (0.4 * 1.3 * 0.02), 1e-14));
        CHECK_THAT(sc[i].T_star, WithinRel(ph.U0 / (12.0e-6 * 1.3 * 0.02), 1e-14));
        for (double model::Scales::*m : {&model::Scales::t_star, &model::Scales::V_star, &model::Scales::E_star,
                                         &model::Scales::U0, &model::Scales::t_T, &model::Scales::V0,
                                         &model::Scales::f0, &model::Scales::Delta_phi})
            CHECK(sc[i].*m == want.*m);
        // Converting a row's result uses the row's scale, not the nominal one.
        CHECK(model::result_unit("p_max", sc[i]).factor == want.P_star);
        CHECK(model::result_unit("v_impact_max", sc[i]).factor == want.Delta_phi / want.t_star);
    }
    CHECK(sc[0].t_star != sc[1].t_star);
    CHECK(sc[0].P_star != io::nominal_scales(s)->P_star);
    CHECK(std::isnan(sc[2].P_star));  // not run
    CHECK(std::isnan(sc[2].t_star));
    // A file without the columns gets the same scales recomputed from /inputs.
    REQUIRE(recomputed.size() == 3);
    for (std::size_t i = 0; i < 2; ++i)
        for (const auto m : {&model::Scales::t_star, &model::Scales::P_star, &model::Scales::T_star, &model::Scales::U0,
                             &model::Scales::V_star, &model::Scales::E_star})
            CHECK(recomputed[i].*m == sc[i].*m);
    CHECK(std::isnan(recomputed[2].P_star));
    CHECK(io::sample_scales_h5(f, s, 0, 3)[1].P_star == sc[1].P_star);  // with columns: read
    const auto one = io::read_sample_scales_h5(f, 1, 1);  // an offset row
    REQUIRE(one.size() == 1);
    CHECK(one[0].P_star == sc[1].P_star);
    f.close();
    // A file written before /physical/scales holds the columns in /inputs_dimensionless: read alike.
    {
        io::Handle g = io::open_file(path, true);
        for (const char* c : io::kScaleAttrs)
            io::check(H5Lmove(g, (std::string("physical/scales/") + c).c_str(), g,
                              (std::string("inputs_dimensionless/") + c).c_str(), H5P_DEFAULT, H5P_DEFAULT),
                      "H5Lmove");
        io::unlink(g, "physical");
    }
    io::Handle old = io::open_file(path, false);
    REQUIRE(io::has_sample_scales_h5(old));
    const auto so = io::read_sample_scales_h5(old, 0, 3);
    for (std::size_t i = 0; i < 2; ++i) CHECK((so[i].P_star == sc[i].P_star && so[i].t_star == sc[i].t_star));
    old.close();
    std::remove(path.c_str());
}
