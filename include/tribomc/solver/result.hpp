// What one sample's solve returns: status, reason, events, orbit class, scalars, series, work.
// The solver never throws for a sample and never prints: failure is data (STYLE.md).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tribomc::solver {

enum class EventKind { Impact, StickBegin, StickEnd, RestBegin, RestEnd, ContactLost, ContactRegained };
const char* to_string(EventKind k);

struct Event {
    double tau = 0.0;
    EventKind kind = EventKind::Impact;
    int stop = 0;  // +1 or −1 for impacts and rest; 0 otherwise
    double v_before = std::numeric_limits<double>::quiet_NaN();
    double v_after = std::numeric_limits<double>::quiet_NaN();
};

/// Orbit classes of MODEL.md, in the order of the HDF5 enum.
enum class OrbitClass {
    P1_slip, P1_stick, P2_slip, P2_stick, P0_slip, P0_stick, periodic_other,
    rest_at_stop, drifting, contact_lost, failed
};
constexpr int kOrbitClassCount = 11;
const char* to_string(OrbitClass c);
/// Parse a class name; returns false when unknown.
bool parse_orbit_class(const std::string& s, OrbitClass& out);

struct Orbit {
    OrbitClass cls = OrbitClass::drifting;
    double period = std::numeric_limits<double>::quiet_NaN();  // NaN where not periodic
    /// Impact pattern of the last cycle: one letter per event in the cycle, "+"/"-" impacts at
    /// φ = +1/−1, "s" a stick phase, "r" rest; e.g. "+" (P1_slip), "+s" (P1_stick), "+-" (P2_slip).
    std::string pattern;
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
};
constexpr int kScalarCount = 13;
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
    Scalars scalars;
    Series series;
    Work work;
    bool ok() const { return status == Status::Ok; }
};

}  // namespace tribomc::solver
