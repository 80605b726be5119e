// Rank correlations (Spearman, PRCC), Morris elementary effects and input rankings (sensitivity.hpp).
#include "tribomc/uq/sensitivity.hpp"

#include <Eigen/Dense>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace tribomc::uq {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_matrix(MatrixView X, std::size_t n, const char* what) {
    if (X.cols == 0 || X.data.size() % X.cols != 0)
        throw std::invalid_argument(std::string(what) + ": matrix of " + std::to_string(X.data.size()) +
                                    " values is not a whole number of rows of " + std::to_string(X.cols));
    if (X.rows() != n)
        throw std::invalid_argument(std::string(what) + ": " + std::to_string(X.rows()) + " rows but " +
                                    std::to_string(n) + " outputs");
}

// Pearson correlation of two equally long vectors (two-pass); NaN when either is constant.
double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const Eigen::VectorXd ca = a.array() - a.mean();
    const Eigen::VectorXd cb = b.array() - b.mean();
    const double saa = ca.squaredNorm(), sbb = cb.squaredNorm();
    if (!(saa > 0.0) || !(sbb > 0.0)) return kNaN;
    return std::clamp(ca.dot(cb) / std::sqrt(saa * sbb), -1.0, 1.0);
}

// Fisher-z interval and t-test p-value of a (partial) correlation r from n rows.
// se: standard error of atanh(r); df: degrees of freedom of the t statistic.
Correlation with_uncertainty(double r, std::int64_t n, double se, double df, double level) {
    Correlation c;
    c.r = r;
    c.n = n;
    if (std::isnan(r)) return c;
    if (std::fabs(r) == 1.0) {  // exact (e.g. monotone data): the interval collapses
        c.ci = {r, r};
        c.p_value = df > 0 ? 0.0 : kNaN;
        return c;
    }
    if (se > 0 && std::isfinite(se)) {
        const double z = std::atanh(r), h = two_sided_z(level) * se;
        c.ci = {std::tanh(z - h), std::tanh(z + h)};
    }
    if (df > 0) {
        const double t = r * std::sqrt(df / (1.0 - r * r));
        c.p_value = 2.0 * gsl_cdf_tdist_Q(std::fabs(t), df);
    }
    return c;
}

}  // namespace

// ----- Ranks and Spearman ---------------------------------------------------------------------

std::vector<double> average_ranks(std::span<const double> x) {
    std::vector<std::size_t> idx;
    idx.reserve(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isnan(x[i])) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    std::vector<double> r(x.size(), kNaN);
    for (std::size_t s = 0; s < idx.size();) {
        std::size_t e = s + 1;
        while (e < idx.size() && x[idx[e]] == x[idx[s]]) ++e;
        const double avg = 0.5 * static_cast<double>(s + 1 + e);  // mean of ranks s+1 … e
        for (std::size_t k = s; k < e; ++k) r[idx[k]] = avg;
        s = e;
    }
    return r;
}

Correlation spearman(std::span<const double> x, std::span<const double> y, double level) {
    check_ci_level(level);
    if (x.size() != y.size())
        throw std::invalid_argument("spearman: x has " + std::to_string(x.size()) + " values, y " +
                                    std::to_string(y.size()));
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isnan(x[i]) && !std::isnan(y[i])) {
            xs.push_back(x[i]);
            ys.push_back(y[i]);
        }
    const auto n = static_cast<std::int64_t>(xs.size());
    if (n < 2) return with_uncertainty(kNaN, n, kNaN, 0, level);
    const std::vector<double> rx = average_ranks(xs), ry = average_ranks(ys);
    const double r = pearson(Eigen::Map<const Eigen::VectorXd>(rx.data(), n),
                             Eigen::Map<const Eigen::VectorXd>(ry.data(), n));
    const double se = n > 3 ? std::sqrt(1.06 / static_cast<double>(n - 3)) : kNaN;
    return with_uncertainty(r, n, se, static_cast<double>(n - 2), level);
}

std::vector<Correlation> spearman_columns(MatrixView X, std::span<const double> y, double level) {
    check_matrix(X, y.size(), "spearman_columns");
    std::vector<Correlation> out;
    std::vector<double> col(y.size());
    for (std::size_t c = 0; c < X.cols; ++c) {
        for (std::size_t r = 0; r < y.size(); ++r) col[r] = X(r, c);
        out.push_back(spearman(col, y, level));
    }
    return out;
}

// ----- PRCC -----------------------------------------------------------------------------------

std::vector<Correlation> prcc(MatrixView X, std::span<const double> y, double level) {
    check_ci_level(level);
    check_matrix(X, y.size(), "prcc");
    const std::size_t d = X.cols;
    // Listwise deletion: a row takes part only when y and every input are numbers.
    std::vector<std::size_t> keep;
    for (std::size_t r = 0; r < y.size(); ++r) {
        bool ok = !std::isnan(y[r]);
        for (std::size_t c = 0; ok && c < d; ++c) ok = !std::isnan(X(r, c));
        if (ok) keep.push_back(r);
    }
    const auto n = static_cast<Eigen::Index>(keep.size());
    const auto q = static_cast<double>(d - 1);  // number of controlled inputs
    std::vector<Correlation> out(d);
    for (auto& c : out) c.n = n;
    if (n <= static_cast<Eigen::Index>(d) + 1) return out;

    // Rank-transform each column and y over the kept rows.
    Eigen::MatrixXd R(n, static_cast<Eigen::Index>(d));
    std::vector<double> tmp(keep.size());
    for (std::size_t c = 0; c < d; ++c) {
        for (std::size_t k = 0; k < keep.size(); ++k) tmp[k] = X(keep[k], c);
        const std::vector<double> rk = average_ranks(tmp);
        R.col(static_cast<Eigen::Index>(c)) = Eigen::Map<const Eigen::VectorXd>(rk.data(), n);
    }
    for (std::size_t k = 0; k < keep.size(); ++k) tmp[k] = y[keep[k]];
    const std::vector<double> rys = average_ranks(tmp);
    const Eigen::Map<const Eigen::VectorXd> ry(rys.data(), n);

    const double df = static_cast<double>(n) - 2.0 - q;
    const double se = static_cast<double>(n) - 3.0 - q > 0 ? 1.0 / std::sqrt(static_cast<double>(n) - 3.0 - q) : kNaN;
    const double scale = static_cast<double>(n);  // ranks are O(n): relative threshold for "no residual"
    for (std::size_t i = 0; i < d; ++i) {
        // Z = [1, ranks of the other inputs]
        Eigen::MatrixXd Z(n, static_cast<Eigen::Index>(d));
        Z.col(0).setOnes();
        for (std::size_t c = 0, j = 1; c < d; ++c)
            if (c != i) Z.col(static_cast<Eigen::Index>(j++)) = R.col(static_cast<Eigen::Index>(c));
        const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Z);
        const Eigen::VectorXd xi = R.col(static_cast<Eigen::Index>(i));
        const Eigen::VectorXd ex = xi - Z * qr.solve(xi);
        const Eigen::VectorXd ey = ry - Z * qr.solve(Eigen::VectorXd(ry));
        double r = kNaN;
        // A residual at rounding level means x_i (or y) is a function of the other inputs' ranks.
        if (ex.norm() > 1e-10 * scale * std::sqrt(scale) && ey.norm() > 1e-10 * scale * std::sqrt(scale))
            r = std::clamp(ex.dot(ey) / (ex.norm() * ey.norm()), -1.0, 1.0);
        out[i] = with_uncertainty(r, n, se, df, level);
    }
    return out;
}

// ----- Morris ---------------------------------------------------------------------------------

MorrisTrajectory morris_trajectory(MatrixView points, std::span<const double> outputs) {
    const std::size_t d = points.cols;
    if (d == 0 || points.data.size() != (d + 1) * d)
        throw std::invalid_argument("morris_trajectory: need (d + 1) × d points, got " +
                                    std::to_string(points.data.size()) + " values for d = " + std::to_string(d));
    if (outputs.size() != d + 1)
        throw std::invalid_argument("morris_trajectory: need d + 1 = " + std::to_string(d + 1) + " outputs, got " +
                                    std::to_string(outputs.size()));
    MorrisTrajectory t;
    t.outputs.assign(outputs.begin(), outputs.end());
    for (std::size_t s = 0; s < d; ++s) {
        int moved = -1;
        for (std::size_t c = 0; c < d; ++c) {
            if (points(s + 1, c) == points(s, c)) continue;
            if (moved >= 0)
                throw std::invalid_argument("morris_trajectory: step " + std::to_string(s) +
                                            " changes more than one input");
            moved = static_cast<int>(c);
        }
        if (moved < 0) throw std::invalid_argument("morris_trajectory: step " + std::to_string(s) + " changes no input");
        t.changed.push_back(moved);
        t.delta.push_back(points(s + 1, static_cast<std::size_t>(moved)) - points(s, static_cast<std::size_t>(moved)));
    }
    return t;
}

std::vector<MorrisTrajectory> morris_trajectories(MatrixView points, std::span<const double> outputs) {
    const std::size_t d = points.cols;
    if (d == 0 || points.data.size() % d != 0 || points.rows() != outputs.size() || outputs.size() % (d + 1) != 0)
        throw std::invalid_argument("morris_trajectories: need T(d + 1) rows of d inputs and one output per row");
    std::vector<MorrisTrajectory> out;
    const std::size_t T = outputs.size() / (d + 1);
    for (std::size_t t = 0; t < T; ++t) {
        const MatrixView pts{points.data.subspan(t * (d + 1) * d, (d + 1) * d), d};
        out.push_back(morris_trajectory(pts, outputs.subspan(t * (d + 1), d + 1)));
    }
    return out;
}

std::vector<MorrisTrajectory> morris_trajectories(std::span<const double> outputs, std::span<const int> inputs,
                                                  std::span<const double> deltas, int d) {
    if (d < 1) throw std::invalid_argument("morris_trajectories: d must be >= 1");
    const auto k = static_cast<std::size_t>(d) + 1;
    if (inputs.size() != outputs.size() || deltas.size() != outputs.size() || outputs.size() % k != 0)
        throw std::invalid_argument("morris_trajectories: outputs, inputs and deltas need T(d + 1) = T·" +
                                    std::to_string(k) + " entries each");
    std::vector<MorrisTrajectory> out(outputs.size() / k);
    for (std::size_t t = 0; t < out.size(); ++t) {
        MorrisTrajectory& tr = out[t];
        tr.outputs.assign(outputs.begin() + static_cast<std::ptrdiff_t>(t * k),
                          outputs.begin() + static_cast<std::ptrdiff_t>((t + 1) * k));
        for (std::size_t s = 1; s < k; ++s) {
            tr.changed.push_back(inputs[t * k + s]);
            tr.delta.push_back(deltas[t * k + s]);
        }
    }
    return out;
}

MorrisIndices morris(std::span<const MorrisTrajectory> trajectories, int d) {
    if (d < 1) throw std::invalid_argument("morris: d must be >= 1");
    const auto ud = static_cast<std::size_t>(d);
    std::vector<Moments> ee(ud);
    std::vector<double> abs_sum(ud, 0.0);
    for (std::size_t t = 0; t < trajectories.size(); ++t) {
        const MorrisTrajectory& tr = trajectories[t];
        if (tr.changed.size() != tr.delta.size() || tr.outputs.size() != tr.changed.size() + 1)
            throw std::invalid_argument("morris: trajectory " + std::to_string(t) +
                                        " needs outputs.size() = changed.size() + 1 = delta.size() + 1");
        for (std::size_t s = 0; s < tr.changed.size(); ++s) {
            const int i = tr.changed[s];
            const double dl = tr.delta[s];
            if (i < 0 || i >= d)
                throw std::invalid_argument("morris: trajectory " + std::to_string(t) + " moves input " +
                                            std::to_string(i) + " outside [0, " + std::to_string(d) + ")");
            if (!std::isfinite(dl) || dl == 0.0)
                throw std::invalid_argument("morris: trajectory " + std::to_string(t) + " has step Δ = " +
                                            std::to_string(dl));
            const double e = (tr.outputs[s + 1] - tr.outputs[s]) / dl;
            if (std::isnan(e)) continue;  // a failed sample on either side of the step
            ee[static_cast<std::size_t>(i)].add(e);
            abs_sum[static_cast<std::size_t>(i)] += std::fabs(e);
        }
    }
    MorrisIndices m;
    for (std::size_t i = 0; i < ud; ++i) {
        const double n = ee[i].count;
        m.n.push_back(static_cast<std::int64_t>(n));
        m.mu.push_back(n > 0 ? ee[i].mean : kNaN);
        m.mu_star.push_back(n > 0 ? abs_sum[i] / n : kNaN);
        m.sigma.push_back(ee[i].stddev());
    }
    return m;
}

// ----- Ranking --------------------------------------------------------------------------------

const char* to_string(RankingMethod m) {
    switch (m) {
        case RankingMethod::TotalSobol: return "ST";
        case RankingMethod::MorrisMuStar: return "mu_star";
        case RankingMethod::AbsPRCC: return "abs_prcc";
        case RankingMethod::None: break;
    }
    return "none";
}

std::vector<int> order_by_score(std::span<const double> score) {
    std::vector<int> order(score.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        const double sa = score[static_cast<std::size_t>(a)], sb = score[static_cast<std::size_t>(b)];
        if (std::isnan(sa)) return false;
        if (std::isnan(sb)) return true;
        return sa > sb;
    });
    return order;
}

Ranking rank_inputs(std::span<const double> st, std::span<const double> mu_star, std::span<const double> prcc) {
    std::size_t d = 0;
    for (auto s : {st, mu_star, prcc}) {
        if (s.empty()) continue;
        if (d != 0 && s.size() != d) throw std::invalid_argument("rank_inputs: arrays of different lengths");
        d = s.size();
    }
    const auto available = [](std::span<const double> s) {
        return std::any_of(s.begin(), s.end(), [](double v) { return !std::isnan(v); });
    };
    Ranking r;
    if (available(st)) {
        r.method = RankingMethod::TotalSobol;
        r.order = order_by_score(st);
    } else if (available(mu_star)) {
        r.method = RankingMethod::MorrisMuStar;
        r.order = order_by_score(mu_star);
    } else if (available(prcc)) {
        r.method = RankingMethod::AbsPRCC;
        std::vector<double> a(prcc.size());
        std::transform(prcc.begin(), prcc.end(), a.begin(), [](double v) { return std::fabs(v); });
        r.order = order_by_score(a);
    }
    return r;
}

}  // namespace tribomc::uq
