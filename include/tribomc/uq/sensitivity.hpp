// Sensitivity analysis on plain arrays (issue 5; DESIGN.md "/sensitivity/<output>/"):
// rank correlations (Spearman, PRCC), Sobol indices from a Saltelli design with bootstrap CIs,
// Morris elementary effects, and the ranking of inputs.
//
// Pure functions, no I/O and no MPI. NaN outputs mark failed samples; each function says how it
// drops them. Shape mismatches are programming errors (std::invalid_argument); a bad scene value
// (bootstrap count, CI level) is a tribomc::ConfigError naming the scene key.
#pragma once

#include "tribomc/uq/stats.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tribomc::uq {

/// Read-only row-major matrix: element (r, c) is data[r·cols + c]; rows() = data.size()/cols.
/// The layout of HDF5 /inputs/values (N × d). data.size() must be a multiple of cols.
struct MatrixView {
    std::span<const double> data;
    std::size_t cols = 0;
    std::size_t rows() const { return cols == 0 ? 0 : data.size() / cols; }
    double operator()(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
};

// ---------------------------------------------------------------------------------------------
// Rank correlations
// ---------------------------------------------------------------------------------------------

/// 1-based ranks of x, ties given the average of the ranks they span (so 10, 20, 20, 30 → 1, 2.5,
/// 2.5, 4). NaN entries get rank NaN and do not count.
std::vector<double> average_ranks(std::span<const double> x);

/// A correlation coefficient with its sampling uncertainty.
struct Correlation {
    double r = std::numeric_limits<double>::quiet_NaN();  // NaN when undefined (n too small, constant data)
    Interval ci;            // Fisher-z interval at the requested level (see each function)
    double p_value = std::numeric_limits<double>::quiet_NaN();  // two-sided, H0: r = 0 (t-distribution)
    std::int64_t n = 0;     // rows used
};

/// Spearman's ρ: the Pearson correlation of average_ranks(x) and average_ranks(y), over the pairs
/// where neither is NaN. CI: tanh(atanh ρ ± z·sqrt(1.06/(n − 3))) (Fieller, Hartley & Pearson 1957);
/// p-value from t = ρ·sqrt((n − 2)/(1 − ρ²)) with n − 2 degrees of freedom (as scipy.stats.spearmanr).
/// CI NaN for n ≤ 3; r NaN when x or y is constant.
Correlation spearman(std::span<const double> x, std::span<const double> y, double level = 0.95);

/// Spearman's ρ of each input column of X (N × d) with y (N), pairwise NaN removal per column.
std::vector<Correlation> spearman_columns(MatrixView X, std::span<const double> y, double level = 0.95);

/// Partial rank correlation coefficients (Iman & Conover 1980; Marino et al. 2008) of each input
/// with y, controlling for the other d − 1 inputs. Rows where y or any input is NaN are dropped
/// (listwise); the rest are rank-transformed; for input i the ranks of x_i and of y are regressed
/// on [1, ranks of the other inputs] by least squares (Eigen, Householder QR) and PRCC_i is the
/// Pearson correlation of the two residuals.
/// CI: Fisher z with standard error 1/sqrt(n − 3 − (d − 1)); p-value: t with n − 2 − (d − 1)
/// degrees of freedom. r NaN when a residual vanishes (x_i or y explained exactly by the others, or
/// constant); everything NaN when n ≤ d + 1.
std::vector<Correlation> prcc(MatrixView X, std::span<const double> y, double level = 0.95);

// ---------------------------------------------------------------------------------------------
// Sobol indices from a Saltelli design
// ---------------------------------------------------------------------------------------------

/// Options of sobol_saltelli(). Defaults match the scene's [sensitivity] defaults (uq/spec.hpp).
struct SobolOptions {
    /// Bootstrap resamples for the CIs ([sensitivity] bootstrap). 0: no CIs (they stay NaN).
    /// 200–1000 is usual; the cost is O(bootstrap · N · d).
    int bootstrap = 200;
    /// Confidence level of the percentile intervals ([sensitivity] level), 0 < level < 1.
    double level = 0.95;
    /// Seed of the resampling. Resample b draws its base indices from the counter-based Philox4x64
    /// stream (key = seed, counter = (b, j)), so results are reproducible bit-for-bit and
    /// independent of threads or call order; every output of one design uses the same resamples.
    std::uint64_t seed = 1;

    /// Throws ConfigError("sensitivity.bootstrap" / "sensitivity.level") for a bad value.
    void validate() const;
};

/// Sobol indices of one output, one entry per input.
struct SobolIndices {
    std::vector<double> S1, ST;          // point estimates (reported as they are, negative included)
    std::vector<Interval> S1_ci, ST_ci;  // bootstrap percentile intervals (NaN when bootstrap = 0)
    std::vector<double> S1_se, ST_se;    // bootstrap standard deviations (NaN when bootstrap = 0)
    /// 1 where the S1 interval lies entirely below zero (hi < 0): a negative estimate that is not
    /// sampling noise (the estimator or the design is wrong for this output). ST (Jansen) is a mean
    /// of squares and cannot be negative, so only S1 is flagged.
    std::vector<std::int8_t> negative_significant;
    double mean = std::numeric_limits<double>::quiet_NaN();      // of f over A ∪ B (used base indices)
    double variance = std::numeric_limits<double>::quiet_NaN();  // of f over A ∪ B (denominator 2n)
    std::int64_t n_used = 0;     // base indices used
    std::int64_t n_dropped = 0;  // base indices dropped because one of their d + 2 values was NaN
    int bootstrap = 0;           // resamples actually used (resamples with zero variance are skipped)
};

/// First-order and total Sobol indices from a Saltelli design (Saltelli et al. 2010, Table 2):
///   inputs: fA[n] = f(A_n), fB[n] = f(B_n), fAB(n, i) = f((A_B^i)_n), where A_B^i is A with its
///   column i taken from B; n = 0..N−1, i = 0..d−1 (fAB is N × d, row-major).
///   V  = variance of f over the 2N values of A ∪ B (mean f0 over the same values),
///   S1_i = (1/N) Σ_n (fB[n] − f0)(fAB(n,i) − fA[n]) / V      (Saltelli 2010, eq. (b); centring by
///          f0 leaves it unbiased and removes its variance's growth with |E f|, Sobol' 2001),
///   ST_i = (1/2N) Σ_n (fA[n] − fAB(n,i))² / V                 (Jansen 1999, eq. (f)).
/// A base index n whose d + 2 values include a NaN is dropped as a whole (DESIGN.md) and counted in
/// n_dropped. Bootstrap: resample the kept base indices with replacement, recompute f0, V, S1, ST;
/// percentile intervals at `level` (type-7 quantiles of the replicates).
/// Everything NaN when fewer than 2 base indices remain or V = 0 (a constant output, e.g. a class
/// indicator that never changes). std::invalid_argument when fB.size() or fAB.rows() ≠ fA.size().
SobolIndices sobol_saltelli(std::span<const double> fA, std::span<const double> fB, MatrixView fAB,
                            const SobolOptions& options = {});

/// The same, from one output column in the saltelli design's row order (uq/design.hpp): base index
/// j occupies rows j(d + 2) + 0 (A_j), + 1 (B_j), + 2 + k (A_B^k_j), so y is N × (d + 2) row-major.
/// std::invalid_argument unless y.size() is a multiple of d + 2.
SobolIndices sobol_saltelli_rows(std::span<const double> y, int d, const SobolOptions& options = {});

/// Randomised-QMC replicates (DESIGN.md: their CIs come from R independent scrambles, not from a
/// bootstrap of one design): y holds R replicates one after the other, each in the row order of
/// sobol_saltelli_rows. Each replicate is estimated alone (no bootstrap); the result is the mean of
/// the R estimates, S1_se/ST_se their standard error s/√R, the CIs mean ± t_{R−1,(1+level)/2}·s/√R
/// and negative_significant from that S1 interval. mean and variance are averages over replicates;
/// n_used and n_dropped are sums; bootstrap = 0. Replicates with undefined indices (V = 0) are left
/// out. Needs replicates ≥ 2 for intervals (R = 1 gives the plain estimate, NaN intervals).
/// Throws ConfigError("sensitivity.level") for a bad level; std::invalid_argument when y.size() is
/// not R·N·(d + 2) or replicates < 1.
SobolIndices sobol_saltelli_replicates(std::span<const double> y, int d, int replicates, double level);

// ---------------------------------------------------------------------------------------------
// Morris elementary effects
// ---------------------------------------------------------------------------------------------

/// One Morris trajectory (Morris 1991; Campolongo et al. 2007) in the unit cube: a start point and
/// d one-at-a-time steps. Step s (s = 0..d−1) moves input changed[s] by delta[s] (signed, in unit-cube
/// coordinates, e.g. ±p/(2(p − 1)) for p levels) and outputs[s + 1] is the output after it;
/// outputs[0] is at the start point. So outputs.size() = changed.size() + 1 = delta.size() + 1.
/// The elementary effect of step s is (outputs[s + 1] − outputs[s]) / delta[s].
/// A full trajectory changes each input once; this struct also accepts other one-at-a-time paths.
struct MorrisTrajectory {
    std::vector<int> changed;     // input index moved at each step, in [0, d)
    std::vector<double> delta;    // signed step in the unit cube, finite and ≠ 0
    std::vector<double> outputs;  // model output at the d + 1 points; NaN for a failed sample
};

/// Build a trajectory from its points in the unit cube ((d + 1) × d, consecutive points differing in
/// exactly one coordinate) and their outputs (d + 1). std::invalid_argument when two consecutive
/// points differ in zero or several coordinates, or the sizes disagree.
MorrisTrajectory morris_trajectory(MatrixView points, std::span<const double> outputs);

/// Split a design stored row by row (trajectory t occupies rows t(d + 1) … t(d + 1) + d of points,
/// d = points.cols; outputs has one value per row) into trajectories.
std::vector<MorrisTrajectory> morris_trajectories(MatrixView points, std::span<const double> outputs);

/// From per-row arrays in the morris design's row order (uq/design.hpp MorrisStep): row
/// t(d + 1) + s holds outputs[row]; for s ≥ 1, inputs[row] is the input that step s changed and
/// deltas[row] its signed change ±Δ in unit-cube units (step 0's entries are ignored).
/// std::invalid_argument when the three arrays differ in length or it is not a multiple of d + 1.
std::vector<MorrisTrajectory> morris_trajectories(std::span<const double> outputs, std::span<const int> inputs,
                                                  std::span<const double> deltas, int d);

/// Morris statistics per input: mu (mean EE), mu_star (mean |EE|, Campolongo et al. 2007) and sigma
/// (sample standard deviation of EE, denominator n − 1; NaN for n < 2), over every step that moved
/// the input. A step is skipped when either output around it is NaN; n counts the effects used.
struct MorrisIndices {
    std::vector<double> mu, mu_star, sigma;
    std::vector<std::int64_t> n;
};
/// d = number of inputs. std::invalid_argument for a malformed trajectory (sizes, changed outside
/// [0, d), delta zero or not finite).
MorrisIndices morris(std::span<const MorrisTrajectory> trajectories, int d);

// ---------------------------------------------------------------------------------------------
// Ranking (DESIGN.md /sensitivity/<output>/ranking)
// ---------------------------------------------------------------------------------------------

enum class RankingMethod { TotalSobol, MorrisMuStar, AbsPRCC, None };
/// "ST", "mu_star", "abs_prcc", "none".
const char* to_string(RankingMethod m);

struct Ranking {
    RankingMethod method = RankingMethod::None;
    std::vector<int> order;  // input indices, most influential first
};

/// Input indices sorted by descending score; NaN scores last; ties by lower index (stable).
std::vector<int> order_by_score(std::span<const double> score);

/// Rank the inputs of one output by ST where available, else mu*, else |PRCC|. A method is
/// available when its array is non-empty and holds at least one non-NaN value; pass an empty span for
/// a method that was not computed. The arrays that are given must have the same length.
Ranking rank_inputs(std::span<const double> st, std::span<const double> mu_star, std::span<const double> prcc);

}  // namespace tribomc::uq
