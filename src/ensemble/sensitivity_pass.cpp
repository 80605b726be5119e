// The analysis part of the post-pass: reads columns, calls tribomc::uq, arranges entries.
#include "tribomc/ensemble/sensitivity_pass.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/si_values.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/exceed.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/result.hpp"
#include "tribomc/uq/sensitivity.hpp"

namespace tribomc::ensemble {

namespace {

constexpr std::int64_t kRowBlock = 1 << 16;

bool all_finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::vector<double> interval_pairs(const std::vector<uq::Interval>& ci) {
    std::vector<double> out;
    out.reserve(2 * ci.size());
    for (const auto& c : ci) {
        out.push_back(c.lo);
        out.push_back(c.hi);
    }
    return out;
}

/// Collects entries of one output; a per-input array with an undefined value is left out whole and
/// its reason recorded (finite data only, see the header).
struct Out {
    std::string base;
    std::vector<SummaryEntry> e;
    std::vector<std::string> undefined;
    bool put(const std::string& name, std::vector<double> v, const std::string& why, std::vector<hsize_t> shape = {}) {
        if (v.empty() || !all_finite(v)) {
            undefined.push_back(name + ": " + why);
            return false;
        }
        e.push_back(SummaryEntry::doubles(base + name, std::move(v), std::move(shape)));
        return true;
    }
};

std::vector<double> read_inputs(hid_t f, const Layout& L) {
    std::vector<double> x(static_cast<std::size_t>(L.n * L.d()));
    if (x.empty()) return x;
    io::Handle ds = io::open_dataset(f, "inputs/values");
    for (std::int64_t r = 0; r < L.n; r += kRowBlock)
        io::read_rows(ds, H5T_NATIVE_DOUBLE, r, std::min(kRowBlock, L.n - r), x.data() + r * L.d());
    return x;
}

constexpr int kFailed = static_cast<int>(solver::OrbitClass::failed);

/// The output column of an item: a scalar (NaN where status ≠ 0), a class indicator, or the
/// indicator of an exceedance "SCALAR > LIMIT" (a limit with a unit: the rows' values in SI).
std::vector<double> output_column(hid_t f, const Layout& L, const io::Scene& scene, const std::string& output,
                                  const std::vector<std::int8_t>& status, const std::vector<std::int8_t>* orbit) {
    if (const auto e = io::parse_exceed_output(scene, output, "sensitivity.outputs")) {
        const std::vector<double> v = e->limit.physical() ? scalar_si_column(f, scene, e->scalar, L.n)
                                                          : read_double_column(f, "samples/" + e->scalar, L.n);
        return exceed_indicator(v, status, e->limit);
    }
    const bool is_class = output.rfind("orbit:", 0) == 0;
    if (is_class && !orbit) throw std::invalid_argument("analysis_pass: unknown output " + output);
    return output_values(output, status, is_class ? std::span<const std::int8_t>(*orbit) : std::span<const std::int8_t>(),
                         is_class ? std::vector<double>() : read_double_column(f, "samples/" + output, L.n));
}

/// Rows that enter rank correlations and maps: draws of the input distribution (mc, lhs, sobol,
/// grid; the A and B blocks of saltelli), or every row of a Morris design (none is such a draw, but
/// the trajectories still span the input box).
std::vector<char> correlation_rows(const uq::Design& design) {
    std::vector<char> use(static_cast<std::size_t>(design.size()), 1);
    if (design.kind() == uq::DesignKind::Morris) return use;
    for (long i = 0; i < design.size(); ++i) use[static_cast<std::size_t>(i)] = design.counts_for_summary(i) ? 1 : 0;
    return use;
}

}  // namespace

std::vector<double> output_values(const std::string& output, std::span<const std::int8_t> status,
                                  std::span<const std::int8_t> orbit, std::vector<double> column) {
    if (output.rfind("orbit:", 0) == 0) {
        solver::OrbitClass cls{};
        if (!solver::parse_orbit_class(output.substr(6), cls) || orbit.size() < status.size())
            throw std::invalid_argument("analysis_pass: unknown output " + output);
        column.resize(status.size());
        for (std::size_t i = 0; i < column.size(); ++i)
            column[i] = status[i] != 0 ? NAN : (orbit[i] == static_cast<int>(cls) ? 1.0 : 0.0);
    } else {
        for (std::size_t i = 0; i < column.size(); ++i)
            if (status[i] != 0) column[i] = NAN;
    }
    return column;
}

std::vector<SummaryEntry> sensitivity_entries(const std::string& output, const std::vector<std::string>& names,
                                              const uq::Design& design, const uq::SensitivitySpec& spec,
                                              std::span<const double> X, std::span<const double> y) {
    const int d = static_cast<int>(names.size());
    const std::size_t rows = y.size();
    // rows may be a prefix of the design (a stop-on-target run that stopped before its budget).
    if (d < 1 || X.size() != rows * static_cast<std::size_t>(d) || static_cast<long>(rows) > design.size())
        throw std::invalid_argument("sensitivity_entries: inputs, output and design sizes disagree");
    Out o;
    o.base = "sensitivity/" + output + "/";
    o.e.push_back(SummaryEntry::strings(o.base + "names", names));
    std::vector<double> st, mu_star, prcc_r;

    // Sobol indices (saltelli designs): bootstrap of one design, or replicates' t-intervals (RQMC).
    if (design.kind() == uq::DesignKind::Saltelli) {
        uq::SobolIndices s;
        if (design.replicates() > 1) {
            s = uq::sobol_saltelli_replicates(y, d, design.replicates(), spec.level);
        } else {
            uq::SobolOptions so;
            so.bootstrap = spec.bootstrap;
            so.level = spec.level;
            so.seed = design.spec().seed;
            s = uq::sobol_saltelli_rows(y, d, so);
        }
        const std::string why_est = s.n_used < 2 ? fmt::format("fewer than 2 complete base indices ({} used)", s.n_used)
                                                 : std::string("zero output variance (a constant output)");
        const bool have = o.put("S1", s.S1, why_est);
        o.put("ST", s.ST, why_est);
        st = s.ST;  // the ranking orders the defined scores (NaN last) even when the array is not stored
        const std::string why_ci = !have ? why_est
                                   : design.replicates() > 1 ? std::string("fewer than 2 replicates with a variance")
                                                             : std::string("no bootstrap (sensitivity.bootstrap = 0)");
        const hsize_t dd = static_cast<hsize_t>(d);
        const bool have_ci = o.put("S1_ci", interval_pairs(s.S1_ci), why_ci, {dd, 2});
        o.put("ST_ci", interval_pairs(s.ST_ci), why_ci, {dd, 2});
        if (have_ci)
            o.e.push_back(SummaryEntry::ints(o.base + "negative_significant",
                                 std::vector<std::int64_t>(s.negative_significant.begin(), s.negative_significant.end())));
        o.e.push_back(SummaryEntry::ints(o.base + "sobol_n_used", {s.n_used}, {0}));
        o.e.push_back(SummaryEntry::ints(o.base + "sobol_n_dropped", {s.n_dropped}, {0}));
        o.e.push_back(SummaryEntry::ints(o.base + "sobol_bootstrap", {s.bootstrap}, {0}));
    }

    // Morris elementary effects.
    if (design.kind() == uq::DesignKind::Morris) {
        std::vector<int> inp(rows);
        std::vector<double> delta(rows);
        for (std::size_t i = 0; i < rows; ++i) {
            const uq::MorrisStep m = design.morris(static_cast<long>(i));
            inp[i] = m.input;
            delta[i] = m.delta;
        }
        const auto traj = uq::morris_trajectories(y, inp, delta, d);
        const uq::MorrisIndices m = uq::morris(traj, d);
        const std::string why = "an input without two valid elementary effects (failed samples next to its steps)";
        o.put("mu_star", m.mu_star, why);
        mu_star = m.mu_star;
        o.put("mu", m.mu, why);
        o.put("sigma", m.sigma, why);
        o.e.push_back(SummaryEntry::ints(o.base + "morris_n", m.n));
    }

    // Rank correlations over the rows that are draws of the input distribution.
    {
        const std::vector<char> use = correlation_rows(design);
        std::vector<double> Xs, ys;
        for (std::size_t i = 0; i < rows; ++i) {
            if (!use[i]) continue;
            ys.push_back(y[i]);
            Xs.insert(Xs.end(), X.begin() + static_cast<long>(i) * d, X.begin() + static_cast<long>(i + 1) * d);
        }
        const uq::MatrixView M{Xs, static_cast<std::size_t>(d)};
        // Coefficients and their CIs (d × 2) of one method's columns.
        auto split = [](const auto& cols, std::vector<double>& r, std::vector<double>& ci) {
            r.clear();
            ci.clear();
            for (const auto& c : cols) {
                r.push_back(c.r);
                ci.push_back(c.ci.lo);
                ci.push_back(c.ci.hi);
            }
        };
        const auto sp = uq::spearman_columns(M, ys, spec.level);
        std::vector<double> r, ci;
        split(sp, r, ci);
        const std::string why = "a constant output or input over the rows, or too few rows";
        o.put("spearman", r, why);
        o.put("spearman_ci", ci, why, {static_cast<hsize_t>(d), 2});
        const auto pr = uq::prcc(M, ys, spec.level);
        split(pr, r, ci);
        const std::string whyp = "an input or the output explained exactly by the other inputs, or too few rows (n <= d + 1)";
        o.put("prcc", r, whyp);
        prcc_r = r;
        o.put("prcc_ci", ci, whyp, {static_cast<hsize_t>(d), 2});
        if (!ys.empty()) o.e.push_back(SummaryEntry::ints(o.base + "correlation_n", {pr.empty() ? 0 : pr.front().n}, {0}));
    }

    const uq::Ranking rk = uq::rank_inputs(st, mu_star, prcc_r);
    if (rk.method != uq::RankingMethod::None) {
        o.e.push_back(SummaryEntry::ints(o.base + "ranking", std::vector<std::int64_t>(rk.order.begin(), rk.order.end())));
        o.e.push_back(SummaryEntry::strings(o.base + "ranking_method", {uq::to_string(rk.method)}));
    } else {
        o.undefined.push_back("ranking: no ST, mu_star or PRCC defined");
    }
    if (!o.undefined.empty()) o.e.push_back(SummaryEntry::strings(o.base + "undefined", o.undefined));
    return std::move(o.e);
}

std::vector<AnalysisItem> analysis_items(hid_t f, const Layout& L, const io::Scene& scene) {
    std::vector<AnalysisItem> items;
    const bool bush = scene.problem.params.kind == model::ModelKind::Bush;
    std::vector<std::string> outs = scene.sensitivity.outputs;
    const bool listed = !outs.empty();
    if (!listed) outs = L.scalars;
    if (L.d() >= 1) {
        for (const auto& s : outs)
            if (s.rfind("orbit:", 0) != 0) items.push_back({AnalysisItem::Kind::Sensitivity, s});
        if (bush && io::exists(f, "samples/orbit")) {
            const auto status = read_int8_column(f, "samples/status", L.n);
            const auto orbit = read_int8_column(f, "samples/orbit", L.n);
            std::vector<std::int64_t> counts(solver::kOrbitClassCount, 0);
            std::int64_t n = 0;
            for (std::size_t i = 0; i < status.size(); ++i) {
                if (status[i] != 0) continue;
                ++n;
                if (orbit[i] >= 0 && orbit[i] < solver::kOrbitClassCount) ++counts[static_cast<std::size_t>(orbit[i])];
            }
            for (int k = 0; k < solver::kOrbitClassCount; ++k) {
                if (k == kFailed) continue;
                const std::string name = std::string("orbit:") + solver::to_string(static_cast<solver::OrbitClass>(k));
                const bool named = std::find(outs.begin(), outs.end(), name) != outs.end();
                const bool varies = counts[static_cast<std::size_t>(k)] > 0 && counts[static_cast<std::size_t>(k)] < n;
                if (listed ? named : varies) items.push_back({AnalysisItem::Kind::Sensitivity, name});
            }
        }
    }
    if (scene.regime && bush) items.push_back({AnalysisItem::Kind::Regime, ""});
    const uq::DesignSpec& ds = scene.design;
    if (bush && ds.kind == uq::DesignKind::Grid && L.d() >= 1) {
        // A one-input sweep (the other uncertain inputs held at their medians).
        const std::size_t swept = ds.points.empty() ? 1 : ds.points.size();
        if (swept == 1) items.push_back({AnalysisItem::Kind::Bifurcation, ""});
    }
    return items;
}

namespace {

std::vector<SummaryEntry> regime_entries(const Layout& L, const io::Scene& scene, const uq::Design& design,
                                         const std::vector<double>& X, const std::vector<std::int8_t>& status,
                                         const std::vector<std::int8_t>& orbit) {
    const uq::RegimeSpec& rs = *scene.regime;
    int col[2] = {-1, -1};
    for (int a = 0; a < 2; ++a)
        for (std::int64_t j = 0; j < L.d(); ++j)
            if (L.inputs[static_cast<std::size_t>(j)] == rs.inputs.at(static_cast<std::size_t>(a))) col[a] = static_cast<int>(j);
    if (col[0] < 0 || col[1] < 0) throw std::invalid_argument("regime: inputs not in /inputs/names");
    const std::vector<char> use = correlation_rows(design);
    // Every finished row counts, failed ones in the class `failed`: a map that hid where samples
    // fail would mislead.
    std::vector<double> x, y;
    std::vector<int> cls;
    for (std::size_t i = 0; i < status.size(); ++i) {
        if (!use[i] || status[i] < 0) continue;
        x.push_back(X[i * static_cast<std::size_t>(L.d()) + static_cast<std::size_t>(col[0])]);
        y.push_back(X[i * static_cast<std::size_t>(L.d()) + static_cast<std::size_t>(col[1])]);
        cls.push_back(status[i] == 1 ? kFailed : orbit[i]);
    }
    auto edges = [&](const std::vector<double>& v, int bins) {
        const auto mm = std::minmax_element(v.begin(), v.end());
        double lo = v.empty() ? 0.0 : *mm.first, hi = v.empty() ? 1.0 : *mm.second;
        if (!(lo < hi)) lo -= 0.5, hi += 0.5;  // a held input: one bin around its value (numpy's rule)
        return uq::uniform_edges(lo, hi, bins);
    };
    const auto ex = edges(x, rs.bins.at(0)), ey = edges(y, rs.bins.at(1));
    const uq::RegimeMap m = uq::regime_map(x, y, cls, solver::kOrbitClassCount, ex, ey);
    std::vector<std::string> names;
    for (int k = 0; k < solver::kOrbitClassCount; ++k) names.emplace_back(solver::to_string(static_cast<solver::OrbitClass>(k)));
    std::vector<double> prob(m.probability);
    for (double& p : prob)
        if (!std::isfinite(p)) p = 0.0;  // an empty cell: most_likely −1, total 0 (documented)
    const hsize_t nx = static_cast<hsize_t>(m.nx), ny = static_cast<hsize_t>(m.ny);
    std::vector<SummaryEntry> e;
    e.push_back(SummaryEntry::strings("regime/inputs", {rs.inputs[0], rs.inputs[1]}));
    e.push_back(SummaryEntry::strings("regime/classes", names));
    e.push_back(SummaryEntry::doubles("regime/edges_" + rs.inputs[0], m.edges_x));
    e.push_back(SummaryEntry::doubles("regime/edges_" + rs.inputs[1], m.edges_y));
    e.push_back(SummaryEntry::ints("regime/most_likely", std::vector<std::int64_t>(m.most_likely.begin(), m.most_likely.end()), {nx, ny}));
    e.push_back(SummaryEntry::doubles("regime/probability", prob, {nx, ny}));
    e.push_back(SummaryEntry::ints("regime/counts", m.counts, {nx, ny, static_cast<hsize_t>(m.n_classes)}));
    e.push_back(SummaryEntry::ints("regime/total", m.total, {nx, ny}));
    return e;
}

}  // namespace

std::vector<SummaryEntry> analysis_pass(hid_t f, const Layout& L, const io::Scene& scene, const uq::Design& design,
                                        const std::vector<AnalysisItem>& items) {
    std::vector<SummaryEntry> out;
    if (items.empty()) return out;
    if (design.size() != L.n || design.dim() != L.d())
        throw std::runtime_error(fmt::format("post-pass: the file's scene gives a design of {} rows x {} inputs, the file has {} x {}",
                                             design.size(), design.dim(), L.n, L.d()));
    std::vector<std::int8_t> status = read_int8_column(f, "samples/status", L.n);
    std::vector<std::int8_t> orbit;
    if (io::exists(f, "samples/orbit")) orbit = read_int8_column(f, "samples/orbit", L.n);
    std::vector<double> X = read_inputs(f, L);
    Layout Lr = L;
    if (scene.target.enabled) {
        // A stop-on-target run computes a prefix of the design (whole batches): analyse that.
        std::int64_t n = L.n;
        while (n > 0 && status[static_cast<std::size_t>(n - 1)] < 0) --n;
        const std::int64_t per = design.kind() == uq::DesignKind::Saltelli ? L.d() + 2 : 1;
        n = (n + per - 1) / per * per;
        status.resize(static_cast<std::size_t>(n));
        if (!orbit.empty()) orbit.resize(static_cast<std::size_t>(n));
        X.resize(static_cast<std::size_t>(n * L.d()));
        Lr.n = n;
    }
    // Rank correlations of a design that holds some inputs fixed (a grid's other inputs sit at
    // their medians) are over the inputs that vary: /sensitivity/<output>/names lists those.
    std::vector<std::string> names = L.inputs;
    std::vector<double> Xv;
    const bool structured = design.kind() == uq::DesignKind::Saltelli || design.kind() == uq::DesignKind::Morris;
    if (!structured && L.d() > 0) {
        std::vector<int> varying;
        const std::size_t d = static_cast<std::size_t>(L.d());
        for (std::size_t j = 0; j < d; ++j)
            for (std::size_t i = 1; i < static_cast<std::size_t>(Lr.n); ++i)
                if (X[i * d + j] != X[j]) {
                    varying.push_back(static_cast<int>(j));
                    break;
                }
        if (!varying.empty() && varying.size() < d) {
            names.clear();
            for (int j : varying) names.push_back(L.inputs[static_cast<std::size_t>(j)]);
            Xv.reserve(static_cast<std::size_t>(Lr.n) * varying.size());
            for (std::size_t i = 0; i < static_cast<std::size_t>(Lr.n); ++i)
                for (int j : varying) Xv.push_back(X[i * d + static_cast<std::size_t>(j)]);
        }
    }
    const std::vector<double>& Xs = Xv.empty() ? X : Xv;
    for (const AnalysisItem& it : items) {
        if (it.kind == AnalysisItem::Kind::Sensitivity) {
            const std::vector<double> y = output_column(f, Lr, scene, it.output, status, orbit.empty() ? nullptr : &orbit);
            auto e = sensitivity_entries(it.output, names, design, scene.sensitivity, Xs, y);
            out.insert(out.end(), std::make_move_iterator(e.begin()), std::make_move_iterator(e.end()));
        } else if (it.kind == AnalysisItem::Kind::Regime) {
            auto e = regime_entries(Lr, scene, design, X, status, orbit);
            out.insert(out.end(), std::make_move_iterator(e.begin()), std::make_move_iterator(e.end()));
        } else {
            const Bifurcation b = bifurcation(f, Lr, scene, design, X, status, orbit);
            out.push_back(SummaryEntry::strings("bifurcation/input", {b.input}));
            out.push_back(SummaryEntry::strings("bifurcation/source", {b.source}));
            out.push_back(SummaryEntry::doubles("bifurcation/" + b.input, b.values));
            out.push_back(SummaryEntry::ints("bifurcation/orbit", b.orbit));
            out.push_back(SummaryEntry::ints("bifurcation/offsets", b.offsets));
            out.push_back(SummaryEntry::doubles("bifurcation/v_impact", b.v_impact));
            out.push_back(SummaryEntry::ints("bifurcation/truncated", {b.truncated}, {0}));
        }
    }
    return out;
}

std::vector<SummaryEntry> bifurcation_entries(hid_t f) {
    if (!io::has_attr(f, "scene")) return {};
    const io::Scene scene = io::parse_scene(io::read_attr_string(f, "scene"), "the result file's scene attribute");
    const Layout L = read_layout(f);
    std::vector<AnalysisItem> items;
    for (const auto& it : analysis_items(f, L, scene))
        if (it.kind == AnalysisItem::Kind::Bifurcation) items.push_back(it);
    if (items.empty()) return {};
    const Sampler sampler(run_scene(scene));
    return analysis_pass(f, L, scene, sampler.design(), items);
}

}  // namespace tribomc::ensemble
