// `tribomc solve SCENE [--set KEY=VALUE]... [--times T1,T2,...] [--json] [--out FILE.h5]`: one
// trajectory at the scene's nominal parameters; `tribomc solve FILE.h5 --sample I [--json]`
// replays sample I of an ensemble file with its full event log (DESIGN.md "Command line");
// `--sample argmax:OUTPUT` / `argmin:OUTPUT` the extreme one, `--events all` the whole text log.
#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "tribomc/cli/command.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_extremes.hpp"
#include "tribomc/io/h5_read.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/test_models.hpp"
#include "tribomc/solver/solve.hpp"

namespace {

using namespace tribomc;

constexpr long long kNoSample = std::numeric_limits<long long>::min();

struct SolveArgs {
    std::string input;
    std::vector<std::string> sets;
    std::string times;
    bool json = false;
    std::string out;
    std::string sample_text;       // --sample I (or argmax:OUTPUT, argmin:OUTPUT) as given
    long long sample = kNoSample;  // parsed: kNoSample when not given; any given value is checked
    std::string extreme;           // "argmax:OUTPUT" / "argmin:OUTPUT": resolved against the file
    std::string events = "20";     // --events N (the first and last N of the text log) or all
    int repeat = 1;                // --repeat N: solve N times in this process (timing)
};

// --repeat: the median wall time of solves 2..N, which meet a warm process (the heat kernel and its
// caches shared as in an ensemble); NaN for N = 1.
double g_warm_wall = std::numeric_limits<double>::quiet_NaN();

// --out: checked before the trajectory is solved (a long horizon must not be lost to a typo).
void check_out_path(const std::string& out) {
    namespace fs = std::filesystem;
    if (out.empty()) return;
    std::error_code ec;
    if (fs::is_directory(out, ec)) throw ConfigError("--out", out, "a writable file path", "a directory");
    const fs::path parent = fs::path(out).parent_path().empty() ? fs::path(".") : fs::path(out).parent_path();
    const fs::file_status st = fs::status(parent, ec);
    if (!fs::exists(st)) throw ConfigError("--out", out, "a writable file path", "folder " + parent.string() + " does not exist");
    if (!fs::is_directory(st)) throw ConfigError("--out", out, "a writable file path", parent.string() + " is not a folder");
}

// --sample I: an integer that fits (a value CLI11 would saturate, like 99999999999999999999, is
// named as given); read_stored_sample checks 0 <= I < N against the file.
long long parse_sample(const std::string& t) {
    if (t.empty()) return kNoSample;
    if (t.rfind("argmax:", 0) == 0 || t.rfind("argmin:", 0) == 0) return 0;  // resolved in run_solve
    const std::string allowed =
        "an index 0 <= I < N (N the result file's number of samples), or argmax:OUTPUT / argmin:OUTPUT";
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0') throw ConfigError("--sample", t, allowed, "not an integer");
    if (errno == ERANGE || v == kNoSample) throw ConfigError("--sample", t, allowed, "out of range");
    return v;  // negative too: read_stored_sample names the file's range
}

std::vector<double> parse_times(const std::string& s) {
    std::vector<double> t;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) continue;
        char* end = nullptr;
        const double x = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end != '\0' || !std::isfinite(x) || x < 0.0)
            throw ConfigError("--times", item, "comma-separated finite times >= 0, e.g. --times 1,5,10");
        t.push_back(x);
    }
    if (t.empty()) throw ConfigError("--times", s, "at least one time, e.g. --times 1,5,10");
    return t;
}

// The motion type per timeline window (docs/classes.md §5), as class names.
std::vector<std::string> timeline_names(const solver::Orbit& o) {
    std::vector<std::string> n;
    for (solver::OrbitClass c : o.timeline) n.emplace_back(solver::to_string(c));
    return n;
}

std::vector<double> scaled(std::vector<double> v, double factor) {
    for (double& x : v) x *= factor;
    return v;
}

// `phys`: the trajectory's physical values (a scene with [physical]: its nominal ones, or a
// replayed sample's own), else nullptr. Adds `physical`, `scales`, `units` as `check --json` has
// them (null without [physical]) and `scalars_physical` ({name: {value, unit}}: each scalar times
// its scale, model::result_unit, at these values' scales).
void write_result_json(io::JsonWriter& w, const solver::Problem& pr, const solver::SampleResult& r,
                       const model::Physical* phys) {
    w.begin_object();
    w.key("params");
    io::write_params_json(w, pr.params);
    w.key("effects");
    io::write_effects_json(w, pr.effects);
    io::write_physical_json(w, phys);
    w.field("status", r.ok() ? "ok" : "failed");
    w.field("reason", r.reason);
    const std::optional<model::Scales> sc = phys ? std::optional(model::scales(*phys)) : std::nullopt;
    w.key("events").begin_array();
    for (const auto& e : r.events) {
        w.begin_object().field("tau", e.tau).field("kind", solver::to_string(e.kind));
        if (sc) w.field("t", sc->time_s(e.tau));  // [s], physical scenes (issue 15)
        if (e.stop != 0) w.field("stop", e.stop);
        if (std::isfinite(e.v_before)) w.field("v_before", e.v_before);
        if (std::isfinite(e.v_after)) w.field("v_after", e.v_after);
        w.end_object();
    }
    w.end_array();
    w.key("orbit").begin_object();
    w.field("class", solver::to_string(r.orbit.cls)).field("settled", r.orbit.settled);
    if (std::isfinite(r.orbit.period)) w.field("period", r.orbit.period);
    if (std::isfinite(r.orbit.cycle_drift)) w.field("cycle_drift", r.orbit.cycle_drift);
    w.field("pattern", r.orbit.pattern).field("timeline", timeline_names(r.orbit));
    w.end_object();
    w.key("series").begin_object();
    w.field("tau", r.series.tau);
    for (const char* n : {"phi", "v", "p", "theta", "wear"}) {
        const auto* s = r.series.get(n);
        if (s && !s->empty()) w.field(n, *s);
    }
    w.end_object();
    w.key("scalars").begin_object();
    for (int i = 0; i < solver::kScalarCount; ++i)
        w.field(solver::scalar_names()[static_cast<std::size_t>(i)], solver::get_scalar(r.scalars, i));
    w.end_object();
    if (sc) {
        w.key("series_physical").begin_object();  // the series in SI: t [s], p [Pa], theta [K], ...
        w.field("t", scaled(r.series.tau, sc->t_star));
        std::vector<std::pair<std::string, std::string>> units = {{"t", "s"}};
        for (const char* n : {"phi", "v", "p", "theta", "wear"}) {
            const auto* s = r.series.get(n);
            if (!s || s->empty()) continue;
            const model::UnitScale u = model::result_unit(n, *sc);
            w.field(n, scaled(*s, u.factor));
            units.emplace_back(n, u.unit);
        }
        w.key("units").begin_object();
        for (const auto& [n, u] : units) w.field(n, u);
        w.end_object().end_object();
        w.key("scalars_physical").begin_object();
        for (int i = 0; i < solver::kScalarCount; ++i) {
            const std::string name = solver::scalar_names()[static_cast<std::size_t>(i)];
            const model::UnitScale u = model::result_unit(name, *sc);
            if (!u.known) continue;
            w.key(name).begin_object().field("value", solver::get_scalar(r.scalars, i) * u.factor).field("unit", u.unit);
            w.end_object();
        }
        w.end_object();
    }
    w.key("work").begin_object();
    w.field("steps", r.work.steps).field("rejected_steps", r.work.rejected_steps).field("events", r.work.events);
    w.field("rhs_evals", r.work.rhs_evals).field("modes", r.work.modes).field("wall_seconds", r.work.wall_seconds);
    if (!std::isnan(g_warm_wall)) w.field("wall_seconds_warm", g_warm_wall);
    w.end_object();
    w.end_object();
}

// --events: "all", or N >= 0 (the text log shows the first and last N events of a longer log).
std::size_t parse_events(const std::string& t) {
    if (t == "all") return std::numeric_limits<std::size_t>::max() / 2;
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0' || errno == ERANGE || v < 0)
        throw ConfigError("--events", t, "all, or a count N >= 0 (the first and last N events are printed)");
    return static_cast<std::size_t>(v);
}

// The human-readable trajectory. `phys` (a scene with [physical]): times also in s, event
// velocities in rad/s and the scalars with their SI values and units (issue 15).
void print_human(const solver::Problem& pr, const solver::SampleResult& r, const std::string& origin, std::size_t show,
                 const model::Physical* phys) {
    const auto& m = pr.params;
    const std::optional<model::Scales> sc = phys ? std::optional(model::scales(*phys)) : std::nullopt;
    std::printf("# %s: one trajectory over tau in [0, %g]", origin.c_str(), pr.solver.horizon);
    if (sc) std::printf(", t in [0, %.6g] s (t_star = %.6g s)", sc->time_s(pr.solver.horizon), sc->t_star);
    std::printf("\nparams: eps=%g omega1=%g omega0_sq=%g eta0=%g k=%g gamma1=%g kw=%g Bi=%g omega_t=%g x0=%g v0=%g h_U=%s\n",
                m.eps, m.omega1, m.omega0_sq, m.eta0, m.k, m.gamma1, m.kw, m.Bi, m.omega_t, m.x0, m.v0,
                m.h_U.describe().c_str());
    std::printf("effects: %s\n", pr.effects.describe().c_str());
    std::printf("status: %s%s%s\n", r.ok() ? "ok" : "failed", r.reason.empty() ? "" : " — ", r.reason.c_str());
    std::printf("orbit: %s, %s", solver::to_string(r.orbit.cls), r.orbit.settled ? "settled" : "not settled");
    if (std::isfinite(r.orbit.period)) std::printf(", period %.10g", r.orbit.period);
    if (sc && std::isfinite(r.orbit.period)) std::printf(" (%.6g s)", sc->time_s(r.orbit.period));
    if (std::isfinite(r.orbit.cycle_drift)) std::printf(", cycle drift %.3g per cycle", r.orbit.cycle_drift);
    std::printf(", pattern \"%s\"\n", r.orbit.pattern.c_str());
    std::string tl;
    for (const auto& n : timeline_names(r.orbit)) tl += (tl.empty() ? "" : " ") + n;
    std::printf("timeline (%zu windows of %g): %s\n", r.orbit.timeline.size(),
                r.orbit.timeline.empty() ? 0.0 : pr.solver.horizon / static_cast<double>(r.orbit.timeline.size()), tl.c_str());
    const bool cut = r.events.size() > 2 * show;
    const std::string how = cut ? ", the first and last " + std::to_string(show) + "; --events all prints every one" : "";
    const double vf = sc ? sc->angular_velocity_rad_s(1.0) : 1.0;
    if (sc)
        std::printf("events (%zu%s):\n  %-22s %-14s %-16s %4s %20s %20s\n", r.events.size(), how.c_str(), "tau", "t [s]",
                    "kind", "stop", "v_before [rad/s]", "v_after [rad/s]");
    else
        std::printf("events (%zu%s):\n  %-22s %-16s %4s %20s %20s\n", r.events.size(), how.c_str(), "tau", "kind", "stop",
                    "v_before", "v_after");
    for (std::size_t i = 0; i < r.events.size(); ++i) {
        if (i == show && cut) {
            std::printf("  ... %zu more (--events all prints them, --json too) ...\n", r.events.size() - 2 * show);
            i = r.events.size() - show;
        }
        const auto& e = r.events[i];
        if (sc)
            std::printf("  %-22.15g %-14.8g %-16s %4d %20.12g %20.12g\n", e.tau, sc->time_s(e.tau), solver::to_string(e.kind),
                        e.stop, e.v_before * vf, e.v_after * vf);
        else
            std::printf("  %-22.15g %-16s %4d %20.12g %20.12g\n", e.tau, solver::to_string(e.kind), e.stop, e.v_before,
                        e.v_after);
    }
    std::printf("scalars:\n");
    if (sc) std::printf("  %-15s %-18s %-14s %s\n", "", "dimensionless", "SI", "unit");
    for (int i = 0; i < solver::kScalarCount; ++i) {
        const std::string name = solver::scalar_names()[static_cast<std::size_t>(i)];
        const double x = solver::get_scalar(r.scalars, i);
        if (!sc) {
            std::printf("  %-15s %.12g\n", name.c_str(), x);
            continue;
        }
        const model::UnitScale u = model::result_unit(name, *sc);
        std::printf("  %-15s %-18.12g %-14.6g %s\n", name.c_str(), x, x * u.factor, u.unit.c_str());
    }
    std::printf("work: steps %ld, rejected %ld, events %ld, evaluations %ld, modes %d, wall %.3g s\n", r.work.steps,
                r.work.rejected_steps, r.work.events, r.work.rhs_evals, r.work.modes, r.work.wall_seconds);
    if (!std::isnan(g_warm_wall)) std::printf("work: warm solve (median of the repeats after the first) %.3g s\n", g_warm_wall);
}

// A single trajectory as HDF5: /series/<name>, /events/<field>, scalars and the scene as attributes.
void write_h5(const std::string& path, const io::Scene& sc, const solver::SampleResult& r) {
    namespace fs = std::filesystem;
    const std::string tmp = path + ".partial";
    const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) throw ConfigError("--out", path, "a writable file path", io::error_stack_cause());
    auto vec = [&](hid_t g, const char* name, const std::vector<double>& v) {
        const hsize_t n = v.size();
        const hid_t sp = H5Screate_simple(1, &n, nullptr);
        const hid_t d = H5Dcreate2(g, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (n) H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        H5Dclose(d);
        H5Sclose(sp);
    };
    auto attr_d = [&](hid_t o, const char* name, double x) {
        const hid_t sp = H5Screate(H5S_SCALAR);
        const hid_t a = H5Acreate2(o, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_DOUBLE, &x);
        H5Aclose(a);
        H5Sclose(sp);
    };
    auto attr_s = [&](hid_t o, const char* name, const std::string& s) {
        const hid_t t = H5Tcopy(H5T_C_S1);
        H5Tset_size(t, s.size() + 1);
        const hid_t sp = H5Screate(H5S_SCALAR);
        const hid_t a = H5Acreate2(o, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, t, s.c_str());
        H5Aclose(a);
        H5Sclose(sp);
        H5Tclose(t);
    };
    attr_s(f, "scene", sc.text);
    attr_s(f, "status", r.ok() ? "ok" : "failed");
    attr_s(f, "reason", r.reason);
    attr_s(f, "orbit", solver::to_string(r.orbit.cls));
    attr_s(f, "pattern", r.orbit.pattern);
    attr_d(f, "settled", r.orbit.settled ? 1.0 : 0.0);
    attr_d(f, "cycle_drift", r.orbit.cycle_drift);
    const hid_t gs = H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    vec(gs, "tau", r.series.tau);
    for (const char* n : {"phi", "v", "p", "theta", "wear"}) {
        const auto* s = r.series.get(n);
        if (s && !s->empty()) vec(gs, n, *s);
    }
    H5Gclose(gs);
    const hid_t ge = H5Gcreate2(f, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<double> tau, stop, vb, va, kind;
    for (const auto& e : r.events) {
        tau.push_back(e.tau);
        kind.push_back(static_cast<double>(static_cast<int>(e.kind)));
        stop.push_back(e.stop);
        vb.push_back(e.v_before);
        va.push_back(e.v_after);
    }
    vec(ge, "tau", tau);
    vec(ge, "kind", kind);
    attr_s(ge, "kind_names", "impact,stick_begin,stick_end,rest_begin,rest_end,contact_lost,contact_regained,runaway");
    vec(ge, "stop", stop);
    vec(ge, "v_before", vb);
    vec(ge, "v_after", va);
    H5Gclose(ge);
    const hid_t gc = H5Gcreate2(f, "scalars", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int i = 0; i < solver::kScalarCount; ++i)
        attr_d(gc, solver::scalar_names()[static_cast<std::size_t>(i)], solver::get_scalar(r.scalars, i));
    H5Gclose(gc);
    if (H5Fclose(f) < 0) throw ConfigError("--out", path, "a writable file path", "could not finish the file");
    std::error_code ec;
    fs::rename(tmp, path, ec);  // complete files only: a crash leaves FILE.partial, never a short FILE
    if (ec) throw ConfigError("--out", path, "a writable file path", ec.message());
}

// Replay of a test-model sample (Ishigami, g-function): the stored inputs in the model's order.
void replay_test_model(const SolveArgs& a, const model::Params& p, const io::StoredSample& st) {
    std::vector<double> xs;
    for (const auto& name : model::test_model_inputs(p)) {
        std::size_t k = 0;
        while (k < st.names.size() && st.names[k] != name) ++k;
        if (k == st.names.size()) throw ConfigError("--sample", std::to_string(st.index), "a file with input " + name);
        xs.push_back(st.inputs[k]);
    }
    const double y = model::test_model_output(p, xs);
    const bool ok = std::isfinite(y);
    if (a.json) {
        io::JsonWriter w;
        w.begin_object().field("status", ok ? "ok" : "failed").field("reason", ok ? "" : "non_finite_output");
        w.key("inputs").begin_object();
        for (std::size_t k = 0; k < st.names.size(); ++k) w.field(st.names[k], st.inputs[k]);
        w.end_object().key("scalars").begin_object().field("y", y).end_object().end_object();
        std::printf("%s\n", w.str().c_str());
    } else {
        std::printf("# %s sample %lld (test model)\n", a.input.c_str(), static_cast<long long>(st.index));
        for (std::size_t k = 0; k < st.names.size(); ++k) std::printf("  %s = %.17g\n", st.names[k].c_str(), st.inputs[k]);
        std::printf("scalars:\n  y %.17g\n", y);
    }
    std::fflush(stdout);
    cli::set_exit_code(ok ? cli::kOk : cli::kSamplesFailed);
}

void run_solve(const SolveArgs& a) {
    io::Scene sc;
    solver::Problem pr;
    std::string origin = a.input;
    const bool replay = a.sample != kNoSample;
    check_out_path(a.out);
    std::optional<model::Physical> phys;  // [physical]: the values this trajectory ran at (issue 7)
    if (replay) {
        io::require_hdf5_file(a.input, "an HDF5 result file of `tribomc run` (with --sample)");
        long long index = a.sample;
        std::string picked;  // "argmax:p_max = 1.87" for an extreme sample
        if (!a.extreme.empty()) {
            const bool largest = a.extreme.rfind("argmax:", 0) == 0;
            const std::string output = a.extreme.substr(7);
            const io::Extremes e = io::extreme_rows(a.input, output, 1, largest, "--sample", a.extreme);
            if (e.rows.empty())
                throw ConfigError("--sample", a.extreme, "argmax:/argmin: of an output with at least one ok sample",
                                  "no ok sample has a value of " + output);
            index = e.rows.front().index;
            picked = fmt::format(" ({} = {})", a.extreme, e.rows.front().value);
        }
        const auto st = io::read_stored_sample(a.input, index);
        sc = io::parse_scene(st.scene, a.input + ":scene", a.sets);
        pr = sc.problem;
        if (pr.params.kind != model::ModelKind::Bush) {  // a test model: y from its inputs, as the run does
            replay_test_model(a, pr.params, st);
            return;
        }
        // Physical inputs (issue 7) are mapped through eq. 15 exactly as the run mapped them.
        const std::string why = io::sample_params(sc, st.names, st.inputs.data(), pr.params);
        if (!why.empty())
            throw ConfigError("--sample", std::to_string(index), "a sample whose inputs map to a valid model", why);
        phys = io::sample_physical(sc, st.names, st.inputs.data());
        origin = a.input + " sample " + std::to_string(index) + picked;
    } else {
        if (io::is_result_file(a.input))
            throw ConfigError("--sample", "(missing)", "an index 0 <= I < N: replaying a result file needs --sample I");
        sc = io::load_scene(a.input, a.sets);
        pr = sc.problem;
        if (pr.params.kind != model::ModelKind::Bush)  // was: the bush at default parameters, silently
            throw ConfigError("model.kind", pr.params.kind == model::ModelKind::Ishigami ? "\"ishigami\"" : "\"gfunction\"",
                              "\"bush\", or a result file with --sample I to replay a test-model sample",
                              "a test model has no trajectory to solve");
        phys = sc.physical;
    }
    pr.effects.events = true;  // one trajectory: always the full event log
    if (!a.times.empty()) {
        pr.outputs.times = parse_times(a.times);
        for (double t : pr.outputs.times)
            if (t > pr.solver.horizon) {
                char txt[32];
                std::snprintf(txt, sizeof txt, "%g", t);
                throw ConfigError("--times", txt,
                                  "times within the horizon 0 <= t <= solver.horizon = " + format_number(pr.solver.horizon));
            }
        pr.outputs.grid_points = 0;
        pr.outputs.series = {"phi", "v", "p", "theta", "wear"};  // --times: every series (DESIGN.md)
    }
    if (!pr.outputs.grid().empty() && pr.outputs.series.empty()) pr.outputs.series = {"phi", "v", "p", "theta", "wear"};
    const auto r = solver::solve(pr);
    if (a.repeat > 1) {
        std::vector<double> walls;
        for (int i = 1; i < a.repeat; ++i) {
            const auto ri = solver::solve(pr);
            // every repeat must give the first one's trajectory bit for bit (the shared caches hold
            // pure functions of their keys)
            auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
                return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
            };
            if (!(same(ri.series.tau, r.series.tau) && same(ri.series.p, r.series.p) && same(ri.series.theta, r.series.theta) &&
                  same(ri.series.v, r.series.v) && ri.events.size() == r.events.size() &&
                  std::memcmp(&ri.scalars.p_max, &r.scalars.p_max, sizeof(double)) == 0))
                throw std::runtime_error("solve --repeat: repeat " + std::to_string(i + 1) + " differs from the first solve");
            walls.push_back(ri.work.wall_seconds);
        }
        std::sort(walls.begin(), walls.end());
        g_warm_wall = walls[walls.size() / 2];
    }
    if (a.json) {
        io::JsonWriter w;
        write_result_json(w, pr, r, phys ? &*phys : nullptr);
        std::printf("%s\n", w.str().c_str());
    } else {
        print_human(pr, r, origin, parse_events(a.events), phys ? &*phys : nullptr);
    }
    if (!a.out.empty()) write_h5(a.out, sc, r);
    std::fflush(stdout);
    cli::set_exit_code(r.ok() ? cli::kOk : cli::kSamplesFailed);
}

const cli::Registrar reg(20, [](CLI::App& app) {
    static SolveArgs args;
    CLI::App* cmd = app.add_subcommand(
        "solve", "Solve one trajectory at a scene's nominal parameters, or replay sample I of a result file");
    cmd->add_option("INPUT", args.input, "scene file (TOML), or a result file FILE.h5 with --sample I")->required();
    cmd->add_option("--set", args.sets, "override a scene key: KEY=VALUE with a dotted KEY (model.k=0.95); repeatable");
    cmd->add_option("--times", args.times, "output times T1,T2,... for the series (default: the scene's [outputs])");
    cmd->add_flag("--json", args.json, "print one JSON object: params, effects, status, events, orbit, series, scalars, work");
    cmd->add_option("--out", args.out, "also write the trajectory (series, events, scalars) to FILE.h5");
    cmd->add_option("--sample", args.sample_text,
                    "replay sample I of the result file INPUT with its full event log; argmax:OUTPUT or argmin:OUTPUT "
                    "replays the ok sample with the largest or smallest OUTPUT (ties: the lower index)");
    cmd->add_option("--events", args.events,
                    "text output: all, or N to print the first and last N events (default 20); --json has every event");
    cmd->add_option("--repeat", args.repeat,
                    "solve N times in this process and report the median wall time of solves 2..N (work.wall_seconds_warm; "
                    "1 <= N <= 100000)");
    cmd->callback([] {
        args.sample = parse_sample(args.sample_text);
        if (args.sample != kNoSample && args.sample_text.rfind("arg", 0) == 0) args.extreme = args.sample_text;
        parse_events(args.events);  // a bad --events is bad input before any work
        if (args.repeat < 1 || args.repeat > 100000)
            throw ConfigError("--repeat", std::to_string(args.repeat), "1 <= N <= 100000");
        run_solve(args);
    });
});

}  // namespace
