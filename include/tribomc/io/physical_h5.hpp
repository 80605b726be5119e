// Result files of scenes in physical units (issue 7, docs/result-file.md): the nominal scales as
// root attributes with units, each row's own scales in /physical/scales, and
// /inputs_dimensionless (the rows mapped through eq. 15) next to /inputs (which holds the sampled
// values in the units they were given: SI for physical keys). Serial HDF5: call on one rank, on
// a file opened with the sec2 driver (the ensemble's finish phase).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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
/// reason invalid_physical:...). Also the per-sample scales /physical/scales/<scale> (N,
/// float64, attribute `unit`; files written before this group had them in /inputs_dimensionless,
/// which the readers below still read) for every scale of kScaleAttrs whose nominal value is defined
/// (T_star and t_T only with the heat group): each row's own t*, P*, T*, U0, V*, t_T, V0, f0, Δφ,
/// E*, which differ from the nominal ones when scale-defining inputs are uncertain (Omega, kappa,
/// F0 through f0 → t*, V*, E*; E1, nu1, U0, R1 → P*; U0, alpha1 → T*, ...). NaN where the
/// values are. Replaces an existing group. Rows are processed in chunks (flat memory).
/// No-op for a scene without [physical].
void write_inputs_dimensionless_h5(hid_t file, const Scene& s);

/// True when the file has the root scales and every per-sample scale column that
/// write_inputs_dimensionless_h5() writes for them (files of scenes with [physical] written
/// before the columns existed have only t_star and P_star: false).
bool has_sample_scales_h5(hid_t file);

/// The per-sample scales of rows [row0, row0 + n): one model::Scales per row from the
/// /physical/scales/<scale> columns (or /inputs_dimensionless/<scale> in older files) (NaN for rows not run or outside the map's domain);
/// the fields without a column (alpha0, mu0, gamma; T_star, t_T of a scene without heat) keep
/// the root attributes' nominal values. Convert a result with model::result_unit(name, row's
/// Scales). Throws std::runtime_error unless has_sample_scales_h5(file).
std::vector<model::Scales> read_sample_scales_h5(hid_t file, std::int64_t row0, std::int64_t n);

/// The per-sample scales of rows [row0, row0 + n) of a result file of scene `s` (its `scene`
/// attribute): read_sample_scales_h5() when the file has the columns, else recomputed from
/// /inputs/values with the scene's own map (sample_physical, model::scales; NaN for rows not run
/// or outside the map's domain) — for files written before the columns existed, or killed before
/// their final phase. Fields without a per-sample value keep the scene's nominal scales. Throws
/// std::invalid_argument for a scene without [physical].
std::vector<model::Scales> sample_scales_h5(hid_t file, const Scene& s, std::int64_t row0, std::int64_t n);

}  // namespace tribomc::io
