// The allowed ranges of the solver options (option_ranges.hpp): one table, read by the scene
// parser, `check`, the solver and the heat couplings alike.
#include "tribomc/solver/option_ranges.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tribomc/model/errors.hpp"

namespace tribomc::solver {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using S = SolverOptions;

// The ranges are those the code that uses the option needs: pde_points >= 4 for the radial
// method of lines (heat_pde.cpp) and <= 400 for its dense Radau solve; 3..12 Gauss–Lobatto
// nodes (colloc.cpp).
const std::vector<OptionRange> kRanges = {
    {"horizon", 0.0, 1e9, true, false, false, false, [](const S& o) { return o.horizon; }},
    {"rtol", 0.0, 1.0, true, true, false, false, [](const S& o) { return o.rtol; }},
    {"atol", 0.0, kInf, true, false, false, false, [](const S& o) { return o.atol; }},
    {"h_max", 0.0, kInf, true, false, false, false, [](const S& o) { return o.h_max; }},
    {"fixed_step", 0.0, kInf, false, false, false, false, [](const S& o) { return o.fixed_step; }},
    {"modes", 1, 100000, false, false, true, false, [](const S& o) { return double(o.modes); }},
    {"pde_points", 4, 400, false, false, true, false, [](const S& o) { return double(o.pde_points); }},
    {"colloc_nodes", 3, 12, false, false, true, false, [](const S& o) { return double(o.colloc_nodes); }},
    {"colloc_sqrt_nodes", 3, 12, false, false, true, false, [](const S& o) { return double(o.colloc_sqrt_nodes); }},
    {"colloc_rtol", 1e-13, 1e-2, false, false, false, false, [](const S& o) { return o.colloc_rtol; }},
    {"heat_ode_rate", 0.0, kInf, true, false, false, false, [](const S& o) { return o.heat_ode_rate; }},
    {"heat_stability", 0.0, 6.0, true, false, false, false, [](const S& o) { return o.heat_stability; }},
    {"heat_flux_nodes", 2, 20, false, false, true, false, [](const S& o) { return double(o.heat_flux_nodes); }},
    {"heat_predictor", 0, 4, false, false, true, false, [](const S& o) { return double(o.heat_predictor); }},
    {"tail_tmin", 0.0, 1.0, true, false, false, false, [](const S& o) { return o.tail_tmin; }},
    {"tail_ratio", 1.0, kInf, true, false, false, false, [](const S& o) { return o.tail_ratio; }},
    {"tail_nodes", 1, 20, false, false, true, false, [](const S& o) { return double(o.tail_nodes); }},
    // direct_step <= 1 and its bound by the horizon: check_direct_step, only where the method runs.
    {"direct_step", 0.0, kInf, true, false, false, false, [](const S& o) { return o.direct_step; }},
    {"max_events", 1, kInf, false, false, true, false, [](const S& o) { return double(o.max_events); }},
    {"max_event_rate", 0.0, kInf, true, false, false, false, [](const S& o) { return o.max_event_rate; }},
    {"max_steps", 1, kInf, false, false, true, false, [](const S& o) { return double(o.max_steps); }},
    // The design-dependent bound (N = 0 or 2 <= N <= the design's rows): io/scene.cpp check_design.
    {"accuracy_pilot", 0, kInf, false, false, true, false, [](const S& o) { return double(o.accuracy_pilot); }},
    {"chatter_speed", 0.0, 1.0, true, true, false, false, [](const S& o) { return o.chatter_speed; }},
    // NaN (unset) means 100·max h_U (docs/runaway.md §4); validate() lets it pass.
    {"p_runaway", 0.0, kInf, true, false, false, true, [](const S& o) { return o.p_runaway; }},
};

std::string number_text(const OptionRange& r, double x) {
    if (r.integer && std::isfinite(x)) return fmt::format("{}", static_cast<long long>(x));
    return format_number(x);
}

}  // namespace

bool OptionRange::contains(double x) const {
    if (std::isnan(x)) return false;
    if (std::isinf(x) && !(allow_inf && x > 0)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
}

std::string OptionRange::text() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
        return fmt::format("{} {} {} {} {}", number_text(*this, lo), lo_open ? "<" : "<=", name, hi_open ? "<" : "<=",
                           number_text(*this, hi));
    if (has_lo) return fmt::format("{} {} {}", name, lo_open ? ">" : ">=", number_text(*this, lo));
    return fmt::format("{} {} {}", name, hi_open ? "<" : "<=", number_text(*this, hi));
}

const std::vector<OptionRange>& option_ranges() { return kRanges; }

const OptionRange& option_range(std::string_view name) {
    for (const auto& r : kRanges)
        if (name == r.name) return r;
    throw std::out_of_range("option_range: no range for solver." + std::string(name));
}

void check_option(std::string_view name, double value) {
    const OptionRange& r = option_range(name);
    if (!r.contains(value))
        throw ConfigError("solver." + std::string(name), number_text(r, value), r.text(), "out of range");
}

void check_direct_step(const SolverOptions& o) {
    constexpr double kMaxDirectSteps = 2e6;  // O((horizon/step)^2) work (heat_direct.cpp)
    const double H = o.horizon;
    const bool too_large = !(o.direct_step <= 1.0), too_many = H / o.direct_step > kMaxDirectSteps;
    if (!too_large && !too_many) return;
    const double lo = H / kMaxDirectSteps;
    const std::string range =
        lo <= 1.0 ? fmt::format("{} <= direct_step <= 1: horizon/direct_step <= 2e6 for solver.horizon = {}, as the "
                                "direct heat method's cost grows with (horizon/step)^2",
                                format_number(lo), format_number(H))
                  : fmt::format("none with solver.horizon = {} > 2e6: use solver.heat = \"modal\" or \"pde\"",
                                format_number(H));
    throw ConfigError("solver.direct_step", format_number(o.direct_step), range,
                      too_large ? "larger than 1"
                                : fmt::format("{} steps over the horizon, more than 2e6", format_number(H / o.direct_step)));
}

void validate(const SolverOptions& o, bool heat_on) {
    for (const auto& r : kRanges) {
        const double x = r.get(o);
        if (r.allow_inf && std::isnan(x)) continue;  // p_runaway unset
        check_option(r.name, x);
    }
    if (heat_on && o.heat == HeatMethod::Direct) check_direct_step(o);
}

}  // namespace tribomc::solver
