// Scenes in physical units (issue 7): reading [physical], the [model]/[physical] exclusivity,
// per-sample mapping of uncertain physical inputs, and the views with units. The formulas are
// in model/physical.cpp; this file only wires them into scenes.
#include "tribomc/io/physical_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "physical_detail.hpp"
#include "scene_keys.hpp"
#include "toml_util.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/plausibility.hpp"
#include "tribomc/uq/distributions.hpp"

namespace tribomc::io {

namespace {

bool given(double x) { return !std::isnan(x); }

bool contains(const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}

const detail::Key<model::Params>& model_h_U_key() {
    for (const auto& k : detail::model_keys())
        if (k.name == "h_U") return k;
    throw std::logic_error("model key h_U missing");
}

// h_U as a toml node, written by the [model] key's writer (same syntax; times in s here).
toml::table h_U_table(const model::LoadHistory& h) {
    model::Params tmp;
    tmp.h_U = h;
    toml::table t;
    model_h_U_key().write(tmp, t);
    return t;
}

// The uncertain physical inputs' 0.1 % and 99.9 % quantiles (an unbounded lognormal K_w is
// plausible when its bulk is) and physical.unchecked, for the plausibility checks.
model::PlausibilityInputs plausibility_inputs(const Scene& s) {
    model::PlausibilityInputs in;
    in.unchecked = s.physical_unchecked;
    for (const auto& d : s.uncertain)
        if (model::is_physical_name(d.name)) {
            const uq::Distribution dist(d);
            in.quantiles[d.name] = {dist.quantile(0.001), dist.quantile(0.999)};
        }
    return in;
}

struct ScaleEntry {
    const char* name;
    double model::Scales::*member;
    const char* unit;
    const char* doc;
};
const ScaleEntry kScales[] = {
    {"t_star", &model::Scales::t_star, "s", "time = tau*t_star"},
    {"P_star", &model::Scales::P_star, "Pa", "pressure = p*P_star"},
    {"T_star", &model::Scales::T_star, "K", "temperature rise = theta*T_star"},
    {"U0", &model::Scales::U0, "m", "wear = u^w*U0"},
    {"V_star", &model::Scales::V_star, "m/s", "sliding speed = (omega1 - v)*V_star"},
    {"t_T", &model::Scales::t_T, "s", "thermal time scale R1^2/a1"},
    {"V0", &model::Scales::V0, "m/s", "shaft surface speed Omega*R1"},
    {"f0", &model::Scales::f0, "1", "kinetic friction at the shaft speed, F0 - kappa*V0"},
    {"alpha0", &model::Scales::alpha0, "1", "f0/F0"},
    {"mu0", &model::Scales::mu0, "1", "(1 - alpha0)/alpha0"},
    {"gamma", &model::Scales::gamma, "1", "gamma of eq. 15 (omega1 = 1/(gamma*sqrt(alpha0)))"},
    {"Delta_phi", &model::Scales::Delta_phi, "rad", "angle = phi*Delta_phi"},
    {"E_star", &model::Scales::E_star, "J/m", "energy per unit length B2*(Delta_phi/t_star)^2"},
};

std::string sig(double x) { return std::isnan(x) ? "n/a" : fmt::format("{:.6g}", x); }

}  // namespace

// ---- parser hooks --------------------------------------------------------------------------------

namespace detail {

std::vector<std::string> physical_input_names() { return model::physical_names(); }

void read_physical(Scene& s, const toml::table& root) {
    const toml::node* n = root.get("physical");
    if (!n) return;
    const toml::table& t = read_table(*n, "physical", "a table [physical] of dimensional inputs (SI units)");
    std::vector<std::string> known = model::physical_names();
    known.push_back("h_U");
    known.push_back("unchecked");
    check_known(t, "physical", known);
    if (s.problem.params.kind != model::ModelKind::Bush)
        throw ConfigError("physical", "[physical]", "model.kind = \"bush\"", "the test models have no physical units");
    model::Physical p;
    for (const auto& k : model::physical_keys())
        if (const toml::node* v = t.get(k.name))
            model::set_physical(p, k.name,
                                read_real(*v, "physical." + k.name, any_finite(), k.range.allowed + " [" + k.unit + "]"));
    if (const toml::node* v = t.get("h_U")) {
        model::Params tmp;
        model_h_U_key().read(tmp, *v, "physical.h_U", s);
        p.h_U = tmp.h_U;
    }
    if (const toml::node* v = t.get("unchecked")) {
        std::vector<std::string> ranged;  // the keys with a plausible range (model/plausibility.hpp)
        for (const auto& r : model::plausible_ranges()) ranged.push_back(r.key);
        s.physical_unchecked = read_names(*v, "physical.unchecked", ranged, 0, ranged.size());
    }
    s.physical = std::move(p);
}

void finish_physical(Scene& s, const toml::table& root) {
    if (!s.physical) {
        for (const auto& d : s.uncertain)
            if (model::is_physical_name(d.name))
                throw ConfigError("uncertain." + d.name, "[uncertain." + d.name + "]",
                                  "a [physical] table with the mechanical keys (docs/scenes.md)",
                                  "a physical input needs the scene in physical units");
        return;
    }
    model::Physical& ph = *s.physical;
    // A key given only as uncertain: its median is the nominal value (`solve`, `check`).
    for (const auto& d : s.uncertain)
        if (model::is_physical_name(d.name) && !given(model::get_physical(ph, d.name)))
            model::set_physical(ph, d.name, uq::Distribution(d).median());

    // Each parameter from [model] or [physical], never both.
    const toml::table* model = root.get("model") ? root.get("model")->as_table() : nullptr;
    for (const auto& name : model::derived_params(ph)) {
        const std::string src = "physical." + model::physical_sources(name).front();
        if (const toml::node* v = model ? model->get(name) : nullptr)
            throw ConfigError("model." + name, value_text(*v),
                              fmt::format("model.{} or {}, not both (with [physical], {} follows from eq. 15)", name,
                                          src, name),
                              fmt::format("given in both [model] and [physical] ({})", src));
        if (s.is_uncertain(name))
            throw ConfigError("uncertain." + name, "[uncertain." + name + "]",
                              fmt::format("an uncertain physical input instead, e.g. [uncertain.{}]",
                                          model::physical_sources(name).front()),
                              fmt::format("model.{} is derived from [physical] ({})", name, src));
    }

    // Single keys before joint conditions, the model's own ranges before plausibility (issue 15).
    model::validate_physical_keys(ph, "physical.");
    const model::PlausibilityInputs plausible = plausibility_inputs(s);
    model::check_plausible_keys(ph, plausible);
    model::validate_physical(ph, "physical.");
    model::check_plausible_derived(ph, plausible);
    model::Params p = s.problem.params;
    model::apply_physical(ph, p);
    try {
        model::validate(p, "");
    } catch (const ConfigError& e) {
        throw ConfigError("physical", "[physical]", e.allowed(),
                          fmt::format("maps to model.{} = {}, out of range", e.key(), e.value()));
    }
    s.problem.params = p;

    // The support of the uncertain inputs: each input's own range (uq::check_support knows the
    // physical keys through model::param_range), then every corner of the box spanned by the
    // bounded inputs mapped through eq. 15 (the regime conditions are monotone in each input).
    for_each_support_corner(s, [&](const std::vector<SupportCorner>& corner) {
        model::Physical pc = ph;
        model::Params qc = s.problem.params;
        std::string text;
        for (const auto& c : corner) {
            const std::string& name = c.spec->name;
            if (model::is_physical_name(name)) model::set_physical(pc, name, c.x);
            else model::set_param(qc, name, c.x);
            text += (text.empty() ? "" : ", ") + name + " = " + format_number(c.x);
        }
        std::string failed_key, allowed, what;
        try {
            model::apply_physical(pc, qc);
            model::validate(qc, "model.");
        } catch (const ConfigError& e) {
            failed_key = e.key();
            allowed = e.allowed();
            what = e.what();
        }
        if (failed_key.empty() && what.empty()) return;
        // Blame the input the failed check names when it is uncertain, else the first one.
        std::size_t blame = 0;
        for (std::size_t i = 0; i < corner.size(); ++i)
            if ("physical." + corner[i].spec->name == failed_key || "model." + corner[i].spec->name == failed_key)
                blame = i;
        throw_support_corner(corner[blame], allowed,
                             "the support of the uncertain inputs reaches an invalid model (at " + text + ": " + what + ")");
    });
}

std::vector<std::string> derived_model_keys(const Scene& s) {
    return s.physical ? model::derived_params(*s.physical) : std::vector<std::string>{};
}

}  // namespace detail

// ---- public --------------------------------------------------------------------------------------

std::string sample_params(const Scene& s, const std::vector<std::string>& names, const double* x, model::Params& out) {
    out = s.problem.params;
    if (!s.physical) {
        for (std::size_t k = 0; k < names.size(); ++k) model::set_param(out, names[k], x[k]);
        return "";
    }
    model::Physical ph = *s.physical;
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (model::is_physical_name(names[k])) model::set_physical(ph, names[k], x[k]);
        else model::set_param(out, names[k], x[k]);
    }
    return model::try_apply_physical(ph, out);
}

std::optional<model::Physical> sample_physical(const Scene& s, const std::vector<std::string>& names, const double* x) {
    if (!s.physical) return std::nullopt;
    model::Physical ph = *s.physical;
    for (std::size_t k = 0; k < names.size(); ++k)
        if (model::is_physical_name(names[k])) model::set_physical(ph, names[k], x[k]);
    return ph;
}

std::optional<model::Scales> nominal_scales(const Scene& s) {
    if (!s.physical) return std::nullopt;
    return model::scales(*s.physical);
}

std::vector<std::string> dimensionless_input_names(const Scene& s) {
    if (!s.physical) return {};
    const auto derived = model::derived_params(*s.physical);
    std::vector<std::string> v;
    for (const auto& n : model::scalar_param_names())
        if (n != "a" && n != "b" && (contains(derived, n) || s.is_uncertain(n))) v.push_back(n);
    return v;
}

bool param_varies(const Scene& s, const std::string& name) {
    if (s.is_uncertain(name)) return true;
    if (!s.physical || !contains(model::derived_params(*s.physical), name)) return false;
    for (const auto& src : model::physical_sources(name))
        if (s.is_uncertain(src)) return true;
    return false;
}

void write_physical_json(JsonWriter& w, const Scene& s) { write_physical_json(w, s.physical ? &*s.physical : nullptr); }

void write_physical_json(JsonWriter& w, const model::Physical* p) {
    if (!p) {
        w.key("physical").null();
        w.key("scales").null();
        w.key("units").null();
        return;
    }
    const model::Physical& ph = *p;
    const model::Scales sc = model::scales(ph);
    w.key("physical").begin_object();
    for (const auto& k : model::physical_keys()) {
        const double x = ph.*(k.member);
        if (given(x)) w.field(k.name, x);
    }
    if (ph.h_U) {
        w.key("h_U");
        const toml::table t = h_U_table(*ph.h_U);
        const toml::node& h = *t.get("h_U");
        if (h.is_table()) {
            w.begin_object();
            if (ph.h_U->kind == model::LoadHistory::Kind::Ramp) w.field("ramp", ph.h_U->ramp);
            else w.field("times", ph.h_U->times).field("values", ph.h_U->values);
            w.end_object();
        } else {
            w.value(h.value_or(1.0));
        }
    }
    w.end_object();
    w.key("scales").begin_object();
    for (const auto& e : kScales) w.field(e.name, sc.*(e.member));
    w.end_object();
    w.key("units").begin_object();
    for (const auto& k : model::physical_keys())
        if (given(ph.*(k.member))) w.field(k.name, k.unit);
    if (ph.h_U) w.field("h_U", "s (times)");
    for (const auto& e : kScales) w.field(e.name, e.unit);
    w.end_object();
}

std::string physical_effective_toml(const Scene& s) {
    if (!s.physical) return "";
    const model::Physical& ph = *s.physical;
    std::string out = "[physical]\n";
    for (const auto& k : model::physical_keys()) {
        const double x = ph.*(k.member);
        if (!given(x)) continue;
        const std::string line = k.name + " = " + detail::toml_float(x);
        out += fmt::format("{:<28}# {}: {}{}\n", line, k.unit, k.doc, s.is_uncertain(k.name) ? " (uncertain)" : "");
    }
    if (ph.h_U) {
        const toml::table t = h_U_table(*ph.h_U);
        out += fmt::format("{:<28}# times in s\n", "h_U = " + detail::inline_toml(*t.get("h_U")));
    }
    if (!s.physical_unchecked.empty()) {
        toml::array a;
        for (const auto& k : s.physical_unchecked) a.push_back(k);
        out += fmt::format("{:<28}# plausibility not checked (docs/scenes.md)\n", "unchecked = " + detail::inline_toml(a));
    }
    const model::Params& q = s.problem.params;
    out += "# eq. 15 gives (in place of these [model] keys):\n#  ";
    std::size_t col = 3;
    const auto derived = model::derived_params(ph);
    for (std::size_t i = 0; i < derived.size(); ++i) {
        const std::string& n = derived[i];
        std::string item = n == "h_U" ? "h_U = " + q.h_U.describe() : n + " = " + sig(model::get_param(q, n));
        if (param_varies(s, n)) item += " (varies)";
        if (i + 1 < derived.size()) item += ",";
        if (col + item.size() > 96) {
            out += "\n#  ";
            col = 3;
        }
        out += " " + item;
        col += item.size() + 1;
    }
    out += "\n# scales:";
    const model::Scales sc = model::scales(ph);
    col = 9;
    for (const auto& e : kScales) {
        std::string item = fmt::format("{} = {}", e.name, sig(sc.*(e.member)));
        if (std::string(e.unit) != "1") item += std::string(" ") + e.unit;
        if (&e != &kScales[std::size(kScales) - 1]) item += ",";
        if (col + item.size() > 96) {
            out += "\n#  ";
            col = 3;
        }
        out += " " + item;
        col += item.size() + 1;
    }
    out += fmt::format("\n# results in units: time = tau*t_star, pressure = p*P_star, temperature rise = theta*T_star, "
                       "wear = u^w*U0 (solver.horizon = {} is {} s)\n",
                       format_number(s.problem.solver.horizon), sig(sc.time_s(s.problem.solver.horizon)));
    return out;
}

std::vector<PhysicalKeyDoc> physical_key_docs() {
    std::vector<PhysicalKeyDoc> v;
    for (const auto& k : model::physical_keys()) {
        std::string def = k.group == "mechanics" ? "required"
                          : k.group == "heat"    ? "none (all five heat keys or none; then model.gamma1, Bi, omega_t)"
                          : k.group == "wear"    ? "none (then model.kw)"
                                                 : (k.name == "phi2_0" ? "none (then model.x0)" : "none (then model.v0)");
        v.push_back({k.name, "float", def, k.range.allowed + " [" + k.unit + "]", k.doc + " [" + k.unit + "]"});
    }
    v.push_back({"unchecked", "array of strings", "[]",
                 "keys of [physical] that have a plausible range (docs/scenes.md \"Plausible ranges\")",
                 "keys whose plausibility for machine elements is not checked (the model's own ranges still are)"});
    v.push_back({"h_U", "float or table", "none (then model.h_U)",
                 "as model.h_U, with the ramp and the table times in s",
                 "imposed interference (load) history h_U(t), times in seconds (mapped to tau = t/t_star)"});
    return v;
}

}  // namespace tribomc::io
