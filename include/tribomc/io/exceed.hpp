// Exceedance limits with units (docs/scenes.md "Units"): `outputs.exceed = { theta_max = "12 K" }`
// and the sensitivity output `sensitivity.outputs = ["theta_max > 12 K"]` (the indicator of the
// event). A limit is a number (in the scene's dimensionless units) or, in a scene with [physical],
// a string "NUMBER UNIT" whose unit measures the scalar: theta_max/theta_final in K (needs the heat
// keys), p_* in Pa, wear_final in m, period in s, v_impact_max in rad/s, impact_energy in J/m.
#pragma once

#include <optional>
#include <string>

#include "tribomc/solver/options.hpp"

namespace tribomc::io {

struct Scene;

/// A dimensionless limit (text: the number's shortest round-trip form).
solver::ExceedLimit dimensionless_limit(double value);
/// A limit "12 K" for `scalar` of scene `s` (its [physical] table already read). Throws
/// ConfigError(path, "\"12 K\"", ...) for a malformed quantity, a unit that does not measure the
/// scalar, a scene without [physical], or theta_* without the heat keys.
solver::ExceedLimit physical_limit(const Scene& s, const std::string& scalar, const std::string& text,
                                   const std::string& path);

/// "SCALAR > LIMIT", a sensitivity output that is the indicator of an exceedance.
struct ExceedOutput {
    std::string scalar;
    solver::ExceedLimit limit;
    /// The output's name as stored (/sensitivity/<name>/): "theta_max > 12 K", "p_max > 1.5".
    std::string name() const { return scalar + " > " + limit.text; }
};
/// Parse "SCALAR > LIMIT" (LIMIT a number, or a quantity with a unit as for physical_limit()).
/// nullopt when `text` has no '>'; throws ConfigError(path, ...) when it has one and is malformed.
std::optional<ExceedOutput> parse_exceed_output(const Scene& s, const std::string& text, const std::string& path);

}  // namespace tribomc::io
