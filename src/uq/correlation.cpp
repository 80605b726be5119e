#include "tribomc/uq/correlation.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "tribomc/model/errors.hpp"
#include "tribomc/uq/rng.hpp"

namespace tribomc::uq {

namespace {

std::string list(const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s + "]";
}

Eigen::MatrixXd score_target_of(const Eigen::MatrixXd& rho) {
    Eigen::MatrixXd p = rho;
    for (Eigen::Index i = 0; i < p.rows(); ++i)
        for (Eigen::Index j = 0; j < p.cols(); ++j)
            p(i, j) = i == j ? 1.0 : 2.0 * std::sin(std::numbers::pi * rho(i, j) / 6.0);
    return p;
}

}  // namespace

void validate(const CorrelationSpec& spec, const std::vector<std::string>& names, DesignKind kind) {
    if (kind == DesignKind::Saltelli || kind == DesignKind::Morris || kind == DesignKind::Grid) {
        const char* k = kind == DesignKind::Saltelli ? "saltelli" : kind == DesignKind::Morris ? "morris" : "grid";
        throw ConfigError("correlation", "", "a [correlation] only with design.kind = mc, lhs or sobol",
                          std::string("a rank correlation would break the structure of a ") + k + " design");
    }
    const std::size_t k = spec.inputs.size();
    if (k < 2)
        throw ConfigError("correlation.inputs", list(spec.inputs), "at least two uncertain inputs",
                          "nothing to correlate");
    for (std::size_t i = 0; i < k; ++i) {
        if (std::find(names.begin(), names.end(), spec.inputs[i]) == names.end())
            throw ConfigError("correlation.inputs", "\"" + spec.inputs[i] + "\"",
                              "names of uncertain inputs: " + list(names), "not an uncertain input");
        for (std::size_t j = 0; j < i; ++j)
            if (spec.inputs[j] == spec.inputs[i])
                throw ConfigError("correlation.inputs", "\"" + spec.inputs[i] + "\"", "distinct names",
                                  "listed twice");
    }
    if (spec.rank.size() != k)
        throw ConfigError("correlation.rank", std::to_string(spec.rank.size()) + " rows",
                          std::to_string(k) + "x" + std::to_string(k) + " (one row per input)", "wrong shape");
    Eigen::MatrixXd rho(k, k);
    for (std::size_t i = 0; i < k; ++i) {
        if (spec.rank[i].size() != k)
            throw ConfigError("correlation.rank", "row " + std::to_string(i + 1) + " has " +
                                                      std::to_string(spec.rank[i].size()) + " entries",
                              std::to_string(k) + " entries per row", "wrong shape");
        for (std::size_t j = 0; j < k; ++j) {
            const double r = spec.rank[i][j];
            if (!std::isfinite(r) || r < -1.0 || r > 1.0)
                throw ConfigError("correlation.rank", format_number(r), "-1 <= rho <= 1",
                                  "entry (" + std::to_string(i + 1) + ", " + std::to_string(j + 1) + ")");
            rho(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = r;
        }
    }
    for (std::size_t i = 0; i < k; ++i) {
        if (spec.rank[i][i] != 1.0)
            throw ConfigError("correlation.rank", format_number(spec.rank[i][i]), "1 on the diagonal",
                              "diagonal entry " + std::to_string(i + 1));
        for (std::size_t j = 0; j < i; ++j)
            if (std::fabs(spec.rank[i][j] - spec.rank[j][i]) > 1e-12)
                throw ConfigError("correlation.rank",
                                  format_number(spec.rank[i][j]) + " vs " + format_number(spec.rank[j][i]),
                                  "a symmetric matrix",
                                  "entries (" + std::to_string(i + 1) + ", " + std::to_string(j + 1) + ") and (" +
                                      std::to_string(j + 1) + ", " + std::to_string(i + 1) + ") differ");
    }
    // Positive definite: Cholesky must succeed with a pivot clearly above round-off, for the
    // matrix as given and for the normal-score target derived from it.
    auto pd = [](const Eigen::MatrixXd& m) {
        Eigen::LLT<Eigen::MatrixXd> llt(m);
        if (llt.info() != Eigen::Success) return false;
        const Eigen::MatrixXd l = llt.matrixL();
        return l.diagonal().minCoeff() > 1e-7;
    };
    if (!pd(rho))
        throw ConfigError("correlation.rank", "", "a positive definite matrix", "not positive definite");
    if (!pd(score_target_of(rho)))
        throw ConfigError("correlation.rank", "", "a positive definite matrix (also after 2 sin(pi rho / 6))",
                          "its normal-score equivalent is not positive definite");
    const long kmin = std::max<long>(16, 4 * static_cast<long>(k));
    if (spec.block < kmin)
        throw ConfigError("correlation.block", std::to_string(spec.block), "block >= " + std::to_string(kmin),
                          "too few rows per Iman-Conover block");
}

RankCorrelation::RankCorrelation(const CorrelationSpec& spec, const std::vector<std::string>& names,
                                 DesignKind kind) {
    validate(spec, names, kind);
    block_ = spec.block;
    const auto k = static_cast<Eigen::Index>(spec.inputs.size());
    target_.resize(k, k);
    for (Eigen::Index i = 0; i < k; ++i) {
        columns_.push_back(static_cast<int>(std::find(names.begin(), names.end(), spec.inputs[static_cast<std::size_t>(i)]) -
                                            names.begin()));
        for (Eigen::Index j = 0; j < k; ++j)
            target_(i, j) = spec.rank[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
    score_target_ = score_target_of(target_);
    score_chol_ = Eigen::LLT<Eigen::MatrixXd>(score_target_).matrixL();
}

long RankCorrelation::blocks(long n_rep) const { return std::max<long>(1, n_rep / block_); }

long RankCorrelation::block_of(long n, long n_rep) const { return std::min(n / block_, blocks(n_rep) - 1); }

long RankCorrelation::block_rows(long b, long n_rep) const {
    return b == blocks(n_rep) - 1 ? n_rep - b * block_ : block_;
}

void RankCorrelation::rearrange(double* u, long n, int d, std::uint64_t seed, int replicate, long block_index) const {
    const auto k = static_cast<Eigen::Index>(columns_.size());
    const auto nn = static_cast<Eigen::Index>(n);
    if (n < 2) return;
    // van der Waerden scores, each column in its own random order (Fisher–Yates on Philox words
    // at counter (block, ⌊i/4⌋, column)).
    std::vector<double> scores(static_cast<std::size_t>(n));
    for (long j = 0; j < n; ++j)
        scores[static_cast<std::size_t>(j)] =
            gsl_cdf_ugaussian_Pinv(static_cast<double>(j + 1) / static_cast<double>(n + 1));
    const Philox rng(seed, Stream::ImanConover, static_cast<std::uint32_t>(replicate));
    Eigen::MatrixXd S(nn, k);
    std::vector<double> col(scores);
    for (Eigen::Index c = 0; c < k; ++c) {
        col = scores;
        for (long i = n - 1; i >= 1; --i) {
            const auto w = rng(static_cast<std::uint64_t>(block_index), static_cast<std::uint64_t>(i) / 4,
                               static_cast<std::uint64_t>(c))[static_cast<std::size_t>(i) % 4];
            std::swap(col[static_cast<std::size_t>(i)], col[bounded(w, static_cast<std::uint64_t>(i) + 1)]);
        }
        for (Eigen::Index i = 0; i < nn; ++i) S(i, c) = col[static_cast<std::size_t>(i)];
    }
    // Sample correlation of the scores, E = QQᵀ; T = S Q⁻ᵀ Lᵀ has sample correlation LLᵀ exactly.
    const Eigen::RowVectorXd mean = S.colwise().mean();
    const Eigen::MatrixXd C = S.rowwise() - mean;
    Eigen::MatrixXd E = (C.transpose() * C) / static_cast<double>(n - 1);
    const Eigen::VectorXd sd = E.diagonal().cwiseSqrt();
    E = sd.cwiseInverse().asDiagonal() * E * sd.cwiseInverse().asDiagonal();
    Eigen::MatrixXd Y;  // Q⁻¹ Sᵀ: scores with identity sample correlation
    Eigen::LLT<Eigen::MatrixXd> llt(E);
    if (llt.info() == Eigen::Success)
        Y = llt.matrixL().solve(S.transpose());
    else
        Y = S.transpose();  // degenerate score sample (tiny blocks): skip the correction
    // T = (L Y)ᵀ has sample correlation P = LLᵀ. The ranks of T then have a Spearman matrix close
    // to, but (by sampling) not exactly, the target: correct P by the remaining error, scaled by
    // d(2 sin(πρ/6))/dρ, for a few rounds and keep the ranks closest to the target.
    const double mid = 0.5 * static_cast<double>(n - 1);
    const double ss = static_cast<double>(n) * (static_cast<double>(n) * static_cast<double>(n) - 1.0) / 12.0;  // Σ (r − mid)²
    std::vector<std::vector<long>> order(static_cast<std::size_t>(k), std::vector<long>(static_cast<std::size_t>(n)));
    std::vector<std::vector<long>> best;
    std::vector<std::vector<double>> rk(static_cast<std::size_t>(k), std::vector<double>(static_cast<std::size_t>(n)));
    double best_err = INFINITY;
    Eigen::MatrixXd P = score_target_;
    for (int round = 0; round < kRounds; ++round) {
        Eigen::LLT<Eigen::MatrixXd> lp(P);
        if (lp.info() != Eigen::Success) break;  // the correction left the PD cone: keep the best so far
        const Eigen::MatrixXd T = (Eigen::MatrixXd(lp.matrixL()) * Y).transpose();
        for (Eigen::Index c = 0; c < k; ++c) {
            auto& o = order[static_cast<std::size_t>(c)];
            std::iota(o.begin(), o.end(), 0L);
            std::stable_sort(o.begin(), o.end(), [&](long a, long b) { return T(a, c) < T(b, c); });
            for (long q = 0; q < n; ++q) rk[static_cast<std::size_t>(c)][static_cast<std::size_t>(o[static_cast<std::size_t>(q)])] = static_cast<double>(q) - mid;
        }
        double err = 0;
        Eigen::MatrixXd R = Eigen::MatrixXd::Identity(k, k);
        for (Eigen::Index i = 0; i < k; ++i)
            for (Eigen::Index j = 0; j < i; ++j) {
                double sxy = 0;
                const auto& ri = rk[static_cast<std::size_t>(i)];
                const auto& rj = rk[static_cast<std::size_t>(j)];
                for (long q = 0; q < n; ++q) sxy += ri[static_cast<std::size_t>(q)] * rj[static_cast<std::size_t>(q)];
                R(i, j) = R(j, i) = sxy / ss;
                err = std::max(err, std::fabs(R(i, j) - target_(i, j)));
            }
        if (err < best_err) {
            best_err = err;
            best = order;
        }
        if (err < 1e-3) break;
        for (Eigen::Index i = 0; i < k; ++i)
            for (Eigen::Index j = 0; j < k; ++j)
                if (i != j)
                    P(i, j) += (target_(i, j) - R(i, j)) * (std::numbers::pi / 3.0) * std::cos(std::numbers::pi * target_(i, j) / 6.0);
    }
    // Reorder each correlated column to the chosen ranks.
    std::vector<double> values(static_cast<std::size_t>(n));
    for (Eigen::Index c = 0; c < k; ++c) {
        const int jc = columns_[static_cast<std::size_t>(c)];
        const auto& o = best[static_cast<std::size_t>(c)];
        for (long i = 0; i < n; ++i) values[static_cast<std::size_t>(i)] = u[i * d + jc];
        std::sort(values.begin(), values.end());
        for (long q = 0; q < n; ++q) u[o[static_cast<std::size_t>(q)] * d + jc] = values[static_cast<std::size_t>(q)];
    }
}

}  // namespace tribomc::uq
