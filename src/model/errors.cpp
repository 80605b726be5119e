#include "tribomc/model/errors.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tribomc {

static std::string make_message(const std::string& key, const std::string& value, const std::string& allowed,
                                const std::string& detail) {
    std::string m = key.empty() ? std::string() : key;
    if (!value.empty()) m += (m.empty() ? "" : " = ") + value;
    if (!detail.empty()) m += (m.empty() ? "" : ": ") + detail;
    if (!allowed.empty()) m += " (allowed: " + allowed + ")";
    return m;
}

ConfigError::ConfigError(std::string key, std::string value, std::string allowed, std::string detail)
    : std::runtime_error(make_message(key, value, allowed, detail)),
      key_(std::move(key)), value_(std::move(value)), allowed_(std::move(allowed)) {}

std::string format_number(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return fmt::format("{}", x);  // shortest round-trip representation
}

}  // namespace tribomc
