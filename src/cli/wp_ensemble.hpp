// `tribomc work-precision SCENE --ensemble` (cmd_wp_ensemble.cpp; docs/work-precision.md
// "The ensemble study").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tribomc::cli {

struct WpEnsembleArgs {
    std::string scene;
    std::vector<std::string> sets;
    std::string out;
    std::int64_t pilot = 200;
    std::string ladder = "default";
    bool no_plot = false;
    std::string plot_script;  // scripts/plot_ensemble_precision.py, found as the per-sample one
};

/// Initialises and finalises MPI; returns the exit code (2 for bad input, printed by rank 0).
int run_wp_ensemble(const WpEnsembleArgs& a);

}  // namespace tribomc::cli
