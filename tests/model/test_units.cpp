// Quantities with units (model/units.hpp): a limit or a time as a user writes it, "1.6e-2 nm", is
// the double nearest to the decimal value they mean (1.6e-11), not 1.6e-2 * 1e-9.
#include "tribomc/model/units.hpp"

#include <catch2/catch.hpp>

#include <string>

using tribomc::model::parse_quantity;
using tribomc::model::Quantity;

namespace {
Quantity ok(const std::string& t) {
    Quantity q;
    std::string why;
    INFO(t);
    REQUIRE(parse_quantity(t, q, why));
    return q;
}
std::string why_not(const std::string& t) {
    Quantity q;
    std::string why;
    CHECK_FALSE(parse_quantity(t, q, why));
    return why;
}
}  // namespace

TEST_CASE("A quantity with a decimal prefix is the double nearest to its decimal value", "[units]") {
    CHECK(ok("0.1 um").si == 1e-7);
    CHECK(ok("1.6e-2 nm").si == 1.6e-11);
    CHECK(1.6e-2 * 1e-9 != 1.6e-11);  // 1.6000000000000003e-11: not what the user means
    CHECK(ok("6 MPa").si == 6e6);
    CHECK(ok("4.27 MPa").si == 4.27e6);
    CHECK(ok("1.6e-2 nm").si == 1.6e-11);
    CHECK(ok("12 K").si == 12.0);
    CHECK(ok("12K").si == 12.0);                 // the space is optional
    CHECK(ok("  0.5 s ").si == 0.5);
    CHECK(ok("20 ms").si == 0.02);
    CHECK(ok("250 us").si == 2.5e-4);
    CHECK(ok("250 \xc2\xb5s").si == 2.5e-4);    // µ (micro sign) as u
    CHECK(ok("3 \xce\xbcm").si == 3e-6);        // μ (Greek mu) as u
    CHECK(ok("-5 kPa").si == -5000.0);
    CHECK(ok("2 GPa").base == "Pa");
    CHECK(ok("0.1 um").text() == "0.1 um");
    CHECK(ok("1.6e-2 nm").text() == "0.016 nm");
    CHECK(ok("3 rad/s").base == "rad/s");
}

TEST_CASE("Text that is not NUMBER UNIT is refused with the reason", "[units]") {
    CHECK(why_not("12") == "no unit");
    CHECK(why_not("K") == "no number before the unit");
    CHECK(why_not("12 kK") == "unknown unit \"kK\"");
    CHECK(why_not("12 mps") == "unknown unit \"mps\"");
    CHECK(why_not("nan K") == "not a finite decimal number");
    CHECK(why_not("inf s") == "not a finite decimal number");
    CHECK(why_not("0x10 s") == "not a finite decimal number");
    CHECK(why_not("1e999 Pa") == "not a finite decimal number");
    CHECK(why_not("") == "no number before the unit");
}
