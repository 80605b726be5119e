#!/usr/bin/python3
"""`tribomc work-precision SCENE --ensemble` (issue 16; docs/work-precision.md "The ensemble study").

Usage: check_ensemble_precision.py TRIBOMC REPO WORKDIR

Checks, each against an independent truth:
- the edge cases: a scene without uncertain inputs and a pilot larger than the design exit 2 naming the key;
- ensemble_precision.csv has exactly the issue's columns; the tight setting's own bias and interval are 0;
- the mean bias and its t-interval, a quantile bias, an exceedance bias and the mean's projected half-width
  recomputed with numpy/scipy from the per-setting pilot values (pilot.csv);
- pilot.csv and every statistic (not the timings) are the same on 1 and 2 ranks;
- a Saltelli design's pilot is whole base indices (d + 2 rows each);
- samples that fail at some settings are reported as a failure rate and as P(class=failed), never dropped.
"""
import csv
import os
import subprocess
import sys

import numpy as np
from scipy import stats

BIN, REPO, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
DEFAULT = os.path.join(REPO, "ensembles/default.toml")
COLUMNS = ["setting", "statistic", "bias", "bias_ci_low", "bias_ci_high", "halfwidth", "cost_per_sample",
           "class_change_rate"]


def study(scene, out, *extra, ranks=1, expect=0):
    cmd = [BIN, "work-precision", scene, "--ensemble", "--out", out, "--no-plot", *extra]
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks)] + cmd
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    assert p.returncode == expect, (cmd, p.returncode, p.stdout, p.stderr)
    return p


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def edge_cases():
    p = study(os.path.join(REPO, "ensembles/paper-fig3.toml"), os.path.join(WORK, "none"), expect=2)
    assert "uncertain" in p.stderr and p.stderr.count("error:") == 1, p.stderr
    p = study(DEFAULT, os.path.join(WORK, "big"), "--pilot", "2001", expect=2)
    assert "--pilot" in p.stderr and "2001" in p.stderr and "2000" in p.stderr, p.stderr
    p = study(DEFAULT, os.path.join(WORK, "big"), "--pilot", "2001", ranks=2, expect=2)
    assert p.stderr.count("error:") == 1, p.stderr  # printed once, by rank 0
    print("ok: edge cases exit 2 naming the key")


def pilot_values(d):
    rows = read(os.path.join(d, "pilot.csv"))
    by = {}
    for r in rows:
        by.setdefault(int(r["setting"]), []).append(r)
    return by


def against_numpy(d):
    with open(os.path.join(d, "ensemble_precision.csv")) as f:
        assert f.readline().strip().split(",") == COLUMNS
    res = read(os.path.join(d, "ensemble_precision.csv"))
    settings = read(os.path.join(d, "settings.csv"))
    tight = settings[0]["setting"]
    for r in res:
        if r["setting"] == tight:
            assert float(r["bias"]) == 0 and float(r["bias_ci_low"]) == 0 and float(r["bias_ci_high"]) == 0, r
    pv = pilot_values(d)
    n = len(pv[0])
    ref = np.array([float(r["theta_max"]) for r in pv[0]])
    checked = 0
    for s in (2, 9):
        trial = np.array([float(r["theta_max"]) for r in pv[s]])
        diff = trial - ref
        h = stats.t.ppf(0.975, n - 1) * diff.std(ddof=1) / np.sqrt(n)
        row = {r["statistic"]: r for r in res if r["setting"] == settings[s]["setting"]}
        m = row["mean(theta_max)"]
        assert np.isclose(float(m["bias"]), diff.mean(), rtol=1e-6, atol=1e-15), (m, diff.mean())
        assert np.isclose(float(m["bias_ci_low"]), diff.mean() - h, rtol=1e-6, atol=1e-15), (m, h)
        assert np.isclose(float(m["bias_ci_high"]), diff.mean() + h, rtol=1e-6, atol=1e-15), (m, h)
        assert np.isclose(float(m["halfwidth"]), 1.959963985 * ref.std(ddof=1) / np.sqrt(2000), rtol=1e-6)
        q = row["q0.9(theta_max)"]
        assert np.isclose(float(q["bias"]), np.quantile(trial, 0.9) - np.quantile(ref, 0.9), rtol=1e-6, atol=1e-15)
        e = row["P(theta_max > 1.1)"]
        ind = (trial > 1.1).astype(float) - (ref > 1.1).astype(float)
        assert np.isclose(float(e["bias"]), ind.mean(), atol=1e-12), (e, ind.mean())
        if not ind.any():
            assert np.isclose(float(e["bias_ci_high"]), 3.0 / n) and np.isclose(float(e["bias_ci_low"]), -3.0 / n)
        cls_changed = np.mean([a["class"] != b["class"] for a, b in zip(pv[s], pv[0])])
        assert np.isclose(float(m["class_change_rate"]), cls_changed), (m, cls_changed)
        checked += 1
    lines = open(os.path.join(d, "recommended.txt")).read().split()
    rec = [s for s in settings if s["recommended"] == "1"]
    assert len(rec) == 1 and rec[0]["setting"].split() == lines, (rec, lines)
    assert all("=" in x for x in lines)
    print("ok: columns, tight bias 0, %d settings' mean/quantile/exceedance bias as numpy" % checked)


def same_on_two_ranks(d1, d2):
    a, b = read(os.path.join(d1, "pilot.csv")), read(os.path.join(d2, "pilot.csv"))
    assert a == b, "pilot.csv differs between 1 and 2 ranks"
    x, y = read(os.path.join(d1, "ensemble_precision.csv")), read(os.path.join(d2, "ensemble_precision.csv"))
    assert len(x) == len(y)
    for r, s in zip(x, y):
        for k in COLUMNS:
            if k != "cost_per_sample":
                assert r[k] == s[k], (k, r, s)
    print("ok: the same pilot values and statistics on 1 and 2 ranks")


def saltelli_blocks():
    d = os.path.join(WORK, "sens")
    study(os.path.join(REPO, "ensembles/sensitivity.toml"), d, "--pilot", "10")
    rows = pilot_values(d)[0]
    assert len(rows) == 14, len(rows)  # d = 5 inputs: base indices of 7 rows, 10 rounded up to 2 of them
    print("ok: a Saltelli pilot of 10 rows takes 2 whole base indices (14 rows)")


def failures():
    d = os.path.join(WORK, "fail")
    study(DEFAULT, d, "--pilot", "12", "--set", "solver.max_steps=300")
    pv = pilot_values(d)
    settings = read(os.path.join(d, "settings.csv"))
    res = read(os.path.join(d, "ensemble_precision.csv"))
    rates = []
    for i, s in enumerate(settings):
        rate = np.mean([r["class"] == "failed" for r in pv[i]])
        assert np.isclose(float(s["failure_rate"]), rate), (s, rate)
        rates.append(rate)
    assert any(0 < r < 1 for r in rates) and len(set(rates)) > 1, rates
    for i, s in enumerate(settings[1:], start=1):
        row = [r for r in res if r["setting"] == s["setting"] and r["statistic"] == "P(class=failed)"]
        assert len(row) == 1, (s, row)
        assert np.isclose(float(row[0]["bias"]), rates[i] - rates[0]), (row, rates)
    print("ok: failure rates %s reported per setting and as P(class=failed)" % sorted(set(rates)))


os.makedirs(WORK, exist_ok=True)
edge_cases()
one, two = os.path.join(WORK, "r1"), os.path.join(WORK, "r2")
study(DEFAULT, one, "--pilot", "24")
study(DEFAULT, two, "--pilot", "24", ranks=2)
against_numpy(one)
same_on_two_ranks(one, two)
saltelli_blocks()
failures()
