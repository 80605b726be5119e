// The allowed range of every numeric solver option: the one home of these ranges (issue 17,
// defect 2). The scene parser (src/io/scene_keys.cpp), `check`, `solve`, `run` and the heat
// couplings all read them here, so no sample can fail on a value the scene layer accepted.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tribomc/solver/options.hpp"

namespace tribomc::solver {

/// One option's interval (ends open or closed) and how to read it from SolverOptions.
struct OptionRange {
    const char* name;  // the scene key in [solver]
    double lo, hi;     // ±inf: no bound on that side
    bool lo_open, hi_open;
    bool integer;    // an integer option: ends are whole numbers, shown without a decimal point
    bool allow_inf;  // +inf is a value (solver.p_runaway: never)
    double (*get)(const SolverOptions&);
    bool contains(double x) const;
    /// "4 <= pde_points <= 400", "atol > 0", "max_events >= 1".
    std::string text() const;
};

/// Every numeric option of SolverOptions, in docs/scenes.md order.
const std::vector<OptionRange>& option_ranges();
/// The range of one option by its scene key; std::out_of_range for a name that has none.
const OptionRange& option_range(std::string_view name);
/// ConfigError "solver.NAME = VALUE: out of range (allowed: …)" when `value` is outside.
void check_option(std::string_view name, double value);
/// Every option of `o` against its range, then the direct heat method's cost bound
/// (check_direct_step) when the direct method will run (heat on, solver.heat = "direct").
/// Throws the first violation as a ConfigError.
void validate(const SolverOptions& o, bool heat_on);
/// The direct heat method's step: at most 1, and horizon/direct_step <= 2e6 (its O((horizon/step)^2)
/// cost). Checked only where that method runs, so a scene without it may keep any step > 0.
void check_direct_step(const SolverOptions& o);

}  // namespace tribomc::solver
