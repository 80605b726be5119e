#include "tribomc/model/params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tribomc/model/errors.hpp"

namespace tribomc::model {

// ---- load history ----------------------------------------------------------------------------

double LoadHistory::operator()(double tau) const {
    switch (kind) {
        case Kind::Step: return 1.0;
        case Kind::Ramp: return tau >= ramp ? 1.0 : std::max(tau, 0.0) / ramp;
        case Kind::Table: {
            if (tau <= times.front()) return values.front();
            if (tau >= times.back()) return values.back();
            auto it = std::upper_bound(times.begin(), times.end(), tau);
            const std::size_t i = static_cast<std::size_t>(it - times.begin()) - 1;
            const double w = (tau - times[i]) / (times[i + 1] - times[i]);
            return values[i] + w * (values[i + 1] - values[i]);
        }
    }
    return 1.0;
}

double LoadHistory::slope(double tau) const {
    switch (kind) {
        case Kind::Step: return 0.0;
        case Kind::Ramp: return tau < ramp ? 1.0 / ramp : 0.0;
        case Kind::Table: {
            if (tau < times.front() || tau >= times.back()) return 0.0;
            auto it = std::upper_bound(times.begin(), times.end(), tau);
            const std::size_t i = static_cast<std::size_t>(it - times.begin()) - 1;
            return (values[i + 1] - values[i]) / (times[i + 1] - times[i]);
        }
    }
    return 0.0;
}

bool LoadHistory::is_constant() const {
    if (kind == Kind::Step) return true;
    if (kind == Kind::Ramp) return false;
    return std::all_of(values.begin(), values.end(), [&](double x) { return x == values.front(); });
}

double LoadHistory::max_value() const {
    if (kind != Kind::Table || values.empty()) return 1.0;
    return *std::max_element(values.begin(), values.end());
}

std::vector<double> LoadHistory::breakpoints() const {
    if (kind == Kind::Ramp) return {ramp};
    if (kind == Kind::Table) {
        std::vector<double> b;
        for (double t : times)
            if (t > 0.0) b.push_back(t);
        return b;
    }
    return {};
}

std::string LoadHistory::describe() const {
    switch (kind) {
        case Kind::Step: return "1";
        case Kind::Ramp: return fmt::format("{{ ramp = {} }}", ramp);
        case Kind::Table: {
            auto list = [](const std::vector<double>& v) {
                std::string s = "[";
                for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
                return s + "]";
            };
            return "{ times = " + list(times) + ", values = " + list(values) + " }";
        }
    }
    return "1";
}

// ---- names -----------------------------------------------------------------------------------

namespace {
struct Field {
    const char* name;
    double Params::*member;
};
const Field kFields[] = {
    {"eps", &Params::eps},         {"omega1", &Params::omega1}, {"omega0_sq", &Params::omega0_sq},
    {"eta0", &Params::eta0},       {"k", &Params::k},           {"gamma1", &Params::gamma1},
    {"kw", &Params::kw},           {"Bi", &Params::Bi},         {"omega_t", &Params::omega_t},
    {"x0", &Params::x0},           {"v0", &Params::v0},         {"a", &Params::a},
    {"b", &Params::b},
};
}  // namespace

const std::vector<std::string>& scalar_param_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& f : kFields) n.emplace_back(f.name);
        return n;
    }();
    return names;
}

bool is_scalar_param(const std::string& name) {
    return std::any_of(std::begin(kFields), std::end(kFields), [&](const Field& f) { return name == f.name; });
}

double get_param(const Params& p, const std::string& name) {
    for (const auto& f : kFields)
        if (name == f.name) return p.*(f.member);
    throw ConfigError("model." + name, "", "one of eps, omega1, omega0_sq, eta0, k, gamma1, kw, Bi, omega_t, x0, v0",
                      "unknown parameter");
}

void set_param(Params& p, const std::string& name, double value) {
    for (const auto& f : kFields)
        if (name == f.name) {
            p.*(f.member) = value;
            return;
        }
    throw ConfigError("model." + name, format_number(value),
                      "one of eps, omega1, omega0_sq, eta0, k, gamma1, kw, Bi, omega_t, x0, v0", "unknown parameter");
}

// ---- validation --------------------------------------------------------------------------------

namespace {

// Returns "" when fine, else fills key/allowed. One table of rules shared by validate() and
// check_sample(), so an ensemble sample is judged exactly like a scene value.
struct Violation {
    std::string key, value, allowed, code;
};

bool find_violation(const Params& p, Violation& v) {
    auto bad = [&](const char* key, double x, const char* allowed, const char* code = nullptr) {
        v = {key, format_number(x), allowed, code ? code : std::string("invalid_param:") + key};
        return true;
    };
    if (p.kind != ModelKind::Bush) {
        if (!std::isfinite(p.a)) return bad("a", p.a, "a finite number");
        if (!std::isfinite(p.b)) return bad("b", p.b, "a finite number");
        for (double a : p.a_vec)
            if (!(a >= 0.0) || !std::isfinite(a)) return bad("a", a, "g-function coefficients a_i >= 0, finite");
        return false;
    }
    for (const auto& f : kFields) {
        const double x = p.*(f.member);
        if (!std::isfinite(x)) return bad(f.name, x, "a finite number");
    }
    if (!(p.k >= 0.0 && p.k <= 1.0)) return bad("k", p.k, "0 <= k <= 1");
    if (!(p.eps >= 0.0)) return bad("eps", p.eps, "eps >= 0");
    if (!(p.omega1 > 0.0)) return bad("omega1", p.omega1, "omega1 > 0");
    if (!(p.omega0_sq >= 0.0)) return bad("omega0_sq", p.omega0_sq, "omega0_sq >= 0");
    if (!(p.eta0 < 1.0)) return bad("eta0", p.eta0, "eta0 < 1 (Vmin > 0)", "invalid_friction_law");
    if (!(1.0 + p.eps * p.omega1 * std::min(p.eta0, 0.0) > 0.0)) {
        v = {"eps", format_number(p.eps),
             fmt::format("1 + eps*omega1*min(eta0,0) > 0, i.e. eps < {} at omega1 = {}, eta0 = {} (friction never negative)",
                         format_number(p.eta0 < 0 ? -1.0 / (p.omega1 * p.eta0) : INFINITY), format_number(p.omega1),
                         format_number(p.eta0)),
             "invalid_friction_law"};
        return true;
    }
    if (!(p.gamma1 >= 0.0)) return bad("gamma1", p.gamma1, "gamma1 >= 0 (0 switches heat off)");
    if (!(p.kw >= 0.0)) return bad("kw", p.kw, "kw >= 0 (0 switches wear off)");
    if (!(p.Bi > 0.0)) return bad("Bi", p.Bi, "Bi > 0");
    if (!(p.omega_t > 0.0)) return bad("omega_t", p.omega_t, "omega_t > 0");
    if (!(p.x0 >= -1.0 && p.x0 <= 1.0)) return bad("x0", p.x0, "-1 <= x0 <= 1 (the stops are at +-1)");
    // load history
    const auto& h = p.h_U;
    if (h.kind == LoadHistory::Kind::Ramp && !(h.ramp > 0.0 && std::isfinite(h.ramp)))
        return bad("h_U.ramp", h.ramp, "ramp > 0 (the rise time)");
    if (h.kind == LoadHistory::Kind::Table) {
        if (h.times.empty() || h.times.size() != h.values.size()) {
            v = {"h_U.times", fmt::format("{} times, {} values", h.times.size(), h.values.size()),
                 "as many times as values, at least one", "invalid_param:h_U"};
            return true;
        }
        for (std::size_t i = 0; i < h.times.size(); ++i) {
            if (!std::isfinite(h.times[i]) || h.times[i] < 0.0) return bad("h_U.times", h.times[i], "finite times >= 0");
            if (!std::isfinite(h.values[i])) return bad("h_U.values", h.values[i], "finite values");
            if (i > 0 && !(h.times[i] > h.times[i - 1]))
                return bad("h_U.times", h.times[i], "strictly increasing times");
        }
    }
    return false;
}

}  // namespace

void validate(const Params& p, const std::string& prefix) {
    Violation v;
    if (find_violation(p, v)) throw ConfigError(prefix + v.key, v.value, v.allowed, "out of range");
}

std::string check_sample(const Params& p) {
    Violation v;
    if (!find_violation(p, v)) return "";
    return v.code + ": " + v.key + " = " + v.value + " (allowed: " + v.allowed + ")";
}

}  // namespace tribomc::model
