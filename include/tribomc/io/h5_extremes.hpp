// The extreme samples of a result file (for `tribomc summary FILE --top OUTPUT [N]` and
// `tribomc solve FILE --sample argmax:OUTPUT`): the rows with the largest or smallest value of a
// /samples column, with their inputs, read in blocks (memory O(N_top), not O(N)).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tribomc::io {

struct ExtremeRow {
    std::int64_t index = 0;     // 0-based row, as `solve --sample I` takes it
    double value = 0.0;         // /samples/<output>[index]
    std::string orbit;          // /samples/orbit[index] by its enum name ("" for a file without it)
    std::vector<double> inputs; // /inputs/values[index, :]
};

struct Extremes {
    std::string output;
    std::vector<std::string> input_names;  // /inputs/names
    std::vector<ExtremeRow> rows;          // best first
    std::int64_t candidates = 0;           // ok rows with a value (status 0, not NaN)
};

/// The `n` rows with the largest (`largest`) or smallest value of /samples/<output>, over the rows
/// with status 0 whose value is not NaN; equal values go to the lower index. Throws ConfigError
/// keyed by `key` (e.g. "--top") when `output` is not a scalar column of the file (naming them),
/// ConfigError("FILE", …) when the file is not a result file.
/// `shown` is the value named in that error (default: `output`).
Extremes extreme_rows(const std::string& path, const std::string& output, std::int64_t n, bool largest,
                      const std::string& key, const std::string& shown = "");

}  // namespace tribomc::io
