#!/usr/bin/python3
"""Thermal runaway through the program (issue 15; docs/runaway.md), on ensembles/bronze-bush.toml:

1. `solve --set model.k=0.9 --set solver.horizon=100000 --json`: the bush comes to rest against the
   stop and its thermal loop has the gain g = gamma1*Psi(0)*omega1/(omega_t*Bi) = 8.7 (computed here
   from the mapped parameters), so it runs away: class runaway, status ok, a `runaway` event at
   tau_runaway with t = tau*t_star, p_final = p_runaway = 100, every series point after tau_runaway
   NaN (null in JSON) and none before it; tau_runaway and runaway_rate in SI in scalars_physical.
2. An ensemble of it on 2 ranks: `summary` says P(seizure) in words and numbers (equal to the
   runaway class probability and to the count of finite tau_runaway in /samples), the survival of
   runaway equals numpy's fraction of samples with tau_runaway*t_star > t, the report's index says
   P(seizure) too; a dimensionless scene's summary never says seizure.

usage: check_runaway.py TRIBOMC SOURCE_DIR WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
FAILS = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        FAILS.append(what)


def run(cmd):
    return subprocess.run(cmd, env=ENV, capture_output=True, text=True)


def single(tribomc, scene):
    r = run([tribomc, "solve", scene, "--set", "model.k=0.9", "--set", "solver.horizon=100000", "--json"])
    check(r.returncode == 0, f"solve exits 0 ({r.stderr.strip()[:200]})")
    d = json.loads(r.stdout)
    p, s, sp = d["params"], d["scalars"], d["scalars_physical"]
    g = p["gamma1"] * 1.0 * p["omega1"] / (p["omega_t"] * p["Bi"])  # Psi(0) = 1
    check(abs(s["thermal_gain_rest"] - g) <= 1e-12 * g and g > 8, f"thermal_gain_rest = {s['thermal_gain_rest']:.6g} "
          f"= gamma1 omega1/(omega_t Bi) = {g:.6g} > 1")
    check(d["status"] == "ok" and d["orbit"]["class"] == "runaway", f"status {d['status']}, class {d['orbit']['class']}")
    tr = s["tau_runaway"]
    check(0 < tr < 1e5, f"tau_runaway = {tr:.6g} within the horizon 1e5")
    ev = d["events"][-1]
    t_star = d["scales"]["t_star"]
    check(ev["kind"] == "runaway" and ev["tau"] == tr and abs(ev["t"] - tr * t_star) <= 1e-15 * ev["t"],
          f"the last event is runaway at tau_runaway, t = {ev['t']:.6g} s")
    check(abs(s["p_final"] - 100.0) <= 1e-9 * 100 and abs(s["p_max"] - 100.0) <= 1e-9 * 100,
          f"p_final = p_max = p_runaway = 100 ({s['p_final']!r})")
    tau, pser = d["series"]["tau"], d["series"]["p"]
    after = [x for t, x in zip(tau, pser) if t > tr]
    before = [x for t, x in zip(tau, pser) if t <= tr]
    check(len(after) > 0 and all(x is None for x in after), f"the {len(after)} series points after tau_runaway are NaN")
    check(len(before) > 0 and all(x is not None and x <= 100.0 for x in before), "the points before it are finite, below p_runaway")
    check(sp["tau_runaway"]["unit"] == "s" and abs(sp["tau_runaway"]["value"] - tr * t_star) <= 1e-15 * tr * t_star,
          f"scalars_physical.tau_runaway = {sp['tau_runaway']['value']:.6g} s")
    check(sp["runaway_rate"]["unit"] == "1/s" and abs(sp["runaway_rate"]["value"] - s["runaway_rate"] / t_star)
          <= 1e-12 * sp["runaway_rate"]["value"], f"scalars_physical.runaway_rate = {sp['runaway_rate']['value']:.6g} 1/s")


def ensemble(tribomc, src, scene, work):
    out = os.path.join(work, "seize.h5")
    r = run(["mpiexec", "-n", "2", tribomc, "run", scene, "--out", out, "--quiet", "--set", "model.k=0.9",
             "--set", "solver.horizon=15000", "--set", "design.samples=24"])
    check(r.returncode == 0, f"run exits 0 ({r.stderr.strip()[:200]})")
    js = json.loads(run([tribomc, "summary", out, "--json"]).stdout)
    txt = run([tribomc, "summary", out]).stdout
    with h5py.File(out, "r") as f:
        ok = f["samples/status"][()] == 0
        tr = f["samples/tau_runaway"][()][ok]
        k, n = int(np.isfinite(tr).sum()), int(ok.sum())
        names = list(js["orbit"]["classes"])
        i = names.index("runaway")
        z = js.get("seizure", {})
        check(z.get("count") == k and z.get("n") == n and z.get("probability") == js["orbit"]["probability"][i] == k / n,
              f"summary --json: P(seizure) = {z.get('probability')} = {k}/{n} samples with a finite tau_runaway")
        check(0 < k < n, f"the horizon splits the ensemble: {k} of {n} seized")
        check(f"P(seizure) = {k / n:.6g}" in txt and f"{k} of {n} samples seized" in txt, "summary says P(seizure) in words")
        t_star = f["physical/scales/t_star"][()][ok]
        surv = js["survival"]["runaway"] if isinstance(js.get("survival"), dict) else None
        if surv is not None:
            t = np.array(surv["t"] if "t" in surv else surv["tau"])
            p = np.array(surv["probability"])
            want = np.array([np.mean(~(tr * t_star <= x)) for x in t])
            check(np.allclose(p, want, rtol=0, atol=1e-15), "the survival of runaway in s equals numpy's fraction")
        else:
            check(False, f"summary --json has survival.runaway ({list(js.keys())})")
    rep = os.path.join(work, "report")
    r = run(["/usr/bin/python3", os.path.join(src, "scripts", "report.py"), out, "--out", rep])
    with open(os.path.join(rep, "index.md")) as fh:
        index = fh.read()
    check(r.returncode == 0 and f"P(seizure) = {k / n:.4g}" in index, "the report's index says P(seizure)")
    dim = os.path.join(work, "dim.h5")
    run(["mpiexec", "-n", "2", tribomc, "run", os.path.join(src, "ensembles", "default.toml"), "--out", dim, "--quiet",
         "--set", "design.samples=4"])
    check("seizure" not in run([tribomc, "summary", dim]).stdout, "a dimensionless scene's summary does not say seizure")


def main():
    tribomc, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scene = os.path.join(src, "ensembles", "bronze-bush.toml")
    single(tribomc, scene)
    ensemble(tribomc, src, scene, work)
    print(f"{len(FAILS)} failed" if FAILS else "all passed")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
