// Orbit classes (MODEL.md "Orbit classes") from the marks a trajectory leaves: impacts, stick
// phases, rests and turning points, over a settling window at the end of the horizon.
#pragma once

#include <vector>

#include "tribomc/solver/options.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::solver {

/// One mark: '+' / '-' an impact at φ = +1 / −1 (value: velocity before), 's' a stick phase begins
/// (value: φ), 'r' a rest at the stop begins, 'm' a maximum of φ in slip (value: φ; lets motion
/// without impacts be classified).
struct Mark {
    double tau;
    char sym;
    double value;
};

struct EndState {
    bool failed = false;
    bool contact_open = false;  // contact open at the end of the horizon
    bool resting = false;       // at rest against a stop at the end of the horizon
};

/// The settled motion. Precedence: failed > contact_lost > rest_at_stop > periodic classes > drifting.
/// A periodic class needs the symbol pattern to repeat over the window (at least two full cycles)
/// and successive periods, impact velocities and stick positions to agree within rtol.
Orbit classify(const std::vector<Mark>& marks, double horizon, const ClassifyOptions& opt, const EndState& end);

/// The effective window length (opt.window, or 30 % of the horizon when 0).
double classify_window(double horizon, const ClassifyOptions& opt);

}  // namespace tribomc::solver
