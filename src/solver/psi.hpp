// The heat modes' response to the collocation step's flux bases (internal header; used by
// heat_coupling.cpp, tested in tests/solver/test_colloc.cpp).
#pragma once

#include <gsl/gsl_sf_dawson.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace tribomc::solver::detail {

constexpr double kPsiDead = 40.0;  // from here on the asymptotic series (e^{−40} ≈ 4e-18)

// The kernel's response to the collocation path's flux bases: ψ_α(x) = ∫₀¹ e^{−x(1−t)}·t^α dt, so
// that a mode of rate λ driven by (u/hs)^α on (0, Δ) gains Δ·(Δ/hs)^α·ψ_α(λΔ). Basis b = 0: α_m = m
// (ψ_m = m!·φ_{m+1}(−x)); b = 1 (the half basis of the first step after an event, a polynomial in
// √(u/hs)): α_m = m/2. For every α
//   ψ_{α+1} = (1 − (α+1)·ψ_α)/x                        (forward; stable for x ≥ 1),
//   ψ_α = Σ_i (−x)^i·Γ(α+1)/Γ(α+i+2)                   (x < 1: kPsiTaylor terms, < 1e-17),
//   ψ_α ~ Σ_i (−1)^i·α(α−1)…(α−i+1)/x^{i+1}            (x ≥ kPsiDead: exact to e^{−x} for integer α,
//                                                      where it ends at i = α; for half-integer α
//                                                      asymptotic, kPsiAsym terms: < 1e-16 relative
//                                                      at x = 40),
// and the half chain starts from ψ_{−1/2}(x) = 2·D(√x)/√x (D: Dawson's integral), ψ_{1/2} =
// (1 − D(√x)/√x)/x.
// Dawson's integral D(y) = e^{−y²}∫₀^y e^{t²} dt for the half chain's base, ~15× cheaper than
// gsl_sf_dawson (which costs ~640 instructions a call, 14 % of a Figure 3 sample's): on [1, 8)
// Chebyshev series of 14 terms on panels of width 1/2 (their coefficients fall below 3e-16 by
// the 13th), fitted once to GSL at the Chebyshev points; from 8 on the asymptotic series
// D(y) = (1/2y)·Σ_k (2k−1)!!/(2y²)^k (16 terms: < 2e-16 relative at y = 8); below 1 GSL.
inline double dawson(double y) {
    constexpr int kPanels = 14, kCoef = 14;
    struct Tab {
        double c[kPanels][kCoef];
        Tab() {
            // The DCT's sums in long double (in double their round-off, ~3e-16 per coefficient,
            // summed to 3e-15); its cosines in double (long double ones cost 3 M instructions).
            const double pi = 3.141592653589793;
            double cs[kCoef][kCoef];  // cos(π·j·(k + 1/2)/N)
            for (int j = 0; j < kCoef; ++j)
                for (int k = 0; k < kCoef; ++k) cs[j][k] = std::cos(pi * ((j * (2 * k + 1)) % (4 * kCoef)) / (2 * kCoef));
            for (int p = 0; p < kPanels; ++p) {
                double f[kCoef];
                for (int k = 0; k < kCoef; ++k) f[k] = gsl_sf_dawson(1.25 + 0.5 * p + 0.25 * cs[1][k]);
                for (int j = 0; j < kCoef; ++j) {
                    long double a = 0.0L;
                    for (int k = 0; k < kCoef; ++k) a += static_cast<long double>(f[k]) * cs[j][k];
                    c[p][j] = static_cast<double>((j == 0 ? 1.0L : 2.0L) * a / kCoef);
                }
            }
        }
    };
    if (!(y >= 1.0)) return gsl_sf_dawson(y);
    if (y >= 8.0) {
        const double r = 1.0 / (2.0 * y * y);
        double s = 1.0, t = 1.0;
        for (int k = 1; k <= 16; ++k) {
            t *= (2 * k - 1) * r;
            s += t;
        }
        return s / (2.0 * y);
    }
    static const Tab T;
    const int p = std::min(kPanels - 1, static_cast<int>((y - 1.0) * 2.0));
    const double t = 4.0 * (y - 1.25 - 0.5 * p), t2 = 2.0 * t;  // in [−1, 1]
    const double* c = T.c[p];
    double b1 = 0.0, b2 = 0.0;
    for (int j = kCoef - 1; j > 0; --j) {
        const double b0 = c[j] + t2 * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    return c[0] + t * b1 - b2;
}

constexpr int kPsiMax = 13;     // m ≤ 12
constexpr int kPsiTaylor = 19;  // = KernelCoupling::kTerms (the prefix power sums' rows)
constexpr int kPsiAsym = 20;    // ≤ kMaxDeg + 1: the suffix sums' rows are m ≤ kMaxDeg + 1
struct PsiTables {
    double taylor[2][kPsiMax][kPsiTaylor];
    double asym[2][kPsiMax][kPsiAsym];
    int nasym[2][kPsiMax];
    PsiTables() {
        for (int b = 0; b < 2; ++b)
            for (int m = 0; m < kPsiMax; ++m) {
                const long double a = b ? 0.5L * m : static_cast<long double>(m);
                long double t = 1.0L;  // Γ(α+1)/Γ(α+i+2) = 1/((α+1)…(α+i+1))
                for (int i = 0; i < kPsiTaylor; ++i) {
                    t /= a + i + 1;
                    taylor[b][m][i] = static_cast<double>(t);
                }
                long double f = 1.0L;  // (−1)^i·α(α−1)…(α−i+1)
                nasym[b][m] = b && (m % 2) ? kPsiAsym : m + 1;
                for (int i = 0; i < kPsiAsym; ++i) {
                    asym[b][m][i] = i < nasym[b][m] ? static_cast<double>(f) : 0.0;
                    f *= -(a - i);
                }
            }
    }
};
inline const PsiTables& psi_tables() {
    static const PsiTables t;
    return t;
}
// The basis variable for an offset ratio Δ/hs: the flux basis is x^m, x = Δ/hs or √(Δ/hs) (half),
// i.e. (Δ/hs)^{α_m}.
inline double basis_x(bool half, double ratio) { return half ? std::sqrt(ratio) : ratio; }

// ψ_{α_m}(x), m = 0..deg, of one mode (out), and e^{−x} (*e).
inline void psi_mode(double x, bool half, int deg, double* out, double* e) {
    *e = x < 745.0 ? std::exp(-x) : 0.0;
    if (x < 1.0) {
        const PsiTables& T = psi_tables();
        for (int m = 0; m <= deg; ++m) {
            const double* c = T.taylor[half][m];
            double s = 0.0;
            for (int i = kPsiTaylor; i-- > 0;) s = s * (-x) + c[i];
            out[m] = s;
        }
        return;
    }
    const double r = 1.0 / x;
    double pi = (1.0 - *e) * r, ph = 0.0;
    if (half) {
        const double y = std::sqrt(x);
        ph = (1.0 - dawson(y) / y) * r;
    }
    out[0] = pi;
    for (int m = 1; m <= deg; ++m) {
        if (half && m % 2) {
            if (m > 1) ph = (1.0 - 0.5 * m * ph) * r;  // ψ_{m/2} from ψ_{m/2 − 1}
            out[m] = ph;
        } else {
            const int k = half ? m / 2 : m;
            pi = (1.0 - k * pi) * r;
            out[m] = pi;
        }
    }
}

// ψ_{α_m} for m = 0..deg over n modes with x ≥ 1 (mode-parallel), one column at a time:
// col(m, ψ_m) with ψ_m an array over the modes. e = e^{−x}, r = 1/x; wi, wh: work (n each).
template <class Col>
void psi_columns(int n, const double* x, const double* r, const double* e, bool half, int deg, double* wi, double* wh,
                 Col&& col) {
    using CMap = Eigen::Map<const Eigen::ArrayXd>;
    const CMap rv(r, n), ev(e, n);
    Eigen::Map<Eigen::ArrayXd> pi(wi, n), ph(wh, n);
    pi = (1.0 - ev) * rv;
    if (half)
        for (int j = 0; j < n; ++j) {
            const double y = std::sqrt(x[j]);
            wh[j] = (1.0 - dawson(y) / y) * r[j];
        }
    col(0, pi);
    for (int m = 1; m <= deg; ++m) {
        if (half && m % 2) {
            if (m > 1) ph = (1.0 - 0.5 * m * ph) * rv;
            col(m, ph);
        } else {
            const double k = half ? m / 2 : m;
            pi = (1.0 - k * pi) * rv;
            col(m, pi);
        }
    }
}

// ψ_{α_m}(x) for x ≥ kPsiDead by the asymptotic series (one mode; heat_coupling.cpp sums the
// same series over the modes with suffix sums of w/λ^i).
inline double psi_asym(double x, bool half, int m) {
    const PsiTables& T = psi_tables();
    double s = 0.0;
    for (int i = T.nasym[half][m]; i-- > 0;) s += T.asym[half][m][i] * std::pow(x, -(i + 1));
    return s;
}

}  // namespace tribomc::solver::detail
