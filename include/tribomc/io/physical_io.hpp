// Scenes in physical units (issue 7): the [physical] table and [uncertain.<physical key>]
// inputs, mapped through eq. 15 (model/physical.hpp) to the solver's dimensionless parameters,
// per sample; and the views that print them with units (check, JSON, result files).
//
// Rules (docs/scenes.md "[physical]"):
//  - [physical] holds the paper's dimensional quantities in SI units (model::physical_keys());
//    the mechanical keys are required, the heat keys (alpha1, lambda1, a1, alpha_T, eta) go
//    together, K_w, phi2_0, omega2_0 and h_U (times in s) are optional.
//  - A model parameter comes either from [model] or from [physical], never both: with [physical],
//    model.eps, omega1, omega0_sq, eta0 (and gamma1, Bi, omega_t with the heat keys; kw with
//    K_w; x0, v0 with phi2_0, omega2_0; h_U with physical.h_U) are derived, and giving them in
//    [model] or as [uncertain.NAME] is an error naming both keys. k stays in [model].
//  - [uncertain.<physical key>] is sampled in physical units and mapped per sample; a key given
//    only as uncertain takes its distribution's median as nominal value.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tribomc/model/physical.hpp"

namespace tribomc::io {

struct Scene;
class JsonWriter;

/// Sample inputs → solver parameters: the scene's nominal parameters with the row's inputs set
/// (names as Scene::input_names(): physical keys in SI units, model names dimensionless) and,
/// for a scene with [physical], eq. 15 applied to the row's physical values. Returns "" and sets
/// `out`, or a failure reason for the sample ("invalid_physical:Omega: ...") when the row's
/// physical values leave the map's domain (e.g. an unbounded normal Omega above V_min/R1).
std::string sample_params(const Scene& s, const std::vector<std::string>& names, const double* x, model::Params& out);

/// The physical values of one sample: the scene's nominal [physical] values with the row's
/// physical inputs (names as Scene::input_names()) set, unchecked; nullopt without [physical].
std::optional<model::Physical> sample_physical(const Scene& s, const std::vector<std::string>& names, const double* x);

/// The scales of eq. 15 at the scene's nominal physical values; nullopt without [physical].
std::optional<model::Scales> nominal_scales(const Scene& s);

/// The dimensionless parameters that vary per sample in a scene with [physical]: the derived
/// scalar parameters (model::derived_params, without h_U) and the uncertain model-named inputs
/// (e.g. k), in canonical order. Empty without [physical]. Column order of /inputs_dimensionless.
std::vector<std::string> dimensionless_input_names(const Scene& s);

/// True when model parameter `name` varies across samples: it is uncertain itself, or it is
/// derived from [physical] and one of its physical sources is uncertain.
bool param_varies(const Scene& s, const std::string& name);

/// `physical`, `scales` and `units` members of an open JSON object (DESIGN.md `check --json`):
/// physical = {key: value in SI, ..., "h_U": as in a scene (times in s)}, scales = {V0, f0,
/// alpha0, mu0, gamma, P_star, t_star, V_star, T_star, t_T, U0, Delta_phi, E_star}, units =
/// {key or scale: SI unit}. All three null without [physical].
void write_physical_json(JsonWriter& w, const Scene& s);
/// The same for given physical values (a replayed sample's, sample_physical()); all three null
/// for nullptr. The values must be valid (model::validate_physical; throws ConfigError).
void write_physical_json(JsonWriter& w, const model::Physical* p);

/// The effective [physical] section as TOML with a unit comment per key, followed by comment
/// lines giving the derived dimensionless parameters and the scales with units. "" without
/// [physical].
std::string physical_effective_toml(const Scene& s);

/// Rows for docs/scenes.md: {key, type, default, allowed, doc} of every [physical] key.
struct PhysicalKeyDoc {
    std::string key, type, default_value, allowed, doc;
};
std::vector<PhysicalKeyDoc> physical_key_docs();

}  // namespace tribomc::io
