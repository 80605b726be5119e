#!/usr/bin/python3
"""A fair scipy implementation of the bush-shaft model with frictional heat and wear (issue 3
item 8), to measure what the C++ solver gains.

Same model as MODEL.md (slip, Filippov stick at v = omega1, impacts at phi = +-1, friction kinks,
the Robin heat problem in the shaft, Archard wear), written the way a careful Python user would:
  - radial heat equation by Chebyshev collocation in s = r^2 (theta is even in r; spectral
    accuracy for p and theta(1,.) alike, no tail model needed), the Robin row eliminated, so the
    coupled p = P0/(1 - kappa*g) is solved exactly (as in the C++ couplings);
  - scipy.integrate.solve_ivp with a stiff implicit method (Radau by default, BDF/LSODA on request)
    and the ANALYTIC Jacobian of the full coupled system;
  - events located by solve_ivp on its dense output (impacts, reaching v = omega1 with the
    Filippov stick test, stick release, friction kinks), each a terminal event followed by a
    restart with the new state (the friction branch is a discrete state, never sign(omega1 - v)).
Limits (not needed for the Figure 3 scene; the script stops with an error if they occur): the
step load h_U = 1 only, no chatter accumulation / rest at a stop, no contact loss.

Usage (from the repository root, after building tribomc):
  /usr/bin/python3 bench/scipy_baseline.py [--tribomc build/tribomc] [--scene SCENE] [--set K=V]...
        [--scan] [--points N] [--rtol R] [--method Radau] [--rounds R] [--warm W] [--cpp-set K=V]...
  --scan   scan Chebyshev points x rtol, write bench/scipy_scan.csv, and pick the loosest
           setting whose errors (MODEL.md's norm, against the C++ reference) are at most those
           of the C++ default settings; then time that setting and the C++ default in one run.
Without --scan: time --points/--rtol against the C++ default.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# ---------------------------------------------------------------- parameters and friction law


class Params:
    def __init__(self, d):
        self.eps = d["eps"]
        self.w1 = d["omega1"]
        self.w0sq = d["omega0_sq"]
        self.eta0 = d["eta0"]
        self.k = d["k"]
        self.g1 = d["gamma1"]
        self.kw = d["kw"]
        self.Bi = d["Bi"]
        self.wt = d["omega_t"]
        self.x0 = d["x0"]
        self.v0 = d["v0"]
        if d.get("h_U", 1.0) != 1.0:
            raise SystemExit("scipy baseline: only the unit step load h_U = 1 is implemented")


# Friction branches (regions of v) with their kinks: 0: v < w1*eta0, 1: w1*eta0 < v < w1 (A),
# 2: w1 < v < w1*(2 - eta0) (B), 3: v beyond. On each branch sgn(w1 - v)*Psi(v) = c0 + c1*v.
def branch_bounds(P):
    return [-math.inf, P.w1 * P.eta0, P.w1, P.w1 * (2.0 - P.eta0), math.inf]


def branch_of(P, v, going_up):
    b = branch_bounds(P)
    for i in range(4):
        if b[i] < v < b[i + 1]:
            return i
        if v == b[i + 1]:
            return i + 1 if going_up else i
    return 3


def friction(P, br, v):
    """(sgn, Psi, dPsi/dv) on branch br."""
    sgn = 1.0 if br <= 1 else -1.0
    if br in (0, 3):
        return sgn, 1.0 + P.eps * P.w1 * P.eta0, 0.0
    # |w1 - v| < w1 (1 - eta0): Psi = 1 + eps (w1 - |w1 - v|)
    return sgn, 1.0 + P.eps * (P.w1 - sgn * (P.w1 - v)), P.eps * sgn


# ---------------------------------------------------------------- Chebyshev collocation in s = r^2


def cheb(N):
    """Chebyshev-Gauss-Lobatto points on [-1, 1] (descending) and the differentiation matrix."""
    x = np.cos(np.pi * np.arange(N + 1) / N)
    c = np.ones(N + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(N + 1)
    X = np.tile(x, (N + 1, 1)).T
    dX = X - X.T
    D = np.outer(c, 1.0 / c) / (dX + np.eye(N + 1))
    D -= np.diag(D.sum(axis=1))
    return x, D


def clenshaw_curtis(N):
    """Weights for int_{-1}^{1} f on the Chebyshev-Lobatto points."""
    theta = np.pi * np.arange(N + 1) / N
    w = np.zeros(N + 1)
    v = np.ones(N - 1)
    if N % 2 == 0:
        w[0] = w[N] = 1.0 / (N * N - 1)
        for k in range(1, N // 2):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
        v -= np.cos(N * theta[1:-1]) / (N * N - 1)
    else:
        w[0] = w[N] = 1.0 / (N * N)
        for k in range(1, (N - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
    w[1:-1] = 2.0 * v / N
    return w


class Heat:
    """theta_tau = wt (4 s theta_ss + 4 theta_s) on s in [0, 1]; at s = 1: 2 theta_s + Bi theta = F,
    F = (gamma1/wt) Q. Unknowns theta at the N points s < 1; theta(1) eliminated:
    theta(1) = beta F - d.theta.  p_th = int_0^1 theta ds = c.theta + kappa_F F."""

    def __init__(self, P, N):
        x, Dx = cheb(N)
        s = (x + 1.0) / 2.0  # s[0] = 1 (boundary), s[N] = 0
        D = 2.0 * Dx
        D2 = D @ D
        L = P.wt * (4.0 * s[:, None] * D2 + 4.0 * D)
        beta = 1.0 / (2.0 * D[0, 0] + P.Bi)
        d = 2.0 * D[0, 1:] * beta
        self.A = L[1:, 1:] - np.outer(L[1:, 0], d)
        self.b = L[1:, 0] * beta
        w = clenshaw_curtis(N) / 2.0  # ds = dx/2
        self.c = w[1:] - w[0] * d
        self.kF = w[0] * beta
        self.beta = beta
        self.d = d
        self.n = N
        self.Fscale = P.g1 / P.wt

    def theta1(self, th, F):
        return self.beta * F - self.d @ th


# ---------------------------------------------------------------- the coupled system


class Model:
    def __init__(self, P, N):
        self.P = P
        self.H = Heat(P, N)
        self.n = 2 + N + (1 if P.kw != 0.0 else 0)
        self.wear = P.kw != 0.0
        self.nfev = self.njev = self.nlu = 0

    def pressure(self, y, g):
        """p, and the factor 1/(1 - kappa g) (p = P0/(1 - kappa g))."""
        H = self.H
        th = y[2:2 + H.n]
        u = y[-1] if self.wear else 0.0
        P0 = 1.0 - u + H.c @ th
        kap = H.kF * H.Fscale
        den = 1.0 - kap * g
        p = P0 / den
        if p <= 0.0:
            raise RuntimeError("contact loss: not implemented in the scipy baseline")
        return p, den, kap

    def rhs_slip(self, br):
        P, H = self.P, self.H
        n = H.n

        def f(t, y):
            v = y[1]
            sgn, psi, _ = friction(P, br, v)
            slip = sgn * (P.w1 - v)  # |w1 - v|
            g = psi * slip
            p, _, _ = self.pressure(y, g)
            F = H.Fscale * g * p
            dy = np.empty_like(y)
            dy[0] = v
            dy[1] = -P.w0sq * y[0] + sgn * psi * p
            dy[2:2 + n] = H.A @ y[2:2 + n] + H.b * F
            if self.wear:
                dy[-1] = P.kw * slip * p
            return dy

        def jac(t, y):
            v = y[1]
            sgn, psi, dpsi = friction(P, br, v)
            slip = sgn * (P.w1 - v)
            g = psi * slip
            dg = dpsi * slip - psi * sgn
            p, den, kap = self.pressure(y, g)
            # dp/dy
            dp = np.zeros(self.n)
            dp[2:2 + n] = H.c / den
            dp[1] = p * kap * dg / den
            if self.wear:
                dp[-1] = -1.0 / den
            J = np.zeros((self.n, self.n))
            J[0, 1] = 1.0
            J[1, 0] = -P.w0sq
            J[1, :] += sgn * psi * dp
            J[1, 1] += sgn * dpsi * p
            dF = H.Fscale * (g * dp)
            dF[1] += H.Fscale * dg * p
            J[2:2 + n, :] += np.outer(H.b, dF)
            J[2:2 + n, 2:2 + n] += H.A
            if self.wear:
                J[-1, :] += P.kw * slip * dp
                J[-1, 1] += -P.kw * sgn * p
            return J

        return f, jac

    def rhs_stick(self):
        P, H = self.P, self.H
        n = H.n

        def f(t, y):
            dy = np.zeros_like(y)
            dy[0] = P.w1
            dy[2:2 + n] = H.A @ y[2:2 + n]
            return dy

        def jac(t, y):
            J = np.zeros((self.n, self.n))
            J[2:2 + n, 2:2 + n] = H.A
            return J

        return f, jac

    def observe(self, y, mode, br):
        """p, theta(1), wear."""
        if mode == "stick":
            g = 0.0
        else:
            sgn, psi, _ = friction(self.P, br, y[1])
            g = psi * sgn * (self.P.w1 - y[1])
        p, _, _ = self.pressure(y, g)
        th1 = self.H.theta1(y[2:2 + self.H.n], self.H.Fscale * g * p)
        return p, th1, (y[-1] if self.wear else 0.0)


def simulate(P, N, rtol, atol, T, grid, method="Radau"):
    """Integrate [0, T]; series p, theta(1), wear on `grid`; events (tau, kind)."""
    M = Model(P, N)
    y = np.zeros(M.n)
    y[0], y[1] = P.x0, P.v0
    t = 0.0
    events = []
    out = {"p": [], "theta": [], "wear": []}
    gi = 0
    mode = "slip"
    br = branch_of(P, P.v0, True)
    if abs(P.x0) == 1.0 and P.v0 * P.x0 > 0.0:
        y[1] = -P.k * P.v0
        events.append((0.0, "impact"))
        br = branch_of(P, y[1], False)
    # at tau = 0: the initial state (p = h_U = 1, theta = 0; the collocated boundary value has a
    # feed-through of the flux that only applies for tau > 0)
    while gi < len(grid) and grid[gi] <= 0.0:
        out["p"].append(1.0)
        out["theta"].append(0.0)
        out["wear"].append(0.0)
        gi += 1
    stick_cap = 1.0 + P.eps * P.w1
    nev = 0
    while t < T:
        if mode == "slip":
            f, jac = M.rhs_slip(br)
            b = branch_bounds(P)
            evs = []

            def ev_plus(t, y):
                return y[0] - 1.0

            ev_plus.terminal, ev_plus.direction = True, 1

            def ev_minus(t, y):
                return y[0] + 1.0

            ev_minus.terminal, ev_minus.direction = True, -1
            evs += [ev_plus, ev_minus]
            lo, hi = b[br], b[br + 1]
            if math.isfinite(hi):
                def ev_hi(t, y, hi=hi):
                    return y[1] - hi
                ev_hi.terminal, ev_hi.direction = True, 1
                evs.append(ev_hi)
            if math.isfinite(lo):
                def ev_lo(t, y, lo=lo):
                    return y[1] - lo
                ev_lo.terminal, ev_lo.direction = True, -1
                evs.append(ev_lo)
        else:
            f, jac = M.rhs_stick()

            def ev_release(t, y):
                p, _, _ = M.pressure(y, 0.0)
                return stick_cap * p - abs(P.w0sq * y[0])

            ev_release.terminal, ev_release.direction = True, -1

            def ev_stop(t, y):
                return y[0] - 1.0

            ev_stop.terminal, ev_stop.direction = True, 1
            evs = [ev_release, ev_stop]
        t_eval = [g for g in grid[gi:] if g > t]
        sol = solve_ivp(f, (t, T), y, method=method, jac=jac, rtol=rtol, atol=atol, events=evs,
                        t_eval=t_eval if t_eval else None)
        M.nfev += sol.nfev
        M.njev += sol.njev
        M.nlu += sol.nlu
        if sol.status < 0:
            raise RuntimeError("solve_ivp failed: " + sol.message)
        for k in range(len(sol.t)):
            if gi < len(grid) and abs(sol.t[k] - grid[gi]) <= 1e-12 * max(1.0, grid[gi]):
                pp, th, w = M.observe(sol.y[:, k], mode, br)
                out["p"].append(pp)
                out["theta"].append(th)
                out["wear"].append(w)
                gi += 1
        if sol.status == 0:
            t = T
            break
        # which event
        which = [i for i, te in enumerate(sol.t_events) if len(te)]
        i = which[0]
        te = sol.t_events[i][0]
        ye = sol.y_events[i][0].copy()
        t, y = te, ye
        nev += 1
        if nev > 100000:
            raise RuntimeError("event cap (chatter is not implemented in the scipy baseline)")
        if mode == "slip":
            kind = evs[i].__name__
            if kind in ("ev_plus", "ev_minus"):
                y[0] = 1.0 if kind == "ev_plus" else -1.0
                y[1] = -P.k * y[1]
                if abs(y[1]) < 1e-6:
                    raise RuntimeError("chatter at a stop: not implemented in the scipy baseline")
                events.append((t, "impact"))
                br = branch_of(P, y[1], y[1] > 0)
            else:
                lvl = b[br + 1] if kind == "ev_hi" else b[br]
                y[1] = lvl
                if lvl == P.w1:
                    pp, _, _ = M.pressure(y, 0.0)
                    if abs(P.w0sq * y[0]) <= stick_cap * pp:
                        mode = "stick"
                        events.append((t, "stick_begin"))
                        continue
                br = br + 1 if kind == "ev_hi" else br - 1
        else:
            kind = evs[i].__name__
            y[1] = P.w1
            if kind == "ev_stop":
                y[0] = 1.0
                y[1] = -P.k * P.w1
                events.append((t, "stick_end"))
                events.append((t, "impact"))
                mode = "slip"
                br = branch_of(P, y[1], False)
            else:
                events.append((t, "stick_end"))
                mode = "slip"
                # the force decides the side: -w0^2 phi > 0 pushes v above w1 (branch B)
                br = 2 if -P.w0sq * y[0] > 0 else 1
    return {k: np.array(v) for k, v in out.items()}, events, M


# ---------------------------------------------------------------- comparison with the C++ solver


def norm(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return math.inf
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-3)))


def event_err(ev, ref):
    refk = [(e["tau"], e["kind"]) for e in ref if e["kind"] in ("impact", "stick_begin", "stick_end")]
    if len(ev) != len(refk) or any(a[1] != b[1] for a, b in zip(ev, refk)):
        return math.inf
    return max((abs(a[0] - b[0]) for a, b in zip(ev, refk)), default=0.0)


def run_cpp(exe, scene, sets, extra=()):
    cmd = [exe, "solve", scene, "--json"] + list(extra)
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("tribomc failed: " + " ".join(cmd) + "\n" + r.stderr)
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tribomc", default="build/tribomc")
    ap.add_argument("--scene", default=None)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--scan", action="store_true")
    ap.add_argument("--points", type=int, default=24)
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--method", default="Radau")
    ap.add_argument("--repeats", type=int, default=3, help="C++ runs for the median wall time")
    ap.add_argument("--warm", type=int, default=30,
                    help="solves in one tribomc process for the warm per-sample time (solve --repeat)")
    ap.add_argument("--cpu", type=int, default=None,
                    help="pin this script and the C++ process to CPU N (default: the first CPU this script may "
                         "use; -1: no pinning). The two vCPUs of the CI VM differ in speed by ~1.5x, and a "
                         "scipy run on one against a C++ run on the other skews the ratio by that factor")
    ap.add_argument("--rounds", type=int, default=1,
                    help="alternate the timed scipy run and the C++ process this many times")
    ap.add_argument("--cpp-set", action="append", default=[],
                    help="a scene override for the timed C++ run only (e.g. solver.colloc_rtol=1e-5)")
    ap.add_argument("--target", type=float, default=None,
                    help="with --scan: pick the loosest setting whose p and theta errors are <= TARGET "
                         "(e.g. 1e-6, the issue's accuracy) instead of <= the C++ default's errors")
    ap.add_argument("--scan-out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "scipy_scan.csv"))
    a = ap.parse_args()
    if hasattr(os, "sched_setaffinity") and a.cpu != -1:
        cpu = a.cpu if a.cpu is not None else min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})  # inherited by the tribomc processes
        print(f"pinned to CPU {cpu} (scipy and C++ alike)")
    scene, sets = a.scene, list(a.set)
    if scene is None:
        if os.path.exists("ensembles/paper-fig3.toml"):
            scene = "ensembles/paper-fig3.toml"
        else:  # the Figure 3 scene on the Figure 2a file
            scene = "ensembles/paper-fig2a.toml"
            sets = ["model.gamma1=0.2", "effects.heat=true"] + sets
    sets = ["solver.horizon=40", "outputs.grid={start=0.0,stop=40.0,points=401}",
            'outputs.series=["p","theta","wear"]'] + sets
    # The reference of the work-precision study: modal, memory tail, 400 modes, the DOP853 step at
    # rtol 1e-12 (agrees with the PDE method at 120 points to ~1e-8 in p, ~1e-9 in theta).
    ref = run_cpp(a.tribomc, scene, sets + ["solver.heat=\"modal\"", "solver.modes=400", "solver.tail=\"memory\"",
                                            "solver.heat_step=\"rk\"", "solver.rtol=1e-12", "solver.atol=1e-14"])
    P = Params(ref["params"])
    grid = ref["series"]["tau"]
    T = grid[-1]
    # The C++ default settings: error and median wall time (the solver's own clock).
    runs = [run_cpp(a.tribomc, scene, sets) for _ in range(max(1, a.repeats))]
    walls = sorted(r["work"]["wall_seconds"] for r in runs)
    cpp_wall = walls[len(walls) // 2]
    d = runs[0]
    cpp_err = (norm(d["series"]["p"], ref["series"]["p"]), norm(d["series"]["theta"], ref["series"]["theta"]))
    print(f"C++ default: err p {cpp_err[0]:.3e}, theta {cpp_err[1]:.3e}, wall {cpp_wall:.4f} s (median of "
          f"{len(walls)}), steps {d['work']['steps']}, rhs_evals {d['work']['rhs_evals']}")
    target = (max(cpp_err[0], 1e-12), max(cpp_err[1], 1e-12))
    if a.target is not None:
        if max(cpp_err) > a.target:
            print(f"warning: the C++ default misses the target {a.target:g}")
        target = (a.target, a.target)

    def one(N, rtol):
        t0 = time.perf_counter()
        c0 = time.process_time()
        try:
            s, ev, M = simulate(P, N, rtol, rtol * 1e-2, T, grid, a.method)
            ok, why = True, ""
        except RuntimeError as e:
            return dict(points=N, rtol=rtol, ok=False, reason=str(e))
        wall = time.perf_counter() - t0
        cpu = time.process_time() - c0
        return dict(points=N, rtol=rtol, atol=rtol * 1e-2, method=a.method,
                    err_p=norm(s["p"], ref["series"]["p"]), err_theta=norm(s["theta"], ref["series"]["theta"]),
                    err_wear=norm(s["wear"], ref["series"]["wear"]) if P.kw else 0.0,
                    err_events=event_err(ev, ref["events"]), wall_s=wall, cpu_s=cpu, nfev=M.nfev, njev=M.njev, nlu=M.nlu,
                    ok=ok, reason=why)

    if a.scan:
        rows = []
        for N in (12, 16, 20, 24, 32):
            for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
                r = one(N, rtol)
                rows.append(r)
                print("scan", {k: (f"{v:.3e}" if isinstance(v, float) else v) for k, v in r.items()}, flush=True)
        keys = ["points", "rtol", "atol", "method", "err_p", "err_theta", "err_wear", "err_events", "wall_s", "cpu_s", "nfev",
                "njev", "nlu", "ok", "reason"]
        with open(a.scan_out, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys)
            w.writeheader()
            for r in rows:
                w.writerow({k: r.get(k, "") for k in keys})
        good = [r for r in rows if r["ok"] and r["err_p"] <= target[0] and r["err_theta"] <= target[1]]
        if not good:
            print("no scanned setting reaches the C++ default's error", target)
            return
        best = min(good, key=lambda r: r["wall_s"])
        N, rtol = best["points"], best["rtol"]
        print(f"loosest setting reaching {'the target' if a.target is not None else 'the C++ default'}'s error "
              f"(p {target[0]:.2e}, theta {target[1]:.2e}): points {N}, rtol {rtol:g}")
    else:
        N, rtol = a.points, a.rtol
    # Both in one run, back to back: the C++ cold (the first sample of a process) and warm (the
    # median of solves 2..W in one process, what an ensemble pays per sample, `solve --repeat W`).
    # With --rounds R > 1 the two alternate R times (the machine's speed drifts between runs: on a
    # shared VM by up to ~1.5x within minutes) and the ratios are reported per round, as their
    # median, and as the ratio of the fastest runs of each.
    csets = sets + list(a.cpp_set)
    rounds = []
    for k in range(max(1, a.rounds)):
        r = one(N, rtol)
        c = run_cpp(a.tribomc, scene, csets, ["--repeat", str(max(2, a.warm))])
        cerr = (norm(c["series"]["p"], ref["series"]["p"]), norm(c["series"]["theta"], ref["series"]["theta"]))
        cold, warm = c["work"]["wall_seconds"], c["work"]["wall_seconds_warm"]
        rounds.append((r["wall_s"], cold, warm))
        print(f"scipy {a.method} points {N} rtol {rtol:g}: err p {r['err_p']:.3e}, theta {r['err_theta']:.3e}, "
              f"events {r['err_events']:.3e}, wall {r['wall_s']:.3f} s, cpu {r['cpu_s']:.3f} s, nfev {r['nfev']}, "
              f"njev {r['njev']}, nlu {r['nlu']}")
        print(f"C++ {' '.join(a.cpp_set) or 'default'} in the same run: err p {cerr[0]:.3e}, theta {cerr[1]:.3e}; "
              f"wall {cold:.4f} s cold (the process's first sample), {warm:.5f} s warm (median of solves 2..{max(2, a.warm)})")
        print(f"speed ratio scipy/C++ = {r['wall_s'] / cold:.0f} cold, {r['wall_s'] / warm:.0f} warm", flush=True)
    if len(rounds) > 1:
        def med(v):
            v = sorted(v)
            n = len(v)
            return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
        rc = [s_ / c_ for s_, c_, _ in rounds]
        rw = [s_ / w_ for s_, _, w_ in rounds]
        best = (min(x[0] for x in rounds), min(x[1] for x in rounds), min(x[2] for x in rounds))
        print(f"{len(rounds)} rounds: scipy {best[0]:.3f}-{max(x[0] for x in rounds):.3f} s, C++ warm "
              f"{best[2] * 1e3:.3f}-{max(x[2] for x in rounds) * 1e3:.3f} ms; ratio per round (warm) "
              f"{' '.join(f'{x:.0f}' for x in rw)}; median {med(rw):.0f} warm, {med(rc):.0f} cold; "
              f"fastest against fastest {best[0] / best[2]:.0f} warm, {best[0] / best[1]:.0f} cold")


if __name__ == "__main__":
    main()
