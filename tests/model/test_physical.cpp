// Physical units ↔ dimensionless parameters (paper eq. 15, issue 7): a documented example
// against hand-computed values, the printed definitions against each other and against the
// dimensional equations, invariance under a change of units, round trips, validation.
#include "tribomc/model/errors.hpp"
#include "tribomc/model/friction.hpp"
#include "tribomc/model/physical.hpp"
#include "tribomc/model/ranges.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace tribomc;
using namespace tribomc::model;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kPi = std::numbers::pi;

// The documented example (also ensembles/bronze-bush.toml): a hardened steel shaft of 40 mm
// diameter turning at 40 rad/s (382 rpm) in an oil-lubricated tin-bronze bush.
//  - Steel shaft: E ≈ 210 GPa, ν ≈ 0.3, α ≈ 12e-6 1/K, λ ≈ 45 W/(m K), a = λ/(ρc) ≈
//    45/(7850·480) ≈ 1.2e-5 m²/s (handbook values for carbon steel, e.g. Ashby & Jones,
//    "Engineering Materials 1", and the Engineering Toolbox tables).
//  - Bush: CuSn8 bronze, ρ ≈ 8800 kg/m³, inner radius R1 = 20 mm, outer radius R2 = 28 mm (the
//    springs to the housing act there); B2 = ρπ(R2⁴ − R1⁴)/2 = 8800·π·4.5466e-7/2 ≈ 6.285e-3 kg·m.
//  - Friction of boundary-lubricated bronze on steel: F0 = 0.08 with a mild velocity weakening
//    κ = 2.5e-3 s/m up to V_min = 2.4 m/s (Stribeck-type curves for bronze bushes have f ≈ 0.05–0.15
//    in the boundary/mixed regime; V_min = 3·V0 gives the paper's η0 = −2).
//  - Interference U0 = 0.2 µm (radial), half clearance Δφ = 2 mrad, springs k2 = 1e7 N/m² (per
//    unit length), chosen so that ε, ω1, ω0², η0 land near the paper's 0.01, 2.5, 0.02, −2.
//  - Heat: contact conductance of a thin oil film αT ≈ λ_oil/h ≈ 0.13/6e-6 ≈ 2.25e4 W/(m² K)
//    (Bi = 10 as in the paper); half the frictional heat goes into the bush (η = 0.5, the usual
//    partition for similar conductivities, Blok/Jaeger).
//  - Wear: Archard constant of lubricated bronze on steel K_w ≈ 1e-15 m²/N (1e-6 mm³/(N m); dry
//    contacts are 1e-14 to 1e-12 m²/N).
Physical bronze_bush() {
    Physical p;
    p.R1 = 0.02;
    p.R2 = 0.028;
    p.B2 = 6.285e-3;
    p.k2 = 1.0e7;
    p.Omega = 40.0;
    p.Delta_phi = 2e-3;
    p.F0 = 0.08;
    p.kappa = 2.5e-3;
    p.V_min = 2.4;
    p.E1 = 210e9;
    p.nu1 = 0.3;
    p.U0 = 0.2e-6;
    p.alpha1 = 12e-6;
    p.lambda1 = 45.0;
    p.a1 = 1.2e-5;
    p.alpha_T = 22500.0;
    p.eta = 0.5;
    p.K_w = 1e-15;
    p.phi2_0 = -2e-3;  // at the stop φ = −1 ...
    p.omega2_0 = 0.0;  // ... at rest, as in the paper's Figure 2a
    return p;
}

// The same example with only the mechanical group (heat, wear, initial state left dimensionless).
Physical mechanics_only() {
    Physical p = bronze_bush();
    p.alpha1 = p.lambda1 = p.a1 = p.alpha_T = p.eta = p.K_w = p.phi2_0 = p.omega2_0 = Physical::kUnset;
    return p;
}

// Eq. 5 written out here (independently of the library): f(Vr) = sgn(Vr)·F(|Vr|).
double friction_eq5(const Physical& p, double Vr) {
    const double a = std::fabs(Vr);
    const double F = a <= p.V_min ? p.F0 - p.kappa * a : p.F0 - p.kappa * p.V_min;
    return Vr > 0 ? F : Vr < 0 ? -F : 0.0;
}

std::string error_of(const Physical& p) {
    try {
        validate_physical(p);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("Bronze bush: scales of eq. 15 against hand-computed values", "[physical]") {
    const Scales s = scales(bronze_bush());
    // V0 = 40·0.02 = 0.8 m/s; f0 = 0.08 − 0.0025·0.8 = 0.078; α0 = 0.975; μ0 = 0.025/0.975 = 1/39.
    CHECK_THAT(s.V0, WithinRel(0.8, 1e-15));
    CHECK_THAT(s.f0, WithinRel(0.078, 1e-14));
    CHECK_THAT(s.alpha0, WithinRel(0.975, 1e-14));
    CHECK_THAT(s.mu0, WithinRel(1.0 / 39.0, 1e-14));
    // (1 − 2ν)(1 + ν) = 0.52; P* = 210e9·0.2e-6/(0.52·0.02) = 42000/0.0104 = 4.038462e6 Pa.
    CHECK_THAT(s.P_star, WithinRel(42000.0 / 0.0104, 1e-14));
    // t*² = 6.285e-3·2e-3/(0.078·2π·4e-4·4.038462e6) = 1.257e-5/791.675 = 1.58778e-8 → t* = 1.26006e-4 s.
    CHECK_THAT(s.t_star, WithinRel(1.26006e-4, 1e-5));
    // V* = 0.02·2e-3/t* = 0.317444 m/s; T* = 0.2e-6/(12e-6·1.3·0.02) = 0.641026 K; t_T = 4e-4/1.2e-5 = 33.3333 s.
    CHECK_THAT(s.V_star, WithinRel(0.317444, 1e-5));
    CHECK_THAT(s.T_star, WithinRel(0.2e-6 / 3.12e-7, 1e-14));
    CHECK_THAT(s.t_T, WithinRel(100.0 / 3.0, 1e-14));
    // γ = √(2π·4e-4·4.038462e6·0.08·2e-3/(6.285e-3·1600)) = √(1.62394/10.056) = 0.401860.
    CHECK_THAT(s.gamma, WithinRel(0.401860, 1e-5));
    // E* = B2(Δφ/t*)² = 6.285e-3·(15.8722 rad/s)² = 1.58336 J/m.
    CHECK_THAT(s.E_star, WithinRel(1.58336, 1e-5));
    CHECK(s.U0 == 0.2e-6);
    CHECK(s.Delta_phi == 2e-3);
}

TEST_CASE("Bronze bush: each dimensionless parameter against a hand-computed value", "[physical]") {
    Params base;
    base.k = 0.987;  // k stays dimensionless: untouched by the map
    const Params q = to_dimensionless(bronze_bush(), base);
    // ω1 = Ω t*/Δφ = 40·1.26006e-4/2e-3 = 2.52013
    CHECK_THAT(q.omega1, WithinRel(2.52013, 1e-5));
    // ε = μ0/ω1 = (1/39)/2.52013 = 0.0101745
    CHECK_THAT(q.eps, WithinRel(0.0101745, 1e-5));
    // ω0² = k2 R2² t*²/B2 = 1e7·7.84e-4·1.58778e-8/6.285e-3 = 0.0198059
    CHECK_THAT(q.omega0_sq, WithinRel(0.0198059, 1e-5));
    // η0 = (V0 − Vmin)/V0 = (0.8 − 2.4)/0.8 = −2
    CHECK_THAT(q.eta0, WithinRel(-2.0, 1e-14));
    // Bi = αT R1/λ1 = 22500·0.02/45 = 10
    CHECK_THAT(q.Bi, WithinRel(10.0, 1e-14));
    // ω̃ = t*/t_T = 1.26006e-4/33.3333 = 3.78019e-6
    CHECK_THAT(q.omega_t, WithinRel(3.78019e-6, 1e-5));
    // k^w = K^w Δφ E1/0.52 = 1e-15·2e-3·210e9/0.52 = 8.07692e-7
    CHECK_THAT(q.kw, WithinRel(4.2e-7 / 0.52, 1e-14));
    // γ1 = (1 − η)E1α1R1²f0Δφ/(λ1(1 − 2ν)t_T) = 0.5·210e9·12e-6·4e-4·0.078·2e-3/(45·0.4·33.3333)
    //    = 0.078624/600 = 1.3104e-4
    CHECK_THAT(q.gamma1, WithinRel(1.3104e-4, 1e-13));
    // x0 = φ2(0)/Δφ = −1, v0 = ω2(0) t*/Δφ = 0
    CHECK_THAT(q.x0, WithinRel(-1.0, 1e-15));
    CHECK(q.v0 == 0.0);
    CHECK(q.k == 0.987);
    // The mapped set is a valid model (friction law positive: 1 + εω1η0 = 1 − 2/39 > 0).
    CHECK_NOTHROW(validate(q));
}

TEST_CASE("Eq. 15's printed definitions agree with each other", "[physical]") {
    // ω1 = Ω t*/Δφ = 1/(γ√α0), ε = μ0/ω1 = μ0γ√α0 (= κV*/f0), μ0 = (1 − α0)/α0, over a spread of inputs.
    for (double Omega : {5.0, 40.0, 110.0})
        for (double kappa : {0.0, 1e-3, 8e-3})
            for (double B2 : {1e-3, 6.285e-3, 0.05}) {
                Physical p = bronze_bush();
                p.Omega = Omega;
                p.kappa = kappa;
                p.B2 = B2;
                p.V_min = 3.0 * Omega * p.R1;
                const Scales s = scales(p);
                const Params q = to_dimensionless(p);
                CHECK_THAT(q.omega1, WithinRel(1.0 / (s.gamma * std::sqrt(s.alpha0)), 1e-13));
                CHECK_THAT(s.mu0, WithinAbs((1.0 - s.alpha0) / s.alpha0, 1e-15));
                CHECK_THAT(q.eps, WithinAbs(s.mu0 * s.gamma * std::sqrt(s.alpha0), 1e-15));
                CHECK_THAT(q.eps, WithinAbs(p.kappa * s.V_star / s.f0, 1e-15));
                // V0 = ω1·V*: the shaft speed in units of the sliding-speed scale.
                CHECK_THAT(s.V0, WithinRel(q.omega1 * s.V_star, 1e-13));
            }
}

TEST_CASE("Eq. 15 turns the dimensional equations 1, 5, 9, 12 and 14 into eqs. 16-22", "[physical]") {
    const Physical P = bronze_bush();
    const Scales s = scales(P);
    const Params q = to_dimensionless(P);
    const Friction fr(q);
    const double c = (1 - 2 * P.nu1) * (1 + P.nu1);
    // A state (φ, v, p) and every branch of eq. 17: v < ω1η0 = −5.04, ω1η0 < v < ω1,
    // ω1 < v < ω1(2 − η0) = 10.08, v > ω1(2 − η0).
    for (double v : {-8.0, -3.0, 0.0, 1.2, 2.4, 3.1, 7.5, 12.0})
        for (double phi : {-0.7, 0.3})
            for (double p : {0.6, 1.3}) {
                const double dphi2 = v * P.Delta_phi / s.t_star;  // φ̇2
                const double Vr = P.R1 * (P.Omega - dphi2);       // relative velocity
                const double Pp = p * s.P_star;
                // Eq. 1: B2 φ̈2 + k2 R2² φ2 = f(Vr)·2πR1²·P
                const double ddphi2 = (friction_eq5(P, Vr) * 2 * kPi * P.R1 * P.R1 * Pp -
                                       P.k2 * P.R2 * P.R2 * phi * P.Delta_phi) / P.B2;
                // Eq. 16: φ̈ = −ω0²φ + sgn(ω1 − v)Ψ(v)p
                CHECK_THAT(ddphi2 * s.t_star * s.t_star / P.Delta_phi,
                           WithinAbs(-q.omega0_sq * phi + fr.force_factor(v) * p, 1e-12));
                // Eq. 12: U̇^w = K^w|Vr|P  →  u̇^w = k^w|ω1 − v|p
                const double dUw = P.K_w * std::fabs(Vr) * Pp;
                CHECK_THAT(dUw * s.t_star / P.U0, WithinRel(q.kw * std::fabs(q.omega1 - v) * p, 1e-12));
                // Eq. 9 divided by λ1T*/R1: θ_r + Bi θ = (R1/(λ1T*))(1 − η) f Vr P  =  (γ1/ω̃)Ψ|ω1 − v|p (eq. 20)
                const double flux = (1 - P.eta) * friction_eq5(P, Vr) * Vr * Pp;
                CHECK_THAT(flux * P.R1 / (P.lambda1 * s.T_star),
                           WithinRel(q.gamma1 / q.omega_t * fr.Psi(v) * std::fabs(q.omega1 - v) * p, 1e-12));
            }
    // Eq. 9's left side: λ1 ∂T/∂R + αT T with T = θT*, ∂T/∂R = θ_r T*/R1 gives θ_r + Bi θ.
    CHECK_THAT(P.alpha_T * s.T_star / (P.lambda1 * s.T_star / P.R1), WithinRel(q.Bi, 1e-15));
    // Eq. 7: ∂T/∂t = a1 ΔT  →  ∂θ/∂τ = (a1 t*/R1²) Δ_r θ = ω̃ Δ_r θ (eq. 19).
    CHECK_THAT(P.a1 * s.t_star / (P.R1 * P.R1), WithinRel(q.omega_t, 1e-14));
    // Eq. 14 with a uniform temperature T = θT*: P = 2E1α1/(1 − 2ν)·θT*/2 + P*(h_U − u^w), so in
    // units of P* the thermal term is exactly θ = 2∫₀¹θ r dr: the factor 2 missing from eq. 18.
    const double theta = 0.37;
    const double thermal = 2 * P.E1 * P.alpha1 / (1 - 2 * P.nu1) / (P.R1 * P.R1) * (theta * s.T_star * P.R1 * P.R1 / 2);
    CHECK_THAT(thermal / s.P_star, WithinRel(2 * (theta / 2), 1e-14));
    CHECK_THAT(P.E1 / (c * P.R1) * P.U0, WithinRel(s.P_star, 1e-15));
}

TEST_CASE("A change of units leaves every dimensionless parameter unchanged", "[physical]") {
    // Dimensions of each key as exponents of (length, mass, time, temperature), written here
    // independently of the library's unit strings; h_U times are times.
    struct Dim {
        const char* name;
        int L, M, T, K;
    };
    const Dim dims[] = {
        {"R1", 1, 0, 0, 0},        {"R2", 1, 0, 0, 0},     {"B2", 1, 1, 0, 0},       {"k2", -1, 1, -2, 0},
        {"Omega", 0, 0, -1, 0},    {"Delta_phi", 0, 0, 0, 0}, {"F0", 0, 0, 0, 0},    {"kappa", -1, 0, 1, 0},
        {"V_min", 1, 0, -1, 0},    {"E1", -1, 1, -2, 0},   {"nu1", 0, 0, 0, 0},      {"U0", 1, 0, 0, 0},
        {"alpha1", 0, 0, 0, -1},   {"lambda1", 1, 1, -3, -1}, {"a1", 2, 0, -1, 0},   {"alpha_T", 0, 1, -3, -1},
        {"eta", 0, 0, 0, 0},       {"K_w", 1, -1, 2, 0},   {"phi2_0", 0, 0, 0, 0},   {"omega2_0", 0, 0, -1, 0},
    };
    REQUIRE(std::size(dims) == physical_keys().size());
    Physical si = bronze_bush();
    si.omega2_0 = 3.5;  // a nonzero initial velocity, so v0 is tested too
    si.h_U = LoadHistory{};
    si.h_U->kind = LoadHistory::Kind::Table;
    si.h_U->times = {0.0, 2e-3, 5e-3};
    si.h_U->values = {0.0, 1.0, 0.8};
    const Params ref = to_dimensionless(si);
    // Size of the old unit in new units: (m → mm, kg, s, K); (mm, tonne, s, K) as in FE codes
    // (N = t·mm/s²); (cm, g, ms, mK), an arbitrary consistent system.
    struct System {
        const char* name;
        double L, M, T, K;
    };
    for (const System u : {System{"mm-kg-s", 1e3, 1.0, 1.0, 1.0}, System{"mm-t-s", 1e3, 1e-3, 1.0, 1.0},
                           System{"cm-g-ms-mK", 1e2, 1e3, 1e3, 1e3}}) {
        INFO(u.name);
        Physical x = si;
        for (const Dim& d : dims)
            set_physical(x, d.name,
                         get_physical(si, d.name) * std::pow(u.L, d.L) * std::pow(u.M, d.M) * std::pow(u.T, d.T) *
                             std::pow(u.K, d.K));
        for (double& t : x.h_U->times) t *= u.T;
        const Params q = to_dimensionless(x);
        for (const char* n : {"eps", "omega1", "omega0_sq", "eta0", "gamma1", "kw", "Bi", "omega_t", "x0", "v0"}) {
            INFO(n);
            CHECK_THAT(get_param(q, n), WithinRel(get_param(ref, n), 1e-13));
        }
        REQUIRE(q.h_U.times.size() == 3);
        for (std::size_t i = 0; i < 3; ++i) CHECK_THAT(q.h_U.times[i], WithinAbs(ref.h_U.times[i], 1e-12));
        // The scales change by their own dimensions: P* as a pressure, t* as a time, T* as a temperature.
        const Scales a = scales(si), b = scales(x);
        CHECK_THAT(b.P_star, WithinRel(a.P_star * u.M / (u.L * u.T * u.T), 1e-13));
        CHECK_THAT(b.t_star, WithinRel(a.t_star * u.T, 1e-13));
        CHECK_THAT(b.T_star, WithinRel(a.T_star * u.K, 1e-13));
        CHECK_THAT(b.V_star, WithinRel(a.V_star * u.L / u.T, 1e-13));
    }
}

TEST_CASE("Round trip physical -> dimensionless -> physical", "[physical]") {
    Physical p = bronze_bush();
    p.omega2_0 = -4.0;
    p.h_U = LoadHistory{};
    p.h_U->kind = LoadHistory::Kind::Ramp;
    p.h_U->ramp = 1.5e-3;  // 1.5 ms rise
    const Params q = to_dimensionless(p);
    // Keep geometry and materials; the operating quantities the map is inverted for get
    // placeholders (their presence says which groups to recompute; the values are overwritten).
    Physical base = p;
    for (const char* n : {"Omega", "kappa", "V_min", "k2", "alpha_T", "a1", "eta", "K_w", "phi2_0", "omega2_0"})
        set_physical(base, n, 0.123);
    const Physical back = to_physical(q, base);
    for (const auto& k : physical_keys()) {
        INFO(k.name);
        CHECK_THAT(get_physical(back, k.name), WithinRel(get_physical(p, k.name), 1e-13));
    }
    REQUIRE(back.h_U);
    CHECK(back.h_U->kind == LoadHistory::Kind::Ramp);
    CHECK_THAT(back.h_U->ramp, WithinRel(1.5e-3, 1e-13));
    CHECK_THAT(q.h_U.ramp, WithinRel(1.5e-3 / scales(p).t_star, 1e-14));
}

TEST_CASE("Round trip dimensionless -> physical -> dimensionless at the paper's values", "[physical]") {
    // The paper's Figure 2a/3 set, realised with the bronze bush's geometry and materials.
    Params paper;
    paper.eps = 0.01;
    paper.omega1 = 2.5;
    paper.omega0_sq = 0.02;
    paper.eta0 = -2.0;
    paper.gamma1 = 1e-4;
    paper.Bi = 10.0;
    paper.omega_t = 4e-6;
    paper.kw = 1e-6;
    paper.x0 = -0.5;
    paper.v0 = 0.25;
    const Physical P = to_physical(paper, bronze_bush());
    const Params q = to_dimensionless(P);
    for (const char* n : {"eps", "omega1", "omega0_sq", "eta0", "gamma1", "kw", "Bi", "omega_t", "x0", "v0"}) {
        INFO(n);
        CHECK_THAT(get_param(q, n), WithinRel(get_param(paper, n), 1e-13));
    }
    // ω1 = 2.5 with this bush needs Ω ≈ 39.7 rad/s (379 rpm).
    CHECK_THAT(P.Omega, WithinRel(39.69, 1e-3));
    // The paper's thermal values γ1 = 0.2, ω̃ = 0.1 are reachable only with an absurd
    // diffusivity: t_T = t*/ω̃ = 1.26 ms, a1 = R1²/t_T ≈ 0.32 m²/s (steel: 1.2e-5 m²/s).
    Params hot = paper;
    hot.gamma1 = 0.2;
    hot.omega_t = 0.1;
    CHECK_THAT(to_physical(hot, bronze_bush()).a1, WithinRel(0.32, 2e-2));
    // γ1/ω̃ above (E1α1R1²f0Δφ)/(λ1(1 − 2ν)t*) ≈ 70 would need η < 0: no physical set exists.
    hot.omega_t = 1e-3;
    REQUIRE_THROWS_AS(to_physical(hot, bronze_bush()), ConfigError);
    try {
        to_physical(hot, bronze_bush());
    } catch (const ConfigError& e) {
        CHECK(e.key() == "physical.eta");
        CHECK_THAT(e.what(), Contains("0 <= eta <= 1"));
    }
}

TEST_CASE("Results back in units: p*P*, theta*T*, u*U0, tau*t*", "[physical]") {
    const Scales s = scales(bronze_bush());
    CHECK_THAT(s.pressure_Pa(1.25), WithinRel(1.25 * 42000.0 / 0.0104, 1e-14));
    CHECK_THAT(s.temperature_K(2.0), WithinRel(2.0 * 0.2e-6 / 3.12e-7, 1e-14));
    CHECK_THAT(s.wear_m(1e-3), WithinRel(2e-10, 1e-14));
    CHECK_THAT(s.time_s(100.0), WithinRel(100.0 * s.t_star, 1e-15));
    CHECK_THAT(s.time_s(100.0), WithinRel(0.0126006, 1e-5));  // τ = 100 is 12.6 ms
    CHECK_THAT(s.angular_velocity_rad_s(2.5), WithinRel(2.5 * 2e-3 / s.t_star, 1e-15));

    const auto u = [&](const char* n) { return result_unit(n, s); };
    CHECK(u("p_max").unit == "Pa");
    CHECK(u("p_mean").factor == s.P_star);
    CHECK(u("theta_final").unit == "K");
    CHECK(u("theta_max").factor == s.T_star);
    CHECK(u("wear_final").unit == "m");
    CHECK(u("wear_final").factor == 0.2e-6);
    CHECK(u("period").unit == "s");
    CHECK(u("period").factor == s.t_star);
    CHECK(u("v_impact_max").unit == "rad/s");
    CHECK(u("impact_energy").unit == "J/m");
    CHECK(u("impact_energy").factor == s.E_star);
    CHECK(u("phi").unit == "rad");
    CHECK(u("impacts").factor == 1.0);
    CHECK(u("stick_fraction").unit == "1");
    CHECK_FALSE(u("y").known);
}

TEST_CASE("V0 = Omega*R1 at or above V_min is an error naming physical.Omega and the side", "[physical]") {
    Physical p = bronze_bush();
    p.Omega = 150.0;  // V0 = 3 m/s > V_min = 2.4 m/s
    const std::string e = error_of(p);
    CHECK_THAT(e, Contains("physical.Omega = 150"));
    CHECK_THAT(e, Contains("V0 = Omega*R1 = 3 m/s is above physical.V_min = 2.4 m/s"));
    CHECK_THAT(e, Contains("Omega < V_min/R1 = 120 rad/s"));
    p.Omega = 120.0;  // V0 = V_min exactly
    CHECK_THAT(error_of(p), Contains("is equal to physical.V_min"));
    p.Omega = 119.0;
    CHECK(error_of(p).empty());
    CHECK_THAT(check_physical(bronze_bush()), Catch::Matchers::Equals(""));
    p.Omega = 150.0;
    CHECK_THAT(check_physical(p), Catch::Matchers::StartsWith("invalid_physical:Omega: Omega = 150: V0 = Omega*R1"));
}

TEST_CASE("Friction must stay positive: f0 = F0 - kappa*V0 > 0 and F0 - kappa*V_min > 0", "[physical]") {
    Physical p = bronze_bush();
    p.kappa = 0.2;  // f0 = 0.08 − 0.2·0.8 = −0.08
    CHECK_THAT(error_of(p), Contains("physical.kappa = 0.2: f0 = F0 - kappa*V0 = -0.08 is not positive"));
    CHECK_THAT(error_of(p), Contains("kappa < F0/V0 = 0.1 s/m"));
    p.kappa = 0.05;  // f0 = 0.04 > 0 but F0 − κVmin = 0.08 − 0.12 < 0
    CHECK_THAT(error_of(p), Contains("physical.kappa = 0.05: F0 - kappa*V_min = -0.04 is not positive"));
    p.kappa = 0.03;  // F0 − κVmin = 0.008 > 0
    CHECK(error_of(p).empty());
}

TEST_CASE("Each key's range is checked with its name, value and allowed range", "[physical]") {
    struct Case {
        const char* key;
        double value;
        const char* expect;
    };
    for (const Case c : {Case{"nu1", 0.5, "physical.nu1 = 0.5: out of range (allowed: 0 <= nu1 < 0.5)"},
                         Case{"nu1", -0.1, "physical.nu1 = -0.1: out of range (allowed: 0 <= nu1 < 0.5)"},
                         Case{"E1", 0.0, "physical.E1 = 0: out of range (allowed: E1 > 0)"},
                         Case{"R1", -0.02, "physical.R1 = -0.02: out of range (allowed: R1 > 0)"},
                         Case{"R2", 0.0, "physical.R2 = 0: out of range (allowed: R2 > 0)"},
                         Case{"B2", -1.0, "physical.B2 = -1: out of range (allowed: B2 > 0)"},
                         Case{"k2", -5.0, "physical.k2 = -5: out of range (allowed: k2 >= 0)"},
                         Case{"Delta_phi", 0.0, "physical.Delta_phi = 0: out of range (allowed: Delta_phi > 0)"},
                         Case{"U0", 0.0, "physical.U0 = 0: out of range (allowed: U0 > 0)"},
                         Case{"lambda1", 0.0, "physical.lambda1 = 0: out of range (allowed: lambda1 > 0)"},
                         Case{"a1", -1e-5, "physical.a1 = -1e-05: out of range (allowed: a1 > 0)"},
                         Case{"alpha_T", 0.0, "physical.alpha_T = 0: out of range (allowed: alpha_T > 0)"},
                         Case{"eta", 1.5, "physical.eta = 1.5: out of range (allowed: 0 <= eta <= 1)"},
                         Case{"K_w", -1e-15, "physical.K_w = -1e-15: out of range (allowed: K_w >= 0)"},
                         Case{"kappa", -1e-3, "physical.kappa = -0.001: out of range (allowed: kappa >= 0)"},
                         Case{"F0", 0.0, "physical.F0 = 0: out of range (allowed: F0 > 0)"},
                         Case{"R1", INFINITY, "physical.R1 = inf: not finite (allowed: R1 > 0, finite)"},
                         Case{"phi2_0", 3e-3, "physical.phi2_0 = 0.003: outside the clearance (allowed: |phi2_0| <= Delta_phi = 0.002 rad)"}}) {
        Physical p = bronze_bush();
        set_physical(p, c.key, c.value);
        INFO(c.key << " = " << c.value);
        CHECK(error_of(p) == c.expect);
    }
}

TEST_CASE("Missing keys: the mechanical group is required, the heat group is all or none", "[physical]") {
    Physical p = bronze_bush();
    p.V_min = Physical::kUnset;
    CHECK(error_of(p) == "physical.V_min: missing (required in [physical]) (allowed: V_min > 0 [m/s])");
    p = bronze_bush();
    p.a1 = p.alpha_T = Physical::kUnset;
    CHECK(error_of(p) == "physical.a1: missing (the heat keys alpha1, lambda1, a1, alpha_T, eta go together; given: "
                         "alpha1, lambda1, eta) (allowed: a1 > 0 [m^2/s])");
    // Without the heat group, gamma1/Bi/omega_t/kw/x0/v0 stay as the dimensionless base gives them.
    Params base;
    base.gamma1 = 0.2;
    base.Bi = 3.0;
    base.omega_t = 0.1;
    base.kw = 0.01;
    base.x0 = 0.25;
    base.v0 = 1.0;
    const Params q = to_dimensionless(mechanics_only(), base);
    CHECK(q.gamma1 == 0.2);
    CHECK(q.Bi == 3.0);
    CHECK(q.omega_t == 0.1);
    CHECK(q.kw == 0.01);
    CHECK(q.x0 == 0.25);
    CHECK(q.v0 == 1.0);
    CHECK_THAT(q.omega1, WithinRel(2.52013, 1e-5));
    CHECK(std::isnan(scales(mechanics_only()).T_star));
    CHECK(derived_params(mechanics_only()) == std::vector<std::string>{"eps", "omega1", "omega0_sq", "eta0"});
    CHECK(derived_params(bronze_bush()) == std::vector<std::string>{"eps", "omega1", "omega0_sq", "eta0", "gamma1",
                                                                     "Bi", "omega_t", "kw", "x0", "v0"});
}

TEST_CASE("The load history's times are seconds, mapped to tau = t/t*", "[physical]") {
    Physical p = bronze_bush();
    p.h_U = LoadHistory{};
    p.h_U->kind = LoadHistory::Kind::Table;
    p.h_U->times = {0.0, 1e-3, 4e-3};
    p.h_U->values = {0.0, 1.0, 0.5};
    const double ts = scales(p).t_star;
    const Params q = to_dimensionless(p);
    REQUIRE(q.h_U.kind == LoadHistory::Kind::Table);
    CHECK_THAT(q.h_U.times[1], WithinRel(1e-3 / ts, 1e-14));  // ≈ 7.936
    CHECK_THAT(q.h_U.times[2], WithinRel(31.7444, 1e-5));
    CHECK(q.h_U.values == std::vector<double>{0.0, 1.0, 0.5});
    p.h_U->times = {0.0, 2e-3, 1e-3};
    CHECK(error_of(p) == "physical.h_U.times = 0.001: out of range (allowed: strictly increasing times)");
    p.h_U->kind = LoadHistory::Kind::Ramp;
    p.h_U->ramp = 0.0;
    CHECK(error_of(p) == "physical.h_U.ramp = 0: out of range (allowed: ramp > 0 (the rise time in s))");
}

TEST_CASE("Names: get/set by key, unknown keys, sources of each model parameter", "[physical]") {
    CHECK(physical_keys().size() == 20);
    CHECK(is_physical_name("K_w"));
    CHECK_FALSE(is_physical_name("kw"));  // the dimensionless name is not a physical key
    // No physical name collides with a canonical model name (both share [uncertain.NAME]).
    for (const auto& n : physical_names()) CHECK_FALSE(is_scalar_param(n));
    Physical p;
    set_physical(p, "Omega", 12.0);
    CHECK(p.Omega == 12.0);
    CHECK(get_physical(p, "Omega") == 12.0);
    CHECK_THROWS_WITH(set_physical(p, "omega", 1.0), Contains("physical.omega = 1: unknown key"));
    CHECK(physical_sources("omega1").front() == "Omega");
    CHECK(physical_sources("kw").front() == "K_w");
    CHECK(physical_sources("eta0").front() == "V_min");
    CHECK(physical_sources("k").empty());
    CHECK(physical_range("nu1").allowed == "0 <= nu1 < 0.5");
    CHECK_FALSE(in_range(physical_range("nu1"), 0.5));
    CHECK_FALSE(physical_range("k").known);
    // model::param_range (used by uq::check_support for [uncertain.NAME]) knows the physical keys.
    CHECK(param_range("nu1").known);
    CHECK(param_range("nu1").hi == 0.5);
    CHECK(param_range("nu1").hi_open);
    CHECK(param_range("K_w").lo == 0.0);
    CHECK_FALSE(param_range("K_w").lo_open);
    const std::string d = describe_physical(bronze_bush());
    CHECK_THAT(d, Contains("Omega      = 40"));
    CHECK_THAT(d, Contains("rad/s"));
}

TEST_CASE("Per-sample mapping does not throw and reports the reason", "[physical]") {
    Params q;
    Physical p = bronze_bush();
    CHECK(try_apply_physical(p, q).empty());
    CHECK_THAT(q.omega1, WithinRel(2.52013, 1e-5));
    p.Omega = 200.0;
    const Params before = q;
    const std::string r = try_apply_physical(p, q);
    CHECK_THAT(r, Catch::Matchers::StartsWith("invalid_physical:Omega"));
    CHECK(q.omega1 == before.omega1);  // untouched on failure
}
