#!/usr/bin/python3
"""The known error law through the ensemble study (issue 16 "Checks"; docs/work-precision.md): the direct heat
method's error falls with its step. On a 20 tau horizon, steps 0.025 to 0.00625, the bias of mean theta_max that
`work-precision --ensemble --ladder direct` reports, where its interval excludes 0, has a least-squares order in
log |bias| against log step within [1.5, 3] (the coupled solve does not reach the clean order 2 of a prescribed
flux; the solver's own test asks for >= 1.5).

Usage: check_ensemble_direct_order.py TRIBOMC REPO WORKDIR
"""
import csv
import os
import subprocess
import sys

import numpy as np

BIN, REPO, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
cmd = ["mpiexec", "-n", "2", BIN, "work-precision", os.path.join(REPO, "ensembles/default.toml"), "--ensemble",
       "--ladder", "direct", "--pilot", "40", "--set", "solver.horizon=20",
       "--set", "outputs.grid={start=0.0,stop=20.0,points=21}", "--out", WORK, "--no-plot"]
p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
assert p.returncode == 0, (p.stdout, p.stderr)
steps, biases = [], []
for r in csv.DictReader(open(os.path.join(WORK, "ensemble_precision.csv"))):
    if r["statistic"] != "mean(theta_max)" or "solver.direct_step=" not in r["setting"]:
        continue
    lo, hi = float(r["bias_ci_low"]), float(r["bias_ci_high"])
    h = float(r["setting"].split("solver.direct_step=")[1].split()[0])
    print("step %g: bias %.3e [%.3e, %.3e]" % (h, float(r["bias"]), lo, hi))
    if lo > 0 or hi < 0:
        steps.append(h)
        biases.append(abs(float(r["bias"])))
assert len(steps) >= 2, "fewer than two steps whose bias interval excludes 0"
order = np.polyfit(np.log(steps), np.log(biases), 1)[0]
print("fitted order %.3f over steps %s" % (order, steps))
assert 1.5 <= order <= 3.0, order
