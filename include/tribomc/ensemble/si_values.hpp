// Per-sample values in SI of a result file of a scene with [physical] (issue 15): a scalar column
// times each row's own scale (the row's P*, T*, U0, t*, ... from io::sample_scales_h5: the stored
// per-sample scale columns, or recomputed from /inputs through eq. 15 before they are written).
// Used where a statistic compares a value with a limit given in SI (outputs.exceed = { theta_max =
// "12 K" }, the indicator "theta_max > 12 K"): a scale that varies over the samples makes the SI
// limit a different dimensionless limit for every row.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/solver/options.hpp"

namespace tribomc::ensemble {

/// Rows [0, N) of /samples/<name> in the scalar's SI unit (model::result_unit with the row's
/// scales); NaN where the row's scales are undefined (not run, or outside the map's domain).
/// Throws std::invalid_argument for a scene without [physical].
std::vector<double> scalar_si_column(hid_t f, const io::Scene& s, const std::string& name, std::int64_t N);

/// The indicator of `value > limit` per row: 1 or 0, NaN where status != 0 or the value is NaN.
std::vector<double> exceed_indicator(std::span<const double> values, std::span<const std::int8_t> status,
                                     const solver::ExceedLimit& limit);

}  // namespace tribomc::ensemble
