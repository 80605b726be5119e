// The keys in which two scene texts differ (for `tribomc run --resume`, which refuses a file made
// from another scene and must say in what). Both texts are TOML (the canonical text a result
// file stores, or a scene file with --set applied); tables are compared key by key, down to the
// leaves ("outputs.grid.points"), arrays and other values as their inline TOML text.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tribomc::io {

struct SceneDifference {
    std::string key;    // dotted, e.g. "model.k", "uncertain.kw.sigma"
    std::string left;   // the value in the first text, "(not set)" when absent there
    std::string right;  // the value in the second text, "(not set)" when absent there
};

/// Every key whose value differs between `left` and `right`, in key order. Throws ConfigError
/// (keyed by `left_origin` or `right_origin`) when a text is not TOML.
std::vector<SceneDifference> scene_differences(std::string_view left, std::string_view right,
                                               const std::string& left_origin = "<left>",
                                               const std::string& right_origin = "<right>");

/// "model.k = 0.95 (file: 0.987), design.samples = (not set) (file: 64)" for messages: each
/// difference with the right value first and the left one after `left_label`.
std::string describe_differences(const std::vector<SceneDifference>& d, const std::string& left_label);

}  // namespace tribomc::io
