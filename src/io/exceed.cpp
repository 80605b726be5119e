// Exceedance limits with units (exceed.hpp).
#include "tribomc/io/exceed.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/model/units.hpp"

namespace tribomc::io {

namespace {

bool is_scalar(const Scene& s, const std::string& name) {
    for (const auto& n : output_names(s.problem.params.kind))
        if (n == name) return true;
    return false;
}

// A plain number (the whole text), for "p_max > 1.5".
bool plain_number(const std::string& t, double& x) {
    if (t.empty()) return false;
    char* end = nullptr;
    errno = 0;
    x = std::strtod(t.c_str(), &end);
    return *end == '\0' && std::isfinite(x) && errno != ERANGE && t.find_first_of("xXnNiI") == std::string::npos;
}

}  // namespace

solver::ExceedLimit dimensionless_limit(double value) {
    solver::ExceedLimit l;
    l.value = value;
    l.text = format_number(value);
    return l;
}

solver::ExceedLimit physical_limit(const Scene& s, const std::string& scalar, const std::string& text,
                                   const std::string& path) {
    const std::string shown = "\"" + text + "\"";
    const std::string unit = model::result_unit(scalar, model::Scales{}).unit;
    const std::string units = unit.empty() || unit == "1" ? std::string() : model::units_of(unit);
    const std::string allowed =
        units.empty() ? "a number (" + scalar + " has no unit)"
                      : fmt::format("a number (dimensionless) or \"NUMBER UNIT\" with UNIT one of {} (docs/scenes.md \"Units\")",
                                    units);
    if (!s.physical)
        throw ConfigError(path, shown, "a number: the scene is dimensionless",
                          "a limit with a unit needs a scene in physical units ([physical])");
    if (units.empty()) throw ConfigError(path, shown, allowed, scalar + " is a count or a fraction: it has no unit");
    model::Quantity q;
    std::string why;
    if (!model::parse_quantity(text, q, why)) throw ConfigError(path, shown, allowed, why);
    if (q.base != unit)
        throw ConfigError(path, shown, allowed, fmt::format("{} is in {}, not in {}", scalar, unit, q.unit));
    if (unit == "K" && !s.physical->has_heat())
        throw ConfigError(path, shown, "a scene with the heat keys of [physical] (alpha1, lambda1, a1, alpha_T, eta)",
                          "without them the temperature rise has no scale T_star");
    solver::ExceedLimit l;
    l.value = q.si;
    l.unit = q.unit;
    l.text = q.text();
    return l;
}

std::optional<ExceedOutput> parse_exceed_output(const Scene& s, const std::string& text, const std::string& path) {
    const std::size_t gt = text.find('>');
    if (gt == std::string::npos) return std::nullopt;
    const std::string allowed = "\"SCALAR > LIMIT\", e.g. \"theta_max > 12 K\" or \"p_max > 1.5\"";
    ExceedOutput o;
    o.scalar = model::trim_blanks(text.substr(0, gt));
    const std::string limit = model::trim_blanks(text.substr(gt + 1));
    if (!is_scalar(s, o.scalar))
        throw ConfigError(path, "\"" + text + "\"", allowed, "\"" + o.scalar + "\" is not a scalar output");
    if (limit.empty()) throw ConfigError(path, "\"" + text + "\"", allowed, "no limit after '>'");
    double x = 0.0;
    o.limit = plain_number(limit, x) ? dimensionless_limit(x) : physical_limit(s, o.scalar, limit, path);
    return o;
}

}  // namespace tribomc::io
