// Shared helpers of the heat tests that go through solver::solve (test_fig3*.cpp, test_heat_hard*.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tribomc/solver/solve.hpp"

namespace heat_cases {

using namespace tribomc;

/// The Figure 3 scene (ensembles/paper-fig3.toml): Figure 2a's bush with gamma1 = 0.2, Bi = 10,
/// omega_t = 0.1 over tau in [0, 40], on an 801-point grid.
inline solver::Problem fig3(double kw = 0.0, solver::HeatMethod m = solver::HeatMethod::Modal) {
    solver::Problem pr;
    pr.params.gamma1 = 0.2;
    pr.params.Bi = 10.0;
    pr.params.omega_t = 0.1;
    pr.params.kw = kw;
    pr.effects.heat = true;
    pr.effects.wear = kw > 0.0;
    pr.effects.events = true;
    pr.effects.series = true;
    pr.solver.horizon = 40.0;
    pr.solver.heat = m;
    pr.outputs.grid_start = 0.0;
    pr.outputs.grid_stop = 40.0;
    pr.outputs.grid_points = 801;
    pr.outputs.series = {"p", "theta", "wear", "phi", "v"};
    return pr;
}

/// MODEL.md's error norm: max over the grid of |a − b|/max(|b|, 1e-3).
inline double norm(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0.0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        e = std::max(e, std::fabs(a[i] - b[i]) / std::max(std::fabs(b[i]), 1e-3));
    return a.size() == b.size() ? e : INFINITY;
}

inline std::vector<double> impact_times(const solver::SampleResult& r) {
    std::vector<double> t;
    for (const auto& e : r.events)
        if (e.kind == solver::EventKind::Impact) t.push_back(e.tau);
    return t;
}

inline bool has_event(const solver::SampleResult& r, solver::EventKind k) {
    return std::any_of(r.events.begin(), r.events.end(), [&](const solver::Event& e) { return e.kind == k; });
}

/// Invariants of a heated sample with Q ≥ 0: finite series, p ≥ 0, θ ≥ 0 (up to round-off),
/// u^w non-decreasing. Returns an empty string or what failed.
inline std::string invariants(const solver::SampleResult& r) {
    const auto& s = r.series;
    for (std::size_t i = 0; i < s.tau.size(); ++i) {
        if (!std::isfinite(s.p[i]) || !std::isfinite(s.theta[i]) || !std::isfinite(s.wear[i]))
            return "non-finite at tau = " + std::to_string(s.tau[i]);
        if (s.p[i] < 0.0) return "p < 0 at tau = " + std::to_string(s.tau[i]);
        if (s.theta[i] < -1e-12) return "theta < 0 at tau = " + std::to_string(s.tau[i]);
        if (i > 0 && s.wear[i] < s.wear[i - 1]) return "wear decreases at tau = " + std::to_string(s.tau[i]);
    }
    return "";
}

}  // namespace heat_cases
