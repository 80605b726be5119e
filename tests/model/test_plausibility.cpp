// Plausibility of [physical] inputs (model/plausibility.hpp, issue 15): the documented bronze bush
// passes; a unit slip is an error naming its key and the slip; K_w = 0 and kappa = 0 stay legal;
// an uncertain input is judged by its 0.1 % / 99.9 % quantiles; a failed joint bound names the key
// farthest from its plausible range and lists every key of the bound.
#include "tribomc/model/plausibility.hpp"

#include <catch2/catch.hpp>

#include <string>

#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"

using namespace tribomc;
using namespace tribomc::model;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

Physical bronze() {  // ensembles/bronze-bush.toml
    Physical p;
    p.R1 = 0.02, p.R2 = 0.028, p.B2 = 6.285e-3, p.k2 = 1e7, p.Omega = 40, p.Delta_phi = 2e-3, p.F0 = 0.08;
    p.kappa = 2.5e-3, p.V_min = 2.4, p.E1 = 210e9, p.nu1 = 0.3, p.U0 = 0.2e-6, p.alpha1 = 12e-6, p.lambda1 = 45;
    p.a1 = 1.2e-5, p.alpha_T = 22500, p.eta = 0.5, p.K_w = 1e-15, p.phi2_0 = -2e-3, p.omega2_0 = 0;
    return p;
}

std::string error_of(const Physical& p, const PlausibilityInputs& in = {}) {
    try {
        validate_physical_keys(p);
        check_plausible_keys(p, in);
        validate_physical(p);
        check_plausible_derived(p, in);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("The documented bronze bush is plausible, and so is switching wear and weakening off", "[plausibility]") {
    CHECK(error_of(bronze()).empty());
    Physical p = bronze();
    p.K_w = 0.0;
    p.kappa = 0.0;
    p.k2 = 0.0;
    CHECK(error_of(p).empty());
}

TEST_CASE("A unit slip names its key, the plausible range and the likely slip", "[plausibility]") {
    struct Case {
        const char* key;
        double value;
        const char* expect;
    };
    const Case cases[] = {
        {"U0", 0.2, "physical.U0 = 0.2: an interference of 0.2 m (plausible: 1e-9 … 0.001 m; in mm? 0.2 mm = 0.0002 m; "
                    "in um? 0.2 um = 2e-7 m)"},
        {"R1", 20, "physical.R1 = 20: a shaft radius of 20 m (plausible: 0.001 … 1 m; in mm? 20 mm = 0.02 m)"},
        {"K_w", 1e-6, "physical.K_w = 1e-06: an Archard wear constant of 1e-6 m^2/N (plausible: 0, or 1e-19 … 1e-11 m^2/N; "
                      "in mm^3/(N*m)? 1e-06 mm^3/(N*m) = 1e-15 m^2/N"},
        {"Omega", 40000, "physical.Omega = 40000: a shaft speed of 40000 rad/s (plausible: 0.1 … 10000 rad/s; in rpm? "
                         "40000 rpm = 4188.79 rad/s)"},
        {"E1", 210, "physical.E1 = 210: a Young's modulus of 210 Pa (plausible: 1e9 … 1e12 Pa; in GPa? 210 GPa = 2.1e11 Pa)"},
        {"a1", 12, "physical.a1 = 12: a thermal diffusivity of 12 m^2/s (plausible: 1e-8 … 0.0002 m^2/s; in mm^2/s? "
                   "12 mm^2/s = 1.2e-5 m^2/s)"},
    };
    for (const auto& c : cases) {
        Physical p = bronze();
        set_physical(p, c.key, c.value);
        INFO(c.key);
        CHECK_THAT(error_of(p), StartsWith(c.expect));
        CHECK_THAT(error_of(p), Contains(std::string("physical.unchecked = [\"") + c.key + "\"]"));
        PlausibilityInputs in;  // vouched for: only the model's own conditions remain
        in.unchecked = {c.key};
        CHECK_THAT(error_of(p, in), !StartsWith(std::string("physical.") + c.key + " = " + format_number(c.value) + ": a"));
    }
}

TEST_CASE("An uncertain input is judged by its 0.1 % and 99.9 % quantiles", "[plausibility]") {
    PlausibilityInputs in;
    in.quantiles["K_w"] = {2.0e-16, 5.0e-15};  // a lognormal around 1e-15 (sigma = ln 3 / 2)
    CHECK(error_of(bronze(), in).empty());
    in.quantiles["K_w"] = {9.4e-20, 1.1e-11};
    CHECK_THAT(error_of(bronze(), in), StartsWith("uncertain.K_w: the 0.1 % quantile of its distribution, 9.4e-20 m^2/N"));
    in.quantiles["K_w"] = {1e-16, 3e-11};
    CHECK_THAT(error_of(bronze(), in), StartsWith("uncertain.K_w: the 99.9 % quantile of its distribution, 3e-11 m^2/N"));
    in.unchecked = {"K_w"};
    CHECK(error_of(bronze(), in).empty());
}

TEST_CASE("Single-key ranges come before joint bounds, and a joint bound names its keys by distance", "[plausibility]") {
    Physical p = bronze();
    p.R1 = 20;  // V0 = 800 m/s > V_min too: the single-key range is reported first
    CHECK_THAT(error_of(p), StartsWith("physical.R1 = 20: a shaft radius"));
    PlausibilityInputs in;
    in.unchecked = {"R1"};
    CHECK_THAT(error_of(p, in), StartsWith("physical.R1 = 20: V0 = Omega*R1 = 800 m/s is above physical.V_min = 2.4 m/s; "
                                           "the keys it is formed from, farthest from their plausible range first: "
                                           "R1 = 20 m (1.3 decades above 0.001 … 1 m), Omega = 40 rad/s (plausible), "
                                           "V_min = 2.4 m/s (plausible)"));
    CHECK_THAT(error_of(p, in), Contains("(allowed: R1 < V_min/Omega = 0.06 m"));
    // All keys plausible: the formula's order, Omega first, with what Omega must satisfy.
    Physical q = bronze();
    q.Omega = 200;
    CHECK_THAT(error_of(q), StartsWith("physical.Omega = 200: V0 = Omega*R1 = 4 m/s is above"));
    CHECK_THAT(error_of(q), Contains("(allowed: Omega < V_min/R1 = 120 rad/s"));
    // A derived plausible range: each key plausible, their ratio not.
    Physical r = bronze();
    r.U0 = 5e-4;
    CHECK_THAT(error_of(r), StartsWith("physical.U0 = 0.0005: U0/R1 = 0.025 is not plausible as an interference strain"));
    Physical b = bronze();
    b.B2 = 6.285;  // kg*m for a bronze ring 1000 times denser than any metal
    CHECK_THAT(error_of(b), StartsWith("physical.B2 = 6.285: 2*B2/(pi*(R2^4 - R1^4)) = 8.8004e6 is not plausible"));
}
