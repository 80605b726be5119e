// Internal: the scene parser's hooks for [physical] (physical_io.cpp). Not a public header.
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <string>
#include <vector>

#include "tribomc/io/physical_io.hpp"
#include "tribomc/io/scene.hpp"

namespace tribomc::io::detail {

/// Read [physical] (when the document has it) into s.physical: known keys only, finite numbers,
/// h_U as in [model] with times in s. Range and group checks come later (finish_physical).
/// Call after [model] was read and before [uncertain].
void read_physical(Scene& s, const toml::table& root);

/// The physical keys, which an [uncertain.NAME] table may also name.
std::vector<std::string> physical_input_names();

/// After [uncertain] was read: an uncertain physical key without [physical] is an error; a
/// derived model parameter given in [model] or as [uncertain.NAME] is an error naming both
/// keys; keys given only as uncertain take their distribution's median; the nominal physical
/// values are validated (model::validate_physical, keys "physical.NAME") and mapped into
/// s.problem.params; every corner of the bounded uncertain inputs' box must map to a valid
/// model (error naming uncertain.NAME.lower/upper). No-op without [physical] and without
/// uncertain physical keys. Replaces check_uncertain_support() for scenes with [physical].
void finish_physical(Scene& s, const toml::table& root);

/// One uncertain input at a corner of the support box: its table, the value, and whether it is
/// the upper bound.
struct SupportCorner {
    const uq::DistributionSpec* spec;
    double x;
    bool upper;
};
/// Checks each uncertain input against its own range (uq::check_support), then calls
/// `visit(corner)` for every corner of the box spanned by the bounded inputs (none when no input
/// is bounded or more than 12 are: 2^12 corners at most). Shared by check_uncertain_support
/// (scene.cpp) and finish_physical, which map and validate a corner differently.
void for_each_support_corner(const Scene& s, const std::function<void(const std::vector<SupportCorner>&)>& visit);
/// The error blaming `c` for an invalid corner: uncertain.NAME.lower / upper / values = its value.
[[noreturn]] void throw_support_corner(const SupportCorner& c, const std::string& allowed, const std::string& detail);

/// With [physical]: the derived parameters (which the effective [model] section must not list,
/// so that the effective scene parses again).
std::vector<std::string> derived_model_keys(const Scene& s);

}  // namespace tribomc::io::detail
