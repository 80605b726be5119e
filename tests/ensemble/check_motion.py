#!/usr/bin/python3
"""The ensemble's motion statistics (docs/classes.md §6–§7) against numpy on the file's own rows,
and files written before the motion types.

1. The default heat-and-wear scene at N = 240 on 2 ranks:
   - /samples/orbit_timeline (N x K, the /samples/orbit enum), /samples/settled, /samples/pattern;
   - /summary/orbit/settled_counts, /summary/orbit_timeline (window_edges, counts, probability and its
     Wilson intervals, columns = /summary/orbit/classes) and /summary/survival/<event> (probability,
     pointwise Wilson, the simultaneous DKW ∩ Bonferroni-Wilson band) recomputed here from /samples
     with this script's own Wilson and DKW formulas;
   - consistency: an end state of /samples/orbit is the last window's class; a sample with
     orbit contact_lost has its tau_contact_lost within the horizon;
   - `summary` text shows the settled counts, the timeline and the survival tables, `--json` the
     same numbers as the file.
2. tests/ensemble/data/pre-motion-types.h5, written by tribomc cfedee6 (enum with `drifting`, no
   motion datasets): `summary`, `summary --json` and scripts/report.py still read it, by names.

usage: check_motion.py TRIBOMC SOURCE_DIR WORKDIR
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
Z95 = 1.959963984540054
fails = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        fails.append(what)


def norm_ppf(p):
    """Φ⁻¹(p) by bisection on erf (independent of the C++ quantile)."""
    lo, hi = -40.0, 40.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if 0.5 * (1 + math.erf(mid / math.sqrt(2))) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def wilson(k, n, z=Z95):
    k, n = np.asarray(k, float), float(n)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return np.where(k == 0, 0, np.maximum(0, centre - half)), np.where(k == n, 1, np.minimum(1, centre + half))


def new_file(tribomc, src, work):
    h5 = os.path.join(work, "default.h5")
    r = subprocess.run(["mpirun", "-q", "-n", "2", tribomc, "run", os.path.join(src, "ensembles/default.toml"), "--out", h5,
                        "--quiet", "--set", "design.samples=240"], env=ENV)
    check(r.returncode in (0, 3), f"default.toml at N = 240: exit {r.returncode}")
    with h5py.File(h5, "r") as f:
        enum = h5py.check_enum_dtype(f["samples/orbit"].dtype)
        names = [x.decode() for x in f["summary/orbit/classes"][()]]
        check(names == sorted(enum, key=enum.get), "/summary/orbit/classes are the enum's names in value order")
        check(h5py.check_enum_dtype(f["samples/orbit_timeline"].dtype) == enum, "/samples/orbit_timeline has the same enum")
        st, orbit, tl = f["samples/status"][()], f["samples/orbit"][()], f["samples/orbit_timeline"][()]
        settled, pattern = f["samples/settled"][()], f["samples/pattern"][()]
        N, K = tl.shape
        check(K == 10 and N == 240, f"/samples/orbit_timeline is N x 10 ({N} x {K})")
        g = f["summary/orbit_timeline"]
        H = 100.0
        check(np.array_equal(g["window_edges"][()], H * np.arange(K + 1) / K), "window_edges tile [0, 100]")
        rows = st >= 0
        counts = np.array([[np.sum(tl[rows, w] == c) for c in range(len(names))] for w in range(K)])
        check(np.array_equal(g["counts"][()], counts), "timeline counts = numpy on /samples/orbit_timeline")
        check(np.array_equal(g["probability"][()], counts / rows.sum()), "timeline probability = counts / n")
        lo, hi = wilson(counts, rows.sum())
        ci = g["probability_ci"][()]
        check(ci.shape == (K, len(names), 2) and np.allclose(ci[..., 0], lo, atol=1e-14) and np.allclose(ci[..., 1], hi, atol=1e-14),
              "timeline Wilson intervals = this script's formula")
        sc = np.array([np.sum((st == 0) & (orbit == c) & (settled == 1)) for c in range(len(names))])
        check(np.array_equal(f["summary/orbit/settled_counts"][()], sc), "settled_counts = numpy on /samples/settled")
        check(pattern.dtype.kind == "S" and any(p == b"+" for p in pattern), "/samples/pattern holds the cycles' symbols")
        for end in ("contact_lost", "rest_at_stop", "failed"):
            c = enum[end]
            check(np.array_equal(orbit == c, tl[:, -1] == c), f"{end} in /samples/orbit exactly where the last window is {end}")
        lost = orbit == enum["contact_lost"]
        tcl = f["samples/tau_contact_lost"][()]
        check(lost.any() and np.all(tcl[lost] <= H), "contact_lost samples have tau_contact_lost <= horizon")
        ok = st == 0
        n = ok.sum()
        T = f["series/tau"].shape[0]  # the survival points: the scene's output grid
        bonf_z = norm_ppf(1 - 0.05 / 2 / 2 / T)  # Bonferroni over the T points at alpha/2
        eps = math.sqrt(math.log(2 / (0.05 / 2)) / (2 * n))  # DKW at alpha/2
        for ev, col in (("contact_lost", "tau_contact_lost"), ("rest", "tau_rest"), ("first_stick", "tau_first_stick")):
            s = f[f"summary/survival/{ev}"]
            tau = s["tau"][()]
            t_ev = f[f"samples/{col}"][()][ok]
            alive = np.array([np.sum(~(t_ev <= t)) for t in tau])
            check(np.array_equal(tau, f["series/tau"][()]), f"survival/{ev} on the scene's output grid")
            check(np.array_equal(s["probability"][()], alive / n), f"survival/{ev} = fraction of ok rows with tau > t")
            wl, wh = wilson(alive, n)
            pc = s["probability_ci"][()]
            check(np.allclose(pc[:, 0], wl, atol=1e-14) and np.allclose(pc[:, 1], wh, atol=1e-14), f"survival/{ev}: pointwise Wilson")
            bl, bh = wilson(alive, n, bonf_z)
            p = alive / n
            band = s["band_simultaneous"][()]
            check(np.allclose(band[:, 0], np.maximum.reduce([np.zeros_like(p), p - eps, bl]), atol=1e-9)
                  and np.allclose(band[:, 1], np.minimum.reduce([np.ones_like(p), p + eps, bh]), atol=1e-9),
                  f"survival/{ev}: simultaneous band = DKW(alpha/2) ∩ Bonferroni-Wilson(alpha/2T)")
        surv = f["summary/survival/contact_lost/probability"][()]
    text = subprocess.run([tribomc, "summary", h5], capture_output=True, text=True).stdout
    check("settled unsettled" in text and "motion type over time (10 windows" in text and "survival: P(not reached" in text,
          "summary shows the settled counts, the timeline and the survival tables")
    j = json.loads(subprocess.run([tribomc, "summary", h5, "--json"], capture_output=True, text=True).stdout)
    check(j["orbit"]["settled_counts"] == sc.tolist(), "summary --json: orbit.settled_counts")
    check(np.array_equal(np.array(j["orbit_timeline"]["probability"]), counts / rows.sum()), "summary --json: orbit_timeline")
    check(j["survival"]["contact_lost"]["probability"] == surv.tolist(), "summary --json: survival")


def old_file(tribomc, src, work):
    old = os.path.join(src, "tests/ensemble/data/pre-motion-types.h5")
    r = subprocess.run([tribomc, "summary", old], capture_output=True, text=True)
    check(r.returncode == 0, f"summary of a file written before the motion types: exit {r.returncode} {r.stderr[-200:]}")
    check("drifting" in r.stdout and "settled" not in r.stdout and "motion type over time" not in r.stdout,
          "its class table shows its own classes (drifting), without settled counts or timeline")
    j = json.loads(subprocess.run([tribomc, "summary", old, "--json"], capture_output=True, text=True).stdout)
    with h5py.File(old, "r") as f:
        enum = h5py.check_enum_dtype(f["samples/orbit"].dtype)
        want = int(np.sum(f["samples/orbit"][()] == enum["drifting"]))
    check(j["orbit"]["counts"][j["orbit"]["classes"].index("drifting")] == want, "summary --json counts drifting by name")
    out = os.path.join(work, "old_report")
    r = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/report.py"), old, "--out", out], capture_output=True,
                       text=True)
    check(r.returncode == 0 and os.path.exists(os.path.join(out, "classes.png")), f"report.py reads it {r.stderr[-300:]}")
    index = open(os.path.join(out, "index.md")).read() if os.path.exists(os.path.join(out, "index.md")) else ""
    check("| drifting |" in index and "motion_over_time" not in index, "its index.md lists drifting, no timeline figure")


def main():
    tribomc, src, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    new_file(tribomc, src, work)
    old_file(tribomc, src, work)
    print(f"{len(fails)} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
