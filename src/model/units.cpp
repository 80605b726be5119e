// Quantities with units (units.hpp).
#include "tribomc/model/units.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "tribomc/model/errors.hpp"

namespace tribomc::model {

const std::vector<UnitDef>& unit_table() {
    static const std::vector<UnitDef> t = {
        {"K", "K", 0},        {"Pa", "Pa", 0},      {"kPa", "Pa", 3},   {"MPa", "Pa", 6},   {"GPa", "Pa", 9},
        {"m", "m", 0},        {"mm", "m", -3},      {"um", "m", -6},    {"nm", "m", -9},    {"s", "s", 0},
        {"ms", "s", -3},      {"us", "s", -6},      {"rad/s", "rad/s", 0}, {"J/m", "J/m", 0},
    };
    return t;
}

std::string units_of(const std::string& base) {
    std::string s;
    for (const auto& u : unit_table())
        if (u.base == base) s += (s.empty() ? "" : ", ") + u.name;
    return s;
}

std::string Quantity::text() const { return format_number(value) + " " + unit; }

std::string trim_blanks(const std::string& s) {
    std::size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

namespace {

// "µ" (U+00B5, and the Greek mu U+03BC) is written "u" in the table.
std::string ascii_micro(std::string u) {
    for (const char* mu : {"\xc2\xb5", "\xce\xbc"})
        if (u.rfind(mu, 0) == 0) u.replace(0, 2, 1, 'u');
    return u;
}

// The number's text with its decimal exponent shifted by `shift`: "1.5e-3" shifted by 6 is
// "1.5e3", read by strtod, so "0.1 um" is exactly the double nearest 1e-7 (not 0.1 * 1e-6).
double shifted(const std::string& number, int shift) {
    std::string mant = number;
    long e = 0;
    const std::size_t at = number.find_first_of("eE");
    if (at != std::string::npos) {
        mant = number.substr(0, at);
        e = std::strtol(number.c_str() + at + 1, nullptr, 10);
    }
    return std::strtod(fmt::format("{}e{}", mant, e + shift).c_str(), nullptr);
}

}  // namespace

bool parse_quantity(const std::string& text, Quantity& q, std::string& why) {
    const std::string t = trim_blanks(text);
    const char* begin = t.c_str();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(begin, &end);
    if (end == begin) {
        why = "no number before the unit";
        return false;
    }
    const std::string number(begin, static_cast<const char*>(end));
    if (!std::isfinite(x) || errno == ERANGE || number.find_first_of("xXnNiI") != std::string::npos) {
        why = "not a finite decimal number";
        return false;
    }
    const std::string unit = ascii_micro(trim_blanks(std::string(end)));
    if (unit.empty()) {
        why = "no unit";
        return false;
    }
    for (const auto& u : unit_table())
        if (u.name == unit) {
            q.value = x;
            q.unit = u.name;
            q.base = u.base;
            q.si = shifted(number, u.exp10);
            return true;
        }
    why = fmt::format("unknown unit \"{}\"", unit);
    return false;
}

}  // namespace tribomc::model
