#!/usr/bin/python3
"""`tribomc summary` prints what the run stored (issue 5 item 5): the exceedance probabilities of
outputs.exceed with their Wilson intervals and the statistics conditional on the orbit class, in
the text tables and in --json, each equal to a numpy computation from /samples of the same file.
usage: check_summary.py TRIBOMC WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
SCENE = """
[model]
eps = 0.01
omega1 = 2.5
omega0_sq = 0.02
eta0 = -2.0
[effects]
heat = false
wear = false
[solver]
horizon = 120.0
[classify]
window = 40.0
[uncertain.k]
distribution = "uniform"
lower = 0.90
upper = 1.0
[outputs]
exceed = { impacts = 150, v_impact_max = [2.05, 2.3] }
[design]
kind = "mc"
samples = 300
seed = 4
"""
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def wilson(k, n, level=0.95):
    z = stats.norm.ppf(0.5 + level / 2)
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return c - h, c + h


def main():
    tribomc, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scene, out = os.path.join(work, "s.toml"), os.path.join(work, "s.h5")
    with open(scene, "w") as f:
        f.write(SCENE)
    subprocess.run(["mpiexec", "-n", "2", tribomc, "run", scene, "--out", out, "--quiet"], env=ENV, check=True, timeout=300)
    # the class-conditional table is part of --all (the default answers first: docs/sensitivity.md)
    text = subprocess.run([tribomc, "summary", out, "--all"], capture_output=True, text=True, check=True).stdout
    js = json.loads(subprocess.run([tribomc, "summary", out, "--json"], capture_output=True, text=True, check=True).stdout)
    with h5py.File(out) as f:
        st = f["samples/status"][()]
        ok = st == 0
        orbit = f["samples/orbit"][()]
        codes = h5py.check_enum_dtype(f["samples/orbit"].dtype)
        cols = {k: f["samples/" + k][()] for k in ("impacts", "v_impact_max", "p_max", "rest_fraction")}
    limits = [("impacts", 150.0), ("v_impact_max", 2.05), ("v_impact_max", 2.3)]
    check(len(js.get("exceed", [])) == 3, "summary --json has the three outputs.exceed limits")
    for name, lim in limits:
        x = cols[name][ok]
        x = x[~np.isnan(x)]
        k, n = int(np.sum(x > lim)), x.size
        lo, hi = wilson(k, n)
        e = [d for d in js["exceed"] if d["output"] == name and d["limit"] == lim]
        good = len(e) == 1 and e[0]["exceed"] == k and e[0]["n"] == n and abs(e[0]["probability"] - k / n) < 1e-15 \
            and abs(e[0]["ci"][0] - lo) < 1e-12 and abs(e[0]["ci"][1] - hi) < 1e-12
        check(good, f"P({name} > {lim}) = {k}/{n} with its Wilson CI [{lo:.4f}, {hi:.4f}] in --json ({e})")
        check(f"P({name} > {lim:g})" in text and f" {k} " in text, f"the text table has P({name} > {lim:g})")
    present = [c for c, v in codes.items() if np.sum(ok & (orbit == v)) > 0 and c != "failed"]
    check(len(present) >= 2, f"the sweep gives at least two classes ({present})")
    for c in present:
        m = ok & (orbit == codes[c])
        for name in ("p_max", "impacts", "rest_fraction"):
            x = cols[name][m]
            d = js["conditional"][c][name]
            good = d["n"] == int(m.sum()) and abs(d["mean"] - x.mean()) < 1e-12 * max(1, abs(x.mean()))
            if m.sum() > 1:
                good = good and abs(d["std"] - x.std(ddof=1)) < 1e-10 * max(1, x.std(ddof=1))
            check(good, f"{name} given {c}: n {d['n']}, mean {d['mean']:.6g} (numpy {x.mean():.6g})")
        check(c in text.split("mean given class")[1].splitlines()[0], f"the text table has a column for {c}")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all summary checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
