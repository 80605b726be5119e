// Solve one sample: the reduced solver (MODEL.md). Knows nothing of MPI, files or printing.
#pragma once

#include "tribomc/model/effects.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/solver/options.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::solver {

struct Problem {
    model::Params params;
    model::Effects effects;
    SolverOptions solver;
    ClassifyOptions classify;
    OutputOptions outputs;
};

/// Integrate one trajectory over [0, horizon]: events located exactly, pressure, temperature,
/// wear, orbit class and scalars. Never throws for a sample: invalid parameters (e.g. a sampled
/// friction law that is not physical) or hitting a cap give status Failed with a reason.
SampleResult solve(const Problem& problem);

}  // namespace tribomc::solver
