// Rank correlation between uncertain inputs ([correlation] rank = [[..]], inputs = [..]) by the
// Iman–Conover method (Iman & Conover 1982): the columns of a sample are rearranged (each keeps
// its set of values, so every marginal — and LHS/Sobol' one-dimensional stratification — is
// untouched) so that their ranks follow those of a matrix of normal scores with the target
// correlation.
//
// Iman–Conover needs a whole sample matrix, which would break "row i depends only on
// (seed, design, i)". So it is applied per block: the rows of a replicate are cut into blocks of
// `block` rows (default 1024; the last block takes the remainder, so blocks hold between block
// and 2·block − 1 rows, or the whole replicate if it is shorter), and each block is rearranged on
// its own with score permutations keyed by (seed, replicate, block index). Every rank computes
// the same block for the same row; a row costs one block's work (cached by Design).
//
// Within a block: van der Waerden scores Φ⁻¹(j/(n+1)) in a random order per column; their
// sample correlation E = QQᵀ and the target P = LLᵀ (Cholesky); T = S Q⁻ᵀ Lᵀ has sample
// correlation exactly P; each column of the block is then reordered to the ranks of T's column.
// The target for the scores starts at the Pearson correlation that gives the requested Spearman
// one for normal variables, P_ij = 2 sin(π ρ_ij / 6); since a finite block's ranks miss it by
// sampling error (~0.02 at 1024 rows), P is then corrected by the measured Spearman error for up
// to six rounds (stopping below 1e-3), keeping the ranks closest to the target.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <string>
#include <vector>

#include "tribomc/uq/spec.hpp"

namespace tribomc::uq {

/// Checks a [correlation] against the uncertain input names and the design kind: at least two
/// inputs, distinct, each among `names` ("correlation.inputs"); rank a k×k matrix, finite,
/// entries in [−1, 1], unit diagonal, symmetric, positive definite (Eigen LLT; also the derived
/// normal-score matrix) ("correlation.rank"); block ≥ 16 and ≥ 4k ("correlation.block"); not with
/// saltelli, morris or grid designs ("correlation" — the kind is named in the message).
void validate(const CorrelationSpec& spec, const std::vector<std::string>& names, DesignKind kind);

class RankCorrelation {
public:
    /// Validates (see validate()) and prepares the Cholesky factor of the score target.
    RankCorrelation(const CorrelationSpec& spec, const std::vector<std::string>& names, DesignKind kind);
    /// Indices (into names) of the correlated inputs, in the order of spec.inputs.
    const std::vector<int>& columns() const { return columns_; }
    long block() const { return block_; }
    /// The target Spearman matrix (k×k) and the normal-score Pearson target 2 sin(πρ/6).
    const Eigen::MatrixXd& target() const { return target_; }
    const Eigen::MatrixXd& score_target() const { return score_target_; }

    /// Blocks of a replicate with n_rep rows: how many, and the block holding local row n.
    long blocks(long n_rep) const;
    long block_of(long n, long n_rep) const;
    /// First row and row count of block b.
    long block_begin(long b) const { return b * block_; }
    long block_rows(long b, long n_rep) const;

    /// Rearrange, in place, the correlated columns of the row-major n×d unit matrix u (all d
    /// columns present; only columns() move). Deterministic in (seed, replicate, block_index).
    void rearrange(double* u, long n, int d, std::uint64_t seed, int replicate, long block_index) const;

private:
    static constexpr int kRounds = 6;  // correction rounds of the score target per block
    std::vector<int> columns_;
    long block_ = 1024;
    Eigen::MatrixXd target_, score_target_, score_chol_;
};

}  // namespace tribomc::uq
