// summary: the run's own solver bias beside each interval (issue 16 item 5; docs/result-file.md
// "/run/accuracy"). A file without a pilot estimate (solver.accuracy_pilot = 0, or written before
// it) prints nothing extra.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "summary_data.hpp"
#include "tribomc/ensemble/ensemble_precision.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_read.hpp"

namespace tribomc::cli::summary {

namespace {

// The bias bound over the half-width of [lo, hi] (the run's own interval at its full size).
SolverBias against(const std::map<std::string, SolverBias>& bound, const std::string& statistic, double lo, double hi) {
    const auto it = bound.find(statistic);
    if (it == bound.end()) return {};
    SolverBias b = it->second;
    const double hw = (hi - lo) / 2;
    b.ratio = hw > 0 ? b.bound / hw : (b.bound == 0 ? 0.0 : INFINITY);
    return b;
}

}  // namespace

void load_accuracy(std::int64_t file, Summary& s) {
    const hid_t f = file;
    if (!io::exists(f, "run/accuracy/statistic")) return;
    const auto stat = io::read_strings(f, "run/accuracy/statistic");
    const auto lo = io::read_doubles(f, "run/accuracy/bias_ci_low");
    const auto hi = io::read_doubles(f, "run/accuracy/bias_ci_high");
    std::vector<std::int64_t> no_flips(stat.size(), 0);
    if (io::exists(f, "run/accuracy/no_flips")) no_flips = io::read_int64s(f, "run/accuracy/no_flips");
    std::map<std::string, SolverBias> bound;
    for (std::size_t i = 0; i < stat.size() && i < lo.size() && i < hi.size(); ++i) {
        SolverBias& b = bound[stat[i]];
        b.bound = std::max(std::fabs(lo[i]), std::fabs(hi[i]));
        b.no_flips = i < no_flips.size() && no_flips[i] != 0;
    }
    if (io::exists(f, "run/accuracy/pilot_rows")) s.accuracy_pilot_rows = io::read_int64s(f, "run/accuracy/pilot_rows").at(0);
    for (auto& x : s.scalars) x.bias = against(bound, ensemble::mean_statistic(x.name), x.ci_lo, x.ci_hi);
    for (auto& x : s.exceed) x.bias = against(bound, ensemble::exceed_statistic(x.output, x.limit), x.lo, x.hi);
    s.class_bias.assign(s.classes.size(), SolverBias{});
    for (std::size_t k = 0; k < s.classes.size() && 2 * k + 1 < s.prob_ci.size(); ++k)
        s.class_bias[k] = against(bound, ensemble::class_statistic(s.classes[k]), s.prob_ci[2 * k], s.prob_ci[2 * k + 1]);
}

std::string bias_note(const SolverBias& b, double lo, double hi, bool converted) {
    if (!b.present()) return "";
    const double x = converted ? b.ratio * (hi - lo) / 2 : b.bound;
    return fmt::format("  solver bias \u2264 {:.2g}{}, {:.2g} of the interval", x, b.no_flips ? " (no change in the pilot: 3/n)" : "",
                       b.ratio);
}

}  // namespace tribomc::cli::summary
