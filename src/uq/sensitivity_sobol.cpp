// Sobol indices from a Saltelli design with percentile-bootstrap intervals (sensitivity.hpp).
#include "tribomc/uq/sensitivity.hpp"

#include "tribomc/model/errors.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tribomc::uq {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Base-index draws for bootstrap resample b: counter-based (Philox4x64-10, Salmon et al. 2011), so
// draw j of resample b is a pure function of (seed, b, j) — reproducible and order-free.
// Mapping a 64-bit word to [0, m) by the high half of w·m (Lemire 2019) without the rejection
// step: its bias, at most m/2^64 (< 1e-12 for any design here), is far below bootstrap noise.
// Hand-written because std::uniform_int_distribution's algorithm differs between standard libraries.
class ResampleStream {
public:
    ResampleStream(std::uint64_t seed, std::uint64_t resample) {
        key_.v[0] = seed;
        key_.v[1] = 0x5a17e111ULL;  // domain tag: Sobol bootstrap (other users of Philox use other tags)
        ctr_.v[0] = resample;
        ctr_.v[1] = ctr_.v[2] = ctr_.v[3] = 0;
    }
    std::size_t draw(std::size_t j, std::size_t m) {
        const std::uint64_t block = j / 4;
        if (block != block_ || !have_) {
            ctr_.v[1] = block;
            out_ = r123::Philox4x64()(ctr_, key_);
            block_ = block;
            have_ = true;
        }
        return static_cast<std::size_t>(mulhi(out_.v[j % 4], static_cast<std::uint64_t>(m)));
    }

private:
    static std::uint64_t mulhi(std::uint64_t a, std::uint64_t b) {
        __extension__ using u128 = unsigned __int128;
        return static_cast<std::uint64_t>((static_cast<u128>(a) * b) >> 64);
    }
    r123::Philox4x64::key_type key_{};
    r123::Philox4x64::ctr_type ctr_{};
    r123::Philox4x64::ctr_type out_{};
    std::uint64_t block_ = 0;
    bool have_ = false;
};

// The used base indices' values, packed: per row fA, fB, fAB_0 … fAB_{d−1}.
struct Packed {
    std::size_t d = 0, m = 0;
    std::vector<double> v;  // m × (d + 2)
    const double* row(std::size_t j) const { return v.data() + j * (d + 2); }
};

// S1, ST and the moments over the rows `rows` (a multiset of packed indices; nullptr: 0..m−1).
// Returns false when V is zero (or not finite).
bool estimate(const Packed& p, const std::vector<std::size_t>* rows, std::vector<double>& S1, std::vector<double>& ST,
              double& mean, double& var) {
    const std::size_t m = p.m, d = p.d;
    const auto at = [&](std::size_t k) { return p.row(rows ? (*rows)[k] : k); };
    // Two passes: the mean over A ∪ B, then the centred sums (accurate for outputs with |E f| ≫ σ).
    double s = 0.0;
    for (std::size_t k = 0; k < m; ++k) s += at(k)[0] + at(k)[1];
    mean = s / (2.0 * static_cast<double>(m));
    double ss = 0.0;
    std::vector<double> s1(d, 0.0), st(d, 0.0);
    for (std::size_t k = 0; k < m; ++k) {
        const double* r = at(k);
        const double a = r[0], b = r[1], bc = b - mean;
        ss += (a - mean) * (a - mean) + bc * bc;
        for (std::size_t i = 0; i < d; ++i) {
            const double ab = r[2 + i];
            s1[i] += bc * (ab - a);               // Saltelli 2010 (b), centred
            st[i] += (a - ab) * (a - ab);         // Jansen 1999 (f)
        }
    }
    var = ss / (2.0 * static_cast<double>(m));
    if (!(var > 0.0) || !std::isfinite(var)) return false;
    for (std::size_t i = 0; i < d; ++i) {
        S1[i] = s1[i] / static_cast<double>(m) / var;
        ST[i] = st[i] / (2.0 * static_cast<double>(m)) / var;
    }
    return true;
}

}  // namespace

void SobolOptions::validate() const {
    if (bootstrap < 0)
        throw ConfigError("sensitivity.bootstrap", std::to_string(bootstrap), "an integer >= 0 (0: no intervals)");
    check_ci_level(level);
}

SobolIndices sobol_saltelli(std::span<const double> fA, std::span<const double> fB, MatrixView fAB,
                            const SobolOptions& options) {
    options.validate();
    const std::size_t N = fA.size();
    if (fB.size() != N)
        throw std::invalid_argument("sobol_saltelli: f(A) has " + std::to_string(N) + " values, f(B) " +
                                    std::to_string(fB.size()));
    if (fAB.cols == 0 || fAB.data.size() != N * fAB.cols)
        throw std::invalid_argument("sobol_saltelli: f(A_B) must be N × d = " + std::to_string(N) + " × d, got " +
                                    std::to_string(fAB.data.size()) + " values");
    const std::size_t d = fAB.cols;

    // Drop every base index with a NaN among its d + 2 values (DESIGN.md).
    Packed p;
    p.d = d;
    p.v.reserve(N * (d + 2));
    SobolIndices out;
    for (std::size_t n = 0; n < N; ++n) {
        bool ok = !std::isnan(fA[n]) && !std::isnan(fB[n]);
        for (std::size_t i = 0; ok && i < d; ++i) ok = !std::isnan(fAB(n, i));
        if (!ok) {
            ++out.n_dropped;
            continue;
        }
        p.v.push_back(fA[n]);
        p.v.push_back(fB[n]);
        for (std::size_t i = 0; i < d; ++i) p.v.push_back(fAB(n, i));
    }
    p.m = p.v.size() / (d + 2);
    out.n_used = static_cast<std::int64_t>(p.m);

    out.S1.assign(d, kNaN);
    out.ST.assign(d, kNaN);
    out.S1_ci.assign(d, Interval{});
    out.ST_ci.assign(d, Interval{});
    out.S1_se.assign(d, kNaN);
    out.ST_se.assign(d, kNaN);
    out.negative_significant.assign(d, 0);
    if (p.m < 2) return out;
    if (!estimate(p, nullptr, out.S1, out.ST, out.mean, out.variance)) {
        out.S1.assign(d, kNaN);
        out.ST.assign(d, kNaN);
        return out;
    }
    if (options.bootstrap == 0) return out;

    // Bootstrap: replicate r of index i at rep[i][r].
    std::vector<std::vector<double>> rep1(d), repT(d);
    std::vector<std::size_t> rows(p.m);
    std::vector<double> S1(d), ST(d);
    for (int b = 0; b < options.bootstrap; ++b) {
        ResampleStream rs(options.seed, static_cast<std::uint64_t>(b));
        for (std::size_t j = 0; j < p.m; ++j) rows[j] = rs.draw(j, p.m);
        double mean, var;
        if (!estimate(p, &rows, S1, ST, mean, var)) continue;  // a resample of identical values
        for (std::size_t i = 0; i < d; ++i) {
            rep1[i].push_back(S1[i]);
            repT[i].push_back(ST[i]);
        }
    }
    out.bootstrap = static_cast<int>(rep1[0].size());
    if (out.bootstrap < 2) return out;
    const double lo = 0.5 * (1.0 - options.level), hi = 0.5 * (1.0 + options.level);
    for (std::size_t i = 0; i < d; ++i) {
        out.S1_se[i] = moments(rep1[i]).stddev();
        out.ST_se[i] = moments(repT[i]).stddev();
        std::sort(rep1[i].begin(), rep1[i].end());
        std::sort(repT[i].begin(), repT[i].end());
        out.S1_ci[i] = {quantile_sorted(rep1[i], lo), quantile_sorted(rep1[i], hi)};
        out.ST_ci[i] = {quantile_sorted(repT[i], lo), quantile_sorted(repT[i], hi)};
        out.negative_significant[i] = out.S1_ci[i].hi < 0.0 ? 1 : 0;
    }
    return out;
}

namespace {
// Split an interleaved N × (d + 2) block into f(A), f(B), f(A_B).
void split_rows(std::span<const double> y, std::size_t d, std::vector<double>& fA, std::vector<double>& fB,
                std::vector<double>& fAB) {
    const std::size_t N = y.size() / (d + 2);
    fA.resize(N);
    fB.resize(N);
    fAB.resize(N * d);
    for (std::size_t j = 0; j < N; ++j) {
        const double* r = y.data() + j * (d + 2);
        fA[j] = r[0];
        fB[j] = r[1];
        std::copy(r + 2, r + 2 + d, fAB.begin() + static_cast<std::ptrdiff_t>(j * d));
    }
}
}  // namespace

SobolIndices sobol_saltelli_rows(std::span<const double> y, int d, const SobolOptions& options) {
    if (d < 1 || y.size() % (static_cast<std::size_t>(d) + 2) != 0)
        throw std::invalid_argument("sobol_saltelli_rows: " + std::to_string(y.size()) +
                                    " outputs is not N(d + 2) for d = " + std::to_string(d));
    std::vector<double> fA, fB, fAB;
    split_rows(y, static_cast<std::size_t>(d), fA, fB, fAB);
    return sobol_saltelli(fA, fB, MatrixView{fAB, static_cast<std::size_t>(d)}, options);
}

SobolIndices sobol_saltelli_replicates(std::span<const double> y, int d, int replicates, double level) {
    check_ci_level(level);
    if (d < 1 || replicates < 1 || y.size() % (static_cast<std::size_t>(replicates) * (static_cast<std::size_t>(d) + 2)) != 0)
        throw std::invalid_argument("sobol_saltelli_replicates: " + std::to_string(y.size()) +
                                    " outputs is not R·N(d + 2) for R = " + std::to_string(replicates) +
                                    ", d = " + std::to_string(d));
    const std::size_t ud = static_cast<std::size_t>(d);
    const std::size_t per = y.size() / static_cast<std::size_t>(replicates);
    std::vector<Moments> m1(ud), mT(ud);
    Moments mean, var;
    SobolIndices out;
    for (int r = 0; r < replicates; ++r) {
        const SobolIndices s =
            sobol_saltelli_rows(y.subspan(static_cast<std::size_t>(r) * per, per), d, SobolOptions{0, level, 1});
        out.n_used += s.n_used;
        out.n_dropped += s.n_dropped;
        if (std::isnan(s.variance) || std::isnan(s.S1[0])) continue;  // undefined in this replicate
        mean.add(s.mean);
        var.add(s.variance);
        for (std::size_t i = 0; i < ud; ++i) {
            m1[i].add(s.S1[i]);
            mT[i].add(s.ST[i]);
        }
    }
    out.mean = mean.count > 0 ? mean.mean : kNaN;
    out.variance = var.count > 0 ? var.mean : kNaN;
    out.S1.assign(ud, kNaN);
    out.ST.assign(ud, kNaN);
    out.S1_se.assign(ud, kNaN);
    out.ST_se.assign(ud, kNaN);
    out.S1_ci.assign(ud, Interval{});
    out.ST_ci.assign(ud, Interval{});
    out.negative_significant.assign(ud, 0);
    for (std::size_t i = 0; i < ud; ++i) {
        if (m1[i].count == 0) continue;
        out.S1[i] = m1[i].mean;
        out.ST[i] = mT[i].mean;
        out.S1_se[i] = m1[i].standard_error();
        out.ST_se[i] = mT[i].standard_error();
        out.S1_ci[i] = mean_ci(m1[i], level);
        out.ST_ci[i] = mean_ci(mT[i], level);
        out.negative_significant[i] = out.S1_ci[i].hi < 0.0 ? 1 : 0;
    }
    return out;
}

}  // namespace tribomc::uq
