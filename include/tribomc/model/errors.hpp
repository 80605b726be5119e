// Configuration errors: thrown once, at load/validation time, never per sample.
#pragma once

#include <stdexcept>
#include <string>

namespace tribomc {

/// A bad input value. `key` is the dotted key path (e.g. "model.k"), `value` its text as given,
/// `allowed` a human description of what is accepted ("0 <= k <= 1"). what() is one line:
///   model.k = 1.5: out of range (allowed: 0 <= k <= 1)
class ConfigError : public std::runtime_error {
public:
    ConfigError(std::string key, std::string value, std::string allowed, std::string detail = "");
    const std::string& key() const { return key_; }
    const std::string& value() const { return value_; }
    const std::string& allowed() const { return allowed_; }

private:
    std::string key_, value_, allowed_;
};

/// Shortest round-trip text of a double, for messages ("0.987", "1e-12", "nan").
std::string format_number(double x);

}  // namespace tribomc
