// The analysis post-pass (issue 5): /sensitivity entries from a design's rows, dropping failed
// rows, leaving undefined statistics out, the regime map and bifurcation from a result file, and the
// finiteness check of write_entries. No MPI: files are written serially.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>

#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/ensemble/sensitivity_pass.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/test_models.hpp"
#include "tribomc/solver/result.hpp"
#include "tribomc/uq/design.hpp"

using namespace tribomc;
using namespace tribomc::ensemble;
using Catch::Matchers::WithinAbs;

namespace {

std::string temp_path(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("tribomc_test_sp_") + name)).string();
}

uq::DistributionSpec uniform(const std::string& name, double lo, double hi) {
    uq::DistributionSpec s;
    s.name = name;
    s.kind = uq::DistKind::Uniform;
    s.lower = lo;
    s.upper = hi;
    return s;
}

std::map<std::string, const SummaryEntry*> by_path(const std::vector<SummaryEntry>& e) {
    std::map<std::string, const SummaryEntry*> m;
    for (const auto& x : e) m[x.path] = &x;
    return m;
}

struct IshigamiRun {
    std::unique_ptr<uq::Design> design;
    std::vector<double> X, y;
};

IshigamiRun ishigami_rows(long N, std::uint64_t seed) {
    uq::DesignSpec ds;
    ds.kind = uq::DesignKind::Saltelli;
    ds.samples = N;
    ds.seed = seed;
    const double pi = std::numbers::pi;
    IshigamiRun r;
    r.design = std::make_unique<uq::Design>(ds, std::vector<uq::DistributionSpec>{uniform("x1", -pi, pi), uniform("x2", -pi, pi),
                                                                                  uniform("x3", -pi, pi)});
    r.X.resize(static_cast<std::size_t>(r.design->size()) * 3);
    r.design->rows(0, r.design->size(), r.X.data());
    for (long i = 0; i < r.design->size(); ++i)
        r.y.push_back(model::ishigami(r.X[3 * i], r.X[3 * i + 1], r.X[3 * i + 2], 7.0, 0.1));
    return r;
}

}  // namespace

TEST_CASE("Sobol entries of Ishigami rows cover the analytic indices and rank x1, x2, x3 by ST") {
    const IshigamiRun r = ishigami_rows(4096, 3);
    uq::SensitivitySpec spec;
    spec.bootstrap = 200;
    const auto e = sensitivity_entries("y", {"x1", "x2", "x3"}, *r.design, spec, r.X, r.y);
    const auto m = by_path(e);
    const model::AnalyticIndices a = model::ishigami_indices(7.0, 0.1);
    REQUIRE(m.count("sensitivity/y/S1"));
    REQUIRE(m.count("sensitivity/y/ST_ci"));
    const auto& S1 = m.at("sensitivity/y/S1")->d;
    const auto& ST = m.at("sensitivity/y/ST")->d;
    const auto& S1ci = m.at("sensitivity/y/S1_ci")->d;
    const auto& STci = m.at("sensitivity/y/ST_ci")->d;
    REQUIRE(m.at("sensitivity/y/S1_ci")->shape == std::vector<hsize_t>{3, 2});
    for (int i = 0; i < 3; ++i) {
        // The 95 % intervals hold the exact values (widened by their own width for the 5 % tail).
        const double w1 = S1ci[2 * i + 1] - S1ci[2 * i], wt = STci[2 * i + 1] - STci[2 * i];
        CHECK(w1 > 0);
        CHECK(w1 < 0.08);
        CHECK_THAT(S1[i], WithinAbs(a.S1[i], w1));
        CHECK_THAT(ST[i], WithinAbs(a.ST[i], wt));
    }
    CHECK(m.at("sensitivity/y/ranking")->i == std::vector<std::int64_t>{0, 1, 2});
    CHECK(m.at("sensitivity/y/ranking_method")->s == std::vector<std::string>{"ST"});
    CHECK(m.at("sensitivity/y/sobol_n_used")->i == std::vector<std::int64_t>{4096});
    CHECK(m.at("sensitivity/y/names")->s == std::vector<std::string>{"x1", "x2", "x3"});
    // Spearman and PRCC come from the A and B rows only (2N of them).
    CHECK(m.at("sensitivity/y/correlation_n")->i == std::vector<std::int64_t>{2 * 4096});
    CHECK(m.count("sensitivity/y/undefined") == 0);
    for (const auto& x : e) CHECK(x.finite());
}

TEST_CASE("A failed row drops its whole base index from the Sobol estimate and is counted") {
    IshigamiRun r = ishigami_rows(256, 5);
    r.y[5 * 7 + 3] = NAN;   // base index 7, row A_B^1
    r.y[5 * 100 + 0] = NAN; // base index 100, row A
    uq::SensitivitySpec spec;
    spec.bootstrap = 20;
    const auto m_e = sensitivity_entries("y", {"x1", "x2", "x3"}, *r.design, spec, r.X, r.y);
    const auto m = by_path(m_e);
    CHECK(m.at("sensitivity/y/sobol_n_used")->i == std::vector<std::int64_t>{254});
    CHECK(m.at("sensitivity/y/sobol_n_dropped")->i == std::vector<std::int64_t>{2});
    // Correlations drop the failed A row only (the A_B^1 row is not a draw).
    CHECK(m.at("sensitivity/y/correlation_n")->i == std::vector<std::int64_t>{2 * 256 - 1});
}

TEST_CASE("A constant output stores no indices, says why, and every stored number is finite") {
    IshigamiRun r = ishigami_rows(64, 1);
    std::fill(r.y.begin(), r.y.end(), 2.5);
    uq::SensitivitySpec spec;
    spec.bootstrap = 10;
    const auto e = sensitivity_entries("c", {"x1", "x2", "x3"}, *r.design, spec, r.X, r.y);
    const auto m = by_path(e);
    CHECK(m.count("sensitivity/c/S1") == 0);
    CHECK(m.count("sensitivity/c/ST") == 0);
    CHECK(m.count("sensitivity/c/spearman") == 0);
    CHECK(m.count("sensitivity/c/ranking") == 0);
    REQUIRE(m.count("sensitivity/c/undefined"));
    const auto& why = m.at("sensitivity/c/undefined")->s;
    CHECK(why.front().rfind("S1: zero output variance", 0) == 0);
    CHECK(why.back().rfind("ranking:", 0) == 0);
    for (const auto& x : e) CHECK(x.finite());
}

TEST_CASE("Without bootstrap the Sobol point estimates are stored and their intervals are not") {
    const IshigamiRun r = ishigami_rows(256, 2);
    uq::SensitivitySpec spec;
    spec.bootstrap = 0;
    const auto m_e = sensitivity_entries("y", {"x1", "x2", "x3"}, *r.design, spec, r.X, r.y);
    const auto m = by_path(m_e);
    CHECK(m.count("sensitivity/y/S1"));
    CHECK(m.count("sensitivity/y/S1_ci") == 0);
    CHECK(m.count("sensitivity/y/negative_significant") == 0);
    const auto& why = m.at("sensitivity/y/undefined")->s;
    CHECK(why.front() == "S1_ci: no bootstrap (sensitivity.bootstrap = 0)");
}

TEST_CASE("Morris rows give mu_star in proportion to a linear model's slopes and rank by it") {
    uq::DesignSpec ds;
    ds.kind = uq::DesignKind::Morris;
    ds.levels = 4;
    ds.trajectories = 12;
    ds.seed = 9;
    const uq::Design design(ds, {uniform("a", 0, 1), uniform("b", 0, 2), uniform("c", 0, 1)});
    std::vector<double> X(static_cast<std::size_t>(design.size()) * 3), y;
    design.rows(0, design.size(), X.data());
    for (long i = 0; i < design.size(); ++i) y.push_back(0.5 * X[3 * i] + 3.0 * X[3 * i + 1] - 1.0 * X[3 * i + 2]);
    uq::SensitivitySpec spec;
    const auto m_e = sensitivity_entries("y", {"a", "b", "c"}, design, spec, X, y);
    const auto m = by_path(m_e);
    // An elementary effect is per unit-cube step: slope × the input's range.
    const auto& mu = m.at("sensitivity/y/mu_star")->d;
    CHECK_THAT(mu[0], WithinAbs(0.5, 1e-12));
    CHECK_THAT(mu[1], WithinAbs(6.0, 1e-12));
    CHECK_THAT(mu[2], WithinAbs(1.0, 1e-12));
    CHECK_THAT(m.at("sensitivity/y/sigma")->d[1], WithinAbs(0.0, 1e-12));
    CHECK(m.at("sensitivity/y/ranking")->i == std::vector<std::int64_t>{1, 2, 0});
    CHECK(m.at("sensitivity/y/ranking_method")->s == std::vector<std::string>{"mu_star"});
    CHECK(m.count("sensitivity/y/S1") == 0);
}

TEST_CASE("settled_impact_speeds keeps |v| of the impacts in the window, the last 64 at most") {
    std::vector<double> tau, vb;
    std::vector<int> kind;
    for (int e = 0; e < 200; ++e) {
        tau.push_back(e * 0.5);
        kind.push_back(e % 3 == 0 ? static_cast<int>(solver::EventKind::StickBegin) : static_cast<int>(solver::EventKind::Impact));
        vb.push_back(e % 2 ? -(1.0 + e) : (1.0 + e));
    }
    const auto few = settled_impact_speeds(tau, kind, vb, 95.0);  // events 190..199, impacts among them
    std::vector<double> expect;
    for (int e = 190; e < 200; ++e)
        if (e % 3 != 0) expect.push_back(1.0 + e);
    CHECK(few == expect);
    const auto many = settled_impact_speeds(tau, kind, vb, 0.0);
    REQUIRE(many.size() == static_cast<std::size_t>(kBifurcationMaxImpacts));
    CHECK(many.back() == 200.0);
    for (double v : many) CHECK(v > 0);
    CHECK_THROWS_AS(settled_impact_speeds(tau, kind, std::vector<double>{1.0}, 0.0), std::invalid_argument);
}

TEST_CASE("write_entries leaves out non-finite entries and writes string entries, and pack keeps strings") {
    const std::string path = temp_path("entries.h5");
    std::filesystem::remove(path);
    std::vector<SummaryEntry> e(4);
    e[0].path = "summary/a/mean";
    e[0].shape = {0};
    e[0].d = {1.5};
    e[1].path = "summary/a/std";
    e[1].shape = {0};
    e[1].d = {NAN};
    e[2].path = "sensitivity/a/prcc";
    e[2].d = {0.5, INFINITY};
    e[3].path = "sensitivity/a/names";
    e[3].s = {"k", "eps"};
    e[3].is_string = true;
    const auto back = unpack(pack(e));
    REQUIRE(back.size() == 4);
    CHECK(back[3].is_string);
    CHECK(back[3].s == e[3].s);
    CHECK_FALSE(back[1].finite());
    {
        io::Handle f = io::create_file(path);
        CHECK(write_entries(f, back) == 2);
    }
    io::Handle f = io::open_file(path, false);
    CHECK(io::exists(f, "summary/a/mean"));
    CHECK_FALSE(io::exists(f, "summary/a/std"));
    CHECK_FALSE(io::exists(f, "sensitivity/a/prcc"));
    CHECK(io::read_strings(f, "sensitivity/a/names") == e[3].s);
}

namespace {

/// A serially written result file for a bush scene: rows from the scene's design, scalars and
/// classes from a rule instead of the solver (the pass only reads columns).
std::string write_file(const char* name, const std::string& scene_text,
                       const std::function<void(double k, double* scalars, int& status, int& orbit)>& rule) {
    const std::string path = temp_path(name);
    std::filesystem::remove(path);
    const io::Scene scene = io::parse_scene(scene_text, "<test>");
    const uq::Design design(scene.design, scene.uncertain);
    Layout L;
    L.n = design.size();
    L.inputs = design.names();
    L.scalars = {"p_max", "v_impact_max"};
    FileMeta meta;
    meta.scene = scene.text;
    meta.design = uq::design_kind_name(design.kind());
    create_result_file(path, L, meta);
    io::Handle f = io::open_file(path, true);
    const std::size_t n = static_cast<std::size_t>(L.n), d = static_cast<std::size_t>(L.d());
    std::vector<double> X(n * d), p(n), v(n);
    std::vector<std::int8_t> st(n), ob(n);
    design.rows(0, L.n, X.data());
    const std::size_t kcol = static_cast<std::size_t>(std::find(L.inputs.begin(), L.inputs.end(), "k") - L.inputs.begin());
    REQUIRE(kcol < d);
    for (std::size_t i = 0; i < n; ++i) {
        double s[2];
        int status = 0, orbit = 0;
        rule(X[i * d + kcol], s, status, orbit);
        p[i] = s[0];
        v[i] = s[1];
        st[i] = static_cast<std::int8_t>(status);
        ob[i] = static_cast<std::int8_t>(orbit);
    }
    io::write_rows(io::open_dataset(f, "inputs/values"), H5T_NATIVE_DOUBLE, 0, L.n, X.data());
    io::write_rows(io::open_dataset(f, "samples/p_max"), H5T_NATIVE_DOUBLE, 0, L.n, p.data());
    io::write_rows(io::open_dataset(f, "samples/v_impact_max"), H5T_NATIVE_DOUBLE, 0, L.n, v.data());
    io::write_rows(io::open_dataset(f, "samples/orbit"), orbit_enum_type(), 0, L.n, ob.data());
    io::write_rows(io::open_dataset(f, "samples/status"), H5T_NATIVE_INT8, 0, L.n, st.data());
    return path;
}

constexpr int kP1 = static_cast<int>(solver::OrbitClass::P1_slip);
constexpr int kStick = static_cast<int>(solver::OrbitClass::P1_stick);
constexpr int kFailedClass = static_cast<int>(solver::OrbitClass::failed);

}  // namespace

TEST_CASE("The post-pass of a file adds /sensitivity for scalars and varying class indicators, and /regime") {
    const std::string scene = R"(
[uncertain.k]
distribution = "uniform"
lower = 0.9
upper = 1.0
[uncertain.eps]
distribution = "uniform"
lower = 0.005
upper = 0.015
[design]
kind = "mc"
samples = 400
seed = 3
[regime]
inputs = ["k", "eps"]
bins = [2, 2]
)";
    // Stick below k = 0.95, slip above; one failed sample; p_max rises with k only.
    int calls = 0;
    const std::string path = write_file("mc.h5", scene, [&](double k, double* s, int& status, int& orbit) {
        s[0] = 1.0 + k;
        s[1] = 2.0;
        status = calls++ == 17 ? 1 : 0;
        orbit = status ? kFailedClass : (k < 0.95 ? kStick : kP1);
    });
    io::Handle f = io::open_file(path, false);
    const Layout L = read_layout(f);
    const auto e = postpass(f, L, {0, 1}, {}, PostpassOptions{});
    const auto m = by_path(e);
    // Scalars, and the two classes that occur (not the failed one, not the absent ones).
    CHECK(m.count("sensitivity/p_max/spearman"));
    CHECK(m.count("sensitivity/orbit:P1_slip/prcc"));
    CHECK(m.count("sensitivity/orbit:P1_stick/prcc"));
    CHECK(m.count("sensitivity/orbit:failed/names") == 0);
    CHECK(m.count("sensitivity/orbit:P2_slip/names") == 0);
    // p_max = 1 + k: Spearman 1 with k, ranked first (inputs in canonical order: eps, k).
    REQUIRE(L.inputs == std::vector<std::string>{"eps", "k"});
    CHECK_THAT(m.at("sensitivity/p_max/spearman")->d[1], WithinAbs(1.0, 1e-12));
    // PRCC of eps is undefined (p_max is exactly a function of k): the array is not stored, but the
    // ranking still orders the defined scores, NaN last.
    CHECK(m.count("sensitivity/p_max/prcc") == 0);
    CHECK(m.at("sensitivity/p_max/ranking")->i == std::vector<std::int64_t>{1, 0});
    CHECK(m.at("sensitivity/orbit:P1_slip/spearman")->d[1] > 0.8);
    // A constant v_impact_max: nothing estimated, the reason stored.
    CHECK(m.count("sensitivity/v_impact_max/spearman") == 0);
    CHECK(m.count("sensitivity/v_impact_max/undefined"));
    // Regime map 2 × 2 over (k, eps), k-major: stick in the low-k cells, slip in the high-k cells.
    REQUIRE(m.count("regime/most_likely"));
    CHECK(m.at("regime/most_likely")->shape == std::vector<hsize_t>{2, 2});
    CHECK(m.at("regime/most_likely")->i == std::vector<std::int64_t>{kStick, kStick, kP1, kP1});
    std::int64_t total = 0;
    for (auto t : m.at("regime/total")->i) total += t;
    CHECK(total == 400);  // the failed sample is in the map, as class `failed`
    for (double pr : m.at("regime/probability")->d) CHECK((pr > 0.5 && pr <= 1.0));
    CHECK(m.at("regime/inputs")->s == std::vector<std::string>{"k", "eps"});
    CHECK(m.count("regime/edges_k"));
    // Items are shared by scalar ownership: a rank holding only scalar 1 gets every odd item.
    const auto part_e = postpass(f, L, {1}, {}, PostpassOptions{});
    const auto part = by_path(part_e);
    CHECK(part.count("sensitivity/p_max/names") == 0);
    CHECK(part.count("sensitivity/v_impact_max/names") == 1);
}

TEST_CASE("A grid in k gives a bifurcation entry and correlations over the swept input only") {
    const std::string scene = R"(
[uncertain.k]
distribution = "uniform"
lower = 0.9
upper = 1.0
[uncertain.eps]
distribution = "uniform"
lower = 0.005
upper = 0.015
[design]
kind = "grid"
points = [11]
inputs = ["k"]
)";
    const std::string path = write_file("grid.h5", scene, [&](double k, double* s, int& status, int& orbit) {
        s[0] = k * k;
        s[1] = 3.0 * k;
        status = 0;
        orbit = kP1;
    });
    io::Handle f = io::open_file(path, false);
    const Layout L = read_layout(f);
    const auto m_e = postpass(f, L, {0, 1}, {}, PostpassOptions{});
    const auto m = by_path(m_e);
    CHECK(m.at("sensitivity/p_max/names")->s == std::vector<std::string>{"k"});
    CHECK_THAT(m.at("sensitivity/p_max/spearman")->d.at(0), WithinAbs(1.0, 1e-12));
    REQUIRE(m.count("bifurcation/k"));
    CHECK(m.at("bifurcation/k")->d.size() == 11);
    CHECK_THAT(m.at("bifurcation/k")->d.front(), WithinAbs(0.9, 1e-15));
    CHECK(m.at("bifurcation/offsets")->i.size() == 12);
    CHECK(m.at("bifurcation/source")->s == std::vector<std::string>{"v_impact_max"});
    CHECK_THAT(m.at("bifurcation/v_impact")->d.back(), WithinAbs(3.0, 1e-12));
}

TEST_CASE("bifurcation_entries recomputes the diagram from the file alone, from /events once they exist") {
    const std::string scene = R"(
[uncertain.k]
distribution = "uniform"
lower = 0.9
upper = 1.0
[solver]
horizon = 10.0
[classify]
window = 4.0
[design]
kind = "grid"
points = [3]
)";
    const std::string path = write_file("grid_events.h5", scene, [&](double k, double* s, int& status, int& orbit) {
        s[0] = 1.0;
        s[1] = k;
        status = 0;
        orbit = kP1;
    });
    {
        io::Handle f = io::open_file(path, false);
        const auto e = bifurcation_entries(f);
        const auto m = by_path(e);
        CHECK(m.at("bifurcation/source")->s == std::vector<std::string>{"v_impact_max"});
        CHECK(m.at("bifurcation/v_impact")->d.size() == 3);
    }
    {
        // Sample s has impacts at tau = 1 (transient) and at 7, 8 (settled: window [6, 10]).
        io::Handle f = io::open_file(path, true);
        std::vector<std::int64_t> off = {0, 3, 6, 9};
        std::vector<double> tau, vb;
        std::vector<std::int8_t> kind;
        for (int s = 0; s < 3; ++s)
            for (double t : {1.0, 7.0, 8.0}) {
                tau.push_back(t);
                vb.push_back(-(t + 10.0 * s));
                kind.push_back(static_cast<std::int8_t>(solver::EventKind::Impact));
            }
        io::write_vector(f, "events/offsets", off);
        io::write_vector(f, "events/tau", tau);
        io::write_vector(f, "events/v_before", vb);
        io::Handle kt(H5Tenum_create(H5T_NATIVE_INT8), io::Handle::Kind::Datatype, "enum");
        const std::int8_t v0 = 0;
        H5Tenum_insert(kt, "impact", &v0);
        io::Handle ds = io::create_dataset(f, "events/kind", kt, {9}, nullptr);
        io::write_rows(ds, kt, 0, 9, kind.data());
    }
    io::Handle f = io::open_file(path, false);
    const auto e = bifurcation_entries(f);
    const auto m = by_path(e);
    CHECK(m.at("bifurcation/source")->s == std::vector<std::string>{"events"});
    CHECK(m.at("bifurcation/offsets")->i == std::vector<std::int64_t>{0, 2, 4, 6});
    CHECK(m.at("bifurcation/v_impact")->d == std::vector<double>{7, 8, 17, 18, 27, 28});
}
