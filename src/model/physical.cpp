// Physical units ↔ the canonical dimensionless parameters (paper eq. 15; physical.hpp has the
// formulas and the contract).
#include "tribomc/model/physical.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tribomc/model/errors.hpp"
#include "tribomc/model/plausibility.hpp"

namespace tribomc::model {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

ParamRange make(double lo, bool lo_open, double hi, bool hi_open, std::string allowed) {
    ParamRange r;
    r.lo = lo;
    r.hi = hi;
    r.lo_open = lo_open;
    r.hi_open = hi_open;
    r.allowed = std::move(allowed);
    r.known = true;
    return r;
}
ParamRange positive(const char* n) { return make(0.0, true, kInf, true, std::string(n) + " > 0"); }
ParamRange nonneg(const char* n) { return make(0.0, false, kInf, true, std::string(n) + " >= 0"); }
ParamRange finite() { return make(-kInf, true, kInf, true, "a finite number"); }

const std::vector<PhysicalKey>& key_table() {
    static const std::vector<PhysicalKey> keys = {
        {"R1", "m", "R₁", "mechanics", "shaft radius (the contact surface R = R1)", &Physical::R1, positive("R1")},
        {"R2", "m", "R₂", "mechanics", "radius at which the housing springs act on the bush", &Physical::R2, positive("R2")},
        {"B2", "kg*m", "B₂", "mechanics", "moment of inertia of the bush per unit length (kg m^2 / m)", &Physical::B2,
         positive("B2")},
        {"k2", "N/m^2", "k₂", "mechanics", "spring stiffness per unit length (spring torque k2*R2^2*phi2 per unit length)",
         &Physical::k2, nonneg("k2")},
        {"Omega", "rad/s", "Ω", "mechanics", "angular speed of the shaft; V0 = Omega*R1 must stay below V_min",
         &Physical::Omega, positive("Omega")},
        {"Delta_phi", "rad", "Δφ", "mechanics", "half the angular clearance (stops at phi2 = +-Delta_phi)",
         &Physical::Delta_phi, positive("Delta_phi")},
        {"F0", "1", "F₀", "mechanics", "friction coefficient at vanishing sliding speed (eq. 5)", &Physical::F0,
         positive("F0")},
        {"kappa", "s/m", "κ", "mechanics", "slope of the velocity-weakening friction law F = F0 - kappa*Vr (eq. 5)",
         &Physical::kappa, nonneg("kappa")},
        {"V_min", "m/s", "V_min", "mechanics", "sliding speed above which friction stays F0 - kappa*V_min (eq. 5)",
         &Physical::V_min, positive("V_min")},
        {"E1", "Pa", "E₁", "mechanics", "Young's modulus of the shaft", &Physical::E1, positive("E1")},
        {"nu1", "1", "ν₁", "mechanics", "Poisson's ratio of the shaft", &Physical::nu1,
         make(0.0, false, 0.5, true, "0 <= nu1 < 0.5")},
        {"U0", "m", "U₀", "mechanics", "interference: imposed radial displacement of the shaft surface (eq. 8)",
         &Physical::U0, positive("U0")},
        {"alpha1", "1/K", "α₁", "heat", "linear thermal expansion coefficient of the shaft", &Physical::alpha1,
         positive("alpha1")},
        {"lambda1", "W/(m*K)", "λ₁", "heat", "thermal conductivity of the shaft", &Physical::lambda1,
         positive("lambda1")},
        {"a1", "m^2/s", "a₁", "heat", "thermal diffusivity of the shaft", &Physical::a1, positive("a1")},
        {"alpha_T", "W/(m^2*K)", "α_T", "heat", "heat transfer coefficient at the shaft surface (eq. 9)",
         &Physical::alpha_T, positive("alpha_T")},
        {"eta", "1", "η", "heat", "share of the frictional heat that does not enter the shaft (eq. 9: (1 - eta))",
         &Physical::eta, make(0.0, false, 1.0, false, "0 <= eta <= 1")},
        {"K_w", "1/Pa", "K^w", "wear", "Archard wear constant: wear depth rate = K_w*abs(Vr)*P (eq. 12; m^2/N)",
         &Physical::K_w, nonneg("K_w")},
        {"phi2_0", "rad", "φ₂(0)", "initial", "initial bush angle phi2(0), -Delta_phi <= phi2_0 <= Delta_phi (eq. 4)",
         &Physical::phi2_0, finite()},
        {"omega2_0", "rad/s", "φ̇₂(0)", "initial", "initial bush angular velocity (eq. 4)", &Physical::omega2_0,
         finite()},
    };
    return keys;
}

bool given(double x) { return !std::isnan(x); }

// A violation found by the checks: key (without prefix), value text, allowed text, detail.
struct Violation {
    std::string key, value, allowed, detail;
};

const char* const kHeatKeys[] = {"alpha1", "lambda1", "a1", "alpha_T", "eta"};

// The scales without any checks (callers validate first).
Scales raw_scales(const Physical& p) {
    Scales s;
    s.V0 = p.Omega * p.R1;
    s.f0 = p.F0 - p.kappa * s.V0;
    s.alpha0 = s.f0 / p.F0;
    // μ0 = (1 − α0)/α0 = (F0 − f0)/f0 = κV0/f0: the last form keeps every digit when μ0 ≪ 1.
    s.mu0 = p.kappa * s.V0 / s.f0;
    const double c = (1.0 - 2.0 * p.nu1) * (1.0 + p.nu1);
    s.P_star = p.E1 * p.U0 / (c * p.R1);
    s.t_star = std::sqrt(p.B2 * p.Delta_phi / (s.f0 * 2.0 * kPi * p.R1 * p.R1 * s.P_star));
    s.gamma = std::sqrt(2.0 * kPi * p.R1 * p.R1 * s.P_star * p.F0 * p.Delta_phi / (p.B2 * p.Omega * p.Omega));
    s.V_star = p.R1 * p.Delta_phi / s.t_star;
    const bool heat = p.has_heat();
    s.T_star = heat ? p.U0 / (p.alpha1 * (1.0 + p.nu1) * p.R1) : std::numeric_limits<double>::quiet_NaN();
    s.t_T = heat ? p.R1 * p.R1 / p.a1 : std::numeric_limits<double>::quiet_NaN();
    s.U0 = p.U0;
    s.Delta_phi = p.Delta_phi;
    const double w = p.Delta_phi / s.t_star;
    s.E_star = p.B2 * w * w;
    return s;
}

// Eq. 15 applied to `out` (no checks).
void raw_apply(const Physical& p, const Scales& s, Params& out) {
    out.omega1 = p.Omega * s.t_star / p.Delta_phi;
    out.eps = s.mu0 / out.omega1;
    out.eta0 = (s.V0 - p.V_min) / s.V0;
    out.omega0_sq = p.k2 * p.R2 * p.R2 * s.t_star * s.t_star / p.B2;
    const double c = (1.0 - 2.0 * p.nu1) * (1.0 + p.nu1);
    if (p.has_heat()) {
        out.Bi = p.alpha_T * p.R1 / p.lambda1;
        out.omega_t = s.t_star / s.t_T;
        out.gamma1 = (1.0 - p.eta) * p.E1 * p.alpha1 * p.R1 * p.R1 * s.f0 * p.Delta_phi /
                     (p.lambda1 * (1.0 - 2.0 * p.nu1) * s.t_T);
    }
    if (p.has_wear()) out.kw = p.K_w * p.Delta_phi * p.E1 / c;
    if (given(p.phi2_0)) out.x0 = p.phi2_0 / p.Delta_phi;
    if (given(p.omega2_0)) out.v0 = p.omega2_0 * s.t_star / p.Delta_phi;
    if (p.h_U) {
        LoadHistory h = *p.h_U;
        if (h.kind == LoadHistory::Kind::Ramp) h.ramp /= s.t_star;
        for (double& t : h.times) t /= s.t_star;
        out.h_U = std::move(h);
    }
}

std::string num(double x) { return format_number(x); }
// Derived quantities in messages (V0, f0, bounds): 6 significant digits, not 0.09999999999999999.
std::string sig(double x) { return fmt::format("{:.6g}", x); }

// The checks of single keys: each given value in its range, the mechanical group, the heat group.
bool find_key_violation(const Physical& p, Violation& v) {
    auto bad = [&](const std::string& key, double x, std::string allowed, std::string detail) {
        v = {key, num(x), std::move(allowed), std::move(detail)};
        return true;
    };
    // Each given value in its own range.
    for (const auto& k : key_table()) {
        const double x = p.*(k.member);
        if (!given(x)) continue;
        if (!std::isfinite(x)) return bad(k.name, x, k.range.allowed + ", finite", "not finite");
        if (!in_range(k.range, x)) {
            const std::string hint = slip_hint(k.name, x);
            return bad(k.name, x, k.range.allowed, hint.empty() ? "out of range" : "out of range (" + hint + ")");
        }
    }
    // The mechanical group is required.
    for (const auto& k : key_table())
        if (k.group == "mechanics" && !given(p.*(k.member))) {
            v = {k.name, "", k.range.allowed + " [" + k.unit + "]", "missing (required in [physical])"};
            return true;
        }
    // The heat group: all five or none.
    if (p.has_heat()) {
        std::string have;
        for (const char* n : kHeatKeys)
            if (given(get_physical(p, n))) have += (have.empty() ? "" : ", ") + std::string(n);
        for (const char* n : kHeatKeys)
            if (!given(get_physical(p, n))) {
                const PhysicalKey* k = find_physical_key(n);
                v = {n, "", k->range.allowed + " [" + k->unit + "]",
                     "missing (the heat keys alpha1, lambda1, a1, alpha_T, eta go together; given: " + have + ")"};
                return true;
            }
    }
    return false;
}

// A failed condition on several keys (V0 < V_min, ...): blamed on the key farthest from its
// plausible range (plausibility.hpp; ties: the formula's order), with what that key must satisfy
// and every key of the condition listed by that distance.
struct Bound {
    std::vector<std::string> keys;
    std::vector<std::string> allowed;  // per key, what it must satisfy with the others held
    std::string detail;
};
bool blame(const Physical& p, const Bound& b, Violation& v) {
    const std::vector<std::string> order = order_by_distance(p, b.keys);
    const std::size_t i = static_cast<std::size_t>(std::find(b.keys.begin(), b.keys.end(), order.front()) - b.keys.begin());
    v = {order.front(), num(get_physical(p, order.front())), b.allowed[i],
         b.detail + "; the keys it is formed from, farthest from their plausible range first: " + distance_list(p, order)};
    return true;
}

// The conditions on several keys: the paper's regime, the initial angle, the load history, and
// every mapped parameter finite.
bool find_violation(const Physical& p, Violation& v) {
    if (find_key_violation(p, v)) return true;
    auto bad = [&](const std::string& key, double x, std::string allowed, std::string detail) {
        v = {key, num(x), std::move(allowed), std::move(detail)};
        return true;
    };
    // The paper's regime: the shaft's surface speed on the weakening branch of eq. 5.
    const double V0 = p.Omega * p.R1;
    if (!(V0 < p.V_min))
        return blame(p,
                     {{"Omega", "R1", "V_min"},
                      {fmt::format("Omega < V_min/R1 = {} rad/s (V0 = Omega*R1 below V_min: the paper's regime)", sig(p.V_min / p.R1)),
                       fmt::format("R1 < V_min/Omega = {} m (V0 = Omega*R1 below V_min: the paper's regime)", sig(p.V_min / p.Omega)),
                       fmt::format("V_min > Omega*R1 = {} m/s (V0 = Omega*R1 below V_min: the paper's regime)", sig(V0))},
                      fmt::format("V0 = Omega*R1 = {} m/s is {} physical.V_min = {} m/s", sig(V0),
                                  V0 == p.V_min ? "equal to" : "above", num(p.V_min))},
                     v);
    const double f0 = p.F0 - p.kappa * V0;
    if (!(f0 > 0.0))
        return blame(p,
                     {{"kappa", "F0", "Omega", "R1"},
                      {fmt::format("kappa < F0/V0 = {} s/m", sig(p.F0 / V0)), fmt::format("F0 > kappa*V0 = {}", sig(p.kappa * V0)),
                       fmt::format("Omega < F0/(kappa*R1) = {} rad/s", sig(p.F0 / (p.kappa * p.R1))),
                       fmt::format("R1 < F0/(kappa*Omega) = {} m", sig(p.F0 / (p.kappa * p.Omega)))},
                      fmt::format("f0 = F0 - kappa*V0 = {} is not positive (kinetic friction at the shaft speed V0 = {} m/s)",
                                  sig(f0), sig(V0))},
                     v);
    const double fmin = p.F0 - p.kappa * p.V_min;
    if (!(fmin > 0.0))
        return blame(p,
                     {{"kappa", "F0", "V_min"},
                      {fmt::format("kappa < F0/V_min = {} s/m (friction never negative)", sig(p.F0 / p.V_min)),
                       fmt::format("F0 > kappa*V_min = {} (friction never negative)", sig(p.kappa * p.V_min)),
                       fmt::format("V_min < F0/kappa = {} m/s (friction never negative)", sig(p.F0 / p.kappa))},
                      fmt::format("F0 - kappa*V_min = {} is not positive (the friction coefficient above V_min = {} m/s)",
                                  sig(fmin), num(p.V_min))},
                     v);
    if (given(p.phi2_0) && !(std::fabs(p.phi2_0) <= p.Delta_phi))
        return bad("phi2_0", p.phi2_0, fmt::format("|phi2_0| <= Delta_phi = {} rad", num(p.Delta_phi)),
                   "outside the clearance");
    if (p.h_U) {
        const auto& h = *p.h_U;
        if (h.kind == LoadHistory::Kind::Ramp && !(h.ramp > 0.0 && std::isfinite(h.ramp)))
            return bad("h_U.ramp", h.ramp, "ramp > 0 (the rise time in s)", "out of range");
        if (h.kind == LoadHistory::Kind::Table) {
            if (h.times.empty() || h.times.size() != h.values.size()) {
                v = {"h_U.times", fmt::format("{} times, {} values", h.times.size(), h.values.size()),
                     "as many times as values, at least one", "out of range"};
                return true;
            }
            for (std::size_t i = 0; i < h.times.size(); ++i) {
                if (!std::isfinite(h.times[i]) || h.times[i] < 0.0)
                    return bad("h_U.times", h.times[i], "finite times >= 0 (in s)", "out of range");
                if (!std::isfinite(h.values[i])) return bad("h_U.values", h.values[i], "finite values", "out of range");
                if (i > 0 && !(h.times[i] > h.times[i - 1]))
                    return bad("h_U.times", h.times[i], "strictly increasing times", "out of range");
            }
        }
    }
    // The mapped parameters must be representable (extreme inputs can overflow or underflow).
    const Scales s = raw_scales(p);
    Params q;
    raw_apply(p, s, q);
    const std::pair<const char*, double> mapped[] = {
        {"eps", q.eps}, {"omega1", q.omega1}, {"omega0_sq", q.omega0_sq}, {"eta0", q.eta0}, {"gamma1", q.gamma1},
        {"Bi", q.Bi},   {"omega_t", q.omega_t}, {"kw", q.kw}, {"x0", q.x0}, {"v0", q.v0},
    };
    for (const auto& [name, x] : mapped) {
        const bool ok = std::isfinite(x) && (std::string(name) != "omega1" || x > 0.0) &&
                        (std::string(name) != "omega_t" || x > 0.0) && (std::string(name) != "Bi" || x > 0.0);
        if (!ok) {
            v = {"", "", "inputs whose dimensionless parameters are finite and positive where required",
                 fmt::format("the mapping of [physical] gives model.{} = {} (overflow or underflow)", name, num(x))};
            return true;
        }
    }
    return false;
}

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

}  // namespace

// ---- names -----------------------------------------------------------------------------------

bool Physical::has_heat() const {
    return given(alpha1) || given(lambda1) || given(a1) || given(alpha_T) || given(eta);
}

const std::vector<PhysicalKey>& physical_keys() { return key_table(); }

std::vector<std::string> physical_names() {
    std::vector<std::string> n;
    for (const auto& k : key_table()) n.push_back(k.name);
    return n;
}

const PhysicalKey* find_physical_key(const std::string& name) {
    for (const auto& k : key_table())
        if (k.name == name) return &k;
    return nullptr;
}

bool is_physical_name(const std::string& name) { return find_physical_key(name) != nullptr; }

double get_physical(const Physical& p, const std::string& name) {
    if (const PhysicalKey* k = find_physical_key(name)) return p.*(k->member);
    throw ConfigError("physical." + name, "", "one of " + join(physical_names()), "unknown key");
}

void set_physical(Physical& p, const std::string& name, double value) {
    if (const PhysicalKey* k = find_physical_key(name)) {
        p.*(k->member) = value;
        return;
    }
    throw ConfigError("physical." + name, num(value), "one of " + join(physical_names()), "unknown key");
}

ParamRange physical_range(const std::string& name) {
    if (const PhysicalKey* k = find_physical_key(name)) return k->range;
    ParamRange r;
    r.allowed = "a finite number";
    return r;
}

// ---- checks ----------------------------------------------------------------------------------

void validate_physical_keys(const Physical& p, const std::string& prefix) {
    Violation v;
    if (find_key_violation(p, v)) throw ConfigError(prefix + v.key, v.value, v.allowed, v.detail);
}

void validate_physical(const Physical& p, const std::string& prefix) {
    Violation v;
    if (find_violation(p, v))
        throw ConfigError(v.key.empty() ? prefix.substr(0, prefix.size() - (prefix.ends_with('.') ? 1 : 0))
                                        : prefix + v.key,
                          v.value, v.allowed, v.detail);
}

std::string check_physical(const Physical& p) {
    Violation v;
    if (!find_violation(p, v)) return "";
    const std::string key = v.key.empty() ? "mapping" : v.key;
    std::string r = "invalid_physical:" + key + ": ";
    if (!v.key.empty()) r += v.key + (v.value.empty() ? "" : " = " + v.value) + ": ";
    return r + v.detail + " (allowed: " + v.allowed + ")";
}

// ---- the map ---------------------------------------------------------------------------------

Scales scales(const Physical& p) {
    validate_physical(p);
    return raw_scales(p);
}

std::vector<std::string> derived_params(const Physical& p) {
    std::vector<std::string> d = {"eps", "omega1", "omega0_sq", "eta0"};
    if (p.has_heat()) d.insert(d.end(), {"gamma1", "Bi", "omega_t"});
    if (p.has_wear()) d.push_back("kw");
    if (given(p.phi2_0)) d.push_back("x0");
    if (given(p.omega2_0)) d.push_back("v0");
    if (p.h_U) d.push_back("h_U");
    return d;
}

const std::vector<std::string>& t_star_sources() {
    // t* = √(B2·Δφ/(f0·2π·R1²·P*)) with f0 = F0 − κ·Ω·R1 and P* = E1·U0/((1 − 2ν1)(1 + ν1)·R1).
    static const std::vector<std::string> k = {"B2", "Delta_phi", "R1", "F0", "kappa", "Omega", "E1", "nu1", "U0"};
    return k;
}

std::vector<std::string> physical_sources(const std::string& m) {
    // t* (hence every time-scaled parameter) depends on B2, Delta_phi, f0 (F0, kappa, Omega, R1), P* (E1, nu1, U0, R1).
    const std::vector<std::string>& tstar = t_star_sources();
    auto with = [&](std::vector<std::string> first, bool add_tstar = true) {
        if (add_tstar)
            for (const auto& s : tstar)
                if (std::find(first.begin(), first.end(), s) == first.end()) first.push_back(s);
        return first;
    };
    if (m == "omega1") return with({"Omega"});
    if (m == "eps") return with({"kappa", "F0"});
    if (m == "eta0") return {"V_min", "Omega", "R1"};
    if (m == "omega0_sq") return with({"k2", "R2"});
    if (m == "gamma1") return with({"eta", "alpha1", "lambda1", "a1"});
    if (m == "Bi") return {"alpha_T", "R1", "lambda1"};
    if (m == "omega_t") return with({"a1"});
    if (m == "kw") return {"K_w", "Delta_phi", "E1", "nu1"};
    if (m == "x0") return {"phi2_0", "Delta_phi"};
    if (m == "v0") return with({"omega2_0"});
    if (m == "h_U") return with({"h_U"});
    return {};
}

void apply_physical(const Physical& p, Params& params) {
    validate_physical(p);
    raw_apply(p, raw_scales(p), params);
}

Params to_dimensionless(const Physical& p, const Params& base) {
    Params out = base;
    apply_physical(p, out);
    return out;
}

std::string try_apply_physical(const Physical& p, Params& params) {
    std::string r = check_physical(p);
    if (r.empty()) raw_apply(p, raw_scales(p), params);
    return r;
}

Physical to_physical(const Params& q, const Physical& base) {
    for (const char* n : {"R1", "R2", "B2", "Delta_phi", "F0", "E1", "nu1", "U0"}) {
        const PhysicalKey* k = find_physical_key(n);
        const double x = base.*(k->member);
        if (!given(x) || !std::isfinite(x) || !in_range(k->range, x))
            throw ConfigError(std::string("physical.") + n, num(x), k->range.allowed,
                              "the inverse map needs this geometry/material value");
    }
    if (base.has_heat() && !(given(base.alpha1) && given(base.lambda1)))
        throw ConfigError(given(base.alpha1) ? "physical.lambda1" : "physical.alpha1", "", "a value > 0",
                          "the inverse map of the heat parameters needs alpha1 and lambda1");
    Physical p = base;
    const double c = (1.0 - 2.0 * p.nu1) * (1.0 + p.nu1);
    const double mu0 = q.eps * q.omega1;       // ε = μ0/ω1
    const double f0 = p.F0 / (1.0 + mu0);      // α0 = f0/F0 = 1/(1 + μ0)
    const double P_star = p.E1 * p.U0 / (c * p.R1);
    const double t_star = std::sqrt(p.B2 * p.Delta_phi / (f0 * 2.0 * kPi * p.R1 * p.R1 * P_star));
    p.Omega = q.omega1 * p.Delta_phi / t_star;  // ω1 = Ω t*/Δφ
    const double V0 = p.Omega * p.R1;
    p.kappa = p.F0 * mu0 / ((1.0 + mu0) * V0);  // F0 − f0 = κV0
    p.V_min = V0 * (1.0 - q.eta0);              // η0 = (V0 − Vmin)/V0
    p.k2 = q.omega0_sq * p.B2 / (p.R2 * p.R2 * t_star * t_star);
    if (base.has_heat()) {
        p.alpha_T = q.Bi * p.lambda1 / p.R1;
        const double t_T = t_star / q.omega_t;
        p.a1 = p.R1 * p.R1 / t_T;
        p.eta = 1.0 - q.gamma1 * p.lambda1 * (1.0 - 2.0 * p.nu1) * t_T /
                          (p.E1 * p.alpha1 * p.R1 * p.R1 * f0 * p.Delta_phi);
    }
    if (base.has_wear()) p.K_w = q.kw * c / (p.Delta_phi * p.E1);
    if (given(base.phi2_0)) p.phi2_0 = q.x0 * p.Delta_phi;
    if (given(base.omega2_0)) p.omega2_0 = q.v0 * p.Delta_phi / t_star;
    if (base.h_U) {
        LoadHistory h = q.h_U;
        if (h.kind == LoadHistory::Kind::Ramp) h.ramp *= t_star;
        for (double& t : h.times) t *= t_star;
        p.h_U = std::move(h);
    }
    validate_physical(p);
    return p;
}

// ---- results in units ------------------------------------------------------------------------

UnitScale result_unit(const std::string& n, const Scales& s) {
    auto u = [](double f, const char* unit) { return UnitScale{f, unit, true}; };
    if (n == "p_max" || n == "p_mean" || n == "p_final" || n == "p") return u(s.P_star, "Pa");
    if (n == "theta_max" || n == "theta_final" || n == "theta") return u(s.T_star, "K");
    if (n == "wear_final" || n == "wear") return u(s.U0, "m");
    if (n == "period" || n == "tau" || n == "time" || n.rfind("tau_", 0) == 0) return u(s.t_star, "s");  // tau_contact_lost, ...
    if (n == "v_impact_max" || n == "v") return u(s.Delta_phi / s.t_star, "rad/s");
    if (n == "phi") return u(s.Delta_phi, "rad");
    if (n == "impact_energy") return u(s.E_star, "J/m");
    if (n == "runaway_rate") return u(1.0 / s.t_star, "1/s");  // per unit tau: per t*
    if (n == "impacts" || n == "stick_fraction" || n == "rest_fraction" || n == "cost" || n == "cycle_drift" ||
        n == "thermal_gain_rest" || n == "thermal_gain")
        return u(1.0, "1");
    return UnitScale{1.0, "", false};
}

std::string describe_physical(const Physical& p) {
    std::string out;
    for (const auto& k : key_table()) {
        const double x = p.*(k.member);
        if (!given(x)) continue;
        out += fmt::format("{:<10} = {:<12} {:<10} {}\n", k.name, num(x), k.unit, k.doc);
    }
    if (p.h_U) out += fmt::format("{:<10} = {} (times in s)\n", "h_U", p.h_U->describe());
    return out;
}

}  // namespace tribomc::model
