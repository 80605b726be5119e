#!/usr/bin/python3
"""The recommendation holds (issue 16 "Checks"): `work-precision --ensemble` on ensembles/default.toml (pilot 200),
then the full ensemble run at the recommended setting (the strict one, and the cheapest one passing with the
never-flipped indicators set aside) and at the tight setting, on the same inputs. Every reported statistic, computed
with numpy from /samples of both files, differs by at most 0.1 half-width plus its bias interval.

Usage: check_ensemble_recommendation.py TRIBOMC REPO WORKDIR
"""
import csv
import os
import re
import subprocess
import sys

import h5py
import numpy as np

BIN, REPO, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
SCENE = os.path.join(REPO, "ensembles/default.toml")


def run(*args):
    p = subprocess.run(["mpiexec", "-n", "2", BIN, *args], capture_output=True, text=True, env=ENV)
    assert p.returncode == 0, (args, p.stdout, p.stderr)


def full_run(setting, name):
    out = os.path.join(WORK, name + ".h5")
    sets = [a for kv in setting.split() for a in ("--set", kv)]
    run("run", SCENE, *sets, "--out", out, "--force", "--quiet")
    f = h5py.File(out, "r")
    d = f["samples/orbit"]
    inv = {v: k for k, v in h5py.check_enum_dtype(d.dtype).items()}
    return f["samples"], np.array([inv[int(v)] for v in d[:]])


def statistic(samples, classes, name):
    m = re.match(r"(mean|q[0-9.]+)\((\w+)\)$", name)
    if m:
        x = np.asarray(samples[m.group(2)][:], float)
        x = x[np.isfinite(x)]
        return x.mean() if m.group(1) == "mean" else np.quantile(x, float(m.group(1)[1:]))
    m = re.match(r"P\((\w+) > ([0-9.eE+-]+)\)$", name)
    if m:
        x = np.asarray(samples[m.group(1)][:], float)
        return np.mean(x[np.isfinite(x)] > float(m.group(2)))
    m = re.match(r"P\(class=(\w+)\)$", name)
    if m:
        return np.mean(classes == m.group(1))
    return None  # P(x defined): not a summary statistic


os.makedirs(WORK, exist_ok=True)
study = os.path.join(WORK, "study")
run("work-precision", SCENE, "--ensemble", "--out", study, "--no-plot")
settings = list(csv.DictReader(open(os.path.join(study, "settings.csv"))))
rows = list(csv.DictReader(open(os.path.join(study, "ensemble_precision.csv"))))
strict = [s["setting"] for s in settings if s["recommended"] == "1"][0]
passing = [s for s in settings[1:] if s["passes_flip_free"] == "1"]
chosen = {strict}
if passing:
    chosen.add(min(passing, key=lambda s: float(s["seconds_per_sample"]))["setting"])
tight_s, tight_c = full_run(settings[0]["setting"], "tight")
for k, setting in enumerate(sorted(chosen)):
    s, c = full_run(setting, "rec%d" % k)
    n, worst = 0, 0.0
    for r in rows:
        if r["setting"] != setting:
            continue
        a, b = statistic(s, c, r["statistic"]), statistic(tight_s, tight_c, r["statistic"])
        if a is None:
            continue
        n += 1
        hw = float(r["halfwidth"])
        allowed = 0.1 * hw + max(abs(float(r["bias_ci_low"])), abs(float(r["bias_ci_high"])))
        assert abs(a - b) <= allowed + 1e-9, (setting, r["statistic"], a - b, allowed)
        if hw > 0:
            worst = max(worst, abs(a - b) / hw)
    print("ok: %s: %d statistics of the full run within 0.1 half-width + bias interval of the tight run "
          "(largest difference %.3f half-widths)" % (setting, n, worst))
