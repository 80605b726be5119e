#include "tribomc/ensemble/target.hpp"

#include <cmath>
#include <limits>

#include "tribomc/model/errors.hpp"
#include "tribomc/uq/design.hpp"

namespace tribomc::ensemble {

TargetPlan plan_target(const io::Scene& s) {
    TargetPlan p;
    const uq::DesignSpec& d = s.design;
    p.rows_per_base = d.kind == uq::DesignKind::Saltelli ? static_cast<std::int64_t>(s.uncertain.size()) + 2 : 1;
    if (!s.target.enabled) {
        p.batches = {d.samples};
        return p;
    }
    p.enabled = true;
    const bool growable = d.kind == uq::DesignKind::MC || d.kind == uq::DesignKind::Sobol || d.kind == uq::DesignKind::Saltelli;
    if (!growable || d.replicates > 1)
        throw ConfigError("design.target", std::string(uq::design_kind_name(d.kind)) +
                                               (d.replicates > 1 ? " with replicates = " + std::to_string(d.replicates) : ""),
                          "design.kind = \"mc\", \"sobol\" or \"saltelli\" with replicates = 1",
                          "only a design whose rows do not depend on its size can grow in batches");
    if (s.target.budget < d.samples)
        throw ConfigError("design.target.budget", std::to_string(s.target.budget),
                          "budget >= design.samples = " + std::to_string(d.samples), "smaller than the first batch");
    for (std::int64_t n = d.samples; n <= s.target.budget; n *= 2) {
        p.batches.push_back(n);
        if (n > s.target.budget / 2) break;  // the next doubling would pass the budget (or overflow)
    }
    return p;
}

io::Scene run_scene(const io::Scene& s) {
    io::Scene r = s;
    const TargetPlan p = plan_target(s);
    if (p.enabled) r.design.samples = static_cast<long>(p.batches.back());
    return r;
}

double mean_ci_halfwidth(const uq::Moments& m, double level) {
    if (m.count < 2) return std::numeric_limits<double>::infinity();
    const uq::Interval ci = uq::mean_ci(m, level);
    return std::isfinite(ci.width()) ? 0.5 * ci.width() : std::numeric_limits<double>::infinity();
}

double class_ci_halfwidth(std::int64_t in_class, std::int64_t n, double level) {
    if (n <= 0) return std::numeric_limits<double>::infinity();
    return 0.5 * uq::wilson_interval(in_class, n, level).width();
}

double st_ci_width(std::span<const double> y, int d, const uq::SobolOptions& o) {
    const uq::SobolIndices s = uq::sobol_saltelli_rows(y, d, o);
    double w = 0.0;
    for (const auto& ci : s.ST_ci) {
        if (!std::isfinite(ci.width())) return std::numeric_limits<double>::infinity();
        w = std::max(w, ci.width());
    }
    return s.ST_ci.empty() ? std::numeric_limits<double>::infinity() : w;
}

TargetMonitor::TargetMonitor(const uq::TargetSpec& t, TargetPlan plan) : target_(t), plan_(std::move(plan)) {}

double TargetMonitor::goal() const { return target_.st_width > 0 ? target_.st_width : target_.ci_halfwidth; }

bool TargetMonitor::record(std::int64_t n, double width, double wall_seconds) {
    n_.push_back(static_cast<double>(n));
    width_.push_back(width);
    wall_.push_back(wall_seconds);
    met_ = std::isfinite(width) && width <= goal();
    return met_ || n_.size() >= plan_.batches.size();
}

std::vector<SummaryEntry> TargetMonitor::entries() const {
    std::vector<double> w = width_;
    for (double& x : w)
        if (!std::isfinite(x)) x = std::numeric_limits<double>::max();  // not yet defined (documented)
    return {SummaryEntry::doubles("convergence/n", n_),
            SummaryEntry::doubles("convergence/ci_width", std::move(w)),
            SummaryEntry::doubles("convergence/wall_seconds", wall_),
            SummaryEntry::doubles("convergence/target", {goal()}, {0}),
            SummaryEntry::strings("convergence/output", {target_.output}),
            SummaryEntry::strings("convergence/measure", {target_.st_width > 0 ? "st_width" : "ci_halfwidth"}),
            SummaryEntry::strings("convergence/stop", {met_ ? "met" : "budget"})};
}

}  // namespace tribomc::ensemble
