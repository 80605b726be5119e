#!/usr/bin/python3
"""solver.accuracy_pilot (issue 16 item 5; docs/result-file.md "/run/accuracy") on default.toml
with 400 samples and a pilot of 40 rows, on 2 ranks:
- /samples and /inputs are bit-identical with and without the pilot (compare_h5.py);
- /run/accuracy's rows equal the CSV row of the same setting that `work-precision --ensemble
  --pilot 40` writes (a second command), and the mean and class biases equal what numpy computes
  from that study's pilot.csv (paired differences against the tight reference);
- the pilot's values at the run's setting are the run's own first 40 rows of /samples;
- every /run/accuracy dataset has units and a description;
- `summary` prints "solver bias <= x, y of the interval" with y = x / the printed half-width, in
  text and --json; a file without a pilot shows nothing of it.

usage: check_run_accuracy.py TRIBOMC WORKDIR"""
import csv
import json
import os
import re
import subprocess
import sys
import tomllib

import h5py
import numpy as np

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
SCENE = os.path.join(SRC, "ensembles", "default.toml")
PILOT = 40
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def sh(cmd):
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        raise SystemExit(f"{' '.join(cmd)} exited {r.returncode}")
    return r.stdout


def run(tribomc, out, sets):
    cmd = ["mpiexec", "-n", "2", tribomc, "run", SCENE, "--out", out, "--force", "--quiet", "--set", "design.samples=400"]
    for s in sets:
        cmd += ["--set", s]
    sh(cmd)


def strs(ds):
    return [x.decode() if isinstance(x, bytes) else str(x) for x in ds[()]]


def setting_matches(label, settings):
    """The work-precision label ("solver.modes=10 solver.tail=quasistatic ...") holds the run's values."""
    own = {k: v.strip('"') for k, v in (s.split("=", 1) for s in settings)}
    for tok in label.split():
        k, v = tok.split("=", 1)
        try:
            if float(own[k]) != float(v):
                return False
        except ValueError:
            if own.get(k) != v:
                return False
    return True


def main():
    tribomc, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    a, b, wp = (os.path.join(work, n) for n in ("pilot.h5", "plain.h5", "wp"))
    run(tribomc, a, [f"solver.accuracy_pilot={PILOT}"])
    run(tribomc, b, [])
    r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests", "ensemble", "compare_h5.py"), a, b,
                        "--expect-complete"], capture_output=True, text=True)
    check(r.returncode == 0, "/inputs and /samples bit-identical with and without solver.accuracy_pilot")
    sh(["mpiexec", "-n", "2", tribomc, "work-precision", SCENE, "--ensemble", "--pilot", str(PILOT),
        "--set", "design.samples=400", "--out", wp])

    f = h5py.File(a, "r")
    g = f["run/accuracy"]
    for name, ds in g.items():
        check("units" in ds.attrs and "description" in ds.attrs and len(ds.attrs["description"]) > 0,
              f"/run/accuracy/{name} has units and a description")
    settings = strs(g["settings"])
    with open(SCENE, "rb") as fh:
        solver = tomllib.load(fh)["solver"]
    check(f"solver.modes={solver['modes']}" in settings and f'solver.tail="{solver["tail"]}"' in settings
          and f"solver.accuracy_pilot={PILOT}" in settings, "settings: the scene's effective [solver] values")
    check(int(g["pilot_rows"][()]) == PILOT, "pilot_rows = 40")
    check(float(g["rank_seconds"][()]) > 0, "rank_seconds > 0")
    stat = strs(g["statistic"])
    cols = {k: g[k][()] for k in ("bias", "bias_ci_low", "bias_ci_high", "halfwidth")}

    rows = list(csv.DictReader(open(os.path.join(wp, "ensemble_precision.csv"))))
    labels = list(dict.fromkeys(r["setting"] for r in rows))
    mine = [l for l in labels if setting_matches(l, settings)]
    check(len(mine) == 1, f"work-precision's ladder has the run's setting once ({mine})")
    ref_label = labels[0]
    check(" ".join(strs(g["reference"])) == ref_label, "reference = the study's tight setting")
    csv_rows = {r["statistic"]: r for r in rows if r["setting"] == mine[0]}
    check(sorted(csv_rows) == sorted(stat), f"the same {len(stat)} statistics as the study's CSV")
    worst = 0.0
    for i, s in enumerate(stat):
        for k, col in (("bias", "bias"), ("bias_ci_low", "bias_ci_low"), ("bias_ci_high", "bias_ci_high"),
                       ("halfwidth", "halfwidth")):
            x, y = cols[col][i], float(csv_rows[s][k])
            worst = max(worst, abs(x - y) / max(abs(y), 1e-300) if y != 0 else abs(x))
    check(worst < 1e-5, f"bias, its interval and half-width equal the CSV's (%.6e printing; worst rel. {worst:.1e})")

    # numpy on the study's pilot values: paired mean differences (all LHS rows count).
    pil = list(csv.DictReader(open(os.path.join(wp, "pilot.csv"))))
    idx = {l: str(i) for i, l in enumerate(labels)}
    tr = [p for p in pil if p["setting"] == idx[mine[0]]]
    rf = [p for p in pil if p["setting"] == idx[ref_label]]
    check(len(tr) == PILOT and len(rf) == PILOT, "pilot.csv has 40 rows of both settings")
    for name in ("theta_max", "p_max", "impact_energy"):
        x = np.array([float(p[name]) for p in tr])
        y = np.array([float(p[name]) for p in rf])
        want = float(np.mean(x - y))
        got = cols["bias"][stat.index(f"mean({name})")]
        check(abs(got - want) <= 1e-12 * max(1.0, abs(want)) + 1e-15, f"mean({name}) bias {got:.6g} = numpy {want:.6g}")
        own = f["samples/" + name][:PILOT]
        check(np.array_equal(own, x), f"the pilot's {name} at the run's setting = the run's own first 40 rows")
    for cls in ("P1_slip", "P2_slip", "sparse", "contact_lost"):
        want = float(np.mean([(p["class"] == cls) - (q["class"] == cls) for p, q in zip(tr, rf)]))
        got = cols["bias"][stat.index(f"P(class={cls})")]
        check(abs(got - want) < 1e-15, f"P(class={cls}) bias {got} = numpy {want}")

    # summary: the line beside each interval, with y = x / printed half-width.
    text = sh([tribomc, "summary", a])
    line = next(l for l in text.splitlines() if l.startswith("theta_max "))
    m = re.search(r"\[([-\d.e+]+), ([-\d.e+]+)\].*solver bias \u2264 ([-\d.e+]+), ([-\d.e+]+) of the interval", line)
    check(m is not None, "summary prints 'solver bias <= x, y of the interval' beside mean theta_max: " + line.strip())
    if m:
        lo, hi, x, y = map(float, m.groups())
        i = stat.index("mean(theta_max)")
        bound = max(abs(cols["bias_ci_low"][i]), abs(cols["bias_ci_high"][i]))
        check(abs(x - bound) <= 0.05 * bound, f"x = max |bias interval end| ({x} vs {bound:.3g})")
        check(abs(y - bound / ((hi - lo) / 2)) <= 0.05 * y, f"y = x / half-width of the printed interval ({y})")
    for label in ("P1_slip ", "P(p_max > 1.7)"):
        l = next(l for l in text.splitlines() if l.startswith(label))
        check("solver bias \u2264" in l, f"summary: the line beside {label.strip()}")
    js = json.loads(sh([tribomc, "summary", "--json", a]))
    sb = js["scalars"]["theta_max"]["solver_bias"]
    check(abs(sb["bound"] - bound) <= 1e-12 * bound, "--json scalars.theta_max.solver_bias.bound")
    check("solver_bias" in js["exceed"][0] and len(js["orbit"]["solver_bias"]) == len(js["orbit"]["classes"]),
          "--json: exceed[].solver_bias, orbit.solver_bias per class")
    plain = sh([tribomc, "summary", b])
    check("solver bias" not in plain, "summary of a file without a pilot prints no solver bias")
    jp = json.loads(sh([tribomc, "summary", "--json", b]))
    check("solver_bias" not in jp["scalars"]["theta_max"] and "solver_bias" not in jp["orbit"],
          "--json of a file without a pilot has no solver_bias")
    with h5py.File(b, "r") as fb:
        check("run/accuracy/settings" in fb and "run/accuracy/bias" not in fb,
              "without a pilot /run/accuracy holds the settings only")

    print(f"{len(failures)} failed" if failures else "all ok")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
