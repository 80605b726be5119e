// The paper's dimensional quantities (eqs. 1–14, SI units) and their map to the canonical
// dimensionless parameters (eq. 15 and the scales below it), and results back into units.
//
// Eq. 15 and the scales (paper, section 4), with f0 = f(V0) = F0 − κ·V0 the kinetic friction
// coefficient at the shaft's surface speed V0 = Ω·R1 (the bush at rest):
//   P* = E1·U0 / ((1 − 2ν1)(1 + ν1)·R1)          pressure scale            [Pa]
//   t* = √(B2·Δφ / (f0·2π·R1²·P*))               mechanical time scale     [s]
//   V* = R1·Δφ / t*                              sliding-speed scale       [m/s]
//   T* = U0 / (α1·(1 + ν1)·R1)                   temperature-rise scale    [K]
//   t_T = R1² / a1                               thermal time scale        [s]
//   α0 = f0/F0,  μ0 = (1 − α0)/α0,  γ = √(2π·R1²·P*·F0·Δφ / (B2·Ω²))
//   ω1 = Ω·t*/Δφ = 1/(γ√α0),   ε = μ0/ω1 = μ0·γ·√α0 (= κ·V*/f0),   η0 = (V0 − Vmin)/V0,
//   ω0² = k2·R2²·t*²/B2,   Bi = αT·R1/λ1,   ω̃ = t*/t_T,
//   k^w = K^w·Δφ·E1 / ((1 − 2ν1)(1 + ν1)),   γ1 = (1 − η)·E1·α1·R1²·f0·Δφ / (λ1·(1 − 2ν1)·t_T),
//   τ = t/t*,  φ = φ2/Δφ,  p = P/P*,  θ = T1/T*,  u^w = U^w/U0,  h_U(τ) = h_U(t*·τ).
// Every one of these was checked against the dimensional equations (eqs. 1, 5, 7, 9, 12, 14):
// the printed definitions are mutually consistent (tests/model/test_physical.cpp).
//
// The map holds in the paper's regime V0 < Vmin only: there f(V0) = F0 − κV0 lies on the
// weakening branch and eq. 17's Ψ(0) = 1 is the kinetic friction at rest. Above Vmin the
// friction at rest is saturated and eq. 17 (with η0 > 0) no longer describes eq. 5.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tribomc/model/params.hpp"
#include "tribomc/model/ranges.hpp"

namespace tribomc::model {

/// The dimensional inputs of the paper's model, in SI units. NaN means "not given". The
/// mechanical group is required; the heat group (alpha1, lambda1, a1, alpha_T, eta) is all or
/// nothing (without it γ1, Bi, ω̃ come from the dimensionless parameters and there is no T*);
/// K_w, phi2_0, omega2_0 and h_U are optional (without them kw, x0, v0, h_U stay dimensionless).
struct Physical {
    static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

    // Geometry and inertia (eq. 1)
    double R1 = kUnset;         ///< shaft radius = contact radius R1 [m], > 0
    double R2 = kUnset;         ///< radius at which the housing springs act on the bush R2 [m], > 0
    double B2 = kUnset;         ///< bush moment of inertia per unit length B2 [kg·m] (= kg·m²/m), > 0
    double k2 = kUnset;         ///< spring stiffness per unit length k2 [N/m²]: spring torque per unit length k2·R2²·φ2, >= 0
    double Delta_phi = kUnset;  ///< half the angular clearance Δφ [rad] (stops at φ2 = ±Δφ), > 0
    double Omega = kUnset;      ///< shaft angular speed Ω [rad/s], > 0, with Ω·R1 < V_min
    // Friction law (eq. 5): F(Vr) = F0 − κ·Vr for 0 < Vr <= Vmin, F0 − κ·Vmin above
    double F0 = kUnset;         ///< friction coefficient at vanishing sliding speed F0 [1], > 0
    double kappa = kUnset;      ///< slope of the velocity weakening κ [s/m], >= 0, with F0 − κ·V_min > 0
    double V_min = kUnset;      ///< sliding speed above which friction is constant Vmin [m/s], > Ω·R1
    // Shaft elasticity (eqs. 6, 8, 13, 14)
    double E1 = kUnset;         ///< Young's modulus of the shaft E1 [Pa], > 0
    double nu1 = kUnset;        ///< Poisson's ratio of the shaft ν1 [1], 0 <= nu1 < 0.5
    double U0 = kUnset;         ///< interference: imposed radial displacement of the shaft surface U0 [m], > 0
    // Heat (eqs. 7, 9): all five or none
    double alpha1 = kUnset;     ///< linear thermal expansion coefficient of the shaft α1 [1/K], > 0
    double lambda1 = kUnset;    ///< thermal conductivity of the shaft λ1 [W/(m·K)], > 0
    double a1 = kUnset;         ///< thermal diffusivity of the shaft a1 [m²/s], > 0
    double alpha_T = kUnset;    ///< heat transfer coefficient at the shaft surface αT [W/(m²·K)], > 0
    double eta = kUnset;        ///< share of the frictional heat that does not enter the shaft η [1], 0 <= eta <= 1
    // Wear (eq. 12): U̇^w = K^w·|Vr|·P
    double K_w = kUnset;        ///< Archard wear constant K^w [1/Pa] (= m²/N, depth per sliding distance per pressure), >= 0
    // Initial state (eq. 4)
    double phi2_0 = kUnset;     ///< initial bush angle φ2(0) [rad], |phi2_0| <= Delta_phi
    double omega2_0 = kUnset;   ///< initial bush angular velocity φ̇2(0) [rad/s], finite
    /// Imposed interference history h_U(t) (values dimensionless, as model::LoadHistory) with its
    /// times — the ramp duration or the table times — in seconds.
    std::optional<LoadHistory> h_U;

    /// Any heat key given (validate_physical() then requires all five).
    bool has_heat() const;
    bool has_wear() const { return K_w == K_w; }
};

/// One key of [physical]: its name (the scene key and the uncertain-input name), SI unit, the
/// paper's symbol, group and a line of documentation (docs/scenes.md lists them).
struct PhysicalKey {
    std::string name, unit, symbol, group, doc;
    double Physical::*member;
    ParamRange range;  // the interval a value must lie in (range.allowed: its text); joint conditions in validate_physical()
};
/// The scalar keys, in documentation order (also the order of uncertain physical inputs).
/// Groups: "mechanics" (required), "heat" (all or none), "wear", "initial".
const std::vector<PhysicalKey>& physical_keys();
std::vector<std::string> physical_names();
bool is_physical_name(const std::string& name);
/// The key's entry, or nullptr.
const PhysicalKey* find_physical_key(const std::string& name);
/// Read/write a scalar by name; throws ConfigError("physical.NAME") if unknown.
double get_physical(const Physical& p, const std::string& name);
void set_physical(Physical& p, const std::string& name, double value);
/// The single-value range of a physical key (for uq::check_support of an uncertain physical
/// input); known = false for names that are not physical keys.
ParamRange physical_range(const std::string& name);

/// The scales and intermediate quantities of eq. 15. T*, t_T are NaN without the heat group.
struct Scales {
    double V0 = 0;         ///< Ω·R1, shaft surface speed [m/s]
    double f0 = 0;         ///< f(V0) = F0 − κ·V0, kinetic friction at the shaft speed [1]
    double alpha0 = 0;     ///< f0/F0 [1]
    double mu0 = 0;        ///< (1 − α0)/α0 [1]
    double gamma = 0;      ///< √(2π·R1²·P*·F0·Δφ/(B2·Ω²)) [1]
    double P_star = 0;     ///< pressure scale [Pa]
    double t_star = 0;     ///< mechanical time scale [s]
    double V_star = 0;     ///< sliding-speed scale R1·Δφ/t* [m/s]
    double T_star = 0;     ///< temperature-rise scale [K] (NaN without heat keys)
    double t_T = 0;        ///< thermal time scale R1²/a1 [s] (NaN without heat keys)
    double U0 = 0;         ///< displacement (wear) scale [m]
    double Delta_phi = 0;  ///< angle scale [rad]
    double E_star = 0;     ///< energy per unit length B2·(Δφ/t*)² [J/m] (impact energy)

    // Results back into units.
    double time_s(double tau) const { return tau * t_star; }
    double pressure_Pa(double p) const { return p * P_star; }
    double temperature_K(double theta) const { return theta * T_star; }  // rise above the initial temperature
    double wear_m(double uw) const { return uw * U0; }
    double angle_rad(double phi) const { return phi * Delta_phi; }
    double angular_velocity_rad_s(double v) const { return v * Delta_phi / t_star; }
};

/// Scale factor and SI unit of a result quantity: a scalar of solver::scalar_names() (p_max →
/// P*, "Pa"; theta_max → T*, "K"; wear_final → U0, "m"; period → t*, "s"; v_impact_max → Δφ/t*,
/// "rad/s"; impact_energy → E*, "J/m"; impacts, stick/rest fractions, cost → 1, "1"), a series
/// name ("tau", "p", "theta", "wear", "phi", "v") or "time". Unknown names → {1, ""} with
/// known = false. Physical value = factor × dimensionless value.
struct UnitScale {
    double factor = 1.0;
    std::string unit;
    bool known = false;
};
UnitScale result_unit(const std::string& name, const Scales& s);

/// Validate every given value and the regime conditions. Throws ConfigError naming
/// `prefix + key` (default "physical.KEY"), the value and the allowed range:
///  - missing mechanical keys; a partial heat group (naming the first missing key);
///  - each key's range (R1, R2, B2, Delta_phi, Omega, F0, V_min, E1, U0, alpha1, lambda1, a1,
///    alpha_T > 0; k2, kappa, K_w >= 0; 0 <= nu1 < 0.5; 0 <= eta <= 1; |phi2_0| <= Delta_phi;
///    all finite);
///  - V0 = Ω·R1 < V_min, f0 = F0 − κ·V0 > 0 and F0 − κ·V_min > 0 (friction never negative): a
///    failed one names the key of it farthest from its plausible range (model::order_by_distance;
///    ties: Omega, resp. kappa, first) and lists all of its keys;
///  - the load history (times in s);
///  - every mapped parameter finite (no overflow).
void validate_physical(const Physical& p, const std::string& prefix = "physical.");
/// Only the checks of single keys (each value's range, the mechanical group, the heat group),
/// which come before the plausibility of single keys (plausibility.hpp) and the joint conditions.
void validate_physical_keys(const Physical& p, const std::string& prefix = "physical.");
/// The same checks without throwing: "" when valid, else a sample's failure reason such as
/// "invalid_physical:Omega" (code) — for per-sample mapping in an ensemble.
std::string check_physical(const Physical& p);

/// The scales of eq. 15 (validates first; throws ConfigError).
Scales scales(const Physical& p);

/// The model parameters a Physical determines (canonical names): always eps, omega1,
/// omega0_sq, eta0; gamma1, Bi, omega_t with the heat group; kw with K_w; x0 with phi2_0; v0
/// with omega2_0; "h_U" with a physical h_U. A scene must not give these in [model] too.
std::vector<std::string> derived_params(const Physical& p);
/// The [physical] keys a model parameter is computed from (for messages), e.g. "omega1" →
/// {"Omega", "Delta_phi", "B2", "R1", "F0", "kappa", "E1", "nu1", "U0"}; empty if none.
std::vector<std::string> physical_sources(const std::string& model_name);

/// The [physical] keys the time scale t* depends on (through f0 = F0 − κ·Ω·R1 and P*): B2,
/// Delta_phi, R1, F0, kappa, Omega, E1, nu1, U0. A time given in seconds maps to one τ only when
/// none of them is uncertain.
const std::vector<std::string>& t_star_sources();

/// Overwrite the derived parameters of `params` (derived_params()) with the values eq. 15 gives;
/// the others (k, and γ1/Bi/ω̃/kw/x0/v0/h_U when their physical keys are absent) are kept.
/// Validates first (throws ConfigError).
void apply_physical(const Physical& p, Params& params);
/// apply_physical() on a copy of `base` (the paper's defaults unless given).
Params to_dimensionless(const Physical& p, const Params& base = {});
/// Per-sample form: no throw. Returns "" and sets params, or the check_physical() reason.
std::string try_apply_physical(const Physical& p, Params& params);

/// The inverse map: from dimensionless parameters back to the physical operating quantities.
/// Geometry and materials come from `base` (R1, R2, B2, Delta_phi, F0, E1, nu1, U0, and alpha1,
/// lambda1 when base has the heat group); the result's Omega, kappa, V_min, k2 (from eps,
/// omega1, eta0, omega0_sq), alpha_T, a1, eta (from Bi, omega_t, gamma1; only when base has the
/// heat group), K_w (from kw; when base has K_w), phi2_0, omega2_0 (from x0, v0; when base has
/// them) and h_U (times × t*; when base has h_U) are computed. Throws ConfigError when the
/// result is not a valid Physical (e.g. gamma1 too large for any eta in [0, 1]).
Physical to_physical(const Params& params, const Physical& base);

/// One line per key with value and unit ("R1 = 0.02 m  shaft radius"), for `check`.
std::string describe_physical(const Physical& p);

}  // namespace tribomc::model
