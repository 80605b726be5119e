// Quantities written with a unit in scene files of physical scenes (docs/scenes.md "Units"):
// `outputs.exceed = { theta_max = "12 K" }`, `solver.horizon = "0.5 s"`. A small table of SI
// units and decimal prefixes, nothing more: every entry is a power of ten of its base unit, so a
// value converts to SI by shifting its decimal exponent (no rounding beyond strtod's).
#pragma once

#include <string>
#include <vector>

namespace tribomc::model {

/// One unit of the table: its spelling, the SI base unit it measures in ("K", "Pa", "m", "s",
/// "rad/s", "J/m") and the power of ten to that base (MPa: "Pa", 6).
struct UnitDef {
    std::string name, base;
    int exp10 = 0;
};
/// K; Pa, kPa, MPa, GPa; m, mm, um (µm), nm; s, ms, us (µs); rad/s; J/m.
const std::vector<UnitDef>& unit_table();
/// The units measuring in `base` (for messages: "K" → "K"; "Pa" → "Pa, kPa, MPa, GPa").
std::string units_of(const std::string& base);

/// A number with a unit, e.g. "6 MPa": value 6 as written, unit "MPa", base "Pa", si 6e6.
struct Quantity {
    double value = 0.0;  // as written
    std::string unit;    // the unit as written (µ spelled u)
    std::string base;    // its SI base unit
    double si = 0.0;     // the value in the base unit, correctly rounded (decimal exponent shifted)
    /// Shortest text that reads back the same: "12 K", "6 MPa", "0.1 um".
    std::string text() const;
};

/// `s` without leading and trailing white space (also for callers that split text around a quantity).
std::string trim_blanks(const std::string& s);

/// Parse "NUMBER UNIT" (space optional, a finite number, a unit of unit_table()). Returns false
/// with `why` ("no number", "unknown unit \"kK\"", ...) when the text is not one.
bool parse_quantity(const std::string& text, Quantity& q, std::string& why);

}  // namespace tribomc::model
