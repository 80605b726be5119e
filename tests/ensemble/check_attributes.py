"""Every dataset of a result file describes itself (docs/result-file.md "Attributes"; issue 18 item 4).

Runs `tribomc run` on small scenes that together write every group (series, events, exceedance,
conditional statistics, sensitivity, regime map, bifurcation, stop-on-target, physical units,
saltelli and morris designs, a test model), then walks each file with h5py and fails on any
dataset without both a `units` and a non-empty `description` attribute. A dataset added without
an entry in src/ensemble/dataset_docs.cpp fails here.

Also checks, against independent truths:
- /inputs/values `units` is an array of d strings: "1" for model names, the SI unit of each
  [physical] key (the paper's units: Omega in rad/s, K_w in 1/Pa = m^2/N);
- the per-sample scales /physical/scales/<scale> carry units = unit (the old alias) = the SI unit;
- /design/block against the rows themselves: an A_B^k row equals its base index's A row except in
  column k, which equals the B row's; a Morris step changes exactly the input /design/input.

Usage: check_attributes.py TRIBOMC WORKDIR
"""
import os
import subprocess
import sys

import h5py
import numpy as np

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def run(tribomc, scene, out, sets=(), ranks=2, extra=()):
    cmd = ["mpiexec", "-n", str(ranks), tribomc, "run", scene, "--out", out, "--force", "--quiet", *extra]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=300)
    if r.returncode not in (0, 3):
        print(r.stdout, r.stderr)
        raise SystemExit(f"{' '.join(cmd)} exited {r.returncode}")
    return out


def walk(path):
    """Every dataset without both attributes; the number of datasets."""
    missing, n = [], 0
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            nonlocal n
            if not isinstance(obj, h5py.Dataset):
                return
            n += 1
            a = obj.attrs
            if "units" not in a or "description" not in a or not text(a["description"]).strip():
                missing.append("/" + name)
        f.visititems(visit)
    return missing, n


def check_file(path, what):
    missing, n = walk(path)
    check(n > 0 and not missing, f"{what}: all {n} datasets have units and description"
          + (f"; missing on {missing[:8]}{' ...' if len(missing) > 8 else ''}" if missing else ""))


def column_units(f, name):
    u = f[name].attrs["units"]
    return [text(x) for x in np.atleast_1d(u)]


def check_saltelli_blocks(path):
    with h5py.File(path, "r") as f:
        x = f["inputs/values"][()]
        d = x.shape[1]
        block = f["design/block"][()]
        names = h5py.check_enum_dtype(f["design/block"].dtype)
        inputs = [text(n) for n in f["inputs/names"][()]]
        want = {"A": 0, "B": 1, **{f"A_B^{n}": 2 + k for k, n in enumerate(inputs)}}
        check(names == want, f"saltelli: the block enum names A, B, A_B^<input> ({names})")
        i = np.arange(x.shape[0])
        check(np.array_equal(block, i % (d + 2)) and np.array_equal(f["design/base"][()], i // (d + 2)),
              "saltelli: block and base follow the documented row order (d + 2 rows per base index)")
        ok = True
        for j0 in range(0, x.shape[0], d + 2):
            a, b = x[j0], x[j0 + 1]
            for k in range(d):
                row = x[j0 + 2 + k]
                expect = a.copy()
                expect[k] = b[k]
                ok = ok and np.array_equal(row, expect) and f["design/input"][j0 + 2 + k] == k
        check(ok, "saltelli: every A_B^k row is its A row with column k from its B row (from /inputs/values)")


def check_morris_steps(path):
    with h5py.File(path, "r") as f:
        x = f["inputs/values"][()]
        d = x.shape[1]
        t, s, k = f["design/trajectory"][()], f["design/step"][()], f["design/input"][()]
        i = np.arange(x.shape[0])
        check(np.array_equal(t, i // (d + 1)) and np.array_equal(s, i % (d + 1)),
              "morris: trajectory and step follow the row order (d + 1 rows per trajectory)")
        ok = bool(np.all(k[s == 0] == -1))
        for r in range(x.shape[0]):
            if s[r] == 0:
                continue
            changed = np.flatnonzero(x[r] != x[r - 1])
            ok = ok and list(changed) == [k[r]] and f["design/delta"][r] != 0
        check(ok, "morris: each step changes exactly the input /design/input (from /inputs/values)")


def main():
    tribomc, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    scenes = os.path.join(SRC, "tests", "ensemble", "scenes")
    ens = os.path.join(SRC, "ensembles")
    p = lambda n: os.path.join(work, n)

    # A bush ensemble with series, events, exceedance and class-conditional statistics.
    bush = run(tribomc, os.path.join(scenes, "repro.toml"), p("bush.h5"),
               ["design.samples=24", "outputs.events=true", "outputs.exceed={ p_max = 1.0, impacts = 20.0 }"])
    check_file(bush, "bush (lhs, series, events, exceed)")
    with h5py.File(bush, "r") as f:
        check(column_units(f, "inputs/values") == ["1", "1", "1"] and f["inputs/values"].shape[1] == 3,
              f"/inputs/values units: one '1' per model input ({column_units(f, 'inputs/values')})")
        check(text(f["timing/sample_seconds"].attrs["units"]) == "s", "/timing/sample_seconds in s")
        check(text(f["samples/p_max"].attrs["units"]) == "1" and "P*" in text(f["samples/p_max"].attrs["description"]),
              "/samples/p_max: dimensionless, described as p = P/P*")
        check("P(p_max > 1)" in text(f["summary/p_max/exceed/1/probability"].attrs["description"]),
              "/summary/p_max/exceed/1/probability says what it is the probability of")

    # The saltelli and morris row structure, on a test model (fast).
    sal = run(tribomc, os.path.join(ens, "ishigami.toml"), p("saltelli.h5"), ["design.samples=32", "sensitivity.bootstrap=20"])
    check_file(sal, "ishigami (saltelli, sensitivity)")
    check_saltelli_blocks(sal)
    mor = run(tribomc, os.path.join(ens, "ishigami.toml"), p("morris.h5"),
              ['design.kind="morris"', "design.trajectories=6", "design.levels=4"])
    check_file(mor, "ishigami (morris)")
    check_morris_steps(mor)
    with h5py.File(mor, "r") as f:
        check("design/block" not in f, "morris: no Saltelli block column")

    # Physical units: per-sample scales, SI input columns, regime map.
    phys = run(tribomc, os.path.join(scenes, "physical-scales.toml"), p("physical.h5"),
               ["design.samples=8", 'outputs.exceed={ theta_max = "0.7 K", p_max = [1.0, "4 MPa"] }',
                'sensitivity.outputs=["theta_max > 0.7 K"]'])
    check_file(phys, "physical scene (scales, regime, SI limits, an exceedance's sensitivity)")
    with h5py.File(phys, "r") as f:
        check(column_units(f, "inputs/values") == ["rad/s", "m"], f"/inputs/values units {column_units(f, 'inputs/values')}")
        s = f["physical/scales/P_star"].attrs
        check(text(s["units"]) == "Pa" and text(s["unit"]) == "Pa", "/physical/scales/P_star: units = unit = Pa")
        check(text(f["physical/scales/t_star"].attrs["units"]) == "s", "/physical/scales/t_star in s")
        check(text(f["summary/theta_max/exceed/0.7 K/limit"].attrs["units"]) == "K"
              and text(f["summary/p_max/exceed/4 MPa/limit"].attrs["units"]) == "Pa"
              and text(f["summary/p_max/exceed/1/limit"].attrs["units"]) == "1",
              "an exceedance limit with a unit is in its SI unit, one without is dimensionless")
    br = run(tribomc, os.path.join(ens, "bronze-bush.toml"), p("bronze.h5"), ["design.samples=4"])
    with h5py.File(br, "r") as f:
        check(column_units(f, "inputs/values") == ["rad/s", "1/Pa"], f"bronze bush: Omega in rad/s, K_w in 1/Pa")

    # A one-input grid (bifurcation diagram) and a stop-on-target run (/convergence).
    bif = run(tribomc, os.path.join(ens, "bifurcation-k.toml"), p("bif.h5"), ["design.points=9"])
    check_file(bif, "bifurcation grid")
    conv = run(tribomc, os.path.join(ens, "convergence.toml"), p("target.h5"),
               ["design.samples=8", "design.target.budget=16", "design.target.ci_halfwidth=1e-9"])
    check_file(conv, "stop-on-target")

    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
