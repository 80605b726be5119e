#include "tribomc/model/friction.hpp"

#include <algorithm>
#include <cmath>

namespace tribomc::model {

double Friction::Psi(double v) const {
    // eq. 17 in its continuous form (MODEL.md): 1 + ε(ω1 − min(|ω1 − v|, ω1(1 − η0))).
    return 1.0 + eps * (omega1 - std::min(std::fabs(omega1 - v), omega1 * (1.0 - eta0)));
}

double Friction::force_factor(double v) const {
    if (v < omega1) return Psi(v);
    if (v > omega1) return -Psi(v);
    return 0.0;
}

Branch Friction::branch(double v, int dir) const {
    const double lo = v_low(), hi = v_high();
    auto pick = [&](double x) {
        if (x < lo) return Branch::A;
        if (x < omega1) return Branch::B;
        if (x < hi) return Branch::C;
        return Branch::D;
    };
    if (dir == 0) return pick(v);
    // At a kink, decide by the side the motion goes to.
    if (v == lo) return dir > 0 ? Branch::B : Branch::A;
    if (v == omega1) return dir > 0 ? Branch::C : Branch::B;
    if (v == hi) return dir > 0 ? Branch::D : Branch::C;
    return pick(v);
}

void Friction::linear_coeffs(Branch b, double& c0, double& c1) const {
    switch (b) {
        case Branch::A: c0 = 1.0 + eps * omega1 * eta0; c1 = 0.0; return;          // s = +1
        case Branch::B: c0 = 1.0; c1 = eps; return;                                // s = +1, Ψ = 1 + εv
        case Branch::C: c0 = -(1.0 + 2.0 * eps * omega1); c1 = eps; return;         // s = −1, Ψ = 1 + 2εω1 − εv
        case Branch::D: c0 = -(1.0 + eps * omega1 * eta0); c1 = 0.0; return;        // s = −1
    }
}

}  // namespace tribomc::model
