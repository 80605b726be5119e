// The key tables of the scene parser: one table per section, one entry per key, with its type,
// allowed values, one line of documentation, a reader and a writer (docs/scenes.md has the
// same rows; tests/io check that they agree). Adding a key is adding one entry here and one
// row there.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "scene_keys.hpp"
#include "toml_util.hpp"
#include "tribomc/io/exceed.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/model/units.hpp"
#include "tribomc/model/ranges.hpp"
#include "tribomc/solver/option_ranges.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::io::detail {

namespace {

using model::ModelKind;
using model::Params;
using solver::ClassifyOptions;
using solver::OutputOptions;
using solver::SolverOptions;

constexpr long long kMaxLong = std::numeric_limits<long long>::max();

// ---- key factories ---------------------------------------------------------------------------
// `field` is a callable T& -> X& selecting the member. Writers take a const T; they call `field`
// on a const_cast copy-free reference, which only reads.

template <class T, class F>
Key<T> real_key(std::string name, F field, Range r, std::string doc, std::string allowed = "") {
    Key<T> k;
    k.name = std::move(name);
    k.type = "float";
    k.allowed = allowed.empty() ? r.text(k.name) : allowed;
    k.doc = std::move(doc);
    k.read = [field, r, allowed = k.allowed](T& t, const toml::node& n, const std::string& path, const Scene&) {
        field(t) = read_real(n, path, r, allowed);
    };
    k.write = [field, name = k.name](const T& t, toml::table& out) {
        out.insert_or_assign(name, static_cast<double>(field(const_cast<T&>(t))));
    };
    return k;
}

template <class T, class F>
Key<T> int_key(std::string name, F field, long long lo, long long hi, std::string doc) {
    Key<T> k;
    k.name = std::move(name);
    k.type = "integer";
    k.allowed = hi == kMaxLong ? fmt::format("{} >= {}", k.name, lo) : fmt::format("{} <= {} <= {}", lo, k.name, hi);
    k.doc = std::move(doc);
    k.read = [field, lo, hi, allowed = k.allowed](T& t, const toml::node& n, const std::string& path, const Scene&) {
        using X = std::remove_reference_t<decltype(field(t))>;
        field(t) = static_cast<X>(read_int(n, path, lo, hi, allowed));
    };
    k.write = [field, name = k.name](const T& t, toml::table& out) {
        out.insert_or_assign(name, static_cast<std::int64_t>(field(const_cast<T&>(t))));
    };
    return k;
}

template <class T, class F>
Key<T> bool_key(std::string name, F field, std::string doc) {
    Key<T> k;
    k.name = std::move(name);
    k.type = "boolean";
    k.allowed = "true, false";
    k.doc = std::move(doc);
    k.read = [field](T& t, const toml::node& n, const std::string& path, const Scene&) { field(t) = read_bool(n, path); };
    k.write = [field, name = k.name](const T& t, toml::table& out) {
        out.insert_or_assign(name, static_cast<bool>(field(const_cast<T&>(t))));
    };
    return k;
}

template <class T, class E, class F>
Key<T> choice_key(std::string name, F field, std::vector<std::pair<std::string, E>> choices, std::string doc) {
    Key<T> k;
    std::vector<std::string> names;
    for (const auto& c : choices) names.push_back(c.first);
    k.name = std::move(name);
    k.type = "string";
    k.allowed = quoted_list(names);
    k.doc = std::move(doc);
    k.read = [field, choices, names](T& t, const toml::node& n, const std::string& path, const Scene&) {
        const std::string s = read_name(n, path, names);
        for (const auto& c : choices)
            if (c.first == s) field(t) = c.second;
    };
    k.write = [field, choices, name = k.name](const T& t, toml::table& out) {
        for (const auto& c : choices)
            if (c.second == field(const_cast<T&>(t))) out.insert_or_assign(name, c.first);
    };
    return k;
}

// A time in tau (a number) or, in a scene with [physical], in seconds ("0.5 s", "20 ms"; docs/scenes.md
// "Units"), mapped to tau = t/t_star with the nominal t_star. Refused where t_star varies over the
// samples (an uncertain input among physical::t_star_sources()): one time in seconds would be a
// different tau for each sample, against the tau grids they share. The range applies in tau.
double read_time(const toml::node& n, const std::string& path, const Scene& s, const Range& r, const std::string& allowed) {
    const auto* str = n.as_string();
    if (!str) return read_real(n, path, r, allowed);
    const std::string shown = "\"" + str->get() + "\"";
    const std::string with_time = allowed + " in tau, or a time \"NUMBER UNIT\" (UNIT s, ms or us) in a scene with [physical]";
    model::Quantity q;
    std::string why;
    if (!model::parse_quantity(str->get(), q, why)) throw ConfigError(path, shown, with_time, why);
    if (q.base != "s") throw ConfigError(path, shown, with_time, "a time needs s, ms or us, not " + q.unit);
    if (!s.physical) throw ConfigError(path, shown, allowed + " in tau (a number)", "a time in seconds needs a scene with [physical]");
    const double t_star = model::scales(*s.physical).t_star;
    std::vector<std::string> varying;
    for (const auto& k : model::t_star_sources())
        if (s.is_uncertain(k)) varying.push_back(k);
    if (!varying.empty())
        throw ConfigError(path, shown,
                          fmt::format("{} in tau, e.g. {:.6g} ({} at the nominal t_star = {:.6g} s)", allowed,
                                      q.si / t_star, q.text(), t_star),
                          fmt::format("t_star varies over the samples with the uncertain {} {}, so one time in seconds "
                                      "would be a different tau for each sample",
                                      varying.size() == 1 ? "input" : "inputs", join(varying)));
    const double tau = q.si / t_star;
    if (!r.contains(tau))
        throw ConfigError(path, shown, with_time, fmt::format("is tau = {:.6g}, out of range", tau));
    return tau;
}

template <class T, class F>
Key<T> time_key(std::string name, F field, Range r, std::string doc, std::string allowed = "") {
    Key<T> k = real_key<T>(std::move(name), field, r, std::move(doc), allowed);
    k.type = "float or string";
    k.read = [field, r, bare = k.allowed](T& t, const toml::node& n, const std::string& path, const Scene& s) {
        field(t) = read_time(n, path, s, r, bare);
    };
    k.allowed += " (tau), or a time \"NUMBER UNIT\" (UNIT s, ms or us) with [physical]";
    return k;
}

toml::array real_array(const std::vector<double>& v) {
    toml::array a;
    for (double x : v) a.push_back(x);
    return a;
}

template <class I>
toml::array int_array(const std::vector<I>& v) {
    toml::array a;
    for (I x : v) a.push_back(static_cast<std::int64_t>(x));
    return a;
}

toml::array string_array(const std::vector<std::string>& v) {
    toml::array a;
    for (const auto& x : v) a.push_back(x);
    return a;
}

// An integer or a list of 1..max_len integers in [lo, hi] (design.points, regime.bins).
std::vector<int> read_int_list(const toml::node& n, const std::string& path, long long lo, long long hi,
                               std::size_t max_len, const std::string& allowed) {
    std::vector<int> out;
    if (n.is_array()) {
        const auto& a = *n.as_array();
        if (a.empty() || a.size() > max_len)
            throw ConfigError(path, value_text(n), allowed, fmt::format("{} entries", a.size()));
        for (std::size_t i = 0; i < a.size(); ++i)
            out.push_back(static_cast<int>(read_int(*a.get(i), fmt::format("{}[{}]", path, i), lo, hi, allowed)));
    } else {
        out.push_back(static_cast<int>(read_int(n, path, lo, hi, allowed)));
    }
    return out;
}

// ---- [model] -----------------------------------------------------------------------------------

constexpr unsigned bit(ModelKind k) { return 1u << static_cast<unsigned>(k); }
constexpr unsigned kBush = bit(ModelKind::Bush);
constexpr unsigned kTestModels = bit(ModelKind::Ishigami) | bit(ModelKind::GFunction);

// One line per canonical parameter (MODEL.md). A parameter added to model::scalar_param_names()
// without a line here is reported by the docs test.
std::string param_doc(const std::string& name) {
    static const std::vector<std::pair<std::string, std::string>> docs = {
        {"eps", "slope of the velocity-weakening friction law, eps = mu0/omega1"},
        {"omega1", "shaft speed omega1"},
        {"omega0_sq", "spring stiffness omega0^2"},
        {"eta0", "where the friction law saturates, eta0 = (V0 - Vmin)/V0"},
        {"k", "coefficient of restitution at the stops"},
        {"gamma1", "strength of frictional heating (0: no heating)"},
        {"kw", "Archard wear constant k^w (0: no wear)"},
        {"Bi", "Biot number of the shaft surface"},
        {"omega_t", "ratio of the mechanical to the thermal time scale, t*/t_T"},
        {"x0", "initial angle phi(0); the stops are at -1 and +1"},
        {"v0", "initial angular velocity phi'(0)"},
    };
    for (const auto& [n, d] : docs)
        if (n == name) return d;
    return "";
}

std::string param_allowed(const std::string& name) {
    std::string a = model::param_range(name).allowed;
    if (name == "eps" || name == "omega1" || name == "eta0")
        a += "; and 1 + eps*omega1*min(eta0, 0) > 0 (friction never negative)";
    return a;
}

Key<Params> param_key(const std::string& name) {
    Key<Params> k;
    k.name = name;
    k.type = "float";
    k.allowed = param_allowed(name);
    k.doc = param_doc(name);
    k.mask = kBush;
    k.read = [name, allowed = model::param_range(name).allowed](Params& p, const toml::node& n, const std::string& path,
                                                                const Scene&) {
        model::set_param(p, name, read_real(n, path, any_finite(), allowed));  // ranges: model::validate
    };
    k.write = [name](const Params& p, toml::table& out) { out.insert_or_assign(name, model::get_param(p, name)); };
    return k;
}

const char* kHuAllowed = "1.0 (unit step), a constant, { ramp = tau_r > 0 }, or { times = [..], values = [..] } "
                         "(times >= 0 strictly increasing)";

void read_h_U(Params& p, const toml::node& n, const std::string& path, const Scene&) {
    model::LoadHistory h;
    if (n.is_number()) {
        const double c = read_real(n, path, any_finite(), kHuAllowed);
        if (c != 1.0) {  // a constant load other than the unit step: a one-point table
            h.kind = model::LoadHistory::Kind::Table;
            h.times = {0.0};
            h.values = {c};
        }
    } else if (const auto* t = n.as_table()) {
        check_known(*t, path, {"ramp", "times", "values"});
        const bool ramp = t->contains("ramp"), table = t->contains("times") || t->contains("values");
        if (ramp == table)
            throw ConfigError(path, value_text(n), kHuAllowed,
                              ramp ? "give ramp or times/values, not both" : "needs ramp, or times and values");
        if (ramp) {
            h.kind = model::LoadHistory::Kind::Ramp;
            h.ramp = read_real(*t->get("ramp"), path + ".ramp", gt(0.0), "ramp > 0 (the rise time)");
        } else {
            h.kind = model::LoadHistory::Kind::Table;
            if (!t->contains("times") || !t->contains("values"))
                throw ConfigError(path, value_text(n), kHuAllowed, "a table needs both times and values");
            h.times = read_reals(*t->get("times"), path + ".times", ge(0.0), "times >= 0, strictly increasing", 1,
                                 1u << 20);
            h.values = read_reals(*t->get("values"), path + ".values", any_finite(), "finite values", 1, 1u << 20);
        }
    } else {
        throw ConfigError(path, value_text(n), kHuAllowed, "wrong type: " + type_phrase(n));
    }
    p.h_U = std::move(h);
}

void write_h_U(const Params& p, toml::table& out) {
    const auto& h = p.h_U;
    switch (h.kind) {
        case model::LoadHistory::Kind::Step: out.insert_or_assign("h_U", 1.0); return;
        case model::LoadHistory::Kind::Ramp: out.insert_or_assign("h_U", toml::table{{"ramp", h.ramp}}); return;
        case model::LoadHistory::Kind::Table:
            out.insert_or_assign("h_U", toml::table{{"times", real_array(h.times)}, {"values", real_array(h.values)}});
            return;
    }
}

}  // namespace

const std::vector<double>& default_gfunction_a() {
    // The usual 8-input g-function of Saltelli et al. (2008), §3.6: two important inputs,
    // two of medium importance, four nearly inert ones.
    static const std::vector<double> a = {0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0};
    return a;
}

const std::vector<Key<Params>>& model_keys() {
    static const std::vector<Key<Params>> keys = [] {
        std::vector<Key<Params>> v;
        v.push_back(choice_key<Params, ModelKind>(
            "kind", [](Params& p) -> ModelKind& { return p.kind; },
            {{"bush", ModelKind::Bush}, {"ishigami", ModelKind::Ishigami}, {"gfunction", ModelKind::GFunction}},
            "the model: the bush on the shaft, or an analytic test model for the sensitivity estimators"));
        for (const auto& name : model::scalar_param_names())
            if (name != "a" && name != "b") v.push_back(param_key(name));
        Key<Params> h;
        h.name = "h_U";
        h.type = "float or table";
        h.allowed = kHuAllowed;
        h.doc = "imposed interference (load) history h_U(tau): step, linear ramp to 1, or a table interpolated linearly";
        h.mask = kBush;
        h.read = read_h_U;
        h.write = write_h_U;
        v.push_back(std::move(h));
        Key<Params> a;
        a.name = "a";
        a.type = "float or array of floats";
        a.allowed = "ishigami: a finite number; gfunction: 1 to 40 numbers a_i >= 0";
        a.doc = "test-model coefficients: Ishigami's a, or the g-function's a_i (one per input x_i)";
        a.default_text = "7.0 (ishigami); [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0] (gfunction)";
        a.mask = kTestModels;
        a.read = [](Params& p, const toml::node& n, const std::string& path, const Scene&) {
            if (p.kind == ModelKind::Ishigami) p.a = read_real(n, path, any_finite(), "a finite number");
            else p.a_vec = read_reals(n, path, ge(0.0), "a_i >= 0", 1, 40);
        };
        a.write = [](const Params& p, toml::table& out) {
            if (p.kind == ModelKind::Ishigami) out.insert_or_assign("a", p.a);
            if (p.kind == ModelKind::GFunction) out.insert_or_assign("a", real_array(p.a_vec));
        };
        v.push_back(std::move(a));
        Key<Params> b = real_key<Params>("b", [](Params& p) -> double& { return p.b; }, any_finite(),
                                         "Ishigami's b (y = sin x1 + a sin^2 x2 + b x3^4 sin x1)");
        b.mask = bit(ModelKind::Ishigami);
        v.push_back(std::move(b));
        return v;
    }();
    return keys;
}

unsigned model_mask(const Params& p) { return bit(p.kind); }

// ---- [effects] ---------------------------------------------------------------------------------

const std::vector<Key<Scene>>& effects_keys() {
    static const std::vector<Key<Scene>> keys = [] {
        auto eff = [](std::string name, bool model::Effects::*m, bool EffectsSource::*x, std::string doc,
                      std::string def) {
            Key<Scene> k;
            k.name = std::move(name);
            k.type = "boolean";
            k.allowed = "true, false";
            k.doc = std::move(doc);
            k.default_text = std::move(def);
            k.read = [m, x](Scene& s, const toml::node& n, const std::string& path, const Scene&) {
                s.problem.effects.*m = read_bool(n, path);
                s.effects_explicit.*x = true;
            };
            k.write = [m, name = k.name](const Scene& s, toml::table& out) {
                out.insert_or_assign(name, s.problem.effects.*m);
            };
            return k;
        };
        return std::vector<Key<Scene>>{
            eff("impacts", &model::Effects::impacts, &EffectsSource::impacts,
                "clearance stops at phi = -1, +1 (false: the bush is unbounded, for studies of P0 motion)", "true"),
            eff("stick", &model::Effects::stick, &EffectsSource::stick,
                "Filippov stick at v = omega1 (false: v = omega1 is crossed as a kink)", "true"),
            eff("heat", &model::Effects::heat, &EffectsSource::heat,
                "frictional heating and thermal expansion; true with gamma1 = 0 runs the thermal solver with zero heating",
                "implied: gamma1 != 0 or uncertain"),
            eff("wear", &model::Effects::wear, &EffectsSource::wear,
                "Archard wear; true with kw = 0 runs the wear state with zero wear", "implied: kw != 0 or uncertain"),
        };
    }();
    return keys;
}

// ---- [solver] [classify] [outputs] ---------------------------------------------------------------

// The [solver] ranges are the solver's own (tribomc/solver/option_ranges.hpp), so that a value
// accepted here is one the solver runs with.
Range solver_range(const char* name) {
    const auto& r = solver::option_range(name);
    return Range{r.lo, r.hi, r.lo_open, r.hi_open, r.allow_inf};
}

template <class T, class F>
Key<T> solver_int_key(std::string name, F field, std::string doc) {
    const auto& r = solver::option_range(name);
    const long long hi = std::isfinite(r.hi) ? static_cast<long long>(r.hi) : kMaxLong;
    return int_key<T>(std::move(name), field, static_cast<long long>(r.lo), hi, std::move(doc));
}

// solver.p_runaway (docs/runaway.md §4): unset means 100·max h_U, inf switches the detection off.
Key<SolverOptions> p_runaway_key() {
    const Range r = solver_range("p_runaway");
    Key<SolverOptions> k = real_key<SolverOptions>(
        "p_runaway", [](SolverOptions& o) -> double& { return o.p_runaway; }, r,
        "contact pressure whose rise through it ends a heated sample as runaway (thermal runaway, the model's seizure; "
        "inf: never)",
        "p_runaway > 0, or inf");
    k.write = [](const SolverOptions& o, toml::table& out) {
        if (!std::isnan(o.p_runaway)) out.insert_or_assign("p_runaway", o.p_runaway);
    };
    k.default_text = "100 x max h_U";
    return k;
}

const std::vector<Key<SolverOptions>>& solver_keys() {
    using S = SolverOptions;
    using solver::HeatMethod;
    using solver::HeatTail;
    using solver::MechanicsPath;
    static const std::vector<Key<S>> keys = {
        time_key<S>("horizon", [](S& o) -> double& { return o.horizon; }, solver_range("horizon"),
                    "end of the time horizon tau_end (a time in seconds: mapped with the nominal t_star)"),
        choice_key<S, MechanicsPath>("path", [](S& o) -> MechanicsPath& { return o.path; },
                                     {{"auto", MechanicsPath::Auto},
                                      {"closed_form", MechanicsPath::ClosedForm},
                                      {"rk", MechanicsPath::RK}},
                                     "mechanics integrator: closed form where p is constant (auto), or forced"),
        real_key<S>("rtol", [](S& o) -> double& { return o.rtol; }, solver_range("rtol"),
                    "relative local error tolerance of the Runge-Kutta path (DOP853)"),
        real_key<S>("atol", [](S& o) -> double& { return o.atol; }, solver_range("atol"),
                    "absolute local error tolerance of the Runge-Kutta path"),
        real_key<S>("h_max", [](S& o) -> double& { return o.h_max; }, solver_range("h_max"), "largest Runge-Kutta step"),
        real_key<S>("fixed_step", [](S& o) -> double& { return o.fixed_step; }, solver_range("fixed_step"),
                    "fixed Runge-Kutta step, every step accepted (0: adaptive); for convergence and work-precision studies"),
        choice_key<S, HeatMethod>("heat", [](S& o) -> HeatMethod& { return o.heat; },
                                  {{"modal", HeatMethod::Modal}, {"pde", HeatMethod::PDE}, {"direct", HeatMethod::Direct}},
                                  "heat method: Bessel modes, radial method of lines, or the direct Volterra sum"),
        solver_int_key<S>("modes", [](S& o) -> int& { return o.modes; }, "number of heat modes M (modal method)"),
        choice_key<S, HeatTail>("tail", [](S& o) -> HeatTail& { return o.tail; },
                                {{"none", HeatTail::None}, {"quasistatic", HeatTail::QuasiStatic}, {"memory", HeatTail::Memory}},
                                "correction for the heat modes beyond M"),
        solver_int_key<S>("pde_points", [](S& o) -> int& { return o.pde_points; },
                   "radial grid points of the PDE heat method"),
        choice_key<S, solver::HeatStep>("heat_step", [](S& o) -> solver::HeatStep& { return o.heat_step; },
                                        {{"collocation", solver::HeatStep::Collocation}, {"rk", solver::HeatStep::RK}},
                                        "heat coupling step (modal, pde): Gauss-Lobatto collocation with exact kernel weights, "
                                        "or DOP853 with an in-step flux model (direct: always DOP853)"),
        solver_int_key<S>("colloc_nodes", [](S& o) -> int& { return o.colloc_nodes; },
                   "Gauss-Lobatto nodes per collocation step (heat_step = \"collocation\")"),
        bool_key<S>("colloc_sqrt_start", [](S& o) -> bool& { return o.colloc_sqrt_start; },
                    "the collocation step after a flux jump (an impact, tau = 0) as a polynomial in sqrt(tau - tau_event)"),
        solver_int_key<S>("colloc_sqrt_nodes", [](S& o) -> int& { return o.colloc_sqrt_nodes; },
                   "Gauss-Lobatto nodes of that first step in sqrt(tau - tau_event)"),
        real_key<S>("colloc_rtol", [](S& o) -> double& { return o.colloc_rtol; }, solver_range("colloc_rtol"),
                    "relative local error tolerance of the collocation step (absolute: 1e-2 of it)"),
        real_key<S>("heat_ode_rate", [](S& o) -> double& { return o.heat_ode_rate; }, solver_range("heat_ode_rate"),
                    "heat kernel states with rate <= this are Runge-Kutta states, faster ones are advanced exactly"),
        real_key<S>("heat_stability", [](S& o) -> double& { return o.heat_stability; }, solver_range("heat_stability"),
                    "largest rate*step of the heat states the Runge-Kutta path integrates"),
        solver_int_key<S>("heat_flux_nodes", [](S& o) -> int& { return o.heat_flux_nodes; },
                   "Chebyshev points per step for the heat flux polynomial of the exact update"),
        solver_int_key<S>("heat_predictor", [](S& o) -> int& { return o.heat_predictor; },
                   "probe moments of the in-step heat flux model of the fast states (0: linear interpolation)"),
        real_key<S>("tail_tmin", [](S& o) -> double& { return o.tail_tmin; }, solver_range("tail_tmin"),
                    "memory tail: shortest time after a flux jump that its pseudo-modes resolve"),
        real_key<S>("tail_ratio", [](S& o) -> double& { return o.tail_ratio; }, solver_range("tail_ratio"),
                    "memory tail: ratio of the geometric panels in mu"),
        solver_int_key<S>("tail_nodes", [](S& o) -> int& { return o.tail_nodes; },
                   "memory tail: Gauss-Legendre nodes per panel"),
        real_key<S>("direct_step", [](S& o) -> double& { return o.direct_step; }, solver_range("direct_step"),
                    "direct heat method: step of the uniform history grid (error ~ step^2, cost ~ (horizon/step)^2)"),
        solver_int_key<S>("max_events", [](S& o) -> long& { return o.max_events; },
                   "events per sample before the sample ends as failed"),
        real_key<S>("max_event_rate", [](S& o) -> double& { return o.max_event_rate; }, solver_range("max_event_rate"),
                    "events per unit tau (windows of length 1) before the sample ends as failed"),
        solver_int_key<S>("max_steps", [](S& o) -> long& { return o.max_steps; },
                   "integrator steps per sample before the sample ends as failed"),
        solver_int_key<S>("accuracy_pilot", [](S& o) -> long& { return o.accuracy_pilot; },
                          "tribomc run: 0 off, else N >= 2 design rows solved again at this setting and at the tight "
                          "reference; their solver bias is stored in /run/accuracy and shown by summary"),
        real_key<S>("chatter_speed", [](S& o) -> double& { return o.chatter_speed; }, solver_range("chatter_speed"),
                    "rebound speed below which impacts at a stop are summed as a chatter sequence (<= 1e-4 keeps results "
                    "independent of it)"),
        p_runaway_key(),
    };
    return keys;
}

const std::vector<Key<ClassifyOptions>>& classify_keys() {
    using C = ClassifyOptions;
    static const std::vector<Key<C>> keys = {
        time_key<C>("window", [](C& o) -> double& { return o.window; }, ge(0.0),
                    "settling window at the end of the horizon, in tau (0: 30 % of the horizon)",
                    "0 <= window <= solver.horizon"),
        real_key<C>("rtol", [](C& o) -> double& { return o.rtol; }, open(0.0, 1.0),
                    "relative tolerance for event times and values to repeat from cycle to cycle (settled = 1)"),
        int_key<C>("timeline", [](C& o) -> int& { return o.timeline; }, 1, 1000,
                   "windows of width horizon/timeline that tile the horizon, each classified by the same rules "
                   "(the motion type over time, /samples/orbit_timeline)"),
    };
    return keys;
}

const std::vector<std::string>& series_names() {
    static const std::vector<std::string> n = {"p", "theta", "wear", "phi", "v"};
    return n;
}

const std::vector<Key<OutputOptions>>& outputs_keys() {
    using O = OutputOptions;
    static const std::vector<Key<O>> keys = [] {
        std::vector<Key<O>> v;
        Key<O> times;
        times.name = "times";
        times.type = "array of floats";
        times.allowed = "0 <= t <= solver.horizon, up to 10^7 times";
        times.doc = "output times for series (merged with grid, sorted)";
        times.read = [](O& o, const toml::node& n, const std::string& path, const Scene&) {
            o.times = read_reals(n, path, ge(0.0), "0 <= t <= solver.horizon", 0, 10'000'000);
        };
        times.write = [](const O& o, toml::table& out) { out.insert_or_assign("times", real_array(o.times)); };
        v.push_back(std::move(times));

        Key<O> grid;
        grid.name = "grid";
        grid.type = "table";
        grid.allowed = "{ start >= 0, stop <= solver.horizon, points >= 1 }; defaults start = 0, stop = horizon, points = 101; "
                       "start and stop in tau, or times \"NUMBER UNIT\" (UNIT s, ms or us) with [physical]";
        grid.doc = "uniform output grid of `points` times from start to stop";
        grid.default_text = "none";
        grid.read = [](O& o, const toml::node& n, const std::string& path, const Scene& s) {
            const auto& t = read_table(n, path, "{ start = .., stop = .., points = .. }");
            check_known(t, path, {"start", "stop", "points"});
            o.grid_start = t.contains("start") ? read_time(*t.get("start"), path + ".start", s, ge(0.0), "start >= 0") : 0.0;
            o.grid_stop = t.contains("stop") ? read_time(*t.get("stop"), path + ".stop", s, ge(0.0), "stop >= 0")
                                             : s.problem.solver.horizon;
            o.grid_points = t.contains("points") ? static_cast<int>(read_int(*t.get("points"), path + ".points", 1,
                                                                              10'000'000, "1 <= points <= 10^7"))
                                                 : 101;
        };
        grid.write = [](const O& o, toml::table& out) {
            if (o.grid_points > 0)
                out.insert_or_assign("grid", toml::table{{"start", o.grid_start},
                                                         {"stop", o.grid_stop},
                                                         {"points", static_cast<std::int64_t>(o.grid_points)}});
        };
        v.push_back(std::move(grid));

        Key<O> series;
        series.name = "series";
        series.type = "array of strings";
        series.allowed = quoted_list(series_names());
        series.doc = "time series to record on the output grid (theta: surface temperature theta(1, tau); wear: u^w)";
        series.read = [](O& o, const toml::node& n, const std::string& path, const Scene&) {
            o.series = read_names(n, path, series_names(), 0, series_names().size());
        };
        series.write = [](const O& o, toml::table& out) { out.insert_or_assign("series", string_array(o.series)); };
        v.push_back(std::move(series));

        v.push_back(bool_key<O>("events", [](O& o) -> bool& { return o.events; },
                                "store per-sample event logs in ensemble files"));

        Key<O> exceed;
        exceed.name = "exceed";
        exceed.type = "table";
        exceed.allowed = "{ SCALAR = limit or [limits] }, SCALAR one of the scalar outputs (p_max, theta_max, ...); a limit "
                         "is a number (dimensionless) or, with [physical], \"NUMBER UNIT\" (\"12 K\", \"6 MPa\", \"0.1 um\")";
        exceed.doc = "exceedance limits per scalar output: P(scalar > limit) is estimated with a CI (limits with a unit: "
                     "each sample's value in SI)";
        exceed.read = [](O& o, const toml::node& n, const std::string& path, const Scene& s) {
            const auto& t = read_table(n, path, "{ theta_max = 1.5, p_max = [1.1, 1.2] } or { theta_max = \"12 K\" }");
            check_known(t, path, output_names(s.problem.params.kind));
            o.exceed.clear();
            for (auto&& [k, v] : t) {
                const std::string name(k.str());
                const std::string p = path + "." + name;
                auto one = [&](const toml::node& x, const std::string& at) {
                    if (const auto* str = x.as_string()) return physical_limit(s, name, str->get(), at);
                    return dimensionless_limit(read_real(x, at, any_finite(), "a finite number or \"NUMBER UNIT\""));
                };
                auto& limits = o.exceed[name];
                if (const auto* a = v.as_array()) {
                    if (a->empty() || a->size() > 1000)
                        throw ConfigError(p, value_text(v), "1 to 1000 limits", fmt::format("{} entries", a->size()));
                    for (std::size_t i = 0; i < a->size(); ++i) limits.push_back(one(*a->get(i), fmt::format("{}[{}]", p, i)));
                } else {
                    limits.push_back(one(v, p));
                }
            }
        };
        exceed.write = [](const O& o, toml::table& out) {
            toml::table t;
            for (const auto& [name, limits] : o.exceed) {
                toml::array a;
                for (const auto& l : limits) {
                    if (l.physical()) a.push_back(l.text);
                    else a.push_back(l.value);
                }
                t.insert_or_assign(name, std::move(a));
            }
            out.insert_or_assign("exceed", std::move(t));
        };
        v.push_back(std::move(exceed));
        return v;
    }();
    return keys;
}

// ---- [uncertain.NAME] --------------------------------------------------------------------------

using uq::DistKind;
using uq::DistributionSpec;
constexpr unsigned dbit(DistKind k) { return 1u << static_cast<unsigned>(k); }

const std::vector<std::pair<std::string, DistKind>>& dist_kinds() {
    static const std::vector<std::pair<std::string, DistKind>> k = {
        {"uniform", DistKind::Uniform},       {"normal", DistKind::Normal}, {"truncnormal", DistKind::TruncNormal},
        {"lognormal", DistKind::LogNormal},   {"beta", DistKind::Beta},     {"triangular", DistKind::Triangular},
        {"values", DistKind::Values}};
    return k;
}

unsigned dist_mask(const DistributionSpec& d) { return dbit(d.kind); }

const std::vector<Key<DistributionSpec>>& dist_keys() {
    using D = DistributionSpec;
    static const std::vector<Key<D>> keys = [] {
        auto with = [](Key<D> k, unsigned mask, std::string def = "required") {
            k.mask = mask;
            k.required = mask;
            k.default_text = std::move(def);
            return k;
        };
        const unsigned bounded = dbit(DistKind::Uniform) | dbit(DistKind::TruncNormal) | dbit(DistKind::Beta) |
                                 dbit(DistKind::Triangular);
        const unsigned normal = dbit(DistKind::Normal) | dbit(DistKind::TruncNormal);
        Range bound{};
        bound.allow_inf = true;  // truncnormal may be one-sided; the others reject inf in uq::validate
        std::vector<Key<D>> v;
        v.push_back(with(choice_key<D, DistKind>("distribution", [](D& d) -> DistKind& { return d.kind; }, dist_kinds(),
                                                 "the distribution; its parameters are the keys below"),
                         ~0u));
        v.push_back(with(real_key<D>("lower", [](D& d) -> double& { return d.lower; }, bound,
                                     "lower bound (uniform, truncnormal, beta, triangular)",
                                     "lower < upper; finite except truncnormal (-inf allowed)"),
                         bounded));
        v.push_back(with(real_key<D>("upper", [](D& d) -> double& { return d.upper; }, bound,
                                     "upper bound (uniform, truncnormal, beta, triangular)",
                                     "upper > lower; finite except truncnormal (inf allowed)"),
                         bounded));
        v.push_back(with(real_key<D>("mean", [](D& d) -> double& { return d.mean; }, any_finite(),
                                     "mean (normal; truncnormal: of the normal before truncation)"),
                         normal));
        v.push_back(with(real_key<D>("std", [](D& d) -> double& { return d.std; }, gt(0.0),
                                     "standard deviation (normal; truncnormal: before truncation)"),
                         normal));
        v.push_back(with(real_key<D>("mu", [](D& d) -> double& { return d.mu; }, any_finite(), "lognormal: mean of ln X"),
                         dbit(DistKind::LogNormal)));
        v.push_back(with(real_key<D>("sigma", [](D& d) -> double& { return d.sigma; }, gt(0.0),
                                     "lognormal: standard deviation of ln X"),
                         dbit(DistKind::LogNormal)));
        v.push_back(with(real_key<D>("alpha", [](D& d) -> double& { return d.alpha; }, gt(0.0),
                                     "beta: first shape parameter"),
                         dbit(DistKind::Beta)));
        v.push_back(with(real_key<D>("beta", [](D& d) -> double& { return d.beta; }, gt(0.0),
                                     "beta: second shape parameter"),
                         dbit(DistKind::Beta)));
        v.push_back(with(real_key<D>("mode", [](D& d) -> double& { return d.mode; }, any_finite(),
                                     "triangular: the mode", "lower <= mode <= upper"),
                         dbit(DistKind::Triangular)));
        Key<D> values;
        values.name = "values";
        values.type = "array of floats";
        values.allowed = "1 to 10^6 finite numbers";
        values.doc = "values: the equally likely values (a value listed twice weighs twice)";
        values.read = [](D& d, const toml::node& n, const std::string& path, const Scene&) {
            d.values = read_reals(n, path, any_finite(), "finite numbers", 1, 1'000'000);
        };
        values.write = [](const D& d, toml::table& out) { out.insert_or_assign("values", real_array(d.values)); };
        v.push_back(with(std::move(values), dbit(DistKind::Values)));
        // A distribution's writer writes only its own parameters (mask); the writers above write
        // unconditionally and are filtered by the caller.
        return v;
    }();
    return keys;
}

// ---- [correlation] -----------------------------------------------------------------------------

const std::vector<Key<uq::CorrelationSpec>>& correlation_keys() {
    using C = uq::CorrelationSpec;
    static const std::vector<Key<C>> keys = [] {
        Key<C> inputs;
        inputs.name = "inputs";
        inputs.type = "array of strings";
        inputs.allowed = "2 or more distinct uncertain inputs";
        inputs.doc = "the inputs the rank correlation applies to, in the order of rank's rows";
        inputs.default_text = "every uncertain input";
        inputs.read = [](C& c, const toml::node& n, const std::string& path, const Scene& s) {
            c.inputs = read_names(n, path, s.input_names(), 2, s.input_names().size());
        };
        inputs.write = [](const C& c, toml::table& out) { out.insert_or_assign("inputs", string_array(c.inputs)); };
        Key<C> rank;
        rank.name = "rank";
        rank.type = "array of arrays of floats";
        rank.allowed = "a symmetric positive-definite matrix with unit diagonal, one row per input";
        rank.doc = "target Spearman rank-correlation matrix (Iman-Conover)";
        rank.default_text = "identity";
        rank.read = [](C& c, const toml::node& n, const std::string& path, const Scene&) {
            const auto* a = n.as_array();
            if (!a || a->empty())
                throw ConfigError(path, value_text(n), "an array of rows, e.g. [[1.0, 0.3], [0.3, 1.0]]",
                                  a ? "empty" : "wrong type: " + type_phrase(n));
            c.rank.clear();
            for (std::size_t i = 0; i < a->size(); ++i)
                c.rank.push_back(read_reals(*a->get(i), fmt::format("{}[{}]", path, i), closed(-1.0, 1.0),
                                            "-1 <= r <= 1", 1, 1000));
        };
        rank.write = [](const C& c, toml::table& out) {
            toml::array rows;
            for (const auto& r : c.rank) rows.push_back(real_array(r));
            out.insert_or_assign("rank", std::move(rows));
        };
        Key<C> block = int_key<C>("block", [](C& c) -> long& { return c.block; }, 16, 1'000'000'000,
                                  "rows per Iman-Conover block (each block is rearranged on its own; >= 4 x the inputs)");
        return std::vector<Key<C>>{inputs, rank, block};
    }();
    return keys;
}

// ---- [design] [design.target] [sensitivity] [regime] -------------------------------------------

const std::vector<Key<uq::DesignSpec>>& design_keys() {
    using D = uq::DesignSpec;
    using uq::DesignKind;
    static const std::vector<Key<D>> keys = [] {
        std::vector<Key<D>> v;
        v.push_back(choice_key<D, DesignKind>(
            "kind", [](D& d) -> DesignKind& { return d.kind; },
            {{"mc", DesignKind::MC}, {"lhs", DesignKind::LHS}, {"sobol", DesignKind::Sobol},
             {"saltelli", DesignKind::Saltelli}, {"morris", DesignKind::Morris}, {"grid", DesignKind::Grid}},
            "sampling design: Monte Carlo, Latin hypercube, scrambled Sobol, Saltelli (Sobol indices), Morris, grid"));
        v.push_back(int_key<D>("samples", [](D& d) -> long& { return d.samples; }, 1, 1'000'000'000,
                               "base sample count N (a power of two for sobol and saltelli; saltelli: N(d+2) runs; ignored by morris and grid)"));
        v.push_back(int_key<D>("seed", [](D& d) -> std::uint64_t& { return d.seed; }, 0, kMaxLong,
                               "seed of the counter-based random streams (results depend only on seed, design, index)"));
        v.push_back(int_key<D>("replicates", [](D& d) -> int& { return d.replicates; }, 1, 1000,
                               "independent randomisations (sobol, saltelli, lhs), for confidence intervals"));
        v.push_back(int_key<D>("levels", [](D& d) -> int& { return d.levels; }, 2, 1000, "morris: grid levels p (even)"));
        v.push_back(int_key<D>("trajectories", [](D& d) -> int& { return d.trajectories; }, 2, 1'000'000,
                               "morris: trajectories r (r(d+1) runs)"));
        Key<D> points;
        points.name = "points";
        points.type = "integer or array of integers";
        points.allowed = "one or two entries, each 2 <= points <= 10^6";
        points.doc = "grid: points per swept input (bounded inputs: evenly from lower to upper; others: quantiles)";
        points.default_text = "10 for each of the first two uncertain inputs (or of inputs)";
        points.read = [](D& d, const toml::node& n, const std::string& path, const Scene&) {
            d.points = read_int_list(n, path, 2, 1'000'000, 2, "2 <= points <= 10^6 (one or two entries)");
        };
        points.write = [](const D& d, toml::table& out) {
            if (!d.points.empty()) out.insert_or_assign("points", int_array(d.points));
        };
        v.push_back(std::move(points));
        Key<D> inputs;
        inputs.name = "inputs";
        inputs.type = "array of strings";
        inputs.allowed = "one or two distinct uncertain inputs, as many as points entries";
        inputs.doc = "grid: the inputs swept (the first varies slowest); the other uncertain inputs stay at their medians";
        inputs.default_text = "the first uncertain inputs, one per points entry";
        inputs.read = [](D& d, const toml::node& n, const std::string& path, const Scene& s) {
            d.inputs = read_names(n, path, s.input_names(), 1, 2);
        };
        inputs.write = [](const D& d, toml::table& out) {
            if (!d.inputs.empty()) out.insert_or_assign("inputs", string_array(d.inputs));
        };
        v.push_back(std::move(inputs));
        v.push_back(choice_key<D, DesignKind>("base", [](D& d) -> DesignKind& { return d.base; },
                                              {{"sobol", DesignKind::Sobol}, {"mc", DesignKind::MC}},
                                              "saltelli: the 2d-dimensional base sample, scrambled Sobol (2d <= 40) or Monte Carlo"));
        return v;
    }();
    return keys;
}

std::vector<std::string> target_output_names(ModelKind kind) {
    auto names = output_names(kind);
    if (kind == ModelKind::Bush)
        for (int c = 0; c < solver::kOrbitClassCount; ++c)
            names.push_back(std::string("orbit:") + solver::to_string(static_cast<solver::OrbitClass>(c)));
    return names;
}

const std::vector<Key<uq::TargetSpec>>& target_keys() {
    using T = uq::TargetSpec;
    static const std::vector<Key<T>> keys = [] {
        Key<T> output;
        output.name = "output";
        output.type = "string";
        output.allowed = "a scalar output (p_max, ...; y for test models) or orbit:CLASS";
        output.doc = "the output whose confidence interval decides when to stop";
        output.default_text = "\"p_max\" (\"y\" for test models)";
        output.read = [](T& t, const toml::node& n, const std::string& path, const Scene& s) {
            t.output = read_name(n, path, target_output_names(s.problem.params.kind));
        };
        output.write = [](const T& t, toml::table& out) { out.insert_or_assign("output", t.output); };
        Key<T> budget = int_key<T>("budget", [](T& t) -> long& { return t.budget; }, 0, 1'000'000'000'000LL,
                                   "most base samples the run may grow to (0: 16 x design.samples)");
        budget.default_text = "16 x design.samples";
        return std::vector<Key<T>>{
            output,
            real_key<T>("ci_halfwidth", [](T& t) -> double& { return t.ci_halfwidth; }, ge(0.0),
                        "stop when the half-width of the output mean's CI is below this (0: not used)"),
            real_key<T>("st_width", [](T& t) -> double& { return t.st_width; }, ge(0.0),
                        "or: stop when every total-index CI is narrower than this (saltelli; 0: not used)"),
            budget,
        };
    }();
    return keys;
}

const std::vector<Key<uq::SensitivitySpec>>& sensitivity_keys() {
    using S = uq::SensitivitySpec;
    static const std::vector<Key<S>> keys = [] {
        Key<S> outputs;
        outputs.name = "outputs";
        outputs.type = "array of strings";
        outputs.allowed = "scalar outputs (p_max, ...; y for test models), orbit:CLASS, or \"SCALAR > LIMIT\" (the "
                          "indicator of an exceedance; LIMIT a number or, with [physical], \"12 K\", \"6 MPa\", ...)";
        outputs.doc = "outputs to compute sensitivities for (empty: every scalar output)";
        outputs.read = [](S& o, const toml::node& n, const std::string& path, const Scene& s) {
            // "theta_max > 12 K" entries are parsed (and normalised) here, the others are names.
            const auto names = target_output_names(s.problem.params.kind);
            const toml::array* a = n.as_array();
            o.outputs.clear();
            for (std::size_t i = 0; i < (a ? a->size() : 1); ++i) {
                const toml::node& x = a ? *a->get(i) : n;
                const std::string p = a ? fmt::format("{}[{}]", path, i) : path;
                const auto* str = x.as_string();
                std::optional<ExceedOutput> e = str ? parse_exceed_output(s, str->get(), p) : std::nullopt;
                std::string name = e ? e->name() : read_name(x, p, names);
                if (std::find(o.outputs.begin(), o.outputs.end(), name) != o.outputs.end())
                    throw ConfigError(p, value_text(x), "distinct outputs", "listed twice");
                o.outputs.push_back(std::move(name));
            }
        };
        outputs.write = [](const S& o, toml::table& out) { out.insert_or_assign("outputs", string_array(o.outputs)); };
        return std::vector<Key<S>>{
            int_key<S>("bootstrap", [](S& o) -> int& { return o.bootstrap; }, 0, 1'000'000,
                       "bootstrap resamples for the confidence intervals of the indices (0: none)"),
            real_key<S>("level", [](S& o) -> double& { return o.level; }, open(0.0, 1.0),
                        "confidence level of every interval"),
            outputs,
        };
    }();
    return keys;
}

const std::vector<Key<uq::RegimeSpec>>& regime_keys() {
    using R = uq::RegimeSpec;
    static const std::vector<Key<R>> keys = [] {
        Key<R> inputs;
        inputs.name = "inputs";
        inputs.type = "array of strings";
        inputs.allowed = "two distinct uncertain inputs";
        inputs.doc = "the two inputs spanning the regime map (most likely orbit class per bin)";
        inputs.default_text = "the first two uncertain inputs";
        inputs.read = [](R& r, const toml::node& n, const std::string& path, const Scene& s) {
            r.inputs = read_names(n, path, s.input_names(), 2, 2);
        };
        inputs.write = [](const R& r, toml::table& out) { out.insert_or_assign("inputs", string_array(r.inputs)); };
        Key<R> bins;
        bins.name = "bins";
        bins.type = "integer or array of integers";
        bins.allowed = "1 <= bins <= 10000, one value for both inputs or one per input";
        bins.doc = "bins per input of the regime map";
        bins.default_text = "[20, 20]";
        bins.read = [](R& r, const toml::node& n, const std::string& path, const Scene&) {
            r.bins = read_int_list(n, path, 1, 10000, 2, "1 <= bins <= 10000 (one or two entries)");
        };
        bins.write = [](const R& r, toml::table& out) { out.insert_or_assign("bins", int_array(r.bins)); };
        return std::vector<Key<R>>{inputs, bins};
    }();
    return keys;
}

}  // namespace tribomc::io::detail
