// Rank-local accumulators of a run (DESIGN.md: memory per rank flat in N): moments of every scalar
// over the ok samples, moments per orbit class (the conditional statistics) and class counts
// (failed samples counted as `failed`). Mergeable (uq::Moments, Chan et al.), reduced to rank 0 at
// the end of the run.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

struct Accumulators {
    int n_scalars = 0;
    int n_classes = 0;
    std::vector<uq::Moments> all;       // n_scalars: ok samples (NaN values skipped and counted)
    std::vector<uq::Moments> by_class;  // n_classes × n_scalars (row-major): ok samples of class k
    uq::ClassCounts classes;            // every finished sample; failed ones in class `failed`
    std::int64_t ok = 0, failed = 0;

    Accumulators() = default;
    Accumulators(int scalars, int classes);
    /// One finished row: status 0 (ok) or 1 (failed), its orbit class and its n_scalars values.
    /// Rows with status < 0 (not run) are ignored.
    void add(int status, int orbit, const double* values);
    void merge(const Accumulators& o);
    const uq::Moments& conditional(int cls, int scalar) const {
        return by_class[static_cast<std::size_t>(cls * n_scalars + scalar)];
    }
    /// Reduce every rank's accumulators into rank `root`'s (collective; others keep theirs).
    void reduce(MPI_Comm comm, int root);
};

}  // namespace tribomc::ensemble
