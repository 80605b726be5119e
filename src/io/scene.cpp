// Scene loading: TOML table (+ --set) → sections read through the key tables (scene_keys.cpp)
// → checks across sections → Scene. Also the effective-scene views (TOML for `check`, JSON).
#include "tribomc/io/scene.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "physical_detail.hpp"
#include "scene_keys.hpp"
#include "toml_util.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/test_models.hpp"
#include "tribomc/solver/option_ranges.hpp"
#include "tribomc/uq/design.hpp"
#include "tribomc/uq/distributions.hpp"

namespace tribomc::io {

using namespace detail;
using model::ModelKind;

// ---- Scene members and small helpers -----------------------------------------------------------

const uq::DistributionSpec* Scene::find_uncertain(std::string_view name) const {
    for (const auto& d : uncertain)
        if (d.name == name) return &d;
    return nullptr;
}

std::vector<std::string> Scene::input_names() const {
    std::vector<std::string> n;
    for (const auto& d : uncertain) n.push_back(d.name);
    return n;
}

std::vector<std::string> output_names(ModelKind kind) {
    if (kind != ModelKind::Bush) return {"y"};
    std::vector<std::string> n;
    for (const char* s : solver::scalar_names()) n.emplace_back(s);
    return n;
}

namespace {

const char* kind_name(ModelKind k) {
    switch (k) {
        case ModelKind::Bush: return "bush";
        case ModelKind::Ishigami: return "ishigami";
        case ModelKind::GFunction: return "gfunction";
    }
    return "?";
}

const char* design_name(uq::DesignKind k) {
    switch (k) {
        case uq::DesignKind::MC: return "mc";
        case uq::DesignKind::LHS: return "lhs";
        case uq::DesignKind::Sobol: return "sobol";
        case uq::DesignKind::Saltelli: return "saltelli";
        case uq::DesignKind::Morris: return "morris";
        case uq::DesignKind::Grid: return "grid";
    }
    return "?";
}

const char* dist_name(uq::DistKind k) {
    for (const auto& [n, v] : dist_kinds())
        if (v == k) return n.c_str();
    return "?";
}

// Names an uncertain input may have: the bush's canonical scalar parameters (not the test
// models' a, b), or the test model's inputs x1 … xd.
std::vector<std::string> allowed_inputs(const model::Params& p) {
    if (p.kind != ModelKind::Bush) return model::test_model_inputs(p);
    std::vector<std::string> n;
    for (const auto& s : model::scalar_param_names())
        if (s != "a" && s != "b") n.push_back(s);
    return n;
}

template <class T>
std::vector<std::string> key_names(const std::vector<Key<T>>& keys, unsigned mask = ~0u) {
    std::vector<std::string> n;
    for (const auto& k : keys)
        if (k.mask & mask) n.push_back(k.name);
    return n;
}

// Read one section through its key table, in table order (so `kind` and `distribution`, which
// decide which other keys apply, come first). `mask` gives the current applicability bits.
template <class T>
void read_section(T& obj, const toml::table& t, const std::string& section, const std::vector<Key<T>>& keys,
                  const Scene& scene, unsigned (*mask)(const T&) = nullptr, std::string (*label)(const T&) = nullptr,
                  const std::vector<std::string>& extra_known = {}) {
    auto known = key_names(keys);
    known.insert(known.end(), extra_known.begin(), extra_known.end());
    check_known(t, section, known);
    for (const auto& k : keys) {
        const std::string path = section + "." + k.name;
        const unsigned m = mask ? mask(obj) : ~0u;
        const toml::node* n = t.get(k.name);
        if (!n) {
            if (k.required & m)
                throw ConfigError(path, "", k.allowed, "missing (required" + (label ? " for " + label(obj) : "") + ")");
            continue;
        }
        if (!(k.mask & m))
            throw ConfigError(path, value_text(*n), "keys of [" + section + "] for " + label(obj) + ": " + join(key_names(keys, m)),
                              "not used with " + label(obj));
        k.read(obj, *n, path, scene);
    }
}

std::string model_label(const model::Params& p) { return std::string("kind = \"") + kind_name(p.kind) + "\""; }
std::string dist_label(const uq::DistributionSpec& d) { return std::string("distribution = \"") + dist_name(d.kind) + "\""; }

// Known top-level sections and their keys (for suggestions such as "k" → "model.k").
const std::vector<std::pair<std::string, std::vector<std::string>>>& top_sections() {
    static const std::vector<std::pair<std::string, std::vector<std::string>>> s = {
        {"model", key_names(model_keys())},
        {"physical", [] { auto n = physical_input_names(); n.push_back("h_U"); return n; }()},
        {"effects", key_names(effects_keys())},
        {"solver", key_names(solver_keys())},
        {"classify", key_names(classify_keys())},
        {"outputs", key_names(outputs_keys())},
        {"uncertain", {}},
        {"correlation", key_names(correlation_keys())},
        {"design", key_names(design_keys())},
        {"sensitivity", key_names(sensitivity_keys())},
        {"regime", key_names(regime_keys())},
    };
    return s;
}

void check_top_level(const toml::table& root) {
    std::vector<std::string> sections;
    for (const auto& [n, keys] : top_sections()) sections.push_back(n);
    std::vector<std::string> listed;
    for (const auto& n : sections) listed.push_back("[" + n + "]");
    for (auto&& [k, v] : root) {
        const std::string key(k.str());
        const bool known = std::find(sections.begin(), sections.end(), key) != sections.end();
        if (known) {
            if (!v.is_table())
                throw ConfigError(key, value_text(v), "a table [" + key + "]", "wrong type: " + type_phrase(v));
            continue;
        }
        std::string hint;
        for (const auto& [sec, keys] : top_sections())  // a section's key written at the top level
            if (hint.empty() && std::find(keys.begin(), keys.end(), key) != keys.end()) hint = sec + "." + key;
        if (hint.empty()) hint = nearest_name(key, sections);
        throw ConfigError(toml_key(key), value_text(v), "sections " + join(listed),
                          hint.empty() ? "unknown key" : "unknown key (did you mean " + hint + "?)");
    }
}

// ---- checks across keys and sections -------------------------------------------------------------

std::string corner_text(const std::vector<std::pair<std::string, double>>& c) {
    std::string s;
    for (const auto& [n, x] : c) s += (s.empty() ? "" : ", ") + n + " = " + format_number(x);
    return s;
}

// Every value an uncertain input can take must be a valid parameter (MODEL.md: "for uncertain
// inputs, check them over the joint support"). Single ranges: uq::check_support. Joint
// conditions (the friction law, 1 + eps·omega1·min(eta0, 0) > 0, monotone in each input) are
// checked at every corner of the box spanned by the bounded inputs, the others at their
// nominal values; unbounded inputs (normal, lognormal) that break it fail per sample instead.
void check_uncertain_support(const Scene& s) {
    if (s.problem.params.kind != ModelKind::Bush) return;
    for_each_support_corner(s, [&](const std::vector<SupportCorner>& corner) {
        model::Params p = s.problem.params;
        std::vector<std::pair<std::string, double>> values;
        for (const auto& c : corner) {
            model::set_param(p, c.spec->name, c.x);
            values.emplace_back(c.spec->name, c.x);
        }
        try {
            model::validate(p, "");
        } catch (const ConfigError& e) {
            // Blame the input the failed check names when it is uncertain, else the first one.
            std::size_t blame = 0;
            for (std::size_t i = 0; i < corner.size(); ++i)
                if (corner[i].spec->name == e.key()) blame = i;
            throw_support_corner(corner[blame], e.allowed(),
                                 "the support of the uncertain inputs reaches an invalid model (at " + corner_text(values) +
                                     ", model." + e.key() + " fails)");
        }
    });
}

void apply_effects(Scene& s) {
    auto& e = s.problem.effects;
    const auto& x = s.effects_explicit;
    const auto& p = s.problem.params;
    if (p.kind != ModelKind::Bush) {
        if ((x.heat && e.heat) || (x.wear && e.wear))
            throw ConfigError(x.heat && e.heat ? "effects.heat" : "effects.wear", "true", "false for test models",
                              "heat and wear exist only for kind = \"bush\"");
        e.heat = e.wear = false;
        return;
    }
    auto rule = [&](const char* effect, const char* param, double value, bool explicit_set, bool& on) {
        const bool uncertain = param_varies(s, param);  // uncertain, or derived from an uncertain physical input
        const bool implied = value != 0.0 || uncertain;
        if (!explicit_set) {
            on = implied;
            return;
        }
        // In a [physical] scene the coefficient comes from eq. 15: heat and wear are switched off
        // by leaving their physical keys out, not through [model] (where it may not be set).
        const auto derived = derived_model_keys(s);
        if (!on && implied && std::find(derived.begin(), derived.end(), param) != derived.end()) {
            const bool heat = std::string(effect) == "heat";
            throw ConfigError(std::string("effects.") + effect, "false",
                              fmt::format("{} = true while [physical] gives {}; to switch {} off leave {} out of [physical] "
                                          "(and out of [uncertain])",
                                          effect, heat ? "the thermal keys" : "K_w", effect,
                                          heat ? "eta, alpha1, lambda1, a1 and alpha_T" : "K_w"),
                              fmt::format("contradicts {} = {} from [physical] (eq. 15)", param, format_number(value)));
        }
        if (!on && implied)
            throw ConfigError(std::string("effects.") + effect, "false",
                              fmt::format("{} = true while model.{} != 0 or [uncertain.{}] exists; to switch {} off set "
                                          "model.{} = 0 and drop [uncertain.{}]",
                                          effect, param, param, effect, param, param),
                              uncertain ? fmt::format("contradicts [uncertain.{}]", param)
                                        : fmt::format("contradicts model.{} = {}", param, format_number(value)));
        // on && !implied is allowed: the state runs with a zero coefficient (docs/scenes.md).
    };
    rule("heat", "gamma1", p.gamma1, x.heat, e.heat);
    rule("wear", "kw", p.kw, x.wear, e.wear);
}

void check_solver(const Scene& s) {
    const auto& o = s.problem.solver;
    const auto& e = s.problem.effects;
    if (o.path == solver::MechanicsPath::ClosedForm && (e.heat || e.wear || !s.problem.params.h_U.is_constant())) {
        const char* why = e.heat ? "heat is on" : e.wear ? "wear is on" : "model.h_U is not constant";
        throw ConfigError("solver.path", "\"closed_form\"", "\"auto\" or \"rk\" when the pressure varies in time",
                          fmt::format("the closed-form path needs constant pressure, but {}", why));
    }
    // Every option against the solver's own ranges, and the direct method's cost bound
    // (horizon/direct_step <= 2e6): the same function the solver calls, so `check` accepts
    // exactly what every sample runs with.
    solver::validate(o, e.heat);
    const double H = o.horizon;
    const auto& c = s.problem.classify;
    if (c.window > H)
        throw ConfigError("classify.window", format_number(c.window),
                          "0 <= window <= solver.horizon = " + format_number(H), "longer than the horizon");
    const auto& out = s.problem.outputs;
    for (std::size_t i = 0; i < out.times.size(); ++i)
        if (out.times[i] > H)
            throw ConfigError(fmt::format("outputs.times[{}]", i), format_number(out.times[i]),
                              "0 <= t <= solver.horizon = " + format_number(H), "after the horizon");
    if (out.grid_points > 0) {
        if (out.grid_stop > H)
            throw ConfigError("outputs.grid.stop", format_number(out.grid_stop),
                              "stop <= solver.horizon = " + format_number(H), "after the horizon");
        if (out.grid_points > 1 ? !(out.grid_stop > out.grid_start) : out.grid_stop < out.grid_start)
            throw ConfigError("outputs.grid.stop", format_number(out.grid_stop),
                              (out.grid_points > 1 ? "stop > start = " : "stop >= start = ") + format_number(out.grid_start),
                              "empty grid");
    }
}

bool takes_correlation(uq::DesignKind k) {
    return k == uq::DesignKind::MC || k == uq::DesignKind::LHS || k == uq::DesignKind::Sobol;
}

constexpr long long kMaxRuns = 2'147'483'647;  // a run index is a 32-bit signed int in places (HDF5 rows, MPI counts)

void check_design(Scene& s, const toml::table& root) {
    auto& d = s.design;
    const long long dim = static_cast<long long>(s.uncertain.size());
    const std::string kind = std::string("\"") + design_name(d.kind) + "\"";
    auto need_inputs = [&](long long lo, long long hi) {
        if (dim < lo || dim > hi)
            throw ConfigError("design.kind", kind,
                              lo == hi ? fmt::format("exactly {} [uncertain.NAME] input", lo)
                                       : fmt::format("{} to {} [uncertain.NAME] inputs", lo, hi),
                              fmt::format("the scene has {} uncertain inputs", dim));
    };
    switch (d.kind) {
        case uq::DesignKind::Saltelli:
            if (d.base == uq::DesignKind::Sobol) need_inputs(1, 20);  // 2d Sobol' dimensions, GSL has 40
            else need_inputs(1, 100000);
            break;
        case uq::DesignKind::Sobol: need_inputs(0, 40); break;
        case uq::DesignKind::Morris: need_inputs(1, 100000); break;
        case uq::DesignKind::Grid: need_inputs(1, 100000); break;
        default: break;
    }
    if (d.kind == uq::DesignKind::Grid) {
        // Sweep design.inputs, or the first inputs, one per points entry (uq/design.hpp).
        if (d.points.empty()) d.points.assign(d.inputs.empty() ? std::min<std::size_t>(2, s.uncertain.size()) : d.inputs.size(), 10);
        if (d.inputs.empty()) {
            if (d.points.size() > s.uncertain.size())
                throw ConfigError("design.points", value_text(*root.at_path("design.points").node()),
                                  fmt::format("at most one entry per uncertain input ({})", dim),
                                  fmt::format("{} entries", d.points.size()));
            for (std::size_t i = 0; i < d.points.size(); ++i) d.inputs.push_back(s.uncertain[i].name);
        }
        if (d.inputs.size() != d.points.size())
            throw ConfigError("design.inputs", value_text(*root.at_path("design.inputs").node()),
                              fmt::format("as many inputs as design.points entries ({})", d.points.size()),
                              fmt::format("{} inputs", d.inputs.size()));
    }
    if (d.replicates > 1 && !(d.kind == uq::DesignKind::Sobol || d.kind == uq::DesignKind::Saltelli ||
                              d.kind == uq::DesignKind::LHS))
        throw ConfigError("design.replicates", std::to_string(d.replicates),
                          "1, or design.kind = \"sobol\", \"saltelli\" or \"lhs\"",
                          "replicates randomise QMC and LHS designs only; design.kind = " + kind);
    const long long runs = planned_runs(s);
    if (runs > kMaxRuns) {
        const char* key = d.kind == uq::DesignKind::Morris ? "design.trajectories"
                          : d.kind == uq::DesignKind::Grid ? "design.points"
                                                           : "design.samples";
        const std::string value = d.kind == uq::DesignKind::Morris ? std::to_string(d.trajectories)
                                  : d.kind == uq::DesignKind::Grid ? value_text(*root.at_path("design.points").node())
                                                                   : std::to_string(d.samples);
        throw ConfigError(key, value, fmt::format("at most {} runs in total", kMaxRuns),
                          fmt::format("design.kind = {} with {} inputs gives {} runs", kind, dim, runs));
    }
    // solver.accuracy_pilot (docs/result-file.md "/run/accuracy"): paired differences need two rows,
    // and the pilot is the design's first rows.
    // The pilot compares settings of the bush model's solver over the uncertain inputs
    // (work-precision --ensemble refuses the same scenes), so a test model or a scene without
    // uncertain inputs is refused here, before any sample runs.
    if (const long pilot = s.problem.solver.accuracy_pilot;
        pilot != 0 && (s.problem.params.kind != ModelKind::Bush || s.uncertain.empty()))
        throw ConfigError("solver.accuracy_pilot", std::to_string(pilot),
                          "0 (off) unless the scene is of the bush model with at least one [uncertain.NAME] input",
                          s.uncertain.empty() ? "the scene has no uncertain inputs, so no ensemble to estimate a bias on"
                                              : "a test model has no solver settings to compare");
    if (const long pilot = s.problem.solver.accuracy_pilot; pilot != 0 && (pilot < 2 || pilot > runs))
        throw ConfigError("solver.accuracy_pilot", std::to_string(pilot),
                          fmt::format("0 (off), or 2 <= accuracy_pilot <= {} (the design's rows)", runs),
                          pilot < 2 ? "a pilot needs at least 2 rows" : "more rows than the design has");
    if (s.correlation && !takes_correlation(d.kind))
        throw ConfigError("correlation", "[correlation]", "design.kind = \"mc\", \"lhs\" or \"sobol\" with a [correlation]",
                          "a rank correlation is not possible with design.kind = " + kind);
    // The uq room's Design checks what only it knows (Sobol' sizes are powers of two, Morris
    // levels are even, correlation blocks are large enough, ...), so `check` rejects whatever
    // `run` would. Its set-up reads Sobol' direction numbers for all N points (seconds at
    // N = 2^24); a power of two above 2^16 is probed with 2^16, which passes or fails the same
    // checks (the 2^30 Sobol' limit is above samples' range).
    {
        uq::DesignSpec probe = d;
        if (probe.samples > 65536 && (probe.samples & (probe.samples - 1)) == 0) probe.samples = 65536;
        const uq::Design check(probe, s.uncertain, s.correlation ? &*s.correlation : nullptr);
    }

    auto& t = s.target;
    if (t.enabled) {
        if (t.output.empty()) t.output = output_names(s.problem.params.kind).front();
        if (t.ci_halfwidth > 0.0 && t.st_width > 0.0)
            throw ConfigError("design.target.st_width", format_number(t.st_width), "one of ci_halfwidth and st_width",
                              "both ci_halfwidth and st_width given");
        if (!(t.ci_halfwidth > 0.0) && !(t.st_width > 0.0))
            throw ConfigError("design.target.ci_halfwidth", format_number(t.ci_halfwidth),
                              "ci_halfwidth > 0 (or st_width > 0)", "the target needs a width");
        if (t.st_width > 0.0 && d.kind != uq::DesignKind::Saltelli)
            throw ConfigError("design.target.st_width", format_number(t.st_width), "design.kind = \"saltelli\"",
                              "a total-index target needs Sobol indices; design.kind = " + kind);
        if (t.budget == 0) t.budget = 16 * d.samples;
        if (t.budget < d.samples)
            throw ConfigError("design.target.budget", std::to_string(t.budget),
                              "budget >= design.samples = " + std::to_string(d.samples), "smaller than the first batch");
        // Only a design whose row i does not depend on its size can grow in batches (the same rule
        // as ensemble::plan_target, checked here so that `check` rejects what `run` would).
        const bool growable = d.kind == uq::DesignKind::MC || d.kind == uq::DesignKind::Sobol || d.kind == uq::DesignKind::Saltelli;
        if (!growable || d.replicates > 1)
            throw ConfigError("design.target", kind + (d.replicates > 1 ? " with replicates = " + std::to_string(d.replicates) : ""),
                              "design.kind = \"mc\", \"sobol\" or \"saltelli\" with replicates = 1",
                              "only a design whose rows do not depend on its size can grow in batches");
        // The file holds the whole budget's rows.
        const long double per = d.kind == uq::DesignKind::Saltelli ? static_cast<long double>(dim) + 2 : 1;
        if (static_cast<long double>(t.budget) * per > static_cast<long double>(kMaxRuns))
            throw ConfigError("design.target.budget", std::to_string(t.budget), fmt::format("at most {} runs in total", kMaxRuns),
                              fmt::format("design.kind = {} with {} inputs gives {:.0Lf} runs", kind, dim,
                                          static_cast<long double>(t.budget) * per));
    }
}

void check_correlation(Scene& s) {
    if (!s.correlation) return;
    auto& c = *s.correlation;
    const auto names = s.input_names();
    if (c.inputs.empty()) {
        if (names.size() < 2)
            throw ConfigError("correlation.inputs", "[]", "2 or more uncertain inputs",
                              fmt::format("the scene has {} uncertain inputs", names.size()));
        c.inputs = names;
    }
    const std::size_t n = c.inputs.size();
    if (c.rank.empty()) {  // identity: no correlation (the default)
        c.rank.assign(n, std::vector<double>(n, 0.0));
        for (std::size_t i = 0; i < n; ++i) c.rank[i][i] = 1.0;
    }
    const std::string allowed = fmt::format("a symmetric positive-definite {0}x{0} matrix with unit diagonal", n);
    if (c.rank.size() != n)
        throw ConfigError("correlation.rank", fmt::format("{} rows", c.rank.size()), allowed,
                          fmt::format("{} inputs need {} rows", n, n));
    Eigen::MatrixXd R(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
        if (c.rank[i].size() != n)
            throw ConfigError(fmt::format("correlation.rank[{}]", i), fmt::format("{} entries", c.rank[i].size()),
                              allowed, fmt::format("row {} needs {} entries", i, n));
        for (std::size_t j = 0; j < n; ++j) R(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = c.rank[i][j];
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (c.rank[i][i] != 1.0)
            throw ConfigError(fmt::format("correlation.rank[{}][{}]", i, i), format_number(c.rank[i][i]), allowed,
                              "diagonal entry is not 1");
        for (std::size_t j = 0; j < i; ++j)
            if (std::fabs(c.rank[i][j] - c.rank[j][i]) > 1e-12)
                throw ConfigError(fmt::format("correlation.rank[{}][{}]", i, j), format_number(c.rank[i][j]), allowed,
                                  fmt::format("not symmetric: rank[{}][{}] = {}", j, i, format_number(c.rank[j][i])));
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(R);
    if (llt.info() != Eigen::Success)
        throw ConfigError("correlation.rank", "[...]", allowed, "not positive definite");
}

void check_regime(Scene& s) {
    if (!s.regime) return;
    auto& r = *s.regime;
    if (r.inputs.empty()) {
        const auto names = s.input_names();
        if (names.size() < 2)
            throw ConfigError("regime.inputs", "[]", "two uncertain inputs",
                              fmt::format("the scene has {} uncertain inputs", names.size()));
        r.inputs = {names[0], names[1]};
    }
    if (r.bins.empty()) r.bins = {20, 20};
    if (r.bins.size() == 1) r.bins.push_back(r.bins.front());
}

// ---- the whole document ------------------------------------------------------------------------

const toml::table* section(const toml::table& root, const char* name) {
    const toml::node* n = root.get(name);
    return n ? n->as_table() : nullptr;  // type checked by check_top_level
}

Scene parse_table(const toml::table& root, const std::string& origin) {
    Scene s;
    s.origin = origin;
    check_top_level(root);
    static const toml::table kEmpty;
    auto sec = [&](const char* name) -> const toml::table& {
        const toml::table* t = section(root, name);
        return t ? *t : kEmpty;
    };
    auto& params = s.problem.params;
    read_section(params, sec("model"), "model", model_keys(), s, &model_mask, &model_label);
    if (params.kind == ModelKind::GFunction && params.a_vec.empty()) params.a_vec = default_gfunction_a();
    if (params.kind == ModelKind::Bush) model::validate(params, "model.");
    else model::validate_test_model(params);

    read_physical(s, root);  // [physical] (issue 7); checked and mapped by finish_physical below
    if (const toml::table* u = section(root, "uncertain")) {
        auto allowed = allowed_inputs(params);
        if (params.kind == ModelKind::Bush)  // physical keys may be uncertain too (sampled in SI units)
            for (const auto& n : physical_input_names()) allowed.push_back(n);
        for (auto&& [k, v] : *u) {
            const std::string name(k.str());
            const std::string path = "uncertain." + toml_key(name);
            if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
                const std::string near = nearest_name(name, allowed);
                throw ConfigError(path, value_text(v), "inputs of " + model_label(params) + ": " + join(allowed),
                                  near.empty() ? "unknown input" : "unknown input (did you mean uncertain." + near + "?)");
            }
            uq::DistributionSpec d;
            d.name = name;
            read_section(d, read_table(v, path, "a table: distribution = \"uniform\", lower = .., upper = .."), path,
                         dist_keys(), s, &dist_mask, &dist_label);
            uq::validate(d);
            s.uncertain.push_back(std::move(d));
        }
        std::sort(s.uncertain.begin(), s.uncertain.end(), [&](const auto& a, const auto& b) {
            return std::find(allowed.begin(), allowed.end(), a.name) < std::find(allowed.begin(), allowed.end(), b.name);
        });
        if (!s.physical) {  // with [physical], finish_physical checks the mapped corners
            finish_physical(s, root);  // here: rejects a physical input without [physical]
            check_uncertain_support(s);
        }
    }
    finish_physical(s, root);

    read_section(s, sec("effects"), "effects", effects_keys(), s);
    apply_effects(s);
    read_section(s.problem.solver, sec("solver"), "solver", solver_keys(), s);
    read_section(s.problem.classify, sec("classify"), "classify", classify_keys(), s);
    read_section(s.problem.outputs, sec("outputs"), "outputs", outputs_keys(), s);
    check_solver(s);

    if (const toml::table* c = section(root, "correlation")) {
        s.correlation.emplace();
        read_section(*s.correlation, *c, "correlation", correlation_keys(), s);
        check_correlation(s);
    }
    const toml::table& design = sec("design");
    read_section<uq::DesignSpec>(s.design, design, "design", design_keys(), s, nullptr, nullptr, {"target"});
    if (const toml::node* t = design.get("target")) {
        s.target.enabled = true;
        read_section(s.target, read_table(*t, "design.target", "a table [design.target]"), "design.target",
                     target_keys(), s);
    }
    read_section(s.sensitivity, sec("sensitivity"), "sensitivity", sensitivity_keys(), s);
    if (const toml::table* r = section(root, "regime")) {
        s.regime.emplace();
        read_section(*s.regime, *r, "regime", regime_keys(), s);
    }
    check_design(s, root);
    check_regime(s);

    // What is recorded follows [outputs]; `solve` may switch both on for one trajectory.
    s.problem.effects.events = s.problem.outputs.events;
    s.problem.effects.series = !s.problem.outputs.series.empty();
    s.text = canonical_toml(root);
    return s;
}

// ---- effective views ---------------------------------------------------------------------------

struct Section {
    std::string name;
    toml::table values;
    std::vector<std::string> order;               // key order of the key table
    std::map<std::string, std::string> comments;  // key → comment (effective TOML only)
};

template <class T>
Section make_section(std::string name, const T& obj, const std::vector<Key<T>>& keys, unsigned mask = ~0u) {
    Section sec;
    sec.name = std::move(name);
    for (const auto& k : keys) {
        if (!(k.mask & mask)) continue;
        k.write(obj, sec.values);
        if (sec.values.contains(k.name)) sec.order.push_back(k.name);
    }
    return sec;
}

Section uncertain_section(const uq::DistributionSpec& d) {
    return make_section("uncertain." + toml_key(d.name), d, dist_keys(), dist_mask(d));
}

// Sections of the effective scene, in documentation order.
std::vector<Section> effective_sections(const Scene& s) {
    std::vector<Section> v;
    v.push_back(make_section("model", s.problem.params, model_keys(), model_mask(s.problem.params)));
    for (const auto& n : derived_model_keys(s)) {  // from [physical]: listed there, not in [model]
        auto& m = v.back();
        m.order.erase(std::remove(m.order.begin(), m.order.end(), n), m.order.end());
        m.values.erase(n);
    }
    Section eff = make_section("effects", s, effects_keys());
    auto note = [&](const char* key, bool explicit_set, const char* param) {
        eff.comments[key] = explicit_set ? "explicit"
                                         : fmt::format("implied by model.{}{}", param,
                                                       s.is_uncertain(param) ? " (uncertain)" : "");
    };
    note("heat", s.effects_explicit.heat, "gamma1");
    note("wear", s.effects_explicit.wear, "kw");
    if (s.problem.params.kind == ModelKind::Bush) v.push_back(std::move(eff));
    v.push_back(make_section("solver", s.problem.solver, solver_keys()));
    v.push_back(make_section("classify", s.problem.classify, classify_keys()));
    v.push_back(make_section("outputs", s.problem.outputs, outputs_keys()));
    for (const auto& d : s.uncertain) v.push_back(uncertain_section(d));
    if (s.correlation) v.push_back(make_section("correlation", *s.correlation, correlation_keys()));
    v.push_back(make_section("design", s.design, design_keys()));
    if (s.target.enabled) v.push_back(make_section("design.target", s.target, target_keys()));
    v.push_back(make_section("sensitivity", s.sensitivity, sensitivity_keys()));
    if (s.regime) v.push_back(make_section("regime", *s.regime, regime_keys()));
    return v;
}

void toml_to_json(JsonWriter& w, const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: w.value(n.as_string()->get()); return;
        case toml::node_type::integer: w.value(n.as_integer()->get()); return;
        case toml::node_type::floating_point: w.value(n.as_floating_point()->get()); return;
        case toml::node_type::boolean: w.value(n.as_boolean()->get()); return;
        case toml::node_type::array:
            w.begin_array();
            for (const auto& e : *n.as_array()) toml_to_json(w, e);
            w.end_array();
            return;
        case toml::node_type::table:
            w.begin_object();
            for (auto&& [k, v] : *n.as_table()) {
                w.key(k.str());
                toml_to_json(w, v);
            }
            w.end_object();
            return;
        default: w.value(inline_toml(n)); return;
    }
}

void section_json(JsonWriter& w, const Section& sec, const std::vector<std::string>& skip = {}) {
    w.begin_object();
    for (const auto& k : sec.order) {
        if (std::find(skip.begin(), skip.end(), k) != skip.end()) continue;
        w.key(k);
        toml_to_json(w, *sec.values.get(k));
    }
    w.end_object();
}

}  // namespace

// ---- public entry points -----------------------------------------------------------------------

Scene parse_scene(std::string_view text, const std::string& origin, const std::vector<std::string>& sets) {
    toml::table root = parse_toml(text, origin);
    if (root.empty())
        throw ConfigError(origin, "", "a TOML scene with at least one section, e.g. [model]",
                          "empty scene (no keys; an empty or comment-only file is almost always a mistake)");
    for (const auto& a : sets) apply_set(root, a);
    return parse_table(root, origin);
}

bool read_scene_text(const std::string& path, std::string& text, std::string& why) {
    constexpr std::size_t kMax = 16u << 20;  // as parse_toml's limit
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        why = "is a directory";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        why = std::string("cannot open: ") + std::strerror(errno);
        return false;
    }
    // Read in blocks and stop past the limit: a device or a pipe that never ends (/dev/zero) or
    // a multi-GB file is refused after 16 MiB, not read to the end.
    text.clear();
    std::vector<char> block(1 << 16);
    while (in && text.size() <= kMax) {
        in.read(block.data(), static_cast<std::streamsize>(block.size()));
        text.append(block.data(), static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad()) {
        why = "read error";
        return false;
    }
    if (text.size() > kMax) {
        why = "more than 16 MiB: not a scene file (a scene is a few kB)";
        return false;
    }
    return true;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& sets) {
    std::string text, why;
    if (!read_scene_text(path, text, why)) throw ConfigError(path, "", "a readable TOML scene file", why);
    return parse_scene(text, path, sets);
}

long long planned_runs(const Scene& s) {
    const auto& d = s.design;
    const long double dim = static_cast<long double>(s.uncertain.size());
    long double runs = 0;
    switch (d.kind) {
        case uq::DesignKind::MC:
        case uq::DesignKind::LHS:
        case uq::DesignKind::Sobol: runs = static_cast<long double>(d.samples) * d.replicates; break;
        case uq::DesignKind::Saltelli: runs = static_cast<long double>(d.samples) * (dim + 2) * d.replicates; break;
        case uq::DesignKind::Morris: runs = static_cast<long double>(d.trajectories) * (dim + 1); break;
        case uq::DesignKind::Grid: {
            runs = 1;
            for (int p : d.points) runs *= p;
            break;
        }
    }
    return runs > 9e18L ? static_cast<long long>(9e18) : static_cast<long long>(runs);
}

std::string effective_toml(const Scene& s, bool comments) {
    std::string out;
    for (const auto& sec : effective_sections(s)) {
        if (!out.empty()) out += "\n";
        out += "[" + sec.name + "]\n";
        for (const auto& k : sec.order) {
            std::string line = toml_key(k) + " = " + inline_toml(*sec.values.get(k));
            if (comments)
                if (auto it = sec.comments.find(k); it != sec.comments.end()) line += "  # " + it->second;
            out += line + "\n";
        }
        if (sec.name == "model" && s.physical) out += "\n" + physical_effective_toml(s);
    }
    return out;
}

void write_params_json(JsonWriter& w, const model::Params& p) {
    section_json(w, make_section("model", p, model_keys(), model_mask(p)), {"kind"});
}

void write_effects_json(JsonWriter& w, const model::Effects& e) {
    w.begin_object();
    w.field("impacts", e.impacts).field("stick", e.stick).field("heat", e.heat).field("wear", e.wear);
    w.end_object();
}

void write_scene_json(JsonWriter& w, const Scene& s, bool close_object) {
    const auto secs = effective_sections(s);
    auto find = [&](const std::string& name) -> const Section* {
        for (const auto& sec : secs)
            if (sec.name == name) return &sec;
        return nullptr;
    };
    w.begin_object();
    w.field("scene", s.origin);
    w.field("kind", kind_name(s.problem.params.kind));
    w.key("params");
    write_params_json(w, s.problem.params);
    w.key("effects");
    write_effects_json(w, s.problem.effects);
    w.key("effects_explicit").begin_object();
    w.field("impacts", s.effects_explicit.impacts).field("stick", s.effects_explicit.stick);
    w.field("heat", s.effects_explicit.heat).field("wear", s.effects_explicit.wear);
    w.end_object();
    for (const char* name : {"solver", "classify", "outputs"}) {
        w.key(name);
        section_json(w, *find(name));
    }
    w.key("uncertain").begin_array();
    for (const auto& d : s.uncertain) {
        const Section sec = uncertain_section(d);
        w.begin_object();
        w.field("name", d.name);
        for (const auto& k : sec.order) {
            w.key(k);
            toml_to_json(w, *sec.values.get(k));
        }
        w.end_object();
    }
    w.end_array();
    w.key("correlation");
    if (const Section* c = find("correlation")) section_json(w, *c);
    else w.null();
    w.key("design").begin_object();
    {
        const Section& d = *find("design");
        for (const auto& k : d.order) {
            w.key(k);
            toml_to_json(w, *d.values.get(k));
        }
        // "inputs" may already be the grid's swept inputs (a design key): the count is n_inputs.
        w.field("n_inputs", static_cast<long long>(s.uncertain.size()));
        w.field("runs", planned_runs(s));
        w.key("target");
        if (const Section* t = find("design.target")) section_json(w, *t);
        else w.null();
    }
    w.end_object();
    w.key("sensitivity");
    section_json(w, *find("sensitivity"));
    w.key("regime");
    if (const Section* r = find("regime")) section_json(w, *r);
    else w.null();
    write_physical_json(w, s);  // physical, scales, units (null without [physical])
    if (close_object) w.end_object();
}

const std::vector<KeyDoc>& scene_key_docs() {
    static const std::vector<KeyDoc> docs = [] {
        std::vector<KeyDoc> v;
        auto add = [&](const std::string& section, const auto& keys, const auto& defaults) {
            for (const auto& k : keys) {
                std::string def = k.default_text;
                if (def.empty()) {
                    toml::table t;
                    k.write(defaults, t);
                    def = t.contains(k.name) ? inline_toml(*t.get(k.name)) : "none";
                }
                v.push_back({section, k.name, k.type, def, k.allowed, k.doc});
            }
        };
        const Scene s;
        add("model", model_keys(), s.problem.params);
        for (const auto& d : physical_key_docs())
            v.push_back({"physical", d.key, d.type, d.default_value, d.allowed, d.doc});
        add("effects", effects_keys(), s);
        add("solver", solver_keys(), s.problem.solver);
        add("classify", classify_keys(), s.problem.classify);
        add("outputs", outputs_keys(), s.problem.outputs);
        add("uncertain.NAME", dist_keys(), uq::DistributionSpec{});
        add("correlation", correlation_keys(), uq::CorrelationSpec{});
        add("design", design_keys(), s.design);
        add("design.target", target_keys(), s.target);
        add("sensitivity", sensitivity_keys(), s.sensitivity);
        add("regime", regime_keys(), uq::RegimeSpec{});
        return v;
    }();
    return docs;
}

// ---- support corners (shared with physical_io.cpp) ----------------------------------------------

namespace detail {

void for_each_support_corner(const Scene& s, const std::function<void(const std::vector<SupportCorner>&)>& visit) {
    struct B {
        const uq::DistributionSpec* spec;
        double lo, hi;
    };
    std::vector<B> bounded;
    for (const auto& d : s.uncertain) {
        const uq::Distribution dist(d);
        uq::check_support(dist);
        if (dist.bounded()) bounded.push_back({&d, dist.lower(), dist.upper()});
    }
    if (bounded.empty() || bounded.size() > 12) return;  // 2^12 corners at most
    const std::size_t n = bounded.size();
    std::vector<SupportCorner> corner(n);
    for (std::size_t c = 0; c < (std::size_t{1} << n); ++c) {
        for (std::size_t i = 0; i < n; ++i) {
            const bool upper = (c >> i) & 1u;
            corner[i] = {bounded[i].spec, upper ? bounded[i].hi : bounded[i].lo, upper};
        }
        visit(corner);
    }
}

void throw_support_corner(const SupportCorner& c, const std::string& allowed, const std::string& detail) {
    const char* field = c.spec->kind == uq::DistKind::Values ? "values" : c.upper ? "upper" : "lower";
    throw ConfigError("uncertain." + c.spec->name + "." + field, format_number(c.x), allowed, detail);
}

}  // namespace detail

}  // namespace tribomc::io
