// Solver-induced bias of a statistic from paired samples (issue 16; docs/work-precision.md
// "The ensemble study"): the same pilot rows solved at a trial setting (a) and at a tight
// reference (b). Every function takes the pairs where both values are finite; the caller counts
// the others (failures, a first-passage time reached at one setting only) as indicator flips.
//
// Pure functions, no I/O, no MPI; deterministic (the bootstrap has a fixed seed), so a study gives
// the same table on any number of ranks.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace tribomc::uq {

/// A bias estimate and its 95 % interval.
struct Bias {
    double bias = 0.0, lo = 0.0, hi = 0.0;
};

/// Mean of a − b: the mean of the paired differences with its Student-t interval
/// (t_{0.975, n−1} · sd/√n). n < 2: NaN.
Bias paired_mean_bias(std::span<const double> a, std::span<const double> b);

/// Quantile q of a minus quantile q of b (uq::quantiles' definition), with a paired bootstrap
/// percentile interval: `resamples` resamples of the pair indices (the same for every level),
/// the 2.5 % and 97.5 % points of the resampled differences. One result per level.
std::vector<Bias> paired_quantile_bias(std::span<const double> a, std::span<const double> b,
                                       std::span<const double> levels, int resamples = 400,
                                       std::uint64_t seed = 20261225);

/// P(a) − P(b) of an indicator (0/1 per pair). With no flips (a_i = b_i for all i) the bias is
/// 0 and its interval ±3/n (the rule of three: a 95 % upper bound of the flip rate, which bounds
/// |P(a) − P(b)|); with flips, the t-interval of the paired differences, never narrower than ±3/n.
/// `identical` (the reference against itself): bias and interval 0.
Bias paired_indicator_bias(std::span<const std::int8_t> a, std::span<const std::int8_t> b, bool identical = false);

/// The 95 % half-width of a mean at n_full samples, from the pilot's standard deviation: z·sd/√N
/// (the i.i.d. value; LHS and Sobol' designs do better, so this is conservative for them).
double mean_halfwidth(std::span<const double> pilot, std::int64_t n_full);
/// The 95 % half-width of quantile q at n_full samples: the distribution-free order-statistic
/// interval, (Q(q + δ) − Q(q − δ))/2 with δ = z·√(q(1 − q)/N), Q the pilot's empirical quantile.
double quantile_halfwidth(std::span<const double> pilot, double q, std::int64_t n_full);
/// The 95 % Wilson half-width of a proportion p at n_full samples (what `summary` prints;
/// non-zero at p = 0 or 1).
double proportion_halfwidth(double p, std::int64_t n_full);

}  // namespace tribomc::uq
