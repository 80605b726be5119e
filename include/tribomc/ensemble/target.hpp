// Stop on a target ([design.target], issue 5 item 6): an extensible design grows in batches until
// the confidence interval of one output is narrow enough or the sample budget is spent; the file
// stores the history under /convergence/ (n, ci_width, wall_seconds; docs/sensitivity.md).
//
// Why only mc, sobol and saltelli with one replicate: their row i does not depend on the design's
// size (Philox counters; the Sobol' point n and its Owen scramble do not depend on N; saltelli's
// base index j occupies rows j(d+2) … j(d+2)+d+1 whatever N is), so the file can be allocated for
// the whole budget and the first batches are exactly the design a smaller run would have had.
// lhs strata, morris trajectories, grids and replicate-major layouts all change with N.
// Batches double the base sample count (N0, 2N0, 4N0, …): for Sobol' designs each batch is then a
// (t, m, s)-net again (balanced), which other increments would break.
//
// Pure logic, no MPI and no I/O: the run loop (run.cpp) asks plan_target() for the row count of
// each batch, computes the batch's rows, and hands the measured width to TargetMonitor::record().
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/uq/sensitivity.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

struct TargetPlan {
    bool enabled = false;
    std::int64_t rows_per_base = 1;      // d + 2 for saltelli, 1 otherwise
    std::vector<std::int64_t> batches;   // base samples after each batch: N0, 2N0, …, ≤ budget
    std::int64_t rows(std::size_t b) const { return batches.at(b) * rows_per_base; }
    std::int64_t total_rows() const { return batches.empty() ? 0 : rows(batches.size() - 1); }
};

/// The batches of a scene's target (enabled = false and one batch of design.samples without one).
/// Throws ConfigError("design.target", …) for a design that cannot grow (lhs, morris, grid, or
/// replicates > 1) and ConfigError("design.target.budget", …) when the budget allows no batch.
TargetPlan plan_target(const io::Scene& scene);

/// The scene as the run executes it: with a target, design.samples is the last batch's size, so the
/// file holds every row the budget allows (rows of batches that were not needed keep status −1).
/// `text` is unchanged (the file's scene attribute is the scene as written). Same scene otherwise.
io::Scene run_scene(const io::Scene& scene);

/// Half-width of the mean's CI (Student t at `level`); +inf when fewer than 2 values.
double mean_ci_halfwidth(const uq::Moments& m, double level);
/// Half-width of the Wilson interval of a class probability in_class/n; +inf when n = 0.
double class_ci_halfwidth(std::int64_t in_class, std::int64_t n, double level);
/// Widest total-index CI over the inputs, from an output column in saltelli row order (failed rows
/// NaN); +inf when the indices or their intervals are undefined.
double st_ci_width(std::span<const double> y, int d, const uq::SobolOptions& options);

/// Records the batches of a run and decides when to stop.
class TargetMonitor {
public:
    TargetMonitor(const uq::TargetSpec& target, TargetPlan plan);
    /// The goal: ci_halfwidth, or st_width.
    double goal() const;
    /// After batch b (in order): base samples done, measured width, cumulative wall seconds.
    /// Returns true when the run should stop: the width is at or below the goal, or b was the last
    /// batch the budget allows.
    bool record(std::int64_t n, double width, double wall_seconds);
    bool met() const { return met_; }
    std::size_t batches_done() const { return n_.size(); }
    /// /convergence/ n, ci_width, wall_seconds (one entry per batch; a width that is still
    /// undefined is stored as the largest finite double, never inf), target, output, measure
    /// ("ci_halfwidth" or "st_width") and stop ("met" or "budget").
    std::vector<SummaryEntry> entries() const;

private:
    uq::TargetSpec target_;
    TargetPlan plan_;
    std::vector<double> n_, width_, wall_;
    bool met_ = false;
};

}  // namespace tribomc::ensemble
