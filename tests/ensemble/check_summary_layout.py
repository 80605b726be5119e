#!/usr/bin/python3
"""`tribomc summary` answers first (issue 18 item 2; docs/sensitivity.md "Reading the summary"),
each claim checked against numpy/scipy on the same HDF5 file:

1. The default text starts with the class table, then the exceedances, then the scalars; `cost`
   (solver work) and the per-output sensitivity blocks appear only with --all.
2. Every interval of a probability or a fraction in --json lies in [0, 1]; the mean CI of
   rest_fraction and stick_fraction is the Student t interval of /samples clipped to [0, 1].
3. A class, an exceedance or an indicator output with fewer than 10 samples in it (or out of it)
   is flagged too few to rank, in text and --json, and no other is.
4. The one sensitivity table holds /sensitivity/<output>/ST, or |prcc| without ST, per input.
5. Every S1/ST outside [0, 1] in /sensitivity is flagged with its CI half-width (a small Ishigami
   Saltelli run, where x3's S1 ~ 0 falls below 0 by sampling error), and only those.
6. The Spearman/PRCC disagreement lines are exactly the pairs of /sensitivity with magnitudes
   0.3 apart or opposite signs (both >= 0.2), and the default ensemble has at least one.
usage: check_summary_layout.py TRIBOMC SRCDIR WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(cmd):
    return subprocess.run(cmd, env=ENV, capture_output=True, text=True, check=True, timeout=600).stdout


def ensemble(tribomc, scene, out, *sets):
    args = [a for s in sets for a in ("--set", s)]
    run(["mpiexec", "--oversubscribe", "-n", "2", tribomc, "run", scene, "--out", out, "--quiet", "--force", *args])
    return run([tribomc, "summary", out]), run([tribomc, "summary", out, "--all"]), \
        json.loads(run([tribomc, "summary", out, "--json"]))


def layout(text, full, js):
    first = text.find("motion type"), text.find("exceedance (outputs.exceed)"), text.find("\nscalar ")
    check(0 < first[0] < first[1] < first[2] < text.find("\nsensitivity: which input"),
          f"default text: classes, exceedances, scalars, then the sensitivity table {first}")
    check("\ncost " not in text and "\ncost " in full, "cost (solver work) only with --all")
    check("sensitivity of p_max" not in text and "sensitivity of p_max" in full and "mean given class" in full
          and "mean given class" not in text, "per-output sensitivity blocks and conditional means only with --all")
    check(all(r["output"] != "cost" for r in js["sensitivity_table"]["rows"]), "--json sensitivity_table without cost")


def bounded(f, js):
    ok = f["samples/status"][()] == 0
    for name in ("rest_fraction", "stick_fraction"):
        x = f["samples/" + name][()][ok]
        x = x[~np.isnan(x)]
        lo, hi = stats.t.interval(0.95, x.size - 1, loc=x.mean(), scale=x.std(ddof=1) / np.sqrt(x.size)) \
            if x.std() > 0 else (x.mean(), x.mean())  # a constant column: the point
        got = js["scalars"][name]
        want = [min(max(lo, 0.0), 1.0), min(max(hi, 0.0), 1.0)]
        check(np.allclose(got["mean_ci"], want, rtol=1e-9, atol=1e-15) and got["mean_ci_method"] != "student_t",
              f"{name}: mean CI {got['mean_ci']} = scipy t interval [{lo:.3g}, {hi:.3g}] clipped to [0, 1]")
    cis = [c for c in js["orbit"]["probability_ci"]] + [e["ci"] for e in js.get("exceed", [])]
    cis += [c for row in js.get("orbit_timeline", {}).get("probability_ci", []) for c in row]
    for v in js.get("survival", {}).values():
        cis += v["probability_ci"] + v["band_simultaneous"]
    cis += [js["scalars"][n]["mean_ci"] for n in ("rest_fraction", "stick_fraction")]
    check(len(cis) > 10 and all(0 <= a <= b <= 1 for a, b in cis), f"all {len(cis)} probability/fraction intervals in [0, 1]")
    return any(lo < 0 for lo in (js["scalars"]["rest_fraction"].get("mean_ci_student_t", [0])[:1]))


def few_flags(f, text, js):
    ok = f["samples/status"][()] == 0
    orbit = f["samples/orbit"][()][ok]
    codes = h5py.check_enum_dtype(f["samples/orbit"].dtype)
    n = orbit.size
    flagged = 0
    for c, flag in zip(js["orbit"]["classes"], js["orbit"]["too_few_to_rank"]):
        k = int(np.sum(orbit == codes[c])) if c != "failed" else 0
        want = c != "failed" and (0 < k < 10 or 0 < n - k < 10)
        flagged += want
        if k == 0 and c != "failed" or c == "failed" and js["status"]["failed"] == 0:
            unseen = [ln for ln in text.splitlines() if ln.startswith("not seen (0 samples")]
            check(len(unseen) == 1 and c in unseen[0].split(": ")[-1].split(", ") and not flag,
                  f"class {c}: no sample, listed once as not seen")
            continue
        line = [ln for ln in text.splitlines() if ln.split()[:1] == [c]][0]
        check(flag == want and (("too few to rank" in line) == want), f"class {c}: {k} of {n}, too few to rank: {want}")
        row = [r for r in js["sensitivity_table"]["rows"] if r["output"] == "orbit:" + c]
        if row:
            check(row[0]["support"] == k and row[0]["too_few_to_rank"] == want,
                  f"sensitivity row orbit:{c} carries its {k} samples and the flag {want}")
    for e in js["exceed"]:
        x = f["samples/" + e["output"]][()][ok]
        k = int(np.sum(x[~np.isnan(x)] > e["limit"]))
        want = 0 < k < 10 or 0 < e["n"] - k < 10
        flagged += want
        line = [ln for ln in text.splitlines() if ln.startswith(f"P({e['output']} > {e['limit_text']})")]
        check(e["exceed"] == k and e["too_few_to_rank"] == want and len(line) == 1
              and ("too few to rank" in line[0]) == want, f"P({e['output']} > {e['limit_text']}): {k}, flag {want}")
    return flagged


def table_values(f, js, min_rows):
    t = js["sensitivity_table"]
    good = len(t["rows"]) >= min_rows
    for r in t["rows"]:
        g = f["sensitivity/" + r["output"]]
        names = [s.decode() if isinstance(s, bytes) else s for s in g["names"][()]]
        want = g["ST"][()] if "ST" in g else np.abs(g["prcc"][()])
        method = "ST" if "ST" in g else "|PRCC|"
        vals = [r["values"][t["inputs"].index(nm)] for nm in names]
        good = good and r["method"] == method and np.allclose(vals, want, rtol=0, atol=1e-15)
        ci = g["ST_ci"][()] if "ST" in g else g["prcc_ci"][()]
        hw = [r["half_width"][t["inputs"].index(nm)] for nm in names]
        good = good and np.allclose(hw, (ci[:, 1] - ci[:, 0]) / 2, rtol=1e-12)
    check(good, f"sensitivity_table = /sensitivity ST or |prcc| and their half-widths ({len(t['rows'])} rows)")


def disagreements(f, text, js, expect_some):
    want = set()
    for out in js["sensitivity_table"]["rows"]:
        g = f["sensitivity/" + out["output"]]
        if "spearman" not in g or "prcc" not in g:
            continue
        names = [s.decode() if isinstance(s, bytes) else s for s in g["names"][()]]
        for nm, a, b in zip(names, g["spearman"][()], g["prcc"][()]):
            if abs(abs(a) - abs(b)) >= 0.3 or (a * b < 0 and abs(a) >= 0.2 and abs(b) >= 0.2):
                want.add((out["output"], nm))
    got = {(d["output"], d["input"]) for d in js["sensitivity_table"]["spearman_prcc_disagree"]}
    check(got == want and (len(want) > 0 or not expect_some), f"Spearman/PRCC disagreements = numpy's {sorted(want)[:4]}…")
    for o, i in want:
        check(any(ln.strip().startswith(f"{i} on {o}: Spearman") for ln in text.splitlines()), f"text line: {i} on {o}")


def out_of_range(f, full, js_all):
    want = {}
    for out in f["sensitivity"]:
        g = f["sensitivity/" + out]
        names = [s.decode() if isinstance(s, bytes) else s for s in g["names"][()]]
        for idx in ("S1", "ST"):
            if idx in g:
                for j, v in enumerate(g[idx][()]):
                    if v < 0 or v > 1:
                        ci = g[idx + "_ci"][()][j]
                        want[(out, names[j], idx)] = (v, (ci[1] - ci[0]) / 2)
    got = {(o["output"], o["input"], o["index"]): (o["value"], o["half_width"])
           for o in js_all["sensitivity_table"]["outside_unit_interval"]}
    check(len(want) > 0 and got.keys() == want.keys() and all(np.allclose(got[k], want[k]) for k in want),
          f"indices outside [0, 1] flagged with their half-widths: {want}")
    for (o, i, idx), (v, hw) in want.items():
        check(f"{idx} of {i} on {o} = {v:.3f} lies outside [0, 1]: sampling error (95% CI half-width {hw:.3f})" in full,
              f"text says {idx} of {i} on {o} is sampling error ± {hw:.3f}")


def main():
    tribomc, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "default.h5")
    text, full, js = ensemble(tribomc, os.path.join(src, "ensembles/default.toml"), out, "design.samples=600",
                              "outputs.exceed={ theta_max = 1.1, p_max = [1.7, 1.8] }")  # p_max > 1.8: 5 of 600
    print(text)
    layout(text, full, js)
    with h5py.File(out) as f:
        negative_t = bounded(f, js)
        check(negative_t, "the default ensemble's rest_fraction t interval reaches below 0 (so the clipping is tested)")
        check(few_flags(f, text, js) > 1, "a class and an exceedance are too few to rank")
        table_values(f, js, 10)
        disagreements(f, text, js, expect_some=True)
    ish = os.path.join(work, "ishigami.h5")
    _, full, _ = ensemble(tribomc, os.path.join(src, "ensembles/ishigami.toml"), ish, "design.samples=64",
                          "sensitivity.bootstrap=200")
    js_all = json.loads(run([tribomc, "summary", ish, "--json", "--all"]))
    with h5py.File(ish) as f:
        table_values(f, js_all, 1)
        out_of_range(f, full, js_all)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all summary layout checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
