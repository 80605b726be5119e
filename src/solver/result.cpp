#include "tribomc/solver/result.hpp"

#include <algorithm>
#include <cstring>

#include "tribomc/solver/options.hpp"

namespace tribomc::solver {

const char* to_string(EventKind k) {
    switch (k) {
        case EventKind::Impact: return "impact";
        case EventKind::StickBegin: return "stick_begin";
        case EventKind::StickEnd: return "stick_end";
        case EventKind::RestBegin: return "rest_begin";
        case EventKind::RestEnd: return "rest_end";
        case EventKind::ContactLost: return "contact_lost";
        case EventKind::ContactRegained: return "contact_regained";
        case EventKind::Runaway: return "runaway";
    }
    return "?";
}

static const char* const kClassNames[kOrbitClassCount] = {
    "P1_slip",   "P1_stick",     "P2_slip",      "P2_stick", "P0_slip", "P0_stick", "steady_slip", "periodic_other",
    "sparse",    "irregular",    "rest_at_stop", "contact_lost", "runaway", "failed",  "none"};

const char* to_string(OrbitClass c) { return kClassNames[static_cast<int>(c)]; }

bool parse_orbit_class(const std::string& s, OrbitClass& out) {
    for (int i = 0; i < kOrbitClassCount; ++i)
        if (s == kClassNames[i]) {
            out = static_cast<OrbitClass>(i);
            return true;
        }
    return false;
}

bool is_end_state(OrbitClass c) {
    return c == OrbitClass::rest_at_stop || c == OrbitClass::contact_lost || c == OrbitClass::runaway ||
           c == OrbitClass::failed || c == OrbitClass::none;
}

const std::array<const char*, kScalarCount>& scalar_names() {
    static const std::array<const char*, kScalarCount> n = {
        "p_max", "p_mean", "p_final", "theta_max", "theta_final", "wear_final", "impacts",
        "v_impact_max", "impact_energy", "stick_fraction", "rest_fraction", "period", "cost", "cycle_drift",
        "tau_contact_lost", "tau_rest", "tau_first_stick", "tau_runaway", "runaway_rate", "thermal_gain_rest",
        "thermal_gain"};
    return n;
}

double get_scalar(const Scalars& s, int i) {
    const double* f[kScalarCount] = {&s.p_max, &s.p_mean, &s.p_final, &s.theta_max, &s.theta_final,
                                     &s.wear_final, &s.impacts, &s.v_impact_max, &s.impact_energy,
                                     &s.stick_fraction, &s.rest_fraction, &s.period, &s.cost,
                                     &s.cycle_drift, &s.tau_contact_lost, &s.tau_rest, &s.tau_first_stick,
                                     &s.tau_runaway, &s.runaway_rate, &s.thermal_gain_rest, &s.thermal_gain};
    return (i >= 0 && i < kScalarCount) ? *f[i] : NAN;
}

double get_scalar(const Scalars& s, const std::string& name) {
    const auto& n = scalar_names();
    for (int i = 0; i < kScalarCount; ++i)
        if (name == n[static_cast<std::size_t>(i)]) return get_scalar(s, i);
    return NAN;
}

const std::vector<double>* Series::get(const std::string& name) const {
    if (name == "phi") return &phi;
    if (name == "v") return &v;
    if (name == "p") return &p;
    if (name == "theta") return &theta;
    if (name == "wear") return &wear;
    if (name == "tau") return &tau;
    return nullptr;
}

std::vector<double> OutputOptions::grid() const {
    std::vector<double> g = times;
    if (grid_points > 0) {
        for (int i = 0; i < grid_points; ++i)
            g.push_back(grid_points == 1 ? grid_start
                                         : grid_start + (grid_stop - grid_start) * i / (grid_points - 1));
    }
    std::sort(g.begin(), g.end());
    g.erase(std::unique(g.begin(), g.end()), g.end());
    return g;
}

}  // namespace tribomc::solver
