// Helpers shared by the stats*.cpp and sensitivity*.cpp files (not a public interface).
#pragma once

#include <span>

namespace tribomc::uq::detail {

/// Bin index of x in ascending edges (numpy convention: [e_i, e_{i+1}), the last bin closed);
/// −1 when x is NaN or outside [e_0, e_E].
long bin_of(std::span<const double> edges, double x);

/// std::invalid_argument (prefixed by `what`) unless edges has ≥ 2 strictly increasing entries.
void check_edges(std::span<const double> edges, const char* what);

}  // namespace tribomc::uq::detail
