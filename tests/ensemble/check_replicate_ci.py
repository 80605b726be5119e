#!/usr/bin/python3
"""/summary/<scalar>/mean_ci from design.replicates (issue 17, defect 6; docs/result-file.md).

usage: check_replicate_ci.py TRIBOMC WORKDIR

Runs the Ishigami function (a test model: cheap) with randomised designs and R independent
replicates, and recomputes every scalar's interval with numpy/scipy from /samples: the rows of
each replicate (lhs, sobol: rows r·N … (r+1)·N − 1; saltelli: its A and B rows only), their mean,
and the Student-t interval over the R replicate means with R − 1 degrees of freedom. With
replicates = 1 the interval stays the iid one over the rows. Exit 0 when all agree to 1e-9
(relative: the two t quantiles, GSL's and scipy's, differ by ~1e-11), 1 otherwise."""
import os
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

SCENE = """[model]
kind = "ishigami"
[uncertain.x1]
distribution = "uniform"
lower = -3.141592653589793
upper = 3.141592653589793
[uncertain.x2]
distribution = "uniform"
lower = -3.141592653589793
upper = 3.141592653589793
[uncertain.x3]
distribution = "uniform"
lower = -3.141592653589793
upper = 3.141592653589793
[design]
seed = 3
"""

CASES = [  # kind, samples, replicates
    ("sobol", 64, 8),
    ("lhs", 50, 5),
    ("saltelli", 32, 4),
    ("sobol", 256, 1),
]


def t_interval(x, level):
    x = np.asarray(x, dtype=float)
    h = stats.t.ppf(0.5 + level / 2, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size)
    return np.array([x.mean() - h, x.mean() + h])


def main():
    exe, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(work, "ishigami.toml"), "w") as f:
        f.write(SCENE)
    bad = 0
    for kind, n, reps in CASES:
        out = os.path.join(work, f"{kind}-{reps}.h5")
        if os.path.exists(out):
            os.remove(out)
        subprocess.run([exe, "run", os.path.join(work, "ishigami.toml"), "--out", out, "--quiet",
                        "--set", f'design.kind="{kind}"', "--set", f"design.samples={n}",
                        "--set", f"design.replicates={reps}"], check=True)
        with h5py.File(out, "r") as h:
            status = h["samples/status"][()]
            rows = status.size
            d = 3
            per_rep = rows // reps
            idx = np.arange(rows)
            counted = status == 0
            if kind == "saltelli":  # A and B rows only (DESIGN.md: never the A_B^i blocks)
                counted &= (idx % (d + 2)) < 2
            level = 0.95
            for name in h["summary"]:
                if "mean_ci" not in h["summary"][name]:
                    continue
                got = h["summary"][name]["mean_ci"][()]
                y = h["samples"][name][()]
                ok = counted & ~np.isnan(y)
                if reps > 1:
                    means = [y[ok & (idx // per_rep == r)].mean() for r in range(reps)]
                    want = t_interval(means, level)
                    iid = t_interval(y[ok], level)
                    # the two differ here: the check would catch the iid interval
                    if np.allclose(iid, want, rtol=1e-6, atol=0):
                        print(f"{kind} R={reps} {name}: iid and replicate intervals coincide, test vacuous")
                        bad += 1
                else:
                    want = t_interval(y[ok], level)
                err = np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300))
                print(f"{kind} R={reps} {name}: mean_ci {got} numpy {want} rel. diff {err:.1e}")
                if not err <= 1e-9:
                    bad += 1
    print(f"{len(CASES)} designs checked, {bad} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
