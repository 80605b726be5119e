// `tribomc summary FILE --top OUTPUT [N]`: the N samples with the largest OUTPUT, with their
// inputs and class, and how to replay them (`solve FILE --sample argmax:OUTPUT`). Text or JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tribomc::cli {

/// `args` as given to --top: OUTPUT, optionally N (default 10, 1 <= N <= 1e6). `physical`:
/// --units physical (values of a [physical] scene converted with each sample's own scale).
/// Throws ConfigError for a bad OUTPUT or N.
void print_top(const std::string& file, const std::vector<std::string>& args, bool json, bool physical);

}  // namespace tribomc::cli
