#include "tribomc/model/errors.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tribomc {

// what() must stay one line whatever the user typed (a --set value or a key may contain a
// newline or other control bytes): those are shown escaped, as \n, \r, \t or \xNN.
static std::string one_line(std::string s) {
    std::string out;
    out.reserve(s.size());
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u >= 0x20 && u != 0x7f) out += c;
        else if (c == '\n') out += "\\n";
        else if (c == '\r') out += "\\r";
        else if (c == '\t') out += "\\t";
        else out += fmt::format("\\x{:02x}", u);
    }
    return out;
}

static std::string make_message(const std::string& key, const std::string& value, const std::string& allowed,
                                const std::string& detail) {
    std::string m = key.empty() ? std::string() : key;
    if (!value.empty()) m += (m.empty() ? "" : " = ") + value;
    if (!detail.empty()) m += (m.empty() ? "" : ": ") + detail;
    if (!allowed.empty()) m += " (allowed: " + allowed + ")";
    return m;
}

ConfigError::ConfigError(std::string key, std::string value, std::string allowed, std::string detail)
    : std::runtime_error(make_message(one_line(key), one_line(value), one_line(allowed), one_line(detail))),
      key_(one_line(std::move(key))), value_(one_line(std::move(value))), allowed_(one_line(std::move(allowed))) {}

std::string format_number(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return fmt::format("{}", x);  // shortest round-trip representation
}

}  // namespace tribomc
