#!/usr/bin/python3
"""Sobol indices of the test models through the real ensemble path (issue 5 item 4).

Every estimate here comes from `tribomc run` on ensembles/ishigami.toml or ensembles/gfunction.toml
(the saltelli design, the rows evaluated and written by the MPI ensemble, the post-pass reading
/samples/y back and storing /sensitivity/y), read from the result file with h5py, and compared with
the analytic indices (Ishigami a = 7, b = 0.1; g-function a = [0, 1, 4.5, 9, 99, 99]).

usage: check_sobol_models.py TRIBOMC SOURCE_DIR WORKDIR MODE [--table FILE]
  quick     one run per model at N = 2^12 (1 rank) and one at N = 2^10 on 2 ranks: every index
            within 1.5 half-widths of its 95 % CI, rankings in the analytic order, `tribomc summary
            --json` reporting them; a few seconds.
  coverage  32 seeds at N = 2^14 per model: the 95 % bootstrap CIs cover the analytic values at
            least 85 % of the time (over all S1 and ST of all seeds); prints the N = 2^14 table.
  slopes    RMSE over the S1 and ST of both models against N = 2^8 ... 2^14 (12 seeds per N),
            for a Monte Carlo base (slope in [-0.6, -0.4]) and the scrambled Sobol' base (<= -0.7).
--table FILE writes the coverage table / slopes as markdown (for docs/sensitivity.md).
"""
import json
import re
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

PI = math.pi


def ishigami_indices(a=7.0, b=0.1):
    v1 = 0.5 * (1 + b * PI ** 4 / 5) ** 2
    v2 = a * a / 8
    v13 = 8 * b * b * PI ** 8 / 225
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def gfunction_indices(a):
    a = np.asarray(a, float)
    vi = 1.0 / (3 * (1 + a) ** 2)
    v = np.prod(1 + vi) - 1
    st = np.array([vi[i] * np.prod(np.delete(1 + vi, i)) for i in range(a.size)]) / v
    return vi / v, st


MODELS = {
    "ishigami": ("ensembles/ishigami.toml", ishigami_indices()),
    "gfunction": ("ensembles/gfunction.toml", gfunction_indices([0, 1, 4.5, 9, 99, 99])),
}

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def run(tribomc, scene, out, sets, ranks=1):
    cmd = [tribomc, "run", scene, "--out", out, "--force", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    if ranks > 1:
        cmd = ["mpirun", "-q", "-n", str(ranks)] + cmd
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stderr}")
    with h5py.File(out, "r") as f:
        g = f["sensitivity/y"]
        res = {k: g[k][()] for k in ("S1", "ST") if k in g}
        for k in ("S1_ci", "ST_ci", "ranking"):
            if k in g:
                res[k] = g[k][()]
        res["names"] = [x.decode() for x in g["names"][()]]
        res["n"] = int(f.attrs["n_samples"])
    return res


def main():
    tribomc, src, work, mode = sys.argv[1:5]
    table = sys.argv[sys.argv.index("--table") + 1] if "--table" in sys.argv else None
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    fails = []

    def check(cond, what):
        print(("ok    " if cond else "FAIL  ") + what)
        if not cond:
            fails.append(what)

    lines = []
    if mode == "quick":
        for name, (scene, (s1, st)) in MODELS.items():
            for ranks, n in ((1, 4096), (2, 1024)):
                out = os.path.join(work, f"{name}_{ranks}.h5")
                r = run(tribomc, os.path.join(src, scene), out, [f"design.samples={n}", "sensitivity.bootstrap=300"], ranks)
                d = len(s1)
                check(r["n"] == n * (d + 2), f"{name}: N(d+2) = {n * (d + 2)} rows")
                for key, exact in (("S1", s1), ("ST", st)):
                    est, ci = r[key], r[key + "_ci"]
                    half = (ci[:, 1] - ci[:, 0]) / 2
                    err = np.abs(est - exact)
                    check(bool(np.all(err <= 1.5 * half + 1e-4)),
                          f"{name} N={n} on {ranks} rank(s): {key} within 1.5 CI half-widths of the analytic values "
                          f"(max |err|/half = {np.max(err / np.maximum(half, 1e-12)):.2f})")
                # The analytic order of ST (ties among the a = 99 inputs of the g-function aside).
                order = list(np.argsort(-st, kind="stable"))
                k = 3 if name == "ishigami" else 4
                check(list(r["ranking"][:k]) == order[:k], f"{name}: ranking {list(r['ranking'])} starts {order[:k]}")
            js = subprocess.run([tribomc, "summary", out, "--json"], env=ENV, capture_output=True, text=True)
            check(js.returncode == 0, f"{name}: tribomc summary --json exits 0")
            y = json.loads(js.stdout)["sensitivity"]["y"]
            check(y["ranking_method"] == "ST" and len(y["S1_ci"]) == len(s1) and y["ranked_names"][0] == "x1",
                  f"{name}: summary --json has ST ranking, S1_ci pairs and x1 first")
            txt = subprocess.run([tribomc, "summary", out, "--all"], env=ENV, capture_output=True, text=True).stdout
            check("ranked by ST" in txt and "S1 95% CI" in txt, f"{name}: summary --all prints the Sobol table")
            txt = subprocess.run([tribomc, "summary", out], env=ENV, capture_output=True, text=True).stdout
            check(re.search(r"^y\s+ST\s", txt, re.M) is not None, f"{name}: summary's one sensitivity table has y by ST")
    elif mode == "coverage":
        seeds = range(1, 33)
        for name, (scene, (s1, st)) in MODELS.items():
            covered = total = 0
            last = None
            for seed in seeds:
                out = os.path.join(work, f"{name}.h5")
                r = run(tribomc, os.path.join(src, scene), out, ["design.samples=16384", f"design.seed={seed}"], 2)
                for key, exact in (("S1", s1), ("ST", st)):
                    ci = r[key + "_ci"]
                    covered += int(np.sum((ci[:, 0] <= exact) & (exact <= ci[:, 1])))
                    total += exact.size
                if seed == 1:
                    last = r
            frac = covered / total
            check(frac >= 0.85, f"{name}: 95 % CIs cover the analytic indices in {covered}/{total} = {frac:.3f} of cases (>= 0.85)")
            lines.append(f"\n{name}, N = 2^14, seed 1 (coverage over 32 seeds: {covered}/{total} = {frac:.3f})\n")
            lines.append("| input | S1 | S1 95 % CI | S1 exact | ST | ST 95 % CI | ST exact |")
            lines.append("|---|---|---|---|---|---|---|")
            for i, nm in enumerate(last["names"]):
                lines.append(f"| {nm} | {last['S1'][i]:.4f} | [{last['S1_ci'][i, 0]:.4f}, {last['S1_ci'][i, 1]:.4f}] | {s1[i]:.4f} "
                             f"| {last['ST'][i]:.4f} | [{last['ST_ci'][i, 0]:.4f}, {last['ST_ci'][i, 1]:.4f}] | {st[i]:.4f} |")
    elif mode == "slopes":
        ns = [2 ** m for m in range(8, 15)]
        reps = 12
        for base, lo, hi in (("mc", -0.6, -0.4), ("sobol", -10.0, -0.7)):
            rmse = []
            for n in ns:
                se, cnt = 0.0, 0
                for seed in range(1, reps + 1):
                    for name, (scene, (s1, st)) in MODELS.items():
                        out = os.path.join(work, f"{name}.h5")
                        r = run(tribomc, os.path.join(src, scene), out,
                                [f"design.samples={n}", f"design.seed={seed}", f"design.base={base}", "sensitivity.bootstrap=0"])
                        se += float(np.sum((r["S1"] - s1) ** 2) + np.sum((r["ST"] - st) ** 2))
                        cnt += 2 * s1.size
                rmse.append(math.sqrt(se / cnt))
            slope = float(np.polyfit(np.log(ns), np.log(rmse), 1)[0])
            check(lo <= slope <= hi, f"base {base}: RMSE slope {slope:.3f} in [{lo}, {hi}] "
                                     f"(RMSE {rmse[0]:.2e} at N = 2^8, {rmse[-1]:.2e} at N = 2^14)")
            lines.append(f"| {base} | {slope:.3f} | " + " | ".join(f"{x:.2e}" for x in rmse) + " |")
        lines.insert(0, "| base | slope | " + " | ".join(f"N = 2^{m}" for m in range(8, 15)) + " |")
        lines.insert(1, "|---|---|" + "---|" * len(ns))
    else:
        raise SystemExit(f"unknown mode {mode}")
    if lines:
        print("\n".join(lines))
        if table:
            with open(table, "w") as fh:
                fh.write("\n".join(lines) + "\n")
    print(f"{len(fails)} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
