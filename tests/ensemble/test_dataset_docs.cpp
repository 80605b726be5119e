// The one table of dataset units and descriptions (src/ensemble/dataset_docs.cpp): every dataset
// name the solver and the ensemble write has an entry, with the units of its quantity.
#include <catch2/catch.hpp>

#include <string>

#include "tribomc/ensemble/dataset_docs.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/solver/result.hpp"

using namespace tribomc;
using ensemble::dataset_doc;

TEST_CASE("Every per-sample scalar of the solver has units and a description, also in /summary", "[ensemble][docs]") {
    for (const char* name : solver::scalar_names()) {
        INFO(name);
        const std::string n = name;
        const auto s = dataset_doc("/samples/" + n);
        REQUIRE(s);
        CHECK(s->units == "1");  // every model quantity is stored dimensionless
        CHECK(s->description.size() > 20);
        for (const char* member : {"mean", "std", "mean_ci", "quantiles", "histogram_edges"}) {
            const auto m = dataset_doc("/summary/" + n + "/" + member);
            REQUIRE(m);
            CHECK(m->units == s->units);
            CHECK(m->description.find(n) != std::string::npos);
        }
        CHECK(dataset_doc("/summary/" + n + "/n_valid")->units == "1");
        CHECK(dataset_doc("/summary/conditional/P2_slip/" + n + "/mean"));
    }
}

TEST_CASE("The datasets this round adds are in the table already", "[ensemble][docs]") {
    // Motion types (issue 14) and thermal runaway (issue 15): DESIGN.md's new names.
    for (const char* n : {"settled", "pattern", "cycle_drift", "tau_contact_lost", "tau_rest", "tau_first_stick",
                          "orbit_timeline", "tau_runaway", "runaway_rate", "thermal_gain_rest", "thermal_gain"}) {
        INFO(n);
        CHECK(dataset_doc(std::string("/samples/") + n));
    }
    for (const char* p : {"/summary/orbit_timeline/window_edges", "/summary/orbit_timeline/probability",
                          "/summary/orbit_timeline/probability_ci", "/summary/orbit_timeline/counts",
                          "/summary/orbit_timeline/n", "/summary/orbit/settled_counts",
                          "/summary/survival/rest/band_simultaneous", "/summary/survival/rest/n",
                          "/summary/survival/contact_lost/tau", "/summary/survival/rest/probability",
                          "/summary/survival/first_stick/probability_ci", "/summary/survival/runaway/probability"}) {
        INFO(p);
        CHECK(dataset_doc(p));
    }
    CHECK(dataset_doc("/summary/survival/rest/probability")->description.find("tau_rest") != std::string::npos);
}

TEST_CASE("Inputs: model parameters are dimensionless, physical keys carry their SI unit", "[ensemble][docs]") {
    CHECK(ensemble::input_units({"k", "eps", "x1"}) == std::vector<std::string>{"1", "1", "1"});
    for (const auto& k : model::physical_keys()) {
        INFO(k.name);
        CHECK(ensemble::input_units({k.name}).at(0) == k.unit);
    }
    CHECK(dataset_doc("/regime/edges_Omega")->units == "rad/s");
    CHECK(dataset_doc("/regime/edges_k")->units == "1");
    CHECK(dataset_doc("/bifurcation/k")->units == "1");
    CHECK(dataset_doc("/physical/scales/P_star")->units == "Pa");
    CHECK(dataset_doc("/inputs_dimensionless/t_star")->units == "s");  // files written before /physical/scales
}

TEST_CASE("A dataset the table does not know has no entry (the file test then fails on it)", "[ensemble][docs]") {
    CHECK_FALSE(dataset_doc("/samples/no_such_scalar"));
    CHECK_FALSE(dataset_doc("/summary/no_such_scalar/mean"));
    CHECK_FALSE(dataset_doc("/summary/p_max/no_such_statistic"));
    CHECK_FALSE(dataset_doc("/physical/scales/no_such_scale"));
    CHECK_FALSE(dataset_doc("/no_such_group/x"));
    CHECK(dataset_doc("/summary/p_max/exceed/1.5/probability")->description == "P(p_max > 1.5) over the ok samples that count with a value");
}
