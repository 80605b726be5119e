#!/usr/bin/python3
"""SI in and out of physical scenes (issue 15), through `tribomc run` on 2 ranks:

1. outputs.exceed limits with units on tests/ensemble/scenes/physical-scales.toml (Omega and U0
   uncertain, so t*, P*, T*, U0 differ per sample): every stored P(X > limit) is exactly the
   fraction of /samples/X times the row's stored scale above the limit (the limit's decimal
   exponent shifted, as a user means "1.6e-2 nm"), in /summary, in `summary --json` and in the
   text table; at least one limit gives a different count with the nominal scale (the test can
   tell per-sample from nominal).
2. The sensitivity of an exceedance ("theta_max > 0.75 K") is the rank correlation of its 0/1
   indicator with the inputs: equal to scipy's Spearman of that indicator.
3. `summary` of the physical file is in SI by default (the same numbers as `--units physical`);
   the class-conditional means are in SI, equal to numpy over the rows of each class (classes by the
   file's enum names); `--units dimensionless` is the stored dimensionless table; a dimensionless
   scene's summary is unchanged (no units).
4. solver.horizon = "2 ms" in a scene whose t* is fixed: `solve --json` runs to tau = 2e-3/t*
   and its series_physical.t and events' t are tau*t* in s.

usage: check_si.py TRIBOMC SOURCE_DIR WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
FAILS = []
# scalar -> (limit as written, as stored (normalised), scale column, SI value as a user means it)
LIMITS = {"theta_max": ("0.75 K", "0.75 K", "T_star", float("0.75")),
          "p_max": ("4.2 MPa", "4.2 MPa", "P_star", float("4.2e6")),
          "wear_final": ("1.6e-2 nm", "0.016 nm", "U0", float("1.6e-11"))}


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        FAILS.append(what)


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def stored_scale(f, name):
    """A per-sample scale column as the file stores it (/physical/scales/<name>, or the older
    /inputs_dimensionless/<name>)."""
    for path in (f"physical/scales/{name}", f"inputs_dimensionless/{name}"):
        if path in f:
            return f[path][()]
    raise KeyError(name)


def run(cmd, **kw):
    return subprocess.run(cmd, env=ENV, capture_output=True, text=True, **kw)


def exceedances(tribomc, src, work):
    scene = os.path.join(src, "tests/ensemble/scenes/physical-scales.toml")
    out = os.path.join(work, "si.h5")
    exceed = "{" + ", ".join(f'{k} = "{v[0]}"' for k, v in LIMITS.items()) + "}"
    r = run(["mpiexec", "-n", "2", tribomc, "run", scene, "--out", out, "--quiet", "--set", "design.samples=64",
             "--set", f"outputs.exceed={exceed}", "--set", 'sensitivity.outputs=["theta_max > 0.75 K", "p_max"]'])
    check(r.returncode == 0, f"run with SI limits exits 0 ({r.stderr.strip()[:200]})")
    js = json.loads(run([tribomc, "summary", out, "--json"]).stdout)
    txt = run([tribomc, "summary", out]).stdout
    differs = False
    with h5py.File(out, "r") as f:
        ok = f["samples/status"][()] == 0
        for name, (_, lim, col, si) in LIMITS.items():
            v = (f[f"samples/{name}"][()] * stored_scale(f, col))[ok]
            k, n = int(np.sum(v > si)), int(v.size)
            g = f[f"summary/{name}/exceed/{lim}"]
            check(int(g["exceed"][()][0]) == k and int(g["n"][()][0]) == n and float(g["probability"][()]) == k / n,
                  f"P({name} > {lim}) = {k}/{n} exactly from /samples x /{col} (stored {g['exceed'][()][0]}/{g['n'][()][0]})")
            check(0 < k < n, f"P({name} > {lim}) is strictly between 0 and 1 (the limit discriminates)")
            check(float(g["limit"][()]) == si and text(g["unit"][()][0]) == {"T_star": "K", "P_star": "Pa", "U0": "m"}[col],
                  f"{name}: limit stored as {si!r} with its SI unit")
            nominal = int(np.sum(f[f"samples/{name}"][()][ok] * float(f.attrs[col]) > si))
            differs = differs or nominal != k
            e = [x for x in js["exceed"] if x["output"] == name and x["limit_text"] == lim]
            check(len(e) == 1 and e[0]["exceed"] == k and e[0]["probability"] == k / n and e[0]["limit"] == si,
                  f"summary --json has P({name} > {lim}) with limit {si!r}")
            check(f"P({name} > {lim})" in txt, f"summary prints P({name} > {lim})")
        check(differs, "some SI limit counts differently with the nominal scale (the check tells per-sample from nominal)")
        # 2. the exceedance indicator's rank correlation
        g = f["sensitivity/theta_max > 0.75 K"]
        names = [text(x) for x in g["names"][()]]
        X = f["inputs/values"][()]
        y = (f["samples/theta_max"][()] * stored_scale(f, "T_star") > 0.75).astype(float)
        for j, nm in enumerate(names):
            rho = stats.spearmanr(X[ok, j], y[ok]).statistic
            check(abs(g["spearman"][()][j] - rho) < 1e-12, f"Spearman of 1[theta_max > 0.75 K] with {nm}: "
                  f"{g['spearman'][()][j]:.6f} vs scipy {rho:.6f}")
    return out


def summaries(tribomc, src, work, out):
    a, b = run([tribomc, "summary", out, "--json"]).stdout, run([tribomc, "summary", out, "--json", "--units", "physical"]).stdout
    ja, jb = json.loads(a), json.loads(b)
    check(ja["units"] == "physical" and a == b, "summary of a physical file defaults to --units physical")
    jd = json.loads(run([tribomc, "summary", out, "--json", "--units", "dimensionless"]).stdout)
    with h5py.File(out, "r") as f:
        check(jd["units"] == "dimensionless" and jd["scalars"]["p_max"]["mean"] == float(f["summary/p_max/mean"][()]),
              "--units dimensionless gives the stored dimensionless statistics")
        enum = h5py.check_enum_dtype(f["samples/orbit"].dtype)
        code = f["samples/orbit"][()]
        ok = f["samples/status"][()] == 0
        p = f["samples/p_max"][()] * stored_scale(f, "P_star")
        for cls, d in ja["conditional"].items():
            sel = ok & (code == enum[cls])
            check(d["p_max"]["unit"] == "Pa" and d["p_max"]["n"] == int(sel.sum())
                  and abs(d["p_max"]["mean"] - p[sel].mean()) <= 1e-12 * abs(p[sel].mean()),
                  f"conditional mean of p_max given {cls} in Pa: {d['p_max']['mean']:.9g} vs numpy {p[sel].mean():.9g}")
    # a dimensionless scene is unchanged
    dim = os.path.join(work, "dim.h5")
    r = run(["mpiexec", "-n", "2", tribomc, "run", os.path.join(src, "ensembles/default.toml"), "--out", dim, "--quiet",
             "--set", "design.samples=4"])
    js = json.loads(run([tribomc, "summary", dim, "--json"]).stdout)
    check(r.returncode == 0 and js["units"] == "dimensionless" and "unit" not in js["scalars"]["p_max"],
          "a dimensionless scene's summary stays dimensionless, without units")


def horizon_in_seconds(tribomc, src, work):
    scene = os.path.join(work, "fixed.toml")
    with open(os.path.join(src, "ensembles/bronze-bush.toml")) as f:
        body = f.read()
    # without the uncertain Omega, t* is one number for every sample
    start = body.index("[uncertain.Omega]")
    body = body[:start] + body[body.index("[uncertain.K_w]"):]
    with open(scene, "w") as f:
        f.write(body)
    r = run([tribomc, "solve", scene, "--set", "solver.horizon=2 ms", "--json"])
    check(r.returncode == 0, f"solve with solver.horizon = \"2 ms\" exits 0 ({r.stderr.strip()[:200]})")
    d = json.loads(r.stdout)
    t_star = d["scales"]["t_star"]
    tau, t = d["series"]["tau"], d["series_physical"]["t"]
    check(abs(tau[-1] - 2e-3 / t_star) <= 1e-12 * tau[-1], f"the output grid follows the horizon: tau ends at "
          f"{tau[-1]:.12g} = 2 ms / t_star = {2e-3 / t_star:.12g}")
    check(abs(t[-1] - 2e-3) <= 1e-15 and all(abs(a - b * t_star) <= 1e-15 * max(1, a) for a, b in zip(t, tau)),
          f"series_physical.t = tau*t_star, ending at {t[-1]!r} s")
    ev = d["events"]
    check(len(ev) > 0 and all(abs(e["t"] - e["tau"] * t_star) <= 1e-18 + 1e-15 * e["t"] for e in ev),
          f"every event carries t = tau*t_star [s] ({len(ev)} events)")
    txt = run([tribomc, "solve", scene, "--set", "solver.horizon=2 ms"]).stdout
    check("t [s]" in txt and "t in [0, 0.002] s" in txt, "solve's text gives event times in s and the horizon in s")


def main():
    tribomc, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = exceedances(tribomc, src, work)
    summaries(tribomc, src, work, out)
    horizon_in_seconds(tribomc, src, work)
    print(f"{len(FAILS)} failed" if FAILS else "all passed")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
