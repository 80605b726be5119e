// Bracketed root polishing used by both mechanics paths (internal header).
#pragma once

#include <cmath>
#include <limits>

namespace tribomc::solver::detail {

/// Find t in [l, r] with g(l) < 0 ≤ g(r) where g crosses zero, to adjacent doubles. Safeguarded
/// Anderson–Björck regula falsi with bisection fallback (superlinear, never leaves the bracket).
/// Returns the right end of the final bracket, so g(result) ≥ 0 (the event has happened).
/// `iters` receives the number of evaluations; at most max_iter (the caller reports a hit cap).
template <class G>
double bracket_root(G&& g, double l, double gl, double r, double gr, int& iters, int max_iter = 200) {
    iters = 0;
    if (gr == 0.0) {
        // still try to shrink towards the first point where g ≥ 0
    }
    int side = 0;
    while (iters < max_iter) {
        const double width = r - l;
        if (!(width > 2.0 * std::numeric_limits<double>::epsilon() * std::max(std::fabs(l), std::fabs(r))) ||
            width <= std::numeric_limits<double>::min())
            break;
        double m;
        if (iters % 4 == 3) {
            m = 0.5 * (l + r);  // guaranteed progress every fourth step
        } else {
            m = r - gr * (r - l) / (gr - gl);
            if (!(m > l && m < r)) m = 0.5 * (l + r);
        }
        if (m == l || m == r) {
            m = 0.5 * (l + r);
            if (m == l || m == r) break;
        }
        const double gm = g(m);
        ++iters;
        if (gm >= 0.0) {
            r = m;
            gr = gm;
            if (side == +1) gl *= 0.5;  // Illinois-type damping of the retained end
            side = +1;
        } else {
            l = m;
            gl = gm;
            if (side == -1) gr *= 0.5;
            side = -1;
        }
    }
    return r;
}

}  // namespace tribomc::solver::detail
