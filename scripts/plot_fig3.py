#!/usr/bin/python3
"""Figure 3 of the paper (and Figure 2's phase portraits) from the built solver.

Runs `tribomc solve SCENE --json` itself (binary from $TRIBOMC, else ./build/tribomc) and draws
  - fig3.png: p(tau) and theta(1, tau) for kw = 0 (solid) and kw = 0.01 (dashed),
    from ensembles/paper-fig3.toml;
  - fig2_phase.png: phase portraits (phi against dphi/dtau) for gamma1 = 0 and 0.2,
    from ensembles/paper-fig2a.toml (heat switched on with --set for gamma1 = 0.2).
Usage: /usr/bin/python3 scripts/plot_fig3.py [--out DIR] [--method modal|pde]
Needs Debian's numpy and matplotlib (Agg; no display).
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def tribomc():
    exe = os.environ.get("TRIBOMC") or os.path.join(os.getcwd(), "build", "tribomc")
    if not os.path.exists(exe):
        sys.exit(f"plot_fig3.py: no solver binary at {exe} (set $TRIBOMC or build ./build/tribomc)")
    return exe


def solve(scene, sets):
    cmd = [tribomc(), "solve", scene, "--json"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"plot_fig3.py: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    d = json.loads(r.stdout)
    if d["status"] != "ok":
        sys.exit(f"plot_fig3.py: {' '.join(cmd)}: sample failed: {d['reason']}")
    return d


def series(d, name):
    return np.asarray([np.nan if x is None else x for x in d["series"][name]], dtype=float)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=".", help="output folder for the PNGs (default: .)")
    ap.add_argument("--method", default="modal", choices=["modal", "pde"], help="heat method")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    fig3 = os.path.join(ROOT, "ensembles", "paper-fig3.toml")
    fig2 = os.path.join(ROOT, "ensembles", "paper-fig2a.toml")

    # ---- Figure 3 ----
    runs = {kw: solve(fig3, [f"model.kw={kw}", f"solver.heat={a.method}"]) for kw in ("0.0", "0.01")}
    fig, ax = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for kw, style in (("0.0", "-"), ("0.01", "--")):
        d = runs[kw]
        tau = series(d, "tau")
        ax[0].plot(tau, series(d, "p"), style, color="C0", lw=1.2, label=f"$k^w$ = {float(kw):g}")
        ax[1].plot(tau, series(d, "theta"), style, color="C3", lw=1.2, label=f"$k^w$ = {float(kw):g}")
    ax[0].axhline(1.0, color="0.6", lw=0.8, ls=":", label="$h_U$ = 1")
    ax[0].set_ylabel(r"contact pressure $p(\tau)$")
    ax[1].set_ylabel(r"surface temperature $\theta(1,\tau)$")
    ax[1].set_xlabel(r"$\tau$")
    for x in ax:
        x.legend(loc="lower right", fontsize=9)
        x.grid(alpha=0.3)
    ax[0].set_title(rf"Figure 3: $\gamma_1$ = 0.2, Bi = 10, $\tilde\omega$ = 0.1 ({a.method} heat method)")
    fig.tight_layout()
    p3 = os.path.join(a.out, "fig3.png")
    fig.savefig(p3, dpi=130)
    plt.close(fig)

    # ---- Figure 2 phase portraits ----
    cases = [("0", ["model.gamma1=0"]),
             ("0.2", ["model.gamma1=0.2", "effects.heat=true", f"solver.heat={a.method}"])]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.5), sharey=True)
    for i, (g, sets) in enumerate(cases):
        d = solve(fig2, sets + ['outputs.series=["phi","v"]', "outputs.grid={start=0.0,stop=100.0,points=20001}"])
        phi, v = series(d, "phi"), series(d, "v")
        tau = series(d, "tau")
        late = tau >= 70.0
        ax[i].plot(phi[~late], v[~late], color="0.7", lw=0.6, label=r"$\tau$ < 70")
        ax[i].plot(phi[late], v[late], color="C0", lw=0.9, label=r"$\tau \geq$ 70")
        ax[i].set_title(rf"$\gamma_1$ = {g}: {d['orbit']['class']} (pattern '{d['orbit']['pattern']}')")
        ax[i].set_xlabel(r"$\varphi$")
        ax[i].grid(alpha=0.3)
        ax[i].legend(loc="lower left", fontsize=8)
    ax[0].set_ylabel(r"$\dot\varphi$")
    fig.suptitle("Figure 2: phase portraits without and with frictional heating")
    fig.tight_layout()
    p2 = os.path.join(a.out, "fig2_phase.png")
    fig.savefig(p2, dpi=130)
    plt.close(fig)
    print(p3)
    print(p2)


if __name__ == "__main__":
    main()
