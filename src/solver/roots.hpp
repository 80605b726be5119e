// Bracketed root polishing used by both mechanics paths (internal header).
#pragma once

#include <cmath>
#include <limits>

namespace tribomc::solver::detail {

/// Iteration caps of the root finders below (docs/hardening.md "bounds"). A bracket that is not
/// closed to adjacent doubles within the cap sets `*capped` (when given): the caller ends the
/// sample as failed with reason `root_cap` instead of using an unpolished root.
constexpr int kRootMaxIter = 200;
constexpr int kRootNewtonMaxIter = 100;

/// Find t in [l, r] with g(l) < 0 ≤ g(r) where g crosses zero, to adjacent doubles. Safeguarded
/// Anderson–Björck regula falsi with bisection fallback (superlinear, never leaves the bracket).
/// Returns the right end of the final bracket, so g(result) ≥ 0 (the event has happened).
/// `iters` receives the number of evaluations; at most max_iter. `*capped` (if non-null) is set to
/// whether the cap ended the search before the bracket closed.
template <class G>
double bracket_root(G&& g, double l, double gl, double r, double gr, int& iters, int max_iter = kRootMaxIter,
                    bool* capped = nullptr) {
    iters = 0;
    bool closed = false;
    if (gr == 0.0) {
        // still try to shrink towards the first point where g ≥ 0
    }
    int side = 0;
    while (iters < max_iter) {
        const double width = r - l;
        if (!(width > 2.0 * std::numeric_limits<double>::epsilon() * std::max(std::fabs(l), std::fabs(r))) ||
            width <= std::numeric_limits<double>::min()) {
            closed = true;
            break;
        }
        double m;
        if (iters % 4 == 3) {
            m = 0.5 * (l + r);  // guaranteed progress every fourth step
        } else {
            m = r - gr * (r - l) / (gr - gl);
            if (!(m > l && m < r)) m = 0.5 * (l + r);
        }
        if (m == l || m == r) {
            m = 0.5 * (l + r);
            if (m == l || m == r) {
                closed = true;  // l and r are adjacent doubles
                break;
            }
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
    if (capped) *capped = !closed;
    return r;
}

}  // namespace tribomc::solver::detail

namespace tribomc::solver::detail {

/// As bracket_root, for a g with a cheap derivative: `gd(t, dg)` returns g(t) and sets dg = g'(t).
/// Newton steps from the better end while they stay inside the bracket and shrink it fast enough,
/// bisection otherwise (Numerical Recipes' rtsafe idea); returns the right end (g ≥ 0). At most
/// max_iter evaluations in the Newton phase, then at most kRootMaxIter in the bracket_root finish;
/// `*capped` as for bracket_root.
template <class GD>
double bracket_root_newton(GD&& gd, double l, double gl, double r, double gr, int& iters,
                           int max_iter = kRootNewtonMaxIter, bool* capped = nullptr) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    iters = 0;
    if (capped) *capped = false;
    double x = (std::fabs(gl) < std::fabs(gr)) ? l : r;
    double dg = 0.0;
    double gx = gd(x, dg);
    ++iters;
    double dx_old = r - l, dx = dx_old;
    bool converged = false;
    while (iters < max_iter) {
        if (gx == 0.0) return x;  // an exact zero: g(x) ≥ 0 and the crossing is here
        const double width = r - l;
        if (!(width > 2.0 * eps * std::max(std::fabs(l), std::fabs(r))) || width <= std::numeric_limits<double>::min())
            break;
        const bool newton_ok = dg != 0.0 && std::isfinite(dg);
        if (newton_ok && std::fabs(gx / dg) <= 2.0 * eps * std::fabs(x)) {
            converged = true;  // the Newton step is below round-off
            break;
        }
        double xn = newton_ok ? x - gx / dg : 0.5 * (l + r);
        if (!newton_ok || !(xn > l && xn < r) || std::fabs(2.0 * gx) > std::fabs(dx_old * dg))
            xn = 0.5 * (l + r);  // bisection when Newton leaves the bracket or converges slowly
        if (xn == l || xn == r) break;
        dx_old = dx;
        dx = xn - x;
        x = xn;
        gx = gd(x, dg);
        ++iters;
        if (gx >= 0.0) {
            r = x;
            gr = gx;
        } else {
            l = x;
            gl = gx;
        }
        if (std::fabs(dx) <= 4.0 * eps * std::fabs(x)) {
            converged = true;
            break;
        }
    }
    if (converged) {
        // One probe on the other side of x closes the bracket to one ulp.
        const double probe = gx >= 0.0 ? std::nextafter(x, l) : std::nextafter(x, r);
        double d2;
        const double gp = gd(probe, d2);
        ++iters;
        if (gx >= 0.0 && gp < 0.0) return x;
        if (gx < 0.0 && gp >= 0.0) return probe;
        if (gx >= 0.0) {
            r = x;
            gr = gx;
        } else {
            l = x;
            gl = gx;
        }
        if (gp >= 0.0) {
            r = probe;
            gr = gp;
        } else {
            l = probe;
            gl = gp;
        }
    }
    // Not closed by Newton (rare): finish on the remaining bracket without derivatives.
    int more = 0;
    auto g = [&](double t) {
        double d;
        return gd(t, d);
    };
    r = bracket_root(g, l, gl, r, gr, more, kRootMaxIter, capped);
    iters += more;
    return r;
}

}  // namespace tribomc::solver::detail
