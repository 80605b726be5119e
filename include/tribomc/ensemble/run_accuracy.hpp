// What `tribomc run` records of its own accuracy (issue 16 item 5; docs/result-file.md
// "/run/accuracy"): the effective [solver] settings it ran, and with solver.accuracy_pilot = N
// the pilot estimate of its solver bias — the design's first N rows solved at the run's setting
// and at the tight reference of `work-precision --ensemble` (ensemble_precision.hpp), compared
// statistic by statistic as that study does.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/io/scene.hpp"

namespace tribomc::ensemble {

class Sampler;

/// "solver.KEY=VALUE", every [solver] key of the effective scene (defaults filled in).
std::vector<std::string> effective_solver_settings(const io::Scene& scene);

/// The /run/accuracy entries. Collective over `comm` when solver.accuracy_pilot > 0 (every rank
/// solves its share of the pilot rows); the entries are complete on every rank. The samples of
/// the run are not touched: the pilot rows are solved again.
std::vector<SummaryEntry> run_accuracy_entries(MPI_Comm comm, const io::Scene& scene, const Sampler& sampler);

}  // namespace tribomc::ensemble
