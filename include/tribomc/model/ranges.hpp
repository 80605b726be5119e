// The allowed range of each scalar model parameter, as a table the uq room can check a
// distribution's support against (issue 4: "a normal k cannot stay in [0,1]"). The same bounds
// as model::validate() (params.cpp); joint conditions (the friction-law validity
// 1 + eps·omega1·min(eta0, 0) > 0) are not intervals and stay in validate()/check_sample().
#pragma once

#include <limits>
#include <string>

namespace tribomc::model {

/// An interval with open or closed ends; lo = −inf / hi = +inf when unbounded.
struct ParamRange {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = true, hi_open = true;
    std::string allowed;  // human text, as in validate()'s messages ("0 <= k <= 1")
    bool known = false;   // false: not a model parameter with a range (e.g. a test-model input x1)
};

/// The range of `name` (a canonical name of scalar_param_names(), e.g. "k" → [0, 1]). Names
/// without a range (v0, a, b, or unknown names) give an unbounded range with known = false
/// for unknown names.
ParamRange param_range(const std::string& name);

/// Convenience form: fills the bounds and returns ParamRange::known.
bool param_range(const std::string& name, double& lo, double& hi, bool& lo_open, bool& hi_open);

/// True when x lies in the range (finite check included).
bool in_range(const ParamRange& r, double x);

}  // namespace tribomc::model
