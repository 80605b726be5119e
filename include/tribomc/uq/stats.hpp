// Summary statistics on plain arrays (issue 5; DESIGN.md "/summary"): mergeable moments, mean
// confidence intervals, class counts and Wilson intervals, quantiles, histograms, exceedance
// probabilities, conditional moments and regime maps.
//
// Pure functions, no I/O and no MPI ("Output code never computes statistics; statistics code never
// does I/O"): the ensemble feeds them from its rank-local accumulators and from its post-pass over
// the result file. Failed samples carry NaN outputs: every function here says what it does with
// NaN (they are skipped and counted, never propagated into a statistic).
//
// Errors: a bad configuration value (a CI level from the scene) throws tribomc::ConfigError naming
// the key; a shape mismatch between arrays is a programming error and throws std::invalid_argument.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace tribomc::uq {

/// A closed interval [lo, hi]; both NaN when undefined (e.g. no data).
struct Interval {
    double lo = std::numeric_limits<double>::quiet_NaN();
    double hi = std::numeric_limits<double>::quiet_NaN();
    bool contains(double x) const { return lo <= x && x <= hi; }
    double width() const { return hi - lo; }
};

/// Check a confidence level: throws ConfigError("sensitivity.level", level, "0 < level < 1") unless
/// 0 < level < 1. Every function taking a level calls it.
void check_ci_level(double level);

/// z = Φ⁻¹((1 + level)/2), the two-sided standard-normal quantile of a confidence level (GSL).
double two_sided_z(double level);

// ---------------------------------------------------------------------------------------------
// Mergeable moments (Welford's update, Chan et al.'s pairwise merge)
// ---------------------------------------------------------------------------------------------

/// Count, mean, sum of squared deviations (M2), min and max of a stream of values.
///
/// Flat POD of 6 doubles (count first), so an MPI reduction can treat an array of Moments as
/// doubles: `MPI_Type_contiguous(kMomentsDoubles, MPI_DOUBLE, ...)` plus a user op that calls
/// merge_moments_flat(). The count is a double so the whole record is one type; it is exact up to
/// 2^53 samples.
///
/// add() skips NaN (a failed sample) and counts it in `nan_count`; ±inf is counted as a value
/// (then mean and M2 become inf/NaN, which is what such data deserves).
/// merge() is Chan, Golub & LeVeque (1979), eq. 2.1b: merging partial results in any order (or any
/// tree) agrees with the sequential stream to rounding (≈1e-15 relative for mean and M2).
struct Moments {
    double count = 0.0;                                          // number of values (NaN excluded)
    double mean = 0.0;                                           // running mean (0 when count = 0)
    double m2 = 0.0;                                             // Σ (x − mean)²
    double min = std::numeric_limits<double>::infinity();        // +inf when count = 0
    double max = -std::numeric_limits<double>::infinity();       // −inf when count = 0
    double nan_count = 0.0;                                      // NaN values seen (skipped)

    /// Welford (1962) update with one value.
    void add(double x);
    /// Add every value of xs.
    void add(std::span<const double> xs);
    /// Combine with another accumulator (Chan et al.); `other` may be empty.
    void merge(const Moments& other);

    /// Sample variance M2/(n − 1); NaN when count < 2.
    double variance() const;
    /// Population variance M2/n; NaN when count < 1.
    double population_variance() const;
    /// sqrt(variance()).
    double stddev() const;
    /// Standard error of the mean, stddev()/sqrt(n); NaN when count < 2.
    double standard_error() const;
};
constexpr int kMomentsDoubles = 6;
static_assert(std::is_standard_layout_v<Moments> && std::is_trivially_copyable_v<Moments>);
static_assert(sizeof(Moments) == kMomentsDoubles * sizeof(double), "Moments must be a flat array of doubles");

/// Moments of xs in one call (NaN skipped).
Moments moments(std::span<const double> xs);

/// Element-wise merge of two arrays of `n` Moments laid out flat (n × kMomentsDoubles doubles):
/// inout[j] ← merge(inout[j], in[j]). The body of an MPI user-defined reduction op.
void merge_moments_flat(const double* in, double* inout, std::size_t n);

/// How mean_ci() turns the standard error into an interval.
enum class MeanCiMethod {
    StudentT,  // mean ± t_{n−1, (1+level)/2} · s/√n (default: exact for normal data, conservative else)
    Normal,    // mean ± z_{(1+level)/2} · s/√n (large n)
};

/// Confidence interval for the mean at `level` (0 < level < 1). NaN interval when count < 2.
/// Throws ConfigError("sensitivity.level", the scene key of CI levels) when level is outside (0, 1).
Interval mean_ci(const Moments& m, double level, MeanCiMethod method = MeanCiMethod::StudentT);

// ---------------------------------------------------------------------------------------------
// Proportions and class counts
// ---------------------------------------------------------------------------------------------

/// Wilson (1927) score interval for a binomial proportion `successes`/`n` at `level`:
///   (p̂ + z²/2n ± z·sqrt(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), z = Φ⁻¹((1 + level)/2).
/// Always inside [0, 1], sensible at p̂ = 0 and 1. n = 0 gives [0, 1].
/// Throws ConfigError("sensitivity.level") for level outside (0, 1); std::invalid_argument when
/// successes < 0, n < 0 or successes > n.
Interval wilson_interval(std::int64_t successes, std::int64_t n, double level);

/// Counts of K classes (orbit classes, DESIGN.md /summary/orbit/). Mergeable: `counts` is
/// contiguous int64 (reduce with MPI_INT64_T, MPI_SUM).
struct ClassCounts {
    std::vector<std::int64_t> counts;  // counts[k] = number of samples in class k
    std::int64_t ignored = 0;          // add() calls with a class outside [0, K) (e.g. −1: not run)

    ClassCounts() = default;
    explicit ClassCounts(int n_classes) : counts(static_cast<std::size_t>(n_classes), 0) {}
    int n_classes() const { return static_cast<int>(counts.size()); }
    /// Count one sample of class k; k outside [0, K) is counted in `ignored`.
    void add(int k);
    /// Add another counter with the same K (std::invalid_argument otherwise).
    void merge(const ClassCounts& other);
    /// Σ counts (ignored samples excluded).
    std::int64_t total() const;
    /// counts[k]/total(); NaN when total() = 0.
    double probability(int k) const;
    /// Wilson interval of probability(k) at level.
    Interval probability_ci(int k, double level) const;
};

/// Count the classes of a sample column (values outside [0, K) counted as ignored).
ClassCounts class_counts(std::span<const int> classes, int n_classes);

/// Moments of `values` within each class: result[k] covers the rows with classes[i] = k (rows with
/// a class outside [0, K) skipped; NaN values skipped by Moments::add). Sizes must match.
/// (DESIGN.md /summary/conditional/<class>/<scalar>/: mean, std, n.)
std::vector<Moments> conditional_moments(std::span<const double> values, std::span<const int> classes,
                                         int n_classes);

// ---------------------------------------------------------------------------------------------
// Quantiles (Hyndman & Fan 1996, type 7: R's and numpy's default)
// ---------------------------------------------------------------------------------------------

/// Type-7 quantile of an ascending array without NaN: with h = (n − 1)p, j = ⌊h⌋,
///   Q(p) = x[j] + (h − j)(x[j+1] − x[j]). NaN for an empty array.
/// std::invalid_argument when p is outside [0, 1] or NaN.
double quantile_sorted(std::span<const double> sorted, double p);
/// quantile_sorted at each level.
std::vector<double> quantiles_sorted(std::span<const double> sorted, std::span<const double> levels);
/// The non-NaN values of data, ascending (the input of the *_sorted functions).
std::vector<double> sorted_without_nan(std::span<const double> data);
/// Type-7 quantiles of data with NaN removed (copies and sorts).
std::vector<double> quantiles(std::span<const double> data, std::span<const double> levels);
/// The levels the summary stores by default: 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99.
const std::vector<double>& default_quantile_levels();

// ---------------------------------------------------------------------------------------------
// Histograms (numpy.histogram conventions)
// ---------------------------------------------------------------------------------------------

/// bins + 1 equally spaced edges from lo to hi, as numpy.linspace builds them
/// (edge i = lo + i·(hi − lo)/bins, the last edge exactly hi). Requires bins ≥ 1, finite lo < hi
/// (std::invalid_argument otherwise).
std::vector<double> uniform_edges(double lo, double hi, int bins);

/// Freedman & Diaconis (1981) bin count for the sorted non-NaN data: width h = 2·IQR·n^(−1/3)
/// (IQR from type-7 quantiles), bins = ⌈(max − min)/h⌉, clamped to [1, max_bins]. When IQR = 0 (more
/// than half the values equal) falls back to Sturges, ⌈log2 n⌉ + 1. 1 for n < 2 or max = min.
int freedman_diaconis_bins(std::span<const double> sorted, int max_bins = 1000);

/// Edges over the range of the non-NaN values (numpy.histogram's range): bins equal bins from min
/// to max; bins = 0 chooses Freedman–Diaconis. When min = max the range is widened to
/// [min − 0.5, max + 0.5] (as numpy does); with no finite value, edges [0, 1].
/// Infinite values are left out of the range (and so out of the counts).
std::vector<double> histogram_edges(std::span<const double> data, int bins = 0, int max_bins = 1000);

/// Counts of data in the bins of ascending edges (E + 1 edges, E bins): bins are [e_i, e_{i+1}),
/// the last one closed [e_{E−1}, e_E], as numpy. NaN and values outside [e_0, e_E] are not counted.
std::vector<std::int64_t> histogram_counts(std::span<const double> data, std::span<const double> edges);

struct Histogram {
    std::vector<double> edges;         // bins + 1
    std::vector<std::int64_t> counts;  // bins
};
/// histogram_edges + histogram_counts.
Histogram histogram(std::span<const double> data, int bins = 0, int max_bins = 1000);

// ---------------------------------------------------------------------------------------------
// Exceedance probabilities (DESIGN.md /summary/<scalar>/exceed/<level>)
// ---------------------------------------------------------------------------------------------

struct Exceedance {
    double threshold = 0.0;
    std::int64_t exceed = 0;    // values > threshold
    std::int64_t n = 0;         // non-NaN values
    double probability = std::numeric_limits<double>::quiet_NaN();  // exceed/n; NaN when n = 0
    Interval ci;                // Wilson at the requested level
};
/// P(X > threshold) over the non-NaN values, with its Wilson interval.
Exceedance exceedance(std::span<const double> data, double threshold, double level);

// ---------------------------------------------------------------------------------------------
// Regime map (DESIGN.md /regime/): the most likely class on a 2-D grid of two inputs
// ---------------------------------------------------------------------------------------------

/// Layout: bin (ix, iy) is cell c = ix·ny + iy (x-major, as a row-major nx × ny array);
/// counts[c·K + k] the samples of class k in cell c (a row-major nx × ny × K array).
struct RegimeMap {
    std::vector<double> edges_x, edges_y;
    int nx = 0, ny = 0, n_classes = 0;
    std::vector<std::int64_t> counts;   // nx·ny·K
    std::vector<int> most_likely;       // nx·ny: class with the largest count (lowest index on ties);
                                        //        −1 in an empty cell
    std::vector<double> probability;    // nx·ny: that class's count / cell total; NaN in an empty cell
    std::vector<std::int64_t> total;    // nx·ny: samples in the cell
    std::int64_t outside = 0;           // samples with an input NaN or outside the edges
    std::int64_t ignored = 0;           // samples with a class outside [0, K)
};
/// Bin the samples (x[i], y[i]) with classes[i] by ascending edges (bins as in histogram_counts,
/// last bin closed). x, y, classes must have the same length; each edge array needs ≥ 2 entries.
RegimeMap regime_map(std::span<const double> x, std::span<const double> y, std::span<const int> classes,
                     int n_classes, std::span<const double> edges_x, std::span<const double> edges_y);

}  // namespace tribomc::uq
