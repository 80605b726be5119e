// The velocity-weakening friction law Ψ(v) of paper eq. 17 (MODEL.md "Friction law").
#pragma once

#include "tribomc/model/params.hpp"

namespace tribomc::model {

/// Friction branches of eq. 17 as functions of the bush velocity v (slip velocity ω1 − v).
///  A: v < ω1η0                 Ψ = 1 + εω1η0   (saturated, s = +1)
///  B: ω1η0 < v < ω1            Ψ = 1 + εv      (s = +1)
///  C: ω1 < v < ω1(2 − η0)      Ψ = 1 + 2εω1 − εv (s = −1)
///  D: v > ω1(2 − η0)           Ψ = 1 + εω1η0   (saturated, s = −1)
enum class Branch { A, B, C, D };

struct Friction {
    double eps, omega1, eta0;
    explicit Friction(const Params& p) : eps(p.eps), omega1(p.omega1), eta0(p.eta0) {}
    Friction(double eps_, double omega1_, double eta0_) : eps(eps_), omega1(omega1_), eta0(eta0_) {}

    /// Ψ(v) = 1 + ε(ω1 − min(|ω1 − v|, ω1(1 − η0)))  (eq. 17, continuous form).
    double Psi(double v) const;
    /// The signed friction factor sgn(ω1 − v)·Ψ(v) of eq. 16 (0 at v = ω1: stick is handled apart).
    double force_factor(double v) const;
    /// Kink velocities ω1η0 (lower) and ω1(2 − η0) (upper).
    double v_low() const { return omega1 * eta0; }
    double v_high() const { return omega1 * (2.0 - eta0); }
    /// Branch containing v; at a kink the branch is chosen by the direction of motion `dir`
    /// (+1: the branch above v, −1: the branch below).
    Branch branch(double v, int dir = 0) const;
    /// On branch b, sgn·Ψ = c0 + c1·v (linear). Returns {c0, c1}.
    void linear_coeffs(Branch b, double& c0, double& c1) const;
};

}  // namespace tribomc::model
