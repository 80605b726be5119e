// The accuracy–cost study (work_precision.hpp).
#include "tribomc/solver/work_precision.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

namespace tribomc::solver {

double ErrorNorm::headline() const {
    if (unmatched > 0) return std::numeric_limits<double>::infinity();
    return std::max(p, theta);
}

namespace {

double series_err(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::quiet_NaN();
    double e = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double d = std::fabs(a[i] - b[i]) / std::max(std::fabs(b[i]), 1e-3);
        if (!(d <= e)) e = d;  // NaN propagates
    }
    return e;
}

std::string fmt_g(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
}

}  // namespace

ErrorNorm compare(const SampleResult& a, const SampleResult& ref) {
    ErrorNorm e;
    e.p = series_err(a.series.p, ref.series.p);
    e.theta = series_err(a.series.theta, ref.series.theta);
    e.wear = series_err(a.series.wear, ref.series.wear);
    const std::size_t n = std::min(a.events.size(), ref.events.size());
    std::size_t i = 0;
    for (; i < n; ++i) {
        const Event &x = a.events[i], &y = ref.events[i];
        if (x.kind != y.kind || x.stop != y.stop) break;
        e.events = std::max(e.events, std::fabs(x.tau - y.tau));
    }
    e.unmatched = static_cast<long>(a.events.size() - i + ref.events.size() - i);
    return e;
}

std::string knob_of(const std::string& m) {
    if (m == "rk") return "rtol";
    if (m == "colloc") return "colloc_rtol";
    if (m == "modal-none" || m == "modal-quasistatic" || m == "modal-memory") return "modes";
    if (m == "pde") return "pde_points";
    if (m == "direct") return "direct_step";
    throw std::invalid_argument("work-precision: unknown method '" + m +
                                "' (allowed: colloc, rk, modal-none, modal-quasistatic, modal-memory, pde, direct)");
}

Problem with_setting(const Problem& base, const std::string& m, double v, double heat_rtol) {
    Problem p = base;
    auto& o = p.solver;
    (void)knob_of(m);
    if (m == "colloc") {  // the collocation step (the default) at its tolerance
        o.heat_step = HeatStep::Collocation;
        o.colloc_rtol = v;
        return p;
    }
    if (m == "rk") {  // the DOP853 step at its tolerance
        o.heat_step = HeatStep::RK;
        o.rtol = v;
        o.atol = v * 1e-2;
        return p;
    }
    // The heat knobs on the default (collocation) step at heat_rtol, where the time integration's
    // own error is below theirs (the direct method, which has no collocation step, on DOP853 at it).
    o.heat_step = HeatStep::Collocation;
    o.colloc_rtol = heat_rtol;
    o.rtol = heat_rtol;
    o.atol = heat_rtol * 1e-2;
    if (m == "pde") {
        o.heat = HeatMethod::PDE;
        o.pde_points = static_cast<int>(std::lround(v));
    } else if (m == "direct") {
        o.heat = HeatMethod::Direct;
        o.direct_step = v;
    } else {
        o.heat = HeatMethod::Modal;
        o.modes = static_cast<int>(std::lround(v));
        o.tail = m == "modal-none" ? HeatTail::None : m == "modal-quasistatic" ? HeatTail::QuasiStatic : HeatTail::Memory;
    }
    return p;
}

std::vector<Sweep> default_sweeps(bool quick) {
    if (quick)
        return {{"colloc", {1e-5, 1e-6, 1e-7}},
                {"rk", {1e-5, 1e-7, 1e-9}},
                {"modal-quasistatic", {10, 20, 40}},
                {"modal-memory", {5, 10, 20}},
                {"pde", {8, 12, 16}},
                {"direct", {0.1, 0.05, 0.025}}};
    return {{"colloc", {1e-4, 1e-5, 1e-6, 3e-7, 1e-7, 1e-8, 1e-9, 1e-10}},
            {"rk", {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12}},
            {"modal-none", {10, 20, 40, 80, 160, 320}},
            {"modal-quasistatic", {10, 20, 40, 80, 160, 320}},
            {"modal-memory", {5, 10, 20, 40, 60, 120}},
            {"pde", {8, 12, 16, 24, 32, 48, 64}},
            {"direct", {0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125}}};
}

namespace {

StudyRow measure(const Problem& pr, const SampleResult* ref, int repeats, SampleResult* keep) {
    StudyRow row;
    std::vector<double> walls, cpus;
    SampleResult last;
    auto cpu_now = [] {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    for (int i = 0; i < std::max(1, repeats); ++i) {
        const double c0 = cpu_now();
        last = solve(pr);
        cpus.push_back(cpu_now() - c0);
        walls.push_back(last.work.wall_seconds);
        if (!last.ok()) break;  // a failing setting is not timed further
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    std::sort(walls.begin(), walls.end());
    const std::size_t n = walls.size();
    row.wall_median = median(walls);
    row.cpu_median = median(cpus);
    row.wall_min = walls.front();
    row.repeats = static_cast<int>(n);
    row.work = last.work;
    row.ok = last.ok();
    row.reason = last.reason;
    if (ref) row.err = compare(last, *ref);
    if (keep) *keep = std::move(last);
    return row;
}

}  // namespace

Problem reference_setting(const Problem& base, const StudyOptions& o) {
    // On the DOP853 step at ref_rtol: an integrator independent of the default collocation step.
    Problem p = with_setting(base, o.ref_method, o.ref_value, o.ref_rtol);
    p.solver.heat_step = HeatStep::RK;
    return p;
}

Study run_study(const Problem& base_in, const StudyOptions& o) {
    Problem base = base_in;
    base.effects.series = true;
    base.outputs.series = {"p", "theta", "wear"};
    if (base.outputs.grid().empty()) {
        base.outputs.grid_start = 0.0;
        base.outputs.grid_stop = base.solver.horizon;
        base.outputs.grid_points = 401;
    }
    auto say = [&](const std::string& s) {
        if (o.progress) o.progress(s);
    };
    Study st;
    // Reference and its confirmation by the other method.
    const Problem pref = reference_setting(base, o);
    StudyRow r = measure(pref, nullptr, 1, &st.reference);
    r.method = "reference";
    r.knob = o.ref_method + ":" + knob_of(o.ref_method);
    r.value = o.ref_value;
    st.rows.push_back(r);
    say("reference " + o.ref_method + " " + fmt_g(o.ref_value) + ": " + fmt_g(r.wall_median) + " s" +
        (r.ok ? "" : " FAILED " + r.reason));
    if (!st.reference.ok()) return st;
    Problem pconf = with_setting(base, o.confirm_method, o.confirm_value, o.ref_rtol);
    pconf.solver.heat_step = HeatStep::RK;
    StudyRow c = measure(pconf, &st.reference, 1, nullptr);
    c.method = "confirm";
    c.knob = o.confirm_method + ":" + knob_of(o.confirm_method);
    c.value = o.confirm_value;
    st.rows.push_back(c);
    say("confirm " + o.confirm_method + " " + fmt_g(o.confirm_value) + ": difference p " + fmt_g(c.err.p) + ", theta " +
        fmt_g(c.err.theta) + ", events " + fmt_g(c.err.events));
    // The base settings as they are (the scene's / the solver's defaults).
    StudyRow d = measure(base, &st.reference, o.repeats, nullptr);
    d.method = "default";
    d.knob = "-";
    st.rows.push_back(d);
    say("default: err p " + fmt_g(d.err.p) + ", theta " + fmt_g(d.err.theta) + ", " + fmt_g(d.wall_median) + " s");
    for (const Sweep& sw : o.sweeps) {
        const std::string knob = knob_of(sw.method);
        for (double v : sw.values) {
            StudyRow row = measure(with_setting(base, sw.method, v, o.heat_rtol), &st.reference, o.repeats, nullptr);
            row.method = sw.method;
            row.knob = knob;
            row.value = v;
            say(sw.method + " " + knob + "=" + fmt_g(v) + ": err p " + fmt_g(row.err.p) + ", theta " +
                fmt_g(row.err.theta) + ", events " + fmt_g(row.err.events) + ", " + fmt_g(row.wall_median) + " s" +
                (row.ok ? "" : " FAILED " + row.reason));
            st.rows.push_back(std::move(row));
        }
    }
    return st;
}

std::vector<PostImpact> post_impact_errors(const Problem& trial, const Problem& ref_problem, double window,
                                           int points) {
    std::vector<PostImpact> out;
    Problem r0 = ref_problem;
    r0.effects.events = true;
    const SampleResult ev = solve(r0);
    if (!ev.ok()) return out;
    std::vector<double> times, impacts;
    for (const Event& e : ev.events)
        if (e.kind == EventKind::Impact && e.tau > 0.0 && e.tau + window <= r0.solver.horizon) {
            impacts.push_back(e.tau);
            for (int k = 1; k <= points; ++k) times.push_back(e.tau + window * k / points);
        }
    if (times.empty()) return out;
    auto on_times = [&](Problem p) {
        p.effects.series = true;
        p.outputs.series = {"theta"};
        p.outputs.times = times;
        p.outputs.grid_points = 0;
        return solve(p);
    };
    const SampleResult a = on_times(trial), b = on_times(ref_problem);
    if (!a.ok() || !b.ok() || a.series.theta.size() != times.size() || b.series.theta.size() != times.size()) return out;
    for (std::size_t i = 0; i < impacts.size(); ++i) {
        PostImpact pi;
        pi.tau = impacts[i];
        for (int k = 0; k < points; ++k) {
            const std::size_t j = i * static_cast<std::size_t>(points) + static_cast<std::size_t>(k);
            const double d = std::fabs(a.series.theta[j] - b.series.theta[j]) / std::max(std::fabs(b.series.theta[j]), 1e-3);
            pi.err_theta = std::max(pi.err_theta, d);
        }
        pi.theta_ref = b.series.theta[i * static_cast<std::size_t>(points) + static_cast<std::size_t>(points - 1)];
        out.push_back(pi);
    }
    return out;
}

const char* csv_header() {
    return "method,knob,value,err_p,err_theta,err_wear,err_events,events_unmatched,wall_median_s,wall_min_s,cpu_median_s,repeats,"
           "steps,rejected_steps,events,rhs_evals,modes,status,reason";
}

void write_csv(const Study& s, std::ostream& out) {
    out << csv_header() << '\n';
    auto num = [](double x) {
        char b[40];
        std::snprintf(b, sizeof b, "%.6e", x);
        return std::string(b);
    };
    for (const StudyRow& r : s.rows) {
        std::string reason = r.reason;
        std::replace(reason.begin(), reason.end(), ',', ';');
        std::replace(reason.begin(), reason.end(), '\n', ' ');
        out << r.method << ',' << r.knob << ',' << (std::isnan(r.value) ? std::string("") : fmt_g(r.value)) << ','
            << num(r.err.p) << ',' << num(r.err.theta) << ',' << num(r.err.wear) << ',' << num(r.err.events) << ','
            << r.err.unmatched << ',' << num(r.wall_median) << ',' << num(r.wall_min) << ',' << num(r.cpu_median) << ',' << r.repeats << ','
            << r.work.steps << ',' << r.work.rejected_steps << ',' << r.work.events << ',' << r.work.rhs_evals << ','
            << r.work.modes << ',' << (r.ok ? "ok" : "failed") << ',' << reason << '\n';
    }
}

}  // namespace tribomc::solver
