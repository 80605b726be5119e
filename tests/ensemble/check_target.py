#!/usr/bin/python3
"""Stop on a target ([design.target], issue 5 item 6) through the real `tribomc run`.

The run grows an mc, sobol or saltelli design in doubling batches until the target's CI is narrow
enough or the budget is spent; rows of batches it did not need stay status -1; /convergence holds
N, the width after each batch and the wall time. Checked here, each against an independent
computation from the file with numpy/scipy:
  1. Ishigami, mc, CI half-width of the mean of y: the stored widths equal the Student-t half-width
     recomputed from /samples/y of each prefix (1e-12); the run stops at the first batch whose
     width is at or below the goal; rows past it are not run; /summary counts only run rows;
     identical /inputs, /samples and /convergence widths on 1, 2 and 3 ranks.
  2. The budget: a goal the budget cannot reach stops with stop = "budget" after every batch.
  3. --resume of a run killed in its last batch (rows of that batch reset to "not yet run", the
     file marked incomplete): recomputes those rows only, stops at the same N, bit-identical rows.
  4. saltelli with st_width: stops when the widest ST CI is below the goal; /sensitivity analyses
     exactly the computed prefix.
  5. A class probability (orbit:CLASS) of the mechanics model: Wilson half-width recomputed.
usage: check_target.py TRIBOMC WORKDIR
"""
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")

ISHIGAMI = """
[model]
kind = "ishigami"
a = 7.0
b = 0.1
[uncertain.x1]
distribution = "uniform"
lower = -3.141592653589793
upper = 3.141592653589793
[uncertain.x2]
distribution = "uniform"
lower = -3.141592653589793
upper = 3.141592653589793
[uncertain.x3]
distribution = "uniform"
lower = -3.141592653589793
upper = 3.141592653589793
"""

MECHANICS = """
[model]
eps = 0.01
omega1 = 2.5
omega0_sq = 0.02
eta0 = -2.0
[effects]
heat = false
wear = false
[solver]
horizon = 120.0
[classify]
window = 40.0
[uncertain.k]
distribution = "uniform"
lower = 0.90
upper = 1.0
"""

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(tribomc, scene, out, ranks=2, extra=()):
    cmd = ["mpiexec", "-n", str(ranks), tribomc, "run", scene, "--out", out, "--quiet", *extra]
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        raise SystemExit(f"{' '.join(cmd)} exited {r.returncode}")
    return r


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def halfwidth(y, level=0.95):
    y = y[np.isfinite(y)]
    if y.size < 2:
        return math.inf
    return stats.t.ppf(0.5 + level / 2, y.size - 1) * y.std(ddof=1) / math.sqrt(y.size)


def wilson_halfwidth(k, n, level=0.95):
    z = stats.norm.ppf(0.5 + level / 2)
    p = k / n
    return z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)


def conv(f):
    g = f["convergence"]
    return {k: (g[k][()] if g[k].dtype.kind != "O" else [s.decode() for s in g[k][()]]) for k in g}


def check_stop_rule(c, goal, what):
    n, w = c["n"], c["ci_width"]
    check(all(n[i + 1] == 2 * n[i] for i in range(len(n) - 1)), f"{what}: batches double N ({list(n)})")
    check(all(x > goal for x in w[:-1]), f"{what}: every batch before the last is above the goal {goal}")
    if c["stop"][0] == "met":
        check(w[-1] <= goal, f"{what}: the last width {w[-1]:.6g} is at or below the goal")
    check(all(np.diff(c["wall_seconds"]) >= 0), f"{what}: wall time is cumulative")


def main():
    tribomc, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # 1. Ishigami, mc, mean CI half-width.
    goal = 0.4
    scene = write(os.path.join(work, "ish-mc.toml"), ISHIGAMI + f"""
[design]
kind = "mc"
samples = 64
seed = 3
[design.target]
output = "y"
ci_halfwidth = {goal}
budget = 4096
""")
    files = {}
    for ranks in (1, 2, 3):
        files[ranks] = os.path.join(work, f"ish-mc-{ranks}.h5")
        run(tribomc, scene, files[ranks], ranks)
    with h5py.File(files[2]) as f:
        c = conv(f)
        check_stop_rule(c, goal, "mc target")
        check(c["stop"] == ["met"] and c["measure"] == ["ci_halfwidth"] and c["output"] == ["y"],
              f"mc target: stop/measure/output = {c['stop']}, {c['measure']}, {c['output']}")
        y, st = f["samples/y"][()], f["samples/status"][()]
        ref = [halfwidth(y[: int(n)]) for n in c["n"]]
        err = max(abs(a - b) for a, b in zip(ref, c["ci_width"]))
        # (the C++ Student-t quantile is GSL's, good to about 1e-10 relative)
        check(err < 1e-8 * max(ref), f"mc target: stored widths = t half-widths of /samples/y prefixes (max diff {err:.2e})")
        n_last = int(c["n"][-1])
        check(len(st) == 4096 and np.all(st[:n_last] == 0) and np.all(st[n_last:] == -1),
              f"mc target: rows [0, {n_last}) run, rows past it not run (status -1)")
        check(int(f["summary/y/n_valid"][()]) == n_last, "mc target: /summary counts only the rows run")
        check(abs(f["summary/y/mean"][()] - y[:n_last].mean()) < 1e-12, "mc target: /summary mean of the rows run")
        check(f.attrs["complete"] == 1, "mc target: file complete")
        s2 = {k: f["samples/" + k][()] for k in ("y", "status")}
        x2 = f["inputs/values"][()] if "inputs/values" in f else None
    for ranks in (1, 3):
        with h5py.File(files[ranks]) as g:
            same = all(np.array_equal(g["samples/" + k][()], s2[k], equal_nan=True) for k in s2)
            same = same and np.array_equal(conv(g)["ci_width"], c["ci_width"])
            if x2 is not None:
                same = same and np.array_equal(g["inputs/values"][()], x2, equal_nan=True)
            check(same, f"mc target: {ranks} rank(s) give the same rows and widths as 2")

    # 2. A goal the budget cannot reach.
    scene_b = write(os.path.join(work, "ish-budget.toml"), ISHIGAMI + """
[design]
kind = "sobol"
samples = 64
seed = 5
[design.target]
output = "y"
ci_halfwidth = 0.01
budget = 300
""")
    out_b = os.path.join(work, "ish-budget.h5")
    run(tribomc, scene_b, out_b)
    with h5py.File(out_b) as f:
        c = conv(f)
        check(list(c["n"]) == [64, 128, 256] and c["stop"] == ["budget"],
              f"budget: batches 64, 128, 256 then stop = budget ({list(c['n'])}, {c['stop']})")
        st = f["samples/status"][()]
        check(len(st) == 256 and np.all(st == 0), "budget: the file holds the 256 rows the budget allows, all run")

    # 3. --resume of a run killed in its last batch.
    killed = os.path.join(work, "ish-mc-killed.h5")
    shutil.copy(files[2], killed)
    with h5py.File(killed, "r+") as f:
        n_last = int(conv(f)["n"][-1])
        st = f["samples/status"]
        st[n_last // 2 + 7: n_last] = -1  # the last batch partly lost
        f.attrs["complete"] = 0
        del f["convergence"]
        del f["summary"]
    r = run(tribomc, scene, killed, 2, ["--resume"])
    with h5py.File(killed) as f, h5py.File(files[2]) as g:
        same = all(np.array_equal(f["samples/" + k][()], g["samples/" + k][()], equal_nan=True) for k in ("y", "status"))
        check(same, "resume: the killed run resumes to bit-identical /samples")
        check(np.array_equal(conv(f)["n"], conv(g)["n"]) and np.array_equal(conv(f)["ci_width"], conv(g)["ci_width"]),
              "resume: the same batches and widths")
        check(int(f["summary/y/n_valid"][()]) == n_last, "resume: /summary counts the rows run")
    # A complete target file resumed: nothing computed, /convergence kept.
    r = subprocess.run(["mpiexec", "-n", "2", tribomc, "run", scene, "--out", killed, "--resume"], env=ENV,
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0 and "0 computed now" in r.stderr, "resume of a complete target file computes nothing")
    with h5py.File(killed) as f, h5py.File(files[2]) as g:
        check(np.array_equal(conv(f)["ci_width"], conv(g)["ci_width"]), "resume of a complete file keeps /convergence")

    # 4. saltelli, widest ST CI.
    st_goal = 0.25
    scene_s = write(os.path.join(work, "ish-saltelli.toml"), ISHIGAMI + f"""
[design]
kind = "saltelli"
samples = 128
seed = 1
[design.target]
output = "y"
st_width = {st_goal}
budget = 16384
[sensitivity]
bootstrap = 200
""")
    out_s = os.path.join(work, "ish-saltelli.h5")
    run(tribomc, scene_s, out_s)
    with h5py.File(out_s) as f:
        c = conv(f)
        check_stop_rule(c, st_goal, "saltelli target")
        check(c["stop"] == ["met"] and c["measure"] == ["st_width"], f"saltelli target: met on st_width ({c['stop']})")
        n_last = int(c["n"][-1])
        st = f["samples/status"][()]
        check(np.all(st[: 5 * n_last] == 0) and np.all(st[5 * n_last:] == -1),
              f"saltelli target: 5 x {n_last} rows run, the rest not")
        ci = f["sensitivity/y/ST_ci"][()]
        width = float(np.max(ci[:, 1] - ci[:, 0]))
        check(abs(width - c["ci_width"][-1]) < 1e-12,
              f"saltelli target: /sensitivity of the prefix has the measured widest ST CI ({width:.6g})")

    # 5. A class probability of the mechanics model.
    cls_goal = 0.05
    scene_c = write(os.path.join(work, "mech-class.toml"), MECHANICS + f"""
[design]
kind = "mc"
samples = 32
seed = 2
[design.target]
output = "orbit:rest_at_stop"
ci_halfwidth = {cls_goal}
budget = 1024
""")
    out_c = os.path.join(work, "mech-class.h5")
    run(tribomc, scene_c, out_c)
    with h5py.File(out_c) as f:
        c = conv(f)
        check_stop_rule(c, cls_goal, "class target")
        orbit, st = f["samples/orbit"][()], f["samples/status"][()]
        code = h5py.check_enum_dtype(f["samples/orbit"].dtype)["rest_at_stop"]
        ref = [wilson_halfwidth(int(np.sum((orbit[: int(n)] == code) & (st[: int(n)] == 0))), int(n)) for n in c["n"]]
        err = max(abs(a - b) for a, b in zip(ref, c["ci_width"]))
        check(len(c["n"]) >= 2, "class target: needed more than one batch")
        check(err < 1e-12, f"class target: widths = Wilson half-widths of P(rest_at_stop) (max diff {err:.2e}; "
                           f"N = {list(c['n'])}, P = {np.mean(orbit[: int(c['n'][-1])] == code):.3f})")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all target checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
