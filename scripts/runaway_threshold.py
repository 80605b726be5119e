#!/usr/bin/python3
"""Where thermal runaway begins, with and without wear (issue 15; docs/runaway.md §2-§3).

The bush rests against the stop (x0 = +1, v0 = 0) with the Figure 3 heat parameters (Bi = 10,
omega_t = 0.1, omega1 = 2.5), so its thermal gain is g = gamma1*omega1/(omega_t*Bi) exactly. For each
wear constant k^w the script bisects on g for the smallest gain whose sample runs away (p rises
through solver.p_runaway = 100) within the horizon, with `tribomc solve`, and prints it beside the
threshold of the linearised loop, the g at which s*sum_m b_m/(sigma + lambda_m) - k^w*s/sigma = 1
first has a root sigma > 0 (eq. R8; scipy's Bessel roots).

usage: /usr/bin/python3 scripts/runaway_threshold.py TRIBOMC [--horizon 2000 ...] [--kw 0 0.001 0.01] [--p-runaway 100]
"""
import argparse
import json
import os
import subprocess
import tempfile

import numpy as np
from scipy import optimize, special

SCENE = """[model]
x0 = 1.0
v0 = 0.0
Bi = 10.0
omega_t = 0.1
gamma1 = 0.4
[effects]
heat = true
[solver]
horizon = 2000.0
"""


def runs_away(tribomc, scene, g, kw, horizon, p_runaway):
    gamma1 = g * 0.1 * 10.0 / 2.5
    sets = ["--set", f"model.gamma1={gamma1!r}", "--set", f"model.kw={kw!r}", "--set", f"solver.horizon={horizon!r}",
            "--set", f"solver.p_runaway={p_runaway!r}"]
    if kw > 0:
        sets += ["--set", "effects.wear=true"]
    r = subprocess.run([tribomc, "solve", scene, "--json"] + sets, capture_output=True, text=True)
    return json.loads(r.stdout)["orbit"]["class"] == "runaway"


def measured(tribomc, scene, kw, horizon, p_runaway, lo=0.9, hi=3.0, tol=1e-4):
    assert not runs_away(tribomc, scene, lo, kw, horizon, p_runaway) and runs_away(tribomc, scene, hi, kw, horizon, p_runaway)
    while hi - lo > tol:
        m = 0.5 * (lo + hi)
        (hi, lo) = (m, lo) if runs_away(tribomc, scene, m, kw, horizon, p_runaway) else (hi, m)
    return 0.5 * (lo + hi)


def predicted(kw, Bi=10.0, wt=0.1, s=2.5, M=4000):
    f = lambda m: Bi * special.j0(m) - m * special.j1(m)
    x = np.linspace(1e-6, (M + 2) * np.pi, 400 * M)
    v = f(x)
    i = np.where(np.sign(v[:-1]) != np.sign(v[1:]))[0][:M]
    mu = np.array([optimize.brentq(f, x[j], x[j + 1]) for j in i])
    lam = mu ** 2 * wt

    def F(sig, g):
        gamma1 = g * wt * Bi / s
        return s * np.sum(4 * gamma1 * Bi / (Bi ** 2 + mu ** 2) / (sig + lam)) - (kw * s / sig if kw > 0 else 0.0)
    if kw == 0:
        return 1.0
    excess = lambda g: -optimize.minimize_scalar(lambda ls: -F(np.exp(ls), g), bounds=(-14, 4), method="bounded").fun - 1
    return optimize.brentq(excess, 1.0, 5.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tribomc")
    ap.add_argument("--horizon", type=float, nargs="+", default=[2000.0])
    ap.add_argument("--kw", type=float, nargs="+", default=[0.0, 0.001, 0.01])
    ap.add_argument("--p-runaway", type=float, default=100.0, help="solver.p_runaway (default: the default, 100)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        scene = os.path.join(d, "resting.toml")
        with open(scene, "w") as fh:
            fh.write(SCENE)
        print(f"{'k^w':>8} {'linear theory':>14} " + " ".join(f"{'horizon ' + format(h, 'g'):>14}" for h in a.horizon))
        for kw in a.kw:
            row = [measured(a.tribomc, scene, kw, h, a.p_runaway) for h in a.horizon]
            print(f"{kw:>8g} {predicted(kw):>14.4f} " + " ".join(f"{g:>14.4f}" for g in row))


if __name__ == "__main__":
    main()
