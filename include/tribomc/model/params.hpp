// Model parameters of the bush–shaft contact (MODEL.md, paper eqs. 15–26), in the canonical
// dimensionless names used everywhere: scene files, --set, HDF5 attributes, JSON.
#pragma once

#include <string>
#include <vector>

namespace tribomc::model {

/// Imposed interference (load) history h_U(τ) (MODEL.md "Variables").
///  - Step: h_U = 1 for τ > 0 (the paper's default).
///  - Ramp: rises linearly from 0 at τ = 0 to 1 at τ = ramp, then 1.
///  - Table: piecewise-linear through (times[i], values[i]); values[0] before times[0],
///    the last value after the end. times strictly increasing, at least one point.
struct LoadHistory {
    enum class Kind { Step, Ramp, Table };
    Kind kind = Kind::Step;
    double ramp = 0.0;               // Ramp: τr > 0
    std::vector<double> times;       // Table
    std::vector<double> values;      // Table

    /// h_U(τ) for τ ≥ 0 (right limit at breakpoints; for the step, h_U(0) = 1 = h_U(0⁺)).
    double operator()(double tau) const;
    /// dh_U/dτ on the piece that starts at τ (right derivative).
    double slope(double tau) const;
    /// True when h_U is the same constant for all τ ≥ 0 (step, or a constant table).
    bool is_constant() const;
    /// The largest value h_U takes (1 for the step and the ramp; a table's largest value).
    double max_value() const;
    /// The breakpoints τ > 0 where h_U has a kink (ramp end, table times); the integrators stop there.
    std::vector<double> breakpoints() const;
    /// "1", "{ ramp = 2 }", "{ times = [...], values = [...] }" as in a scene file.
    std::string describe() const;
};

/// Which model a scene runs. The test models (issue 5) share the ensemble path.
enum class ModelKind { Bush, Ishigami, GFunction };

/// Parameters with the paper's values as defaults (MODEL.md table; Figure 2a scene).
struct Params {
    ModelKind kind = ModelKind::Bush;
    double eps = 0.01;        // ε = μ0/ω1, slope of the velocity-weakening friction law
    double omega1 = 2.5;      // ω1, shaft speed
    double omega0_sq = 0.02;  // ω0², spring stiffness
    double eta0 = -2.0;       // η0 = (V0 − Vmin)/V0, where the friction law saturates
    double k = 0.987;         // restitution at the stops, 0 ≤ k ≤ 1
    double gamma1 = 0.0;      // γ1, strength of frictional heating (0: heat off)
    double kw = 0.0;          // k^w, Archard wear constant (0: wear off)
    double Bi = 10.0;         // Biot number of the shaft surface
    double omega_t = 0.1;     // ω̃ = t*/t_T
    double x0 = -1.0;         // φ(0), stops at ±1
    double v0 = 0.0;          // φ̇(0)
    LoadHistory h_U;          // imposed interference history

    // Test models (kind = ishigami: a, b; kind = gfunction: a_vec).
    double a = 7.0;
    double b = 0.1;
    std::vector<double> a_vec;

    /// Static friction capacity Ψ(ω1) = 1 + εω1 (MODEL.md "Friction law").
    double static_capacity() const { return 1.0 + eps * omega1; }
};

/// The canonical scalar names, in a fixed order (for `--set model.NAME`, uncertain inputs, HDF5).
const std::vector<std::string>& scalar_param_names();
/// Read/write a scalar parameter by canonical name; throws ConfigError("model.NAME") if unknown.
double get_param(const Params& p, const std::string& name);
void set_param(Params& p, const std::string& name, double value);
bool is_scalar_param(const std::string& name);

/// Validate every range of MODEL.md / issue 2: k ∈ [0,1], eps ≥ 0, omega1 > 0, omega0_sq ≥ 0,
/// Bi > 0, omega_t > 0, x0 ∈ [−1,1], gamma1 ≥ 0, kw ≥ 0, all finite, the friction-law validity
/// (η0 < 1 and 1 + εω1·min(η0,0) > 0), the load history. Throws ConfigError naming "model.KEY"
/// (prefix configurable for uncertain inputs).
void validate(const Params& p, const std::string& prefix = "model.");

/// The same checks as validate(), without throwing: empty string when valid, else the reason
/// code used for a failed sample (e.g. "invalid_friction_law", "invalid_param:k").
std::string check_sample(const Params& p);

}  // namespace tribomc::model
