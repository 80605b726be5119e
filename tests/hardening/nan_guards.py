#!/usr/bin/python3
"""No NaN or inf reaches /summary or /sensitivity (issue 6 item 5; docs/hardening.md).

Runs tests/hardening/scenes/nan.toml on 2 ranks: an ensemble in which some samples fail (event
cap), a few are periodic and most are not (their `period` is NaN, which DESIGN.md allows in
/samples/period only). Then, with h5py:

  1. every floating-point dataset under /summary and /sensitivity is finite;
  2. the statistics skip failed rows and NaN values: n_valid counts the ok rows with a finite
     value, mean and quantiles agree with numpy over exactly those values (quantiles type 7 =
     numpy's default "linear"), and the histogram counts add up to n_valid;
  3. the file has a mix: failed rows, periodic rows and rows with period = NaN (else the test
     would prove nothing).

A dataset path listed in KNOWN (a glob) is a documented gap with the file to fix: it is reported
as XFAIL instead of failing the test, and as XPASS once it is finite.

usage: nan_guards.py TRIBOMC SCENE WORKDIR
"""
import fnmatch
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

# Known non-finite datasets (glob -> the file to fix). Empty: undefined statistics (no or one
# valid value) used to be written as NaN (src/ensemble/run.cpp finish_file, postpass.cpp); the
# ensemble now leaves them out, so every check here is strict.
KNOWN = {}
# Two runs of the scene: as it is (a mix), and with k so low that no sample is periodic (every
# period is NaN, so the period statistics have no data at all).
SCENARIOS = [
    ("mixed", []),
    ("none periodic", ["--set", "uncertain.k.upper=0.75", "--set", "design.samples=16"]),
]


def known(path):
    for pat, why in KNOWN.items():
        if fnmatch.fnmatch(path, pat):
            return why
    return None


def check_file(out, scenario, check, xfails):
    with h5py.File(out, "r") as f:
        st = f["samples/status"][()]
        period = f["samples/period"][()]
        ok = st == 0
        n_failed, n_periodic, n_nan = int((st == 1).sum()), int(np.isfinite(period[ok]).sum()), int(np.isnan(period[ok]).sum())
        print(f"[{scenario}] {st.size} samples: {n_failed} failed, {n_periodic} periodic, {n_nan} with period = NaN")
        if scenario == "mixed":
            check(n_failed > 0 and n_periodic > 0 and n_nan > 0, "the ensemble mixes failed, periodic and non-periodic samples")
        else:
            check(n_periodic == 0 and n_nan > 0, "no sample is periodic")

        # 1. finiteness of every float dataset under /summary and /sensitivity
        floats = []
        for top in ("summary", "sensitivity"):
            if top in f:
                f[top].visititems(lambda n, o, top=top: floats.append(f"{top}/{n}")
                                  if isinstance(o, h5py.Dataset) and o.dtype.kind == "f" else None)
        print(f"[{scenario}] {len(floats)} floating-point datasets under /summary and /sensitivity")
        check(len(floats) > 20, "there are statistics to check")
        for p in floats:
            v = np.asarray(f[p][()], dtype=float)
            finite = bool(np.all(np.isfinite(v)))
            why = known(p)
            if not finite and why:
                xfails.append(p)
                print(f"XFAIL {p} = {v.ravel()[:4]} (known: {why})")
            elif not finite:
                check(False, f"{p} is finite (it is {v.ravel()[:6]})")

        # 2. the statistics skip failed rows and NaN values
        names = [s.decode() for s in f["run/scalars"][()]]
        levels = f[f"summary/{names[0]}/quantile_levels"][()]
        for s in names:
            x = f[f"samples/{s}"][()][ok]
            x = x[~np.isnan(x)]
            base = f"summary/{s}/"
            check(int(f[base + "n_valid"][()]) == x.size, f"{s}: n_valid = {x.size} (ok rows, NaN skipped)")
            if x.size >= 1:
                m = float(f[base + "mean"][()])
                check(abs(m - x.mean()) <= 1e-12 * max(1.0, abs(x.mean())), f"{s}: mean = numpy mean of the valid values")
                q = f[base + "quantiles"][()]
                check(np.allclose(q, np.quantile(x, levels), rtol=1e-12, atol=1e-14), f"{s}: quantiles = numpy type-7 quantiles")
                check(int(f[base + "histogram_counts"][()].sum()) == x.size, f"{s}: histogram counts add up to n_valid")
        # series bands skip failed rows
        for s in ("phi", "v"):
            y = f[f"series/{s}"][()][ok]
            m = f[f"summary/series/{s}/mean"][()]
            check(np.allclose(m, y.mean(axis=0), rtol=1e-12, atol=1e-14), f"series {s}: mean over the ok rows only")


def main():
    tribomc, scene, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    fails, xfails = [], []

    def check(cond, what):
        if not cond:
            print("FAIL  " + what)
            fails.append(what)

    for i, (scenario, sets) in enumerate(SCENARIOS):
        out = os.path.join(work, f"nan{i}.h5")
        r = subprocess.run(["mpirun", "-q", "-n", "2", tribomc, "run", scene, *sets, "--out", out, "--quiet"], env=env)
        if r.returncode not in (0, 3):
            check(False, f"[{scenario}] exit {r.returncode}, expected 0 or 3")
            continue
        n0 = len(fails)
        check_file(out, scenario, check, xfails)
        print(f"[{scenario}] {'ok' if len(fails) == n0 else 'FAILED'}")
    unused = [p for p in KNOWN if not any(fnmatch.fnmatch(x, p) for x in xfails)]
    for p in unused:
        print(f"XPASS no dataset matching {p} is non-finite any more: remove it from KNOWN")
    print(f"{len(fails)} failed, {len(xfails)} known non-finite datasets (xfail): {', '.join(xfails)}")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
