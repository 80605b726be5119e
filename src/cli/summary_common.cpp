// summary: number formats, the resume command and P(seizure) shared by the text and JSON outputs.
#include <algorithm>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "summary_data.hpp"
#include <unistd.h>

#include <filesystem>

#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::cli::summary {


// The command that finishes an incomplete file: its own scene (`run FILE.h5 --resume`), as many
// ranks as the run that created it, this binary. As root Open MPI needs two variables to start.
std::string shell_word(const std::string& w) {
    const bool plain = !w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=+-") ==
                                         std::string::npos;
    if (plain) return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string resume_command(const Summary& s) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string bin = ec ? std::string("tribomc") : self.string();
    const std::string root = ::geteuid() == 0 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " : "";
    return fmt::format("{}mpiexec -q -n {} {} run {} --resume", root, std::max<std::int64_t>(s.n_ranks, 1), shell_word(bin),
                       shell_word(s.file));
}

std::string num(double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : std::string("-"); }
std::string num4(double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : std::string("-"); }

double quantile_at(const ScalarSummary& x, double level) {
    for (std::size_t k = 0; k < x.levels.size() && k < x.quantiles.size(); ++k)
        if (std::fabs(x.levels[k] - level) < 1e-12) return x.quantiles[k];
    return NAN;
}

// A class with a settledness: the pattern classes that have a symbol period (docs/classes.md §3).
bool has_settledness(const std::string& c) {
    return c.rfind("P1_", 0) == 0 || c.rfind("P2_", 0) == 0 || c.rfind("P0_", 0) == 0 || c == "periodic_other";
}

// P(runaway) of a file of a scene with [physical], in words (issue 15; docs/runaway.md §4): there
// thermal runaway is the seizure of the bush. nullopt for dimensionless files and files whose
// enum has no `runaway` (written before it existed).
std::optional<Seizure> seizure(const Summary& s) {
    if (!s.scales) return std::nullopt;
    const auto it = std::find(s.classes.begin(), s.classes.end(), "runaway");
    const auto k = static_cast<std::size_t>(it - s.classes.begin());
    if (it == s.classes.end() || k >= s.counts.size() || 2 * k + 1 >= s.prob_ci.size()) return std::nullopt;
    Seizure z;
    z.count = s.counts[k];
    for (auto c : s.counts) z.n += c;
    z.probability = k < s.prob.size() ? s.prob[k] : NAN;
    z.lo = s.prob_ci[2 * k];
    z.hi = s.prob_ci[2 * k + 1];
    double P = NAN, H = NAN;  // the scene's p_runaway and horizon
    try {
        const io::Scene sc = io::parse_scene(s.scene, s.file + ":scene");
        const double pr = sc.problem.solver.p_runaway;
        P = std::isnan(pr) ? 100.0 * sc.problem.params.h_U.max_value() : pr;
        H = sc.problem.solver.horizon;
    } catch (const ConfigError&) {
    }
    z.words = fmt::format("P(seizure) = {} [{}, {}] (95% Wilson): {} of {} samples seized within the horizon (tau = {}, "
                          "{} s at the nominal t_star): thermal runaway, the contact pressure rising without bound "
                          "(through solver.p_runaway = {}, {} Pa at the nominal P_star)",
                          num(z.probability), num(z.lo), num(z.hi), z.count == 0 ? std::string("none") : std::to_string(z.count),
                          z.n, num(H), num(H * s.scales->t_star), num(P), num(P * s.scales->P_star));
    for (const auto& x : s.scalars)
        if (x.name == "tau_runaway" && x.n_valid > 0)
            z.words += fmt::format("; time to seizure {} {} (median; 5-95 %: {} to {})", num(quantile_at(x, 0.5)),
                                   x.unit.empty() ? "tau" : x.unit, num(quantile_at(x, 0.05)), num(quantile_at(x, 0.95)));
    return z;
}

}  // namespace tribomc::cli::summary
