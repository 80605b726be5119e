// What one sample's solve returns: status, reason, events, orbit class, scalars, series, work.
// The solver never throws for a sample and never prints: failure is data (STYLE.md).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tribomc::solver {

/// Runaway: p passed solver.p_runaway while rising; the sample ends there (docs/runaway.md §4).
enum class EventKind { Impact, StickBegin, StickEnd, RestBegin, RestEnd, ContactLost, ContactRegained, Runaway };
const char* to_string(EventKind k);

struct Event {
    double tau = 0.0;
    EventKind kind = EventKind::Impact;
    int stop = 0;  // +1 or −1 for impacts and rest; 0 otherwise
    double v_before = std::numeric_limits<double>::quiet_NaN();
    double v_after = std::numeric_limits<double>::quiet_NaN();
};

/// Motion types of MODEL.md ("Orbit classes — revised"), in the order of the HDF5 enum (values
/// fixed once for every file written since; files written before have their own enum, with
/// `drifting`, so readers map classes by the file's enum names, never by position).
/// docs/classes.md §1 says what each one means.
enum class OrbitClass {
    P1_slip, P1_stick, P2_slip, P2_stick, P0_slip, P0_stick, steady_slip, periodic_other, sparse, irregular,
    rest_at_stop, contact_lost, runaway, failed, none
};
constexpr int kOrbitClassCount = 15;
const char* to_string(OrbitClass c);
/// Parse a class name; returns false when unknown.
bool parse_orbit_class(const std::string& s, OrbitClass& out);
/// The end states (rest_at_stop, contact_lost, runaway, failed) and `none`: not a motion pattern.
bool is_end_state(OrbitClass c);

/// The motion type of the classification window and, beside it, whether it has settled
/// (docs/classes.md §2–§4).
struct Orbit {
    OrbitClass cls = OrbitClass::none;
    /// 1 when the window's event times and values repeat with the symbol period to classify.rtol
    /// (always false for the end states and for sparse and irregular motion).
    bool settled = false;
    /// Cycle duration: the mean of the window's last two cycles, also for unsettled motion; NaN
    /// without a symbol period.
    double period = std::numeric_limits<double>::quiet_NaN();
    /// Relative change of the cycle duration per cycle over the window's last cycles (signed:
    /// > 0 while the period grows); NaN with fewer than three cycles.
    double cycle_drift = std::numeric_limits<double>::quiet_NaN();
    /// The cycle's symbols in a canonical rotation: "+"/"-" impacts at φ = +1/−1, "s" a stick
    /// phase, "r" a rest; e.g. "+" (P1_slip), "+s" (P1_stick), "+-" (P2_slip); "m" for P0_slip
    /// (its cycle is one maximum of φ); without a period the window's last marks as they came.
    std::string pattern;
    /// The motion type in each of the classify.timeline windows that tile [0, horizon].
    std::vector<OrbitClass> timeline;
};

/// One mark the trajectory leaves for the classifier: '+' / '-' an impact at φ = +1 / −1 (value:
/// velocity before), 's' a stick phase begins (value: φ), 'r' a rest at the stop begins (value 1),
/// 'm' a maximum of φ in slip (value: φ; lets motion without impacts be classified).
struct Mark {
    double tau;
    char sym;
    double value;
};

/// A change of the state the end states read: the contact opens or closes, a rest begins or ends.
struct StateChange {
    enum class Kind { ContactOpen, ContactClose, RestBegin, RestEnd };
    double tau;
    Kind kind;
};

/// The state at the end of the horizon (the driver's own, authoritative for the last window).
struct EndState {
    bool failed = false;
    bool runaway = false;       // p passed solver.p_runaway while rising (detected by issue 15's code)
    bool contact_open = false;  // contact open at the end of the horizon
    bool resting = false;       // at rest against a stop at the end of the horizon
};

/// What the classifier reads (docs/classes.md §5): the marks in time order, the state changes,
/// when the sample failed or ran away (NaN: never), and the state at the horizon.
struct Trace {
    std::vector<Mark> marks;
    std::vector<StateChange> changes;
    double fail_tau = std::numeric_limits<double>::quiet_NaN();
    double runaway_tau = std::numeric_limits<double>::quiet_NaN();
    EndState end;
};

/// Deterministic work counters (SUNDIALS-style): always available.
struct Work {
    long steps = 0;           // accepted integrator steps (closed-form segments count as steps)
    long rejected_steps = 0;  // RK steps rejected by the error test
    long events = 0;          // located events (impacts, stick, rest, kinks, contact changes)
    long rhs_evals = 0;       // right-hand-side (or closed-form) evaluations
    int modes = 0;            // heat modes in use (0 with heat off)
    double wall_seconds = 0.0;
};

/// Scalars stored per sample (HDF5 /samples/<name>, DESIGN.md). Order is the file's order.
struct Scalars {
    double p_max = NAN, p_mean = NAN, p_final = NAN;
    double theta_max = NAN, theta_final = NAN, wear_final = NAN;
    double impacts = NAN, v_impact_max = NAN, impact_energy = NAN;
    double stick_fraction = NAN, rest_fraction = NAN, period = NAN, cost = NAN;
    /// Orbit::cycle_drift, and the first-passage times (NaN when not reached within the horizon,
    /// 0 when the state holds at τ = 0): contact opens, a rest at a stop begins, a stick begins.
    double cycle_drift = NAN, tau_contact_lost = NAN, tau_rest = NAN, tau_first_stick = NAN;
    /// Thermal runaway (docs/runaway.md): when p passed solver.p_runaway while rising, and its
    /// growth rate over its last e-folding (NaN: no runaway); the steady-state gains of the thermal
    /// loop at rest against the stop (closed form) and of the motion in the classification window.
    double tau_runaway = NAN, runaway_rate = NAN, thermal_gain_rest = NAN, thermal_gain = NAN;
};
constexpr int kScalarCount = 21;
const std::array<const char*, kScalarCount>& scalar_names();
double get_scalar(const Scalars& s, int i);
double get_scalar(const Scalars& s, const std::string& name);  // NaN when unknown

/// Series on the output grid; a name is filled only when requested.
struct Series {
    std::vector<double> tau;
    std::vector<double> phi, v, p, theta, wear;
    const std::vector<double>* get(const std::string& name) const;
};

enum class Status { Ok, Failed };

struct SampleResult {
    Status status = Status::Ok;
    std::string reason;  // empty when ok; a short code plus detail, e.g. "event_cap: 2000000 events by τ = 12.5"
    std::vector<Event> events;
    Orbit orbit;
    /// The classifier's input, kept so that a sample can be classified again with other
    /// [classify] settings without solving it again (tests, benchmarks).
    Trace trace;
    Scalars scalars;
    Series series;
    Work work;
    bool ok() const { return status == Status::Ok; }
};

}  // namespace tribomc::solver
