// Sampling designs ([design], DESIGN.md). The one property every design keeps: sample i's inputs
// depend only on (seed, design spec, distributions, correlation, i) — no state carried from row to
// row, no shared memory — so any rank computes any row independently, in any order, and an
// ensemble gives bit-identical inputs on any number of ranks and after a resume.
//
// A design first makes a unit row u ∈ [0,1]^d, then maps each coordinate through its input's
// quantile (uq/distributions.hpp). Kinds, their size and row order:
//
//  mc        size N. u_ij = Philox4x64(key = (seed, MC), counter = (i, ⌊j/4⌋))[j mod 4] → (0,1)
//            with 53-bit resolution (rng.hpp: never 0 or 1).
//  lhs       size N·R (R = replicates, replicate-major: row i is sample i mod N of replicate ⌊i/N⌋).
//            Column j: stratum π_j(i) of a keyed Feistel permutation of {0..N−1} (a bijection, so
//            the column has exactly one point in each [s/N, (s+1)/N)), plus a Philox jitter in it.
//            Row i costs O(d), no N×d table.
//  sobol     size N·R, replicate-major; N must be a power of two (below). Point n of replicate r is
//            the n-th point of the Sobol' sequence with GSL's direction numbers (gsl_qrng_sobol,
//            Bratley & Fox 1988; d ≤ 40), in Gray-code order like GSL, the origin included,
//            Owen-scrambled (nested uniform scrambling) with a key derived from (seed, r).
//  saltelli  size N(d+2)·R. Base: a 2d-dimensional scrambled Sobol' point (2d ≤ 40, N a power of
//            two) or, with base = mc, a 2d-dimensional Philox point; A_j = its first d coordinates,
//            B_j = its last d. Row order, for replicate r and base index j:
//              i = (r·N + j)(d + 2) + 0        → A_j
//              i = (r·N + j)(d + 2) + 1        → B_j
//              i = (r·N + j)(d + 2) + 2 + k    → A_B^k_j: A_j with column k taken from B_j
//            so the d + 2 rows of one base index are adjacent (a failed one drops that index).
//  morris    size r(d+1) with r = trajectories (Morris 1991). Trajectory t: a base point on the
//            p-level grid {0, 1/(p−1), …, 1} (p = levels, even) with every coordinate in the lower
//            half, a random direction per input, a random order of the inputs; step s = 1..d moves
//            input order[s−1] by ±Δ, Δ = p/(2(p−1)). Row i = t(d+1) + s. Unit values: the level
//            x itself for inputs with a bounded support (so 0 and 1 give the bounds); for inputs
//            unbounded on a side, the level's cell midpoint (l + 1/2)/p, so no level is infinite.
//  grid      size n₁ (one input) or n₁·n₂ (two; the first input varies slowest). Points along an
//            input with a bounded support: lower + (upper − lower)·j/(n−1), both bounds included;
//            unbounded inputs and lists of values: quantiles at (j + 1/2)/n. Every other uncertain
//            input is held at its median. design.samples is ignored.
//
// Why Owen scrambling on top of GSL: GSL's Sobol' generator is deterministic (no error estimate
// from one design; its first point is the origin, which a quantile map sends to −inf) and
// sequential. A random digital shift would fix the first two but keeps the unrandomised error
// rate; Owen's nested scrambling keeps every (t,m,s)-net property of the first 2^m points
// (hence sobol.samples must be a power of two: other sizes lose the balance and the rate) and
// gives RMSE ≈ N^(−3/2) on smooth integrands, independent replicates giving the confidence
// interval (Owen 1997). The origin is not skipped: scrambling moves it, and dropping it would
// break the balance (Owen 2020, "On dropping the first Sobol' point").
//
// Random access: GSL's qrng only steps forward, so at construction the direction numbers
// v_0 … v_{m−1} (m = log2 N) are read off GSL's own sequence (v_k is the XOR of its outputs at
// counts 2^k − 1 and 2^k − 2), costing 2^(m−1)·D GSL steps once per Design; point n is then the
// XOR of v_k over the bits of gray(n) = n ⊕ (n >> 1), so point n ≥ 1 equals GSL's (n−1)-th output.
//
// Rank correlation (uq/correlation.hpp) is applied per block of rows inside a replicate; a
// Design with a correlation caches the last block it computed (guarded by a mutex).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tribomc/uq/distributions.hpp"
#include "tribomc/uq/spec.hpp"

namespace tribomc::uq {

/// "mc", "lhs", "sobol", "saltelli", "morris", "grid".
const char* design_kind_name(DesignKind kind);
/// The inverse; throws ConfigError(key) listing the kinds when unknown.
DesignKind parse_design_kind(const std::string& text, const std::string& key);

/// The Sobol' sequence with random access, from GSL's direction numbers, and its Owen scrambling.
class SobolSequence {
public:
    static constexpr int kMaxDim = 40;   // GSL's SOBOL_MAX_DIMENSION
    static constexpr int kMaxBits = 30;  // GSL's SOBOL_BIT_COUNT: at most 2^30 points
    /// 1 ≤ dim ≤ 40; points n < max_points ≤ 2^30 are addressable.
    SobolSequence(int dim, std::uint64_t max_points);
    int dim() const { return dim_; }
    std::uint64_t max_points() const { return std::uint64_t{1} << bits_; }
    /// The 30-bit integer coordinate j of point n (the value is this / 2^30).
    std::uint32_t raw(std::uint64_t n, int j) const;
    /// Point n unscrambled, in [0,1)^dim (point 0 is the origin).
    void unscrambled(std::uint64_t n, double* u) const;
    /// Coordinate j of point n, Owen-scrambled with `key` (the scramble of coordinate j; see
    /// scramble_key), in (0,1) with 53-bit resolution.
    double scrambled(std::uint64_t n, int j, std::uint64_t key) const;
    /// The key of coordinate j of replicate r for a design seed.
    static std::uint64_t scramble_key(std::uint64_t seed, int replicate, int j);
    /// Owen's nested uniform scrambling of a 30-bit coordinate: digit t (from the top) is flipped
    /// by a hash of (key, t, the digits above it); the 23 digits below the sequence's resolution
    /// (all zero before scrambling) become hash bits of (key, the 30 digits). Returns 53 bits.
    static std::uint64_t owen53(std::uint32_t x30, std::uint64_t key);

private:
    int dim_, bits_;
    std::vector<std::uint32_t> v_;  // v_[k * dim_ + j]: direction number k of coordinate j
};

enum class SaltelliBlock { A, B, AB };
/// Where a Saltelli row sits: replicate, base index j, block, and for A_B^k the input k whose
/// column comes from B (−1 for A and B).
struct SaltelliRow {
    int replicate = 0;
    long base = 0;
    SaltelliBlock block = SaltelliBlock::A;
    int input = -1;
};
/// The total number of runs N(d+2)·R.
long saltelli_runs(long N, int d, int replicates = 1);
/// Row i of a Saltelli design with N base samples and d inputs (row order above).
SaltelliRow saltelli_row(long i, long N, int d);
/// The row index of (replicate, base, block, input) — the inverse of saltelli_row.
long saltelli_index(const SaltelliRow& r, long N, int d);

/// Where a Morris row sits: trajectory, step (0 = the trajectory's start), the input changed at
/// this step (−1 at step 0) and the signed change of its level, ±Δ in unit-grid units (0 at step 0).
/// The elementary effect of `input` is (y(row) − y(row − 1)) / delta.
struct MorrisStep {
    long trajectory = 0;
    int step = 0;
    int input = -1;
    double delta = 0.0;
};

class RankCorrelation;

class Design {
public:
    /// Validates the distributions (uncertain.<name>.<field>: their parameters, and with
    /// check_support() that their support stays inside the model parameter's range), the design
    /// (design.<key>) and the correlation (correlation.<key>). Sizes: samples ≥ 1; replicates ≥ 1 (only lhs, sobol and
    /// saltelli take replicates > 1); sobol: 1 ≤ d ≤ 40, samples a power of two ≤ 2^30;
    /// saltelli: d ≥ 1, 2d ≤ 40 with the Sobol' base, samples a power of two (Sobol' base);
    /// morris: d ≥ 1, levels even ≥ 2, trajectories ≥ 1; grid: one or two points entries ≥ 2
    /// each, inputs among the uncertain ones. A correlation is rejected with saltelli, morris and
    /// grid designs (it would break their structure).
    Design(const DesignSpec& spec, const std::vector<DistributionSpec>& inputs,
           const CorrelationSpec* correlation = nullptr);
    ~Design();
    Design(const Design&) = delete;
    Design& operator=(const Design&) = delete;

    DesignKind kind() const { return spec_.kind; }
    const DesignSpec& spec() const { return spec_; }
    /// The number of rows (runs).
    long size() const { return size_; }
    /// The number of uncertain inputs d (columns of a row).
    int dim() const { return static_cast<int>(dists_.size()); }
    const std::vector<std::string>& names() const { return names_; }
    const std::vector<Distribution>& distributions() const { return dists_; }
    /// Replicates R and rows per replicate (lhs, sobol: N; saltelli: N(d+2); else size()).
    int replicates() const { return spec_.replicates; }
    long replicate_size() const { return size_ / spec_.replicates; }
    int replicate_of(long i) const { return static_cast<int>(i / replicate_size()); }

    /// The unit row of sample i (0 ≤ i < size()): the probabilities fed to the quantile maps.
    void unit_row(long i, double* u) const;
    /// The physical inputs of sample i, in the order of names().
    void row(long i, double* x) const;
    /// Rows first … first + count − 1, row-major (count × dim()).
    void rows(long first, long count, double* x) const;

    /// Saltelli row structure (throws std::logic_error for other kinds).
    SaltelliRow saltelli(long i) const;
    /// Morris row structure (throws std::logic_error for other kinds), and Δ = p/(2(p−1)).
    MorrisStep morris(long i) const;
    double morris_delta() const;
    /// Grid: the swept inputs (indices into names()) and the values along each.
    const std::vector<int>& grid_inputs() const { return grid_inputs_; }
    const std::vector<double>& grid_values(int which) const { return grid_values_.at(static_cast<std::size_t>(which)); }
    /// True when row i is a draw from the input distribution and counts for /summary statistics:
    /// every row of mc, lhs, sobol and grid; the A and B rows of saltelli; no Morris row and no
    /// A_B^i row (DESIGN.md data flow).
    bool counts_for_summary(long i) const;
    /// One line: "sobol: 1024 samples × 4 replicates (Owen-scrambled), seed 7, 3 inputs".
    std::string describe() const;

private:
    void base_unit_row(long i, double* u) const;  // before the rank correlation
    double unit_value(int j, double level_u) const;

    DesignSpec spec_;
    std::vector<Distribution> dists_;
    std::vector<std::string> names_;
    long size_ = 0;
    std::unique_ptr<SobolSequence> sobol_;
    std::vector<int> grid_inputs_;
    std::vector<std::vector<double>> grid_values_, grid_units_;
    std::vector<double> medians_;
    std::unique_ptr<RankCorrelation> corr_;
    struct Cache;
    std::unique_ptr<Cache> cache_;
};

}  // namespace tribomc::uq
