#include "tribomc/uq/design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "tribomc/model/errors.hpp"
#include "tribomc/uq/correlation.hpp"
#include "tribomc/uq/rng.hpp"

namespace tribomc::uq {

namespace {

bool is_power_of_two(long n) { return n > 0 && (n & (n - 1)) == 0; }

std::string power_of_two_hint(long n) {
    long lo = 1;
    while (lo * 2 <= n) lo *= 2;
    return fmt::format("a power of two, e.g. {} or {}", lo, lo * 2);
}

constexpr long kMaxRows = 1L << 46;  // far beyond any run; keeps N·(d+2)·R and counters in range

}  // namespace

const char* design_kind_name(DesignKind kind) {
    switch (kind) {
        case DesignKind::MC: return "mc";
        case DesignKind::LHS: return "lhs";
        case DesignKind::Sobol: return "sobol";
        case DesignKind::Saltelli: return "saltelli";
        case DesignKind::Morris: return "morris";
        case DesignKind::Grid: return "grid";
    }
    return "?";
}

DesignKind parse_design_kind(const std::string& text, const std::string& key) {
    for (DesignKind k : {DesignKind::MC, DesignKind::LHS, DesignKind::Sobol, DesignKind::Saltelli, DesignKind::Morris,
                         DesignKind::Grid})
        if (text == design_kind_name(k)) return k;
    throw ConfigError(key, "\"" + text + "\"", "mc, lhs, sobol, saltelli, morris, grid", "unknown design");
}

struct Design::Cache {
    std::mutex mutex;
    long key = -1;     // replicate · blocks + block of the cached rows
    long begin = 0;    // first global row of the cached block
    long rows = 0;
    std::vector<double> u;  // rows × d, after the rank correlation
};

Design::~Design() = default;

Design::Design(const DesignSpec& spec, const std::vector<DistributionSpec>& inputs, const CorrelationSpec* correlation)
    : spec_(spec) {
    for (const auto& s : inputs) {
        for (const auto& n : names_)
            if (n == s.name)
                throw ConfigError("uncertain." + s.name, "", "each input once", "uncertain input listed twice");
        dists_.emplace_back(s);         // validates the parameters
        check_support(dists_.back());   // and that the support stays in the model parameter's range
        names_.push_back(s.name);
    }
    const int d = dim();
    const long N = spec_.samples;
    const int R = spec_.replicates;
    const char* kind = design_kind_name(spec_.kind);
    auto need_samples = [&] {
        if (N < 1) throw ConfigError("design.samples", std::to_string(N), "samples >= 1");
    };
    if (R < 1) throw ConfigError("design.replicates", std::to_string(R), "replicates >= 1");
    if (R > 1 && spec_.kind != DesignKind::LHS && spec_.kind != DesignKind::Sobol &&
        spec_.kind != DesignKind::Saltelli)
        throw ConfigError("design.replicates", std::to_string(R), "1 for design.kind = " + std::string(kind),
                          "independent replicates are for lhs, sobol and saltelli designs");
    auto sobol_samples = [&](const char* what) {
        if (!is_power_of_two(N))
            throw ConfigError("design.samples", std::to_string(N), power_of_two_hint(N),
                              std::string(what) + " keeps its balance and convergence rate only on 2^m points");
        if (N > (1L << SobolSequence::kMaxBits))
            throw ConfigError("design.samples", std::to_string(N), "samples <= 2^30 (GSL's Sobol' generator)");
    };
    switch (spec_.kind) {
        case DesignKind::MC: need_samples(); size_ = N; break;
        case DesignKind::LHS: need_samples(); size_ = N * R; break;
        case DesignKind::Sobol:
            need_samples();
            if (d > SobolSequence::kMaxDim)
                throw ConfigError("design.kind", "\"sobol\"", "at most 40 uncertain inputs (GSL's Sobol' generator)",
                                  std::to_string(d) + " uncertain inputs");
            sobol_samples("a Sobol' design");
            size_ = N * R;
            if (d > 0) sobol_ = std::make_unique<SobolSequence>(d, static_cast<std::uint64_t>(N));
            break;
        case DesignKind::Saltelli:
            need_samples();
            if (d < 1) throw ConfigError("design.kind", "\"saltelli\"", "at least one uncertain input", "no inputs");
            if (spec_.base != DesignKind::Sobol && spec_.base != DesignKind::MC)
                throw ConfigError("design.base", std::string("\"") + design_kind_name(spec_.base) + "\"", "sobol or mc");
            if (spec_.base == DesignKind::Sobol) {
                if (2 * d > SobolSequence::kMaxDim)
                    throw ConfigError("design.kind", "\"saltelli\"",
                                      "at most 20 uncertain inputs with the Sobol' base (2d <= 40), or design.base = \"mc\"",
                                      std::to_string(d) + " uncertain inputs");
                sobol_samples("the Sobol' base of a Saltelli design");
                sobol_ = std::make_unique<SobolSequence>(2 * d, static_cast<std::uint64_t>(N));
            }
            size_ = saltelli_runs(N, d, R);
            break;
        case DesignKind::Morris:
            if (d < 1) throw ConfigError("design.kind", "\"morris\"", "at least one uncertain input", "no inputs");
            if (spec_.levels < 2 || spec_.levels % 2 != 0)
                throw ConfigError("design.levels", std::to_string(spec_.levels), "an even number >= 2",
                                  "Morris needs an even p so that the step p/(2(p-1)) lands on the grid");
            if (spec_.trajectories < 1)
                throw ConfigError("design.trajectories", std::to_string(spec_.trajectories), "trajectories >= 1");
            size_ = static_cast<long>(spec_.trajectories) * (d + 1);
            break;
        case DesignKind::Grid: {
            const auto& pts = spec_.points;
            if (pts.size() != 1 && pts.size() != 2)
                throw ConfigError("design.points", std::to_string(pts.size()) + " entries",
                                  "one or two entries (points per swept input)");
            for (int p : pts)
                if (p < 2)
                    throw ConfigError("design.points", std::to_string(p), "points >= 2 per input (both bounds)");
            std::vector<std::string> sweep = spec_.inputs;
            if (sweep.empty()) {
                if (d < static_cast<int>(pts.size()))
                    throw ConfigError("design.points", std::to_string(pts.size()) + " entries",
                                      "at most as many entries as uncertain inputs (" + std::to_string(d) + ")");
                sweep.assign(names_.begin(), names_.begin() + static_cast<long>(pts.size()));
            }
            if (sweep.size() != pts.size())
                throw ConfigError("design.inputs", std::to_string(sweep.size()) + " names",
                                  "as many names as design.points entries (" + std::to_string(pts.size()) + ")");
            for (std::size_t w = 0; w < sweep.size(); ++w) {
                const auto it = std::find(names_.begin(), names_.end(), sweep[w]);
                if (it == names_.end())
                    throw ConfigError("design.inputs", "\"" + sweep[w] + "\"", "names of uncertain inputs",
                                      "not an uncertain input");
                const int j = static_cast<int>(it - names_.begin());
                if (std::find(grid_inputs_.begin(), grid_inputs_.end(), j) != grid_inputs_.end())
                    throw ConfigError("design.inputs", "\"" + sweep[w] + "\"", "distinct names", "listed twice");
                grid_inputs_.push_back(j);
                const Distribution& dist = dists_[static_cast<std::size_t>(j)];
                const int n = pts[w];
                std::vector<double> xs(static_cast<std::size_t>(n)), us(xs);
                const bool linear = dist.bounded() && dist.kind() != DistKind::Values;
                for (int q = 0; q < n; ++q) {
                    if (linear) {
                        const double t = static_cast<double>(q) / (n - 1);
                        xs[static_cast<std::size_t>(q)] =
                            q == n - 1 ? dist.upper() : dist.lower() + (dist.upper() - dist.lower()) * t;
                        us[static_cast<std::size_t>(q)] = dist.cdf(xs[static_cast<std::size_t>(q)]);
                    } else {
                        us[static_cast<std::size_t>(q)] = (q + 0.5) / n;
                        xs[static_cast<std::size_t>(q)] = dist.quantile(us[static_cast<std::size_t>(q)]);
                    }
                }
                grid_values_.push_back(std::move(xs));
                grid_units_.push_back(std::move(us));
            }
            size_ = pts.size() == 1 ? pts[0] : static_cast<long>(pts[0]) * pts[1];
            break;
        }
    }
    if (size_ > kMaxRows) throw ConfigError("design.samples", std::to_string(N), "a design of at most 2^46 rows");
    medians_.resize(static_cast<std::size_t>(d));
    for (int j = 0; j < d; ++j) medians_[static_cast<std::size_t>(j)] = dists_[static_cast<std::size_t>(j)].median();
    if (correlation) {
        corr_ = std::make_unique<RankCorrelation>(*correlation, names_, spec_.kind);
        const long k = static_cast<long>(corr_->columns().size());
        if (replicate_size() < k + 2)
            throw ConfigError("design.samples", std::to_string(N),
                              "samples >= " + std::to_string(k + 2) + " with a [correlation] of " + std::to_string(k) +
                                  " inputs");
        cache_ = std::make_unique<Cache>();
    }
}

// ---- rows ---------------------------------------------------------------------------------------

double Design::unit_value(int j, double level) const {
    // Morris levels: bounded supports use the level itself (0 and 1 are the bounds), others the
    // midpoint of the level's cell, so no coordinate maps to ±inf.
    const Distribution& dist = dists_[static_cast<std::size_t>(j)];
    if (dist.bounded()) return level;
    const int p = spec_.levels;
    const double l = std::round(level * (p - 1));
    return (l + 0.5) / p;
}

void Design::base_unit_row(long i, double* u) const {
    const int d = dim();
    const auto ui = static_cast<std::uint64_t>(i);
    switch (spec_.kind) {
        case DesignKind::MC: {
            const Philox g(spec_.seed, Stream::MC);
            for (int j = 0; j < d; j += 4) {
                const auto w = g(ui, static_cast<std::uint64_t>(j / 4));
                for (int q = 0; q < 4 && j + q < d; ++q) u[j + q] = u01(w[static_cast<std::size_t>(q)]);
            }
            return;
        }
        case DesignKind::LHS: {
            const long N = spec_.samples;
            const int r = static_cast<int>(i / N);
            const auto n = static_cast<std::uint64_t>(i % N);
            const Philox jitter(spec_.seed, Stream::LHSJitter, static_cast<std::uint32_t>(r));
            const double dn = static_cast<double>(N);
            for (int j = 0; j < d; ++j) {
                const FeistelPermutation perm(static_cast<std::uint64_t>(N), spec_.seed, Stream::LHSPerm,
                                              static_cast<std::uint32_t>(r), static_cast<std::uint64_t>(j));
                const auto s = static_cast<double>(perm(n));
                const double v = jitter.uniform(n, static_cast<std::uint64_t>(j));
                const double top = (s + 1.0) / dn;
                double x = (s + v) / dn;
                if (x >= top) x = std::nextafter(top, 0.0);  // round-off must not leave the stratum
                u[j] = x;
            }
            return;
        }
        case DesignKind::Sobol: {
            const long N = spec_.samples;
            const int r = static_cast<int>(i / N);
            const auto n = static_cast<std::uint64_t>(i % N);
            for (int j = 0; j < d; ++j) u[j] = sobol_->scrambled(n, j, SobolSequence::scramble_key(spec_.seed, r, j));
            return;
        }
        case DesignKind::Saltelli: {
            const SaltelliRow s = saltelli_row(i, spec_.samples, d);
            // column j comes from A (base coordinate j) or from B (coordinate d + j)
            auto coord = [&](int c) {
                if (sobol_)
                    return sobol_->scrambled(static_cast<std::uint64_t>(s.base), c,
                                             SobolSequence::scramble_key(spec_.seed, s.replicate, c));
                const Philox g(spec_.seed, Stream::SaltelliMC, static_cast<std::uint32_t>(s.replicate));
                return g.uniform(static_cast<std::uint64_t>(s.base), static_cast<std::uint64_t>(c));
            };
            for (int j = 0; j < d; ++j) {
                const bool from_b = s.block == SaltelliBlock::B || (s.block == SaltelliBlock::AB && s.input == j);
                u[j] = coord(from_b ? d + j : j);
            }
            return;
        }
        case DesignKind::Morris: {
            // Trajectory t: base level l_k ∈ {0, …, p/2 − 1}, direction bit, and the order of the
            // inputs (Fisher–Yates), all from Philox words at counter (t, ⌊k/4⌋, purpose).
            const int p = spec_.levels, half = p / 2;
            const long t = i / (d + 1);
            const int step = static_cast<int>(i % (d + 1));
            const Philox g(spec_.seed, Stream::Morris);
            const auto ut = static_cast<std::uint64_t>(t);
            std::vector<int> level(static_cast<std::size_t>(d)), dir(static_cast<std::size_t>(d)),
                order(static_cast<std::size_t>(d));
            for (int k = 0; k < d; ++k) {
                const auto kk = static_cast<std::size_t>(k);
                const auto b = static_cast<std::uint64_t>(k / 4);
                const int l = static_cast<int>(bounded(g(ut, b, 0)[kk % 4], static_cast<std::uint64_t>(half)));
                dir[kk] = (g(ut, b, 1)[kk % 4] >> 63) ? -1 : 1;
                level[kk] = dir[kk] > 0 ? l : l + half;  // a −Δ move starts in the upper half
                order[kk] = k;
            }
            for (int k = d - 1; k >= 1; --k) {
                const auto w = g(ut, static_cast<std::uint64_t>(k / 4), 2)[static_cast<std::size_t>(k) % 4];
                std::swap(order[static_cast<std::size_t>(k)],
                          order[bounded(w, static_cast<std::uint64_t>(k) + 1)]);
            }
            for (int s = 0; s < step; ++s) {
                const auto k = static_cast<std::size_t>(order[static_cast<std::size_t>(s)]);
                level[k] += dir[k] * half;
            }
            for (int k = 0; k < d; ++k)
                u[k] = unit_value(k, static_cast<double>(level[static_cast<std::size_t>(k)]) / (p - 1));
            return;
        }
        case DesignKind::Grid: {
            for (int j = 0; j < d; ++j) u[j] = 0.5;
            const auto& pts = spec_.points;
            long q0 = i, q1 = 0;
            if (pts.size() == 2) {
                q0 = i / pts[1];
                q1 = i % pts[1];
            }
            u[grid_inputs_[0]] = grid_units_[0][static_cast<std::size_t>(q0)];
            if (pts.size() == 2) u[grid_inputs_[1]] = grid_units_[1][static_cast<std::size_t>(q1)];
            return;
        }
    }
}

void Design::unit_row(long i, double* u) const {
    if (i < 0 || i >= size_)
        throw std::out_of_range(fmt::format("Design::unit_row: row {} outside 0..{}", i, size_ - 1));
    if (!corr_) {
        base_unit_row(i, u);
        return;
    }
    const int d = dim();
    const long nrep = replicate_size();
    const int r = static_cast<int>(i / nrep);
    const long n = i % nrep;
    const long b = corr_->block_of(n, nrep);
    const long key = r * corr_->blocks(nrep) + b;
    std::lock_guard<std::mutex> lock(cache_->mutex);
    if (cache_->key != key) {
        const long begin = static_cast<long>(r) * nrep + corr_->block_begin(b);
        const long rows = corr_->block_rows(b, nrep);
        cache_->u.assign(static_cast<std::size_t>(rows * d), 0.0);
        for (long q = 0; q < rows; ++q) base_unit_row(begin + q, cache_->u.data() + q * d);
        corr_->rearrange(cache_->u.data(), rows, d, spec_.seed, r, b);
        cache_->key = key;
        cache_->begin = begin;
        cache_->rows = rows;
    }
    const double* src = cache_->u.data() + (i - cache_->begin) * d;
    std::copy(src, src + d, u);
}

void Design::row(long i, double* x) const {
    const int d = dim();
    if (spec_.kind == DesignKind::Grid) {
        if (i < 0 || i >= size_) throw std::out_of_range(fmt::format("Design::row: row {} outside 0..{}", i, size_ - 1));
        // physical grid values directly (no quantile round trip for the linear bounded grid)
        for (int j = 0; j < d; ++j) x[j] = medians_[static_cast<std::size_t>(j)];
        const auto& pts = spec_.points;
        const long q0 = pts.size() == 2 ? i / pts[1] : i, q1 = pts.size() == 2 ? i % pts[1] : 0;
        x[grid_inputs_[0]] = grid_values_[0][static_cast<std::size_t>(q0)];
        if (pts.size() == 2) x[grid_inputs_[1]] = grid_values_[1][static_cast<std::size_t>(q1)];
        return;
    }
    unit_row(i, x);
    for (int j = 0; j < d; ++j) x[j] = dists_[static_cast<std::size_t>(j)].quantile(x[j]);
}

void Design::rows(long first, long count, double* x) const {
    for (long q = 0; q < count; ++q) row(first + q, x + q * dim());
}

SaltelliRow Design::saltelli(long i) const {
    if (spec_.kind != DesignKind::Saltelli) throw std::logic_error("Design::saltelli on a non-saltelli design");
    return saltelli_row(i, spec_.samples, dim());
}

double Design::morris_delta() const {
    const int p = spec_.levels;
    return static_cast<double>(p) / (2.0 * (p - 1));
}

MorrisStep Design::morris(long i) const {
    if (spec_.kind != DesignKind::Morris) throw std::logic_error("Design::morris on a non-morris design");
    const int d = dim();
    MorrisStep m;
    m.trajectory = i / (d + 1);
    m.step = static_cast<int>(i % (d + 1));
    if (m.step == 0) return m;
    // the same draws as base_unit_row (order and direction of the input changed at this step)
    const Philox g(spec_.seed, Stream::Morris);
    const auto ut = static_cast<std::uint64_t>(m.trajectory);
    std::vector<int> order(static_cast<std::size_t>(d));
    for (int k = 0; k < d; ++k) order[static_cast<std::size_t>(k)] = k;
    for (int k = d - 1; k >= 1; --k) {
        const auto w = g(ut, static_cast<std::uint64_t>(k / 4), 2)[static_cast<std::size_t>(k) % 4];
        std::swap(order[static_cast<std::size_t>(k)], order[bounded(w, static_cast<std::uint64_t>(k) + 1)]);
    }
    m.input = order[static_cast<std::size_t>(m.step - 1)];
    const auto kk = static_cast<std::size_t>(m.input);
    const int dir = (g(ut, static_cast<std::uint64_t>(m.input / 4), 1)[kk % 4] >> 63) ? -1 : 1;
    m.delta = dir * morris_delta();
    return m;
}

bool Design::counts_for_summary(long i) const {
    switch (spec_.kind) {
        case DesignKind::Morris: return false;
        case DesignKind::Saltelli: return saltelli(i).block != SaltelliBlock::AB;
        default: return true;
    }
}

std::string Design::describe() const {
    const int d = dim();
    std::string s = design_kind_name(spec_.kind);
    switch (spec_.kind) {
        case DesignKind::MC: s += fmt::format(": {} samples", spec_.samples); break;
        case DesignKind::LHS: s += fmt::format(": {} samples x {} replicates", spec_.samples, spec_.replicates); break;
        case DesignKind::Sobol:
            s += fmt::format(": {} samples x {} replicates (Owen-scrambled)", spec_.samples, spec_.replicates);
            break;
        case DesignKind::Saltelli:
            s += fmt::format(": {} base samples x {} replicates, {} base, {} runs", spec_.samples, spec_.replicates,
                             spec_.base == DesignKind::MC ? "mc" : "Owen-scrambled Sobol'", size_);
            break;
        case DesignKind::Morris:
            s += fmt::format(": {} trajectories, {} levels, delta {}", spec_.trajectories, spec_.levels,
                             format_number(morris_delta()));
            break;
        case DesignKind::Grid: {
            s += ":";
            for (std::size_t w = 0; w < grid_inputs_.size(); ++w)
                s += fmt::format("{} {} x {}", w ? "," : "", spec_.points[w], names_[static_cast<std::size_t>(grid_inputs_[w])]);
            s += ", others at their median";
            break;
        }
    }
    s += fmt::format(", seed {}, {} inputs", spec_.seed, d);
    if (corr_) s += fmt::format(", rank correlation over {} inputs (Iman-Conover blocks of {})", corr_->columns().size(), corr_->block());
    return s;
}

}  // namespace tribomc::uq
