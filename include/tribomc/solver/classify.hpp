// Motion types (MODEL.md "Orbit classes — revised"; docs/classes.md) from the marks a trajectory
// leaves: impacts, stick phases, rests and turning points. The type is read from the symbol
// sequence of a window alone; whether it has settled (times and values repeating to rtol), its
// period and its cycle drift are answered beside it; end states take precedence. The same rules
// classify the classification window at the end of the horizon and the K timeline windows.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "tribomc/solver/options.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::solver {

/// The pattern analysis of one window (docs/classes.md §2–§3): the motion type from the symbols,
/// and beside it settledness, period and cycle drift.
struct WindowMotion {
    OrbitClass cls = OrbitClass::sparse;
    bool settled = false;
    double period = std::numeric_limits<double>::quiet_NaN();
    double cycle_drift = std::numeric_limits<double>::quiet_NaN();
    std::string pattern;
};

/// Classify the marks of one window (in time order, turning points 'm' included) by their pattern
/// alone, end states not considered.
WindowMotion classify_marks(std::span<const Mark> marks, double rtol);

/// The class of a window given the state at its end (docs/classes.md §4):
/// failed > runaway > contact_lost > rest_at_stop > the pattern class.
OrbitClass with_end_state(OrbitClass pattern, const EndState& at_end);

/// The state at time t from the trace's state changes (tau <= t counts); t >= horizon gives the
/// trace's own end state.
EndState state_at(const Trace& trace, double t, double horizon);

/// The sample's orbit (docs/classes.md §5): the classification window [horizon − window, horizon]
/// with settledness, and the motion type in each of opt.timeline windows tiling [0, horizon].
Orbit classify(const Trace& trace, double horizon, const ClassifyOptions& opt);

/// The effective window length (opt.window, or 30 % of the horizon when 0).
double classify_window(double horizon, const ClassifyOptions& opt);

/// The K + 1 edges of the timeline windows: horizon·k/K, the last exactly the horizon.
std::vector<double> timeline_edges(double horizon, int K);

}  // namespace tribomc::solver
