// Plausible ranges of the [physical] inputs (plausibility.hpp; docs/scenes.md "Plausible ranges"
// gives the sources, which are repeated here in one line each).
#include "tribomc/model/plausibility.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tribomc/model/errors.hpp"

namespace tribomc::model {

namespace {

constexpr double kPi = std::numbers::pi;

// A likely unit slip of one key: the value was written in `unit` and means value*factor in SI.
struct Slip {
    const char* key;
    const char* unit;
    double factor;
};
const Slip kSlips[] = {
    {"R1", "mm", 1e-3},       {"R2", "mm", 1e-3},         {"U0", "mm", 1e-3},        {"U0", "um", 1e-6},
    {"U0", "nm", 1e-9},       {"Omega", "rpm", 2 * kPi / 60}, {"Delta_phi", "degrees", kPi / 180},
    {"F0", "%", 1e-2},        {"V_min", "mm/s", 1e-3},    {"E1", "GPa", 1e9},        {"E1", "MPa", 1e6},
    {"nu1", "%", 1e-2},       {"eta", "%", 1e-2},       {"alpha1", "ppm/K", 1e-6}, {"a1", "mm^2/s", 1e-6},    {"K_w", "mm^3/(N*m)", 1e-9},
    {"B2", "g*m", 1e-3},      {"k2", "N/mm^2", 1e6},
};

// The key's unit as an engineer writes it (K_w in m^2/N, its table unit 1/Pa being the same).
std::string unit_of(const std::string& key) {
    const PhysicalKey* k = find_physical_key(key);
    if (!k || k->unit == "1") return "";
    return k->unit == "1/Pa" ? "m^2/N" : k->unit;
}
// Numbers in messages: 6 significant digits, exponents without padding (1e9, 2.5e-4).
std::string g6(double x) {
    std::string s = fmt::format("{:.6g}", x);
    for (const char* pad : {"e+0", "e+", "e-0"}) {
        const std::size_t at = s.find(pad);
        if (at != std::string::npos) s.replace(at, std::string(pad).size(), std::string(pad) == "e-0" ? "e-" : "e");
    }
    return s;
}
std::string with_unit(double x, const std::string& key) {
    const std::string u = unit_of(key);
    return g6(x) + (u.empty() ? "" : " " + u);
}

bool inside(const PlausibleRange& r, double x) { return (r.zero_ok && x == 0.0) || (x >= r.lo && x <= r.hi); }

std::string range_text(const PlausibleRange& r) {
    const std::string u = unit_of(r.key);
    return fmt::format("{}{} … {}{}", r.zero_ok ? "0, or " : "", g6(r.lo), g6(r.hi),
                       u.empty() ? "" : " " + u);
}

std::string unchecked_text(const std::vector<std::string>& keys) {
    std::string s;
    for (const auto& k : keys) s += (s.empty() ? "" : ", ") + std::string("\"") + k + "\"";
    return "physical.unchecked = [" + s + "]";
}

bool is_unchecked(const PlausibilityInputs& in, const std::string& key) {
    return std::find(in.unchecked.begin(), in.unchecked.end(), key) != in.unchecked.end();
}

[[noreturn]] void throw_key(const PlausibleRange& r, const std::string& config_key, const std::string& value,
                            const std::string& head, double x) {
    const std::string hint = slip_hint(r.key, x);
    const std::string u = unit_of(r.key);
    throw ConfigError(config_key, value,
                      fmt::format("{}{} <= {} <= {}{} for a machine element, or {}", r.zero_ok ? "0, or " : "",
                                  g6(r.lo), r.key, g6(r.hi), u.empty() ? "" : " [" + u + "]",
                                  unchecked_text({r.key})),
                      fmt::format("{} (plausible: {}{})", head, range_text(r), hint.empty() ? "" : "; " + hint));
}

}  // namespace

const std::vector<PlausibleRange>& plausible_ranges() {
    static const std::vector<PlausibleRange> r = {
        {"R1", 1e-3, 1.0, false, "a shaft radius", "shafts of machine elements, from instrument spindles (2 mm) to mill and turbine journals (2 m)"},
        {"R2", 1e-3, 2.0, false, "a bush outer radius", "as R1, with a bush wall up to a shaft radius thick"},
        {"B2", 1e-10, 1e6, false, "a bush inertia per unit length", "rho*pi*(R2^4 - R1^4)/2 over the radii above, rho 300 to 50000 kg/m^3"},
        {"k2", 0.0, 1e12, true, "a spring stiffness per unit length", "0 (no spring) to a stiff steel mounting"},
        {"Omega", 0.1, 1e4, false, "a shaft speed", "1 rpm to 95 000 rpm"},
        {"Delta_phi", 1e-5, 0.5, false, "a half angular clearance", "clearance stops of a few arc seconds to 30 degrees"},
        {"F0", 1e-3, 1.5, false, "a friction coefficient", "hydrodynamic films (0.001) to clean dry metals (about 1)"},
        {"kappa", 0.0, 10.0, true, "a velocity-weakening slope", "0 (no weakening) to a friction drop of 1 over 0.1 m/s"},
        {"V_min", 1e-3, 100.0, false, "a sliding speed", "1 mm/s to 100 m/s, the sliding speeds of plain bearings"},
        {"E1", 1e9, 1e12, false, "a Young's modulus", "polymers (1 GPa) to tungsten carbide (700 GPa)"},
        {"nu1", 0.1, 0.49, false, "a Poisson's ratio", "ceramics and metals 0.2 to 0.35, polymers up to 0.45, rubber 0.49"},
        {"U0", 1e-9, 1e-3, false, "an interference", "1 nm to 1 mm of radial interference (press fits: about 1e-3 of the radius)"},
        {"alpha1", 1e-7, 3e-4, false, "a thermal expansion coefficient", "fused silica (5e-7 1/K) to polyethylene (2e-4 1/K)"},
        {"lambda1", 0.1, 500.0, false, "a thermal conductivity", "polymers (0.2 W/(m*K)) to copper (400 W/(m*K))"},
        {"a1", 1e-8, 2e-4, false, "a thermal diffusivity", "polymers (1e-7 m^2/s) to silver (1.7e-4 m^2/s)"},
        {"alpha_T", 1.0, 1e7, false, "a heat transfer coefficient", "free convection (2 W/(m^2*K)) to thin-film contact conductance"},
        {"eta", 0.0, 1.0, false, "a share of the frictional heat", "the model's own range: a share"},
        {"K_w", 1e-19, 1e-11, true, "an Archard wear constant",
         "specific wear rates of sliding pairs, 1e-10 to 1e-2 mm^3/(N*m) (1 mm^3/(N*m) = 1e-9 m^2/N); 0: no wear"},
    };
    return r;
}

const PlausibleRange* find_plausible_range(const std::string& key) {
    for (const auto& r : plausible_ranges())
        if (r.key == key) return &r;
    return nullptr;
}

const std::vector<DerivedRange>& derived_ranges() {
    static const std::vector<DerivedRange> d = {
        {"U0/R1", {"U0", "R1"}, 1e-7, 1e-2, false, [](const Physical& p) { return p.U0 / p.R1; },
         "an interference strain", "press and shrink fits: 1e-4 to 2e-3 of the radius; 1e-2 is beyond the yield of steel"},
        {"R2/R1", {"R2", "R1"}, 1.0, 10.0, true, [](const Physical& p) { return p.R2 / p.R1; },
         "a bush outer radius over the shaft radius", "the springs act on the bush, outside the shaft, within ten shaft radii"},
        {"2*B2/(pi*(R2^4 - R1^4))", {"B2", "R2", "R1"}, 300.0, 5e4, false,
         [](const Physical& p) { return 2.0 * p.B2 / (kPi * (std::pow(p.R2, 4) - std::pow(p.R1, 4))); },
         "the bush's effective density [kg/m^3]", "polymers (900 kg/m^3) to tungsten (19300 kg/m^3), with attached parts"},
    };
    return d;
}

double plausibility_distance(const std::string& key, double x) {
    const PlausibleRange* r = find_plausible_range(key);
    if (!r || std::isnan(x) || inside(*r, x)) return 0.0;
    if (!(x > 0.0)) return INFINITY;
    return x < r->lo ? std::log10(r->lo / x) : std::log10(x / r->hi);
}

std::vector<std::string> order_by_distance(const Physical& p, const std::vector<std::string>& keys) {
    std::vector<std::string> k = keys;
    std::stable_sort(k.begin(), k.end(), [&](const std::string& a, const std::string& b) {
        return plausibility_distance(a, get_physical(p, a)) > plausibility_distance(b, get_physical(p, b));
    });
    return k;
}

std::string distance_list(const Physical& p, const std::vector<std::string>& ordered) {
    std::string s;
    for (const auto& k : ordered) {
        const double x = get_physical(p, k), d = plausibility_distance(k, x);
        const PlausibleRange* r = find_plausible_range(k);
        std::string where = "plausible";
        if (d > 0.0 && r) where = fmt::format("{:.2g} decades {} {}", d, x < r->lo ? "below" : "above", range_text(*r));
        s += (s.empty() ? "" : ", ") + fmt::format("{} = {} ({})", k, with_unit(x, k), where);
    }
    return s;
}

std::string slip_hint(const std::string& key, double x) {
    const PlausibleRange* r = find_plausible_range(key);
    if (!r) return "";
    std::string s;
    for (const Slip& sl : kSlips) {
        if (key != sl.key || !inside(*r, x * sl.factor)) continue;
        if (std::string(sl.unit) == "%" && x < 2.0) continue;  // eta = 1.5 is a typo more likely than 1.5 %
        const std::string si = unit_of(key);
        s += fmt::format("{}in {}? {} {} = {}{}", s.empty() ? "" : "; ", sl.unit, format_number(x), sl.unit, g6(x * sl.factor),
                         si.empty() ? "" : " " + si);
    }
    if (key == "K_w" && !s.empty()) s += " (a dimensionless wear coefficient k gives K_w = k/H, H the softer surface's hardness in Pa)";
    return s;
}

void check_plausible_keys(const Physical& p, const PlausibilityInputs& in) {
    for (const auto& k : physical_keys()) {
        const PlausibleRange* r = find_plausible_range(k.name);
        if (!r || is_unchecked(in, k.name)) continue;
        const double x = p.*(k.member);
        if (!std::isnan(x) && !inside(*r, x))
            throw_key(*r, "physical." + k.name, format_number(x), fmt::format("{} of {}", r->what, with_unit(x, k.name)), x);
        const auto q = in.quantiles.find(k.name);
        if (q == in.quantiles.end()) continue;
        for (const auto& [level, v] : {std::pair{"0.1 %", q->second.first}, std::pair{"99.9 %", q->second.second}})
            if (!inside(*r, v))
                throw_key(*r, "uncertain." + k.name, "",
                          fmt::format("the {} quantile of its distribution, {}, is not {} for a machine element", level,
                                      with_unit(v, k.name), r->what),
                          v);
    }
}

void check_plausible_derived(const Physical& p, const PlausibilityInputs& in) {
    for (const auto& d : derived_ranges()) {
        if (std::any_of(d.keys.begin(), d.keys.end(), [&](const std::string& k) { return is_unchecked(in, k); })) continue;
        std::vector<std::string> varying;  // the range's uncertain keys: 2^n corners of their quantile box
        for (const auto& k : d.keys)
            if (in.quantiles.count(k)) varying.push_back(k);
        for (std::size_t c = 0; c < (std::size_t{1} << varying.size()); ++c) {
            Physical pc = p;
            std::string at;
            for (std::size_t i = 0; i < varying.size(); ++i) {
                const auto& q = in.quantiles.at(varying[i]);
                set_physical(pc, varying[i], (c >> i) & 1u ? q.second : q.first);
                at += fmt::format("{}{} at its {} quantile", at.empty() ? " (" : ", ", varying[i], (c >> i) & 1u ? "99.9 %" : "0.1 %");
            }
            if (!at.empty()) at += ")";
            const double v = d.value(pc);
            if (v >= d.lo && v <= d.hi && !(d.lo_open && v == d.lo)) continue;
            const std::vector<std::string> order = order_by_distance(pc, d.keys);
            throw ConfigError("physical." + order.front(), format_number(get_physical(pc, order.front())),
                              fmt::format("{} {} {} <= {} for a machine element, or {} (or another of its keys)",
                                          g6(d.lo), d.lo_open ? "<" : "<=", d.name, g6(d.hi),
                                          unchecked_text({order.front()})),
                              fmt::format("{} = {}{} is not plausible as {} (plausible: {} … {}); the keys it is formed "
                                          "from, farthest from their own plausible range first: {}",
                                          d.name, g6(v), at, d.what, g6(d.lo), g6(d.hi),
                                          distance_list(pc, order)));
        }
    }
}

}  // namespace tribomc::model
