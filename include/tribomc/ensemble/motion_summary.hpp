// The ensemble's motion statistics (docs/classes.md §7), from the finished rows of a result file:
//  - /summary/orbit/settled_counts: per class of /samples/orbit, the ok rows with settled = 1;
//  - /summary/orbit_timeline: the probability of each class in each timeline window, with Wilson
//    intervals, over the rows /summary/orbit counts (failed rows as their /samples/orbit_timeline
//    says: the classes before the failure, `failed` from the window it failed in);
//  - /summary/survival/<event>: P(τ_event > t) over the ok rows, with a pointwise Wilson interval
//    and a simultaneous DKW band, for each first-passage scalar the file has (uq/survival.hpp).
// Read one column at a time (the timeline: blocks of rows), like the post-pass.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/ensemble/result_file.hpp"

namespace tribomc::ensemble {

struct MotionSummaryOptions {
    double horizon = 100.0;
    std::vector<double> survival_tau;  // where the survival curves are given
    double level = 0.95;
    /// Rows that count (empty: all); as PostpassOptions::counts.
    std::function<bool(std::int64_t)> counts;
};

/// The survival events and the /samples scalar each one reads: contact_lost ← tau_contact_lost,
/// rest ← tau_rest, first_stick ← tau_first_stick, runaway ← tau_runaway (when a file has it).
const std::vector<std::pair<std::string, std::string>>& survival_events();

/// The survival curves' points: the scene's output grid clipped to [0, horizon], or 101 points
/// on [0, horizon] without one.
std::vector<double> survival_grid(const std::vector<double>& output_grid, double horizon);

/// The entries above for a file of layout L (L.timeline > 0; nothing otherwise).
std::vector<SummaryEntry> motion_summary(hid_t f, const Layout& L, const MotionSummaryOptions& o);

}  // namespace tribomc::ensemble
