// Closed-form flow of one friction branch with constant pressure (issue 2, item 4).
//
// On a branch of eq. 17 with p constant, eq. 16 is linear with constant coefficients:
//     φ̈ = −ω0²·φ + β·φ̇ + f,   β = c1·p,  f = c0·p   (Friction::linear_coeffs).
// With α = β/2 and Ω² = ω0² − α², and the entire functions C(t) = cos(Ωt), S(t) = sin(Ωt)/Ω
// (cosh/sinh for Ω² < 0, 1 and t for Ω² = 0), E(t) = e^{αt}, the solution from (φ0, v0) is
//     v(t)  = E·[v0·C + (a0 − α·v0)·S]
//     a(t)  = E·[a0·C + (α(a0 − α·v0) − Ω²·v0)·S]
//     φ(t) − φ0 = v0·E·S + (f − ω0²·φ0)·J(t),   J = ∫0^t E·S = (1 − E(C − αS))/ω0²
// where J is summed from its Taylor series (J'' = 2αJ' − ω0²J + 1) when ω0²t² < 1, so the
// displacement is accurate to round-off relative to itself even for tiny flights (chatter) and for
// ω0 = 0 or repeated roots. v and a are of the form E·(P·C + Q·S), whose zeros are known in closed
// form: they bracket every extremum of φ and v, so no root of φ = ±1 or v = const can be missed,
// grazing included (a turning point at a stop is an endpoint of a monotone interval).
#pragma once

#include <vector>

namespace tribomc::solver {

class LinearFlow {
public:
    LinearFlow() = default;
    LinearFlow(double omega0_sq, double beta, double f, double phi0, double v0);

    /// Displacement φ(t) − φ0, velocity and acceleration at time t ≥ 0 after the start.
    void eval(double t, double& dphi, double& v, double& a) const;
    double dphi(double t) const;
    double velocity(double t) const;
    double acceleration(double t) const;

    /// Zeros of v(t) (turning points of φ) and of a(t) (extrema of v) in (0, H], ascending.
    void zeros_velocity(double H, std::vector<double>& out) const;
    void zeros_acceleration(double H, std::vector<double>& out) const;

    /// Longest segment for which E, cosh and sinh stay far from overflow and the displacement keeps
    /// full relative accuracy (callers split longer intervals).
    double max_segment() const;

    double phi0() const { return phi0_; }
    double v0() const { return v0_; }
    double a0() const { return a0_; }

private:
    void cs(double t, double& E, double& C, double& S) const;
    double J(double t, double E, double C, double S) const;
    static void zeros_PQ(double P, double Q, double Om2, double H, std::vector<double>& out);

    double w2_ = 0, beta_ = 0, f_ = 0, phi0_ = 0, v0_ = 0;
    double a0_ = 0, alpha_ = 0, Om2_ = 0, w_ = 0;
    double qv_ = 0;  // coefficient of S in v/E
    double qa_ = 0;  // coefficient of S in a/E
};

}  // namespace tribomc::solver
