#include "tribomc/model/ranges.hpp"

#include <cmath>
#include <limits>

#include "tribomc/model/params.hpp"
#include "tribomc/model/physical.hpp"

namespace tribomc::model {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

ParamRange make(double lo, bool lo_open, double hi, bool hi_open, const char* allowed) {
    ParamRange r;
    r.lo = lo;
    r.hi = hi;
    r.lo_open = lo_open;
    r.hi_open = hi_open;
    r.allowed = allowed;
    r.known = true;
    return r;
}
}  // namespace

ParamRange param_range(const std::string& name) {
    // Keep in step with find_violation() in params.cpp.
    if (name == "k") return make(0.0, false, 1.0, false, "0 <= k <= 1");
    if (name == "eps") return make(0.0, false, kInf, true, "eps >= 0");
    if (name == "omega1") return make(0.0, true, kInf, true, "omega1 > 0");
    if (name == "omega0_sq") return make(0.0, false, kInf, true, "omega0_sq >= 0");
    if (name == "eta0") return make(-kInf, true, 1.0, true, "eta0 < 1 (Vmin > 0)");
    if (name == "gamma1") return make(0.0, false, kInf, true, "gamma1 >= 0 (0 switches heat off)");
    if (name == "kw") return make(0.0, false, kInf, true, "kw >= 0 (0 switches wear off)");
    if (name == "Bi") return make(0.0, true, kInf, true, "Bi > 0");
    if (name == "omega_t") return make(0.0, true, kInf, true, "omega_t > 0");
    if (name == "x0") return make(-1.0, false, 1.0, false, "-1 <= x0 <= 1 (the stops are at +-1)");
    if (is_physical_name(name)) return physical_range(name);  // [uncertain.<physical key>] (issue 7)
    ParamRange r;
    r.allowed = "a finite number";
    r.known = is_scalar_param(name);  // v0, a, b: any finite value
    return r;
}

bool param_range(const std::string& name, double& lo, double& hi, bool& lo_open, bool& hi_open) {
    const ParamRange r = param_range(name);
    lo = r.lo;
    hi = r.hi;
    lo_open = r.lo_open;
    hi_open = r.hi_open;
    return r.known;
}

bool in_range(const ParamRange& r, double x) {
    if (!std::isfinite(x)) return false;
    if (r.lo_open ? !(x > r.lo) : !(x >= r.lo)) return false;
    if (r.hi_open ? !(x < r.hi) : !(x <= r.hi)) return false;
    return true;
}

}  // namespace tribomc::model
