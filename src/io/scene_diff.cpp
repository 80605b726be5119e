#include "tribomc/io/scene_diff.hpp"

#include <algorithm>
#include <map>

#include "toml_util.hpp"

namespace tribomc::io {

namespace {

constexpr const char* kNotSet = "(not set)";

// Dotted key -> inline TOML text of every leaf (non-table value) below `t`.
void flatten(const toml::table& t, const std::string& prefix, std::map<std::string, std::string>& out) {
    for (auto&& [k, v] : t) {
        const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const toml::table* sub = v.as_table()) flatten(*sub, key, out);
        else out[key] = detail::value_text(v);
    }
}

}  // namespace

std::vector<SceneDifference> scene_differences(std::string_view left, std::string_view right,
                                               const std::string& left_origin, const std::string& right_origin) {
    std::map<std::string, std::string> a, b;
    flatten(detail::parse_toml(left, left_origin), "", a);
    flatten(detail::parse_toml(right, right_origin), "", b);
    std::vector<SceneDifference> d;
    for (const auto& [k, v] : a) {
        const auto it = b.find(k);
        if (it == b.end()) d.push_back({k, v, kNotSet});
        else if (it->second != v) d.push_back({k, v, it->second});
    }
    for (const auto& [k, v] : b)
        if (a.find(k) == a.end()) d.push_back({k, kNotSet, v});
    std::sort(d.begin(), d.end(), [](const SceneDifference& x, const SceneDifference& y) { return x.key < y.key; });
    return d;
}

std::string describe_differences(const std::vector<SceneDifference>& d, const std::string& left_label) {
    std::string s;
    for (const auto& x : d) s += (s.empty() ? "" : ", ") + x.key + " = " + x.right + " (" + left_label + ": " + x.left + ")";
    return s;
}

}  // namespace tribomc::io
