// Result files of scenes in physical units (issue 7, DESIGN.md "The result file"): the scales as
// root attributes with units, and /inputs_dimensionless next to /inputs (which holds the sampled
// values in the units they were given: SI for physical keys). Serial HDF5: call on one rank, on
// a file opened with the sec2 driver (the ensemble's finish phase).
#pragma once

#include <hdf5.h>

#include <optional>
#include <string>

#include "tribomc/model/physical.hpp"

namespace tribomc::io {

struct Scene;

/// The scales written as root attributes, with a string attribute "<name>_unit" each.
inline constexpr const char* kScaleAttrs[] = {"t_star", "P_star", "T_star", "U0", "V_star", "t_T", "V0", "f0", "Delta_phi", "E_star"};

/// Root attributes: units = "physical", and t_star [s], P_star [Pa], T_star [K], U0 [m],
/// V_star [m/s], t_T [s], V0 [m/s], f0 [1], Delta_phi [rad], E_star [J/m] at the scene's nominal
/// physical values, each with "<name>_unit". No-op for a scene without [physical].
void write_scales_h5(hid_t file, const Scene& s);

/// The scales stored by write_scales_h5(), or nullopt when the file has none (a dimensionless scene).
std::optional<model::Scales> read_scales_h5(hid_t file);

/// /inputs_dimensionless/names (io::dimensionless_input_names) and /inputs_dimensionless/values
/// (N × m float64): each row of /inputs/values mapped through eq. 15 (io::sample_params), NaN
/// for rows not run yet (all-NaN inputs) or whose map fails (those samples are `failed` with
/// reason invalid_physical:...). Also /inputs_dimensionless/t_star, P_star (N): the per-sample
/// scales, which differ from the nominal ones when scale-defining inputs (e.g. Omega through
/// f0) are uncertain. Replaces an existing group. Rows are processed in chunks (flat memory).
/// No-op for a scene without [physical].
void write_inputs_dimensionless_h5(hid_t file, const Scene& s);

}  // namespace tribomc::io
