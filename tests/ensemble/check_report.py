#!/usr/bin/python3
"""scripts/report.py on small result files of `tribomc run` (issue 5 item 7): every figure exists.

1. ensembles/sensitivity.toml at N = 8 (56 solves, 2 ranks): histograms of p_max, theta_max,
   wear_final, class probabilities (settled / unsettled), the motion type over time, the survival
   curves, p/theta/wear bands, Sobol bars per output, the regime map.
2. ensembles/bifurcation-k.toml at 9 points with outputs.events on: the bifurcation diagram.
3. A copy of file 1 with a /convergence group as a stop-on-target run stores it (the run loop's
   batches are not wired into run.cpp yet, see docs/sensitivity.md): the convergence figure.
Each PNG must be a PNG of a sensible size, and index.md must show each of them.

usage: check_report.py TRIBOMC SOURCE_DIR WORKDIR
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def main():
    tribomc, src, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    fails = []

    def check(cond, what):
        print(("ok    " if cond else "FAIL  ") + what)
        if not cond:
            fails.append(what)

    def run(scene, out, sets):
        cmd = ["mpirun", "-q", "-n", "2", tribomc, "run", os.path.join(src, scene), "--out", out, "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        r = subprocess.run(cmd, env=ENV)
        check(r.returncode in (0, 3), f"{scene}: tribomc run exits 0 or 3 (got {r.returncode})")

    def report(h5, out, expect):
        r = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/report.py"), h5, "--out", out], env=ENV,
                           capture_output=True, text=True)
        check(r.returncode == 0, f"report.py {os.path.basename(h5)} exits 0 {r.stderr[-300:]}")
        index = open(os.path.join(out, "index.md")).read() if os.path.exists(os.path.join(out, "index.md")) else ""
        for name in expect:
            p = os.path.join(out, name)
            ok = os.path.exists(p) and open(p, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and 3000 < os.path.getsize(p) < 400000
            check(ok, f"{name} is a PNG of 3 kB..400 kB")
            check(f"]({name})" in index, f"index.md shows {name}")
        return index

    sens = os.path.join(work, "sens.h5")
    run("ensembles/sensitivity.toml", sens, ["design.samples=8", "sensitivity.bootstrap=50"])
    idx = report(sens, os.path.join(work, "sens"),
                 ["hist_p_max.png", "hist_theta_max.png", "hist_wear_final.png", "classes.png", "motion_over_time.png",
                  "survival.png", "bands.png",
                  "sobol_p_max.png", "sobol_theta_max.png", "sobol_wear_final.png", "regime.png"])
    check("| p_max |" in idx and "| orbit class |" in idx and "Sensitivity rankings" in idx,
          "index.md has the scalar, class and ranking tables")

    bif = os.path.join(work, "bif.h5")
    run("ensembles/bifurcation-k.toml", bif, ["design.points=9", "outputs.events=true", "solver.horizon=100",
                                               "classify.window=30"])
    report(bif, os.path.join(work, "bif"), ["bifurcation.png"])

    conv = os.path.join(work, "conv.h5")
    shutil.copy(sens, conv)
    with h5py.File(conv, "a") as f:
        n = np.array([64.0, 128, 256, 512])
        f["convergence/n"] = n
        f["convergence/ci_width"] = 0.2 / np.sqrt(n)
        f["convergence/wall_seconds"] = n * 0.01
        f["convergence/target"] = 0.01
        f["convergence/output"] = np.array([b"p_max"], dtype=object)
    report(conv, os.path.join(work, "conv"), ["convergence.png"])
    print(f"{len(fails)} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
