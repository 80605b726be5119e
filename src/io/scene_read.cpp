// Typed readers for scene values: one-line ConfigErrors naming the key, the value and what is
// allowed (scene_keys.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "scene_keys.hpp"
#include "toml_util.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::io::detail {

bool Range::contains(double x) const {
    if (std::isnan(x)) return false;
    if (std::isinf(x) && !allow_inf) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
}

std::string Range::text(const std::string& name) const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
        return fmt::format("{} {} {} {} {}", format_number(lo), lo_open ? "<" : "<=", name, hi_open ? "<" : "<=",
                           format_number(hi));
    if (has_lo) return fmt::format("{} {} {}", name, lo_open ? ">" : ">=", format_number(lo));
    if (has_hi) return fmt::format("{} {} {}", name, hi_open ? "<" : "<=", format_number(hi));
    return allow_inf ? "a number (-inf and inf allowed)" : "a finite number";
}

Range gt(double lo) { return Range{lo, kInf, true, false, false}; }
Range ge(double lo) { return Range{lo, kInf, false, false, false}; }
Range open(double lo, double hi) { return Range{lo, hi, true, true, false}; }
Range closed(double lo, double hi) { return Range{lo, hi, false, false, false}; }
Range any_finite() { return Range{}; }

std::string join(const std::vector<std::string>& v, const std::string& sep) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
    return s;
}

std::string quoted_list(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_string(v[i]);
    return s;
}

double read_real(const toml::node& n, const std::string& path, const Range& r, const std::string& allowed) {
    double x;
    if (const auto* i = n.as_integer()) x = static_cast<double>(i->get());  // an integer where a float is expected is fine
    else if (const auto* f = n.as_floating_point()) x = f->get();
    else throw ConfigError(path, value_text(n), "a number, " + allowed, "wrong type: " + type_phrase(n));
    if (std::isnan(x) || (std::isinf(x) && !r.allow_inf))
        throw ConfigError(path, value_text(n), allowed, "not a finite number");
    if (!r.contains(x)) throw ConfigError(path, value_text(n), allowed, "out of range");
    return x;
}

long long read_int(const toml::node& n, const std::string& path, long long lo, long long hi, const std::string& allowed) {
    long long x;
    if (const auto* i = n.as_integer()) {
        x = i->get();
    } else if (const auto* f = n.as_floating_point()) {
        // A float where an integer is expected is accepted only when it is integral (4096.0).
        const double d = f->get();
        if (!std::isfinite(d) || d != std::floor(d) || std::fabs(d) >= 9.2e18)
            throw ConfigError(path, value_text(n), "an integer, " + allowed, "not an integer");
        x = static_cast<long long>(d);
    } else {
        throw ConfigError(path, value_text(n), "an integer, " + allowed, "wrong type: " + type_phrase(n));
    }
    if (x < lo || x > hi) throw ConfigError(path, value_text(n), allowed, "out of range");
    return x;
}

bool read_bool(const toml::node& n, const std::string& path) {
    if (const auto* b = n.as_boolean()) return b->get();
    throw ConfigError(path, value_text(n), "true or false", "wrong type: " + type_phrase(n));
}

std::string read_string(const toml::node& n, const std::string& path, const std::string& allowed) {
    if (const auto* s = n.as_string()) return s->get();
    throw ConfigError(path, value_text(n), allowed, "wrong type: " + type_phrase(n) + ", expected a string");
}

std::string read_name(const toml::node& n, const std::string& path, const std::vector<std::string>& names) {
    const std::string allowed = quoted_list(names);
    const std::string s = read_string(n, path, allowed);
    if (std::find(names.begin(), names.end(), s) != names.end()) return s;
    const std::string near = nearest_name(s, names);
    throw ConfigError(path, value_text(n), allowed,
                      near.empty() ? "unknown value" : "unknown value (did you mean " + toml_string(near) + "?)");
}

std::vector<double> read_reals(const toml::node& n, const std::string& path, const Range& r, const std::string& allowed,
                               std::size_t min_len, std::size_t max_len) {
    const auto* a = n.as_array();
    const std::string what = "an array of numbers, " + allowed;
    if (!a) throw ConfigError(path, value_text(n), what, "wrong type: " + type_phrase(n));
    if (a->size() < min_len || a->size() > max_len)
        throw ConfigError(path, value_text(n),
                          max_len == static_cast<std::size_t>(-1)
                              ? fmt::format("at least {} entries, {}", min_len, allowed)
                              : fmt::format("{} to {} entries, {}", min_len, max_len, allowed),
                          fmt::format("{} entries", a->size()));
    std::vector<double> v;
    v.reserve(a->size());
    for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        if (!e.is_number())
            throw ConfigError(fmt::format("{}[{}]", path, i), value_text(e), what, "wrong type: " + type_phrase(e));
        v.push_back(read_real(e, fmt::format("{}[{}]", path, i), r, allowed));
    }
    return v;
}

std::vector<std::string> read_names(const toml::node& n, const std::string& path, const std::vector<std::string>& names,
                                    std::size_t min_len, std::size_t max_len) {
    const std::string allowed = "a list of distinct names from " + quoted_list(names);
    std::vector<std::string> out;
    if (n.is_string()) {
        out.push_back(read_name(n, path, names));
    } else if (const auto* a = n.as_array()) {
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string p = fmt::format("{}[{}]", path, i);
            std::string s = read_name(*a->get(i), p, names);
            if (std::find(out.begin(), out.end(), s) != out.end())
                throw ConfigError(p, value_text(*a->get(i)), allowed, "listed twice");
            out.push_back(std::move(s));
        }
    } else {
        throw ConfigError(path, value_text(n), allowed, "wrong type: " + type_phrase(n));
    }
    if (out.size() < min_len || out.size() > max_len)
        throw ConfigError(path, value_text(n),
                          min_len == max_len ? fmt::format("exactly {} names from {}", min_len, quoted_list(names))
                                             : fmt::format("{} to {} names from {}", min_len, max_len, quoted_list(names)),
                          fmt::format("{} names", out.size()));
    return out;
}

const toml::table& read_table(const toml::node& n, const std::string& path, const std::string& allowed) {
    if (const auto* t = n.as_table()) return *t;
    throw ConfigError(path, value_text(n), allowed, "wrong type: " + type_phrase(n) + ", expected a table");
}

void check_known(const toml::table& t, const std::string& section, const std::vector<std::string>& known) {
    for (auto&& [k, v] : t) {
        const std::string key(k.str());
        if (std::find(known.begin(), known.end(), key) != known.end()) continue;
        const std::string near = nearest_name(key, known);
        throw ConfigError(section + "." + toml_key(key), value_text(v), "keys of [" + section + "]: " + join(known),
                          near.empty() ? "unknown key" : "unknown key (did you mean " + section + "." + near + "?)");
    }
}

}  // namespace tribomc::io::detail
