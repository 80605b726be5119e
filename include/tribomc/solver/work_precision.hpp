// What accuracy costs in time (issue 3 item 5): sweep each method's accuracy knob, measure the
// error of p, θ(1,·), u^w on the output grid and of the event times against a reference (the most
// accurate method at its tightest settings, confirmed by a second, independent method), and the
// cost (median wall time of repeated runs, work counters). Used by `tribomc work-precision`.
// The error norm is MODEL.md's: max over the grid of |a − b|/max(|b|, 1e-3), per series.
#pragma once

#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "tribomc/solver/solve.hpp"

namespace tribomc::solver {

/// Errors of one run against a reference run.
struct ErrorNorm {
    double p = 0.0, theta = 0.0, wear = 0.0;
    double events = 0.0;  // max |τ − τ_ref| over matched events
    long unmatched = 0;   // events of either run without a partner (kind sequence differs)
    /// max(p, θ) (the headline number of a row; +inf when events do not match).
    double headline() const;
};

/// MODEL.md's norm; series missing from either run give NaN. Events are matched in order while
/// their kinds agree (and stops), the rest counts as unmatched.
ErrorNorm compare(const SampleResult& a, const SampleResult& ref);

/// One method and its accuracy knob. Methods: "colloc" (the collocation step, knob colloc_rtol,
/// the heat at the base settings), "rk" (the DOP853 step, knob rtol, atol = rtol/100), "modal-none" | "modal-quasistatic" | "modal-memory" (knob modes),
/// "pde" (knob pde_points), "direct" (knob direct_step).
struct Sweep {
    std::string method;
    std::vector<double> values;  // ordered from loose to tight
};

/// The reference and the confirming run are on the DOP853 step (solver.heat_step = "rk").
/// The knob name of a method ("colloc_rtol", "rtol", "modes", "pde_points", "direct_step"); throws
/// std::invalid_argument for an unknown method.
std::string knob_of(const std::string& method);
/// `base` with the method's knob set to `value` (and the heat method/tail switched accordingly).
Problem with_setting(const Problem& base, const std::string& method, double value, double heat_rtol);

/// The default sweeps (quick: three points each, for tests and smoke runs).
std::vector<Sweep> default_sweeps(bool quick = false);

struct StudyOptions {
    std::vector<Sweep> sweeps = default_sweeps();
    int repeats = 3;           // runs per point; the wall time is their median
    /// Tolerance while a heat knob is swept: colloc_rtol of the collocation step (rtol of the DOP853
    /// step for the direct method, which has no collocation step).
    double heat_rtol = 1e-10;
    /// Reference: method and knob value, at rtol ref_rtol (atol ref_rtol/100); and the
    /// confirming method, an independent discretisation at its tightest setting.
    /// Measured on the Figure 3 scene: modal-memory with 120..800 modes agree to ~1e-11, the PDE
    /// method converges in p like N^-4 (9e-9 at 120 points), so the modal method is the reference.
    std::string ref_method = "modal-memory";
    double ref_value = 400;
    std::string confirm_method = "pde";
    double confirm_value = 120;
    double ref_rtol = 1e-12;
    /// Called after each run with a one-line progress message (the library never prints).
    std::function<void(const std::string&)> progress;
};

/// The reference run's problem: `base` with the reference method and knob, on the DOP853 step at
/// ref_rtol (independent of the default collocation step).
Problem reference_setting(const Problem& base, const StudyOptions& o);

struct StudyRow {
    std::string method, knob;  // "default", "reference", "confirm" for the special rows
    double value = std::numeric_limits<double>::quiet_NaN();
    ErrorNorm err;
    double wall_median = 0.0, wall_min = 0.0;
    /// Median CPU time of the solving thread (robust when other processes share the cores).
    double cpu_median = 0.0;
    int repeats = 0;
    Work work;  // of the last run
    bool ok = true;
    std::string reason;
};

struct Study {
    std::vector<StudyRow> rows;  // reference, confirm (its difference to the reference), default, sweeps
    /// The reference run itself (its series are what the errors are measured against).
    SampleResult reference;
};

/// Run the study on `base` (its output grid; series p, theta, wear are switched on; a grid of
/// 401 points over the horizon when the base has none). Never throws for a failing run: that row
/// has ok = false and its reason.
Study run_study(const Problem& base, const StudyOptions& o);

/// θ(1,·) just after each impact (issue 3 item 8): the error of `trial` against `ref_problem`
/// over (τ_i, τ_i + window] at `points` equally spaced times, per impact τ_i of the reference.
struct PostImpact {
    double tau = 0.0;        // impact time (reference)
    double err_theta = 0.0;  // MODEL.md's norm over the window
    double theta_ref = 0.0;  // reference θ(1,·) at the window's end
};
std::vector<PostImpact> post_impact_errors(const Problem& trial, const Problem& ref_problem, double window = 1e-3,
                                           int points = 10);

/// The CSV (header + one line per row): method,knob,value,err_p,err_theta,err_wear,err_events,
/// events_unmatched,wall_median_s,wall_min_s,cpu_median_s,repeats,steps,rejected_steps,events,rhs_evals,modes,
/// status,reason.
void write_csv(const Study& s, std::ostream& out);
/// The CSV header line (without newline), for tests and readers.
const char* csv_header();

}  // namespace tribomc::solver
