#!/usr/bin/python3
"""Scenes in physical units through the whole ensemble path (issue 7), 2 ranks:

1. ensembles/bronze-bush.toml at a small N: /inputs holds the physical values (Omega in rad/s,
   K_w in 1/Pa), /inputs_dimensionless the eq. 15 map of each row (against an independent
   computation here), the root holds the scales with units, and `summary --units physical` prints
   Pa, K, m, s with the numbers of a per-sample conversion done here with h5py and numpy.
2. tests/ensemble/scenes/physical-scales.toml (Omega and U0 uncertain: t*, P*, T*, U0 differ per
   sample): every statistic of `summary --units physical --json` (mean, std, mean CI, quantiles)
   equals the per-sample conversion, and differs from "nominal scale x dimensionless statistic"
   (what it must not be); a saltelli design counts its A and B rows only.
3. `solve FILE.h5 --sample I --json` of a physical file carries that sample's physical values,
   scales and scalars in units.
4. scripts/report.py on the physical file: figures labelled in Pa, K, m, s (read back from each
   PNG's Description text chunk), captions and index.md saying per-sample; without per-sample
   columns it says NOMINAL (while summary recomputes the row scales from /inputs, and only a scene
   that no longer parses makes summary use the nominal scales); without scales it stays
   dimensionless.

usage: check_physical.py TRIBOMC SOURCE_DIR WORKDIR
"""
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tomllib

import h5py
import numpy as np
from scipy import stats

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
FAILS = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        FAILS.append(what)


def close(a, b, rel=1e-12, abs_=0.0):
    return a is not None and b is not None and abs(a - b) <= rel * max(abs(a), abs(b)) + abs_


def scales(ph):
    """Eq. 15's scales (paper, section 4), written out again here, independent of the C++ code."""
    c = (1 - 2 * ph["nu1"]) * (1 + ph["nu1"])
    V0 = ph["Omega"] * ph["R1"]
    f0 = ph["F0"] - ph["kappa"] * V0
    P = ph["E1"] * ph["U0"] / (c * ph["R1"])
    t = math.sqrt(ph["B2"] * ph["Delta_phi"] / (f0 * 2 * math.pi * ph["R1"] ** 2 * P))
    T = ph["U0"] / (ph["alpha1"] * (1 + ph["nu1"]) * ph["R1"])
    tT = ph["R1"] ** 2 / ph["a1"]
    return dict(t_star=t, P_star=P, T_star=T, U0=ph["U0"], V_star=ph["R1"] * ph["Delta_phi"] / t, t_T=tT, V0=V0,
                f0=f0, Delta_phi=ph["Delta_phi"], E_star=ph["B2"] * (ph["Delta_phi"] / t) ** 2)


def params(ph):
    """Eq. 15's dimensionless parameters."""
    s = scales(ph)
    c = (1 - 2 * ph["nu1"]) * (1 + ph["nu1"])
    mu0 = ph["kappa"] * s["V0"] / s["f0"]
    omega1 = ph["Omega"] * s["t_star"] / ph["Delta_phi"]
    return dict(eps=mu0 / omega1, omega1=omega1, eta0=(s["V0"] - ph["V_min"]) / s["V0"],
                omega0_sq=ph["k2"] * ph["R2"] ** 2 * s["t_star"] ** 2 / ph["B2"],
                Bi=ph["alpha_T"] * ph["R1"] / ph["lambda1"], omega_t=s["t_star"] / s["t_T"],
                gamma1=(1 - ph["eta"]) * ph["E1"] * ph["alpha1"] * ph["R1"] ** 2 * s["f0"] * ph["Delta_phi"]
                / (ph["lambda1"] * (1 - 2 * ph["nu1"]) * s["t_T"]),
                kw=ph["K_w"] * ph["Delta_phi"] * ph["E1"] / c, x0=ph["phi2_0"] / ph["Delta_phi"],
                v0=ph["omega2_0"] * s["t_star"] / ph["Delta_phi"])


FACTOR = {"p_max": ("P_star", "Pa"), "p_mean": ("P_star", "Pa"), "p_final": ("P_star", "Pa"),
          "theta_max": ("T_star", "K"), "theta_final": ("T_star", "K"), "wear_final": ("U0", "m"),
          "period": ("t_star", "s"), "v_impact_max": ("omega", "rad/s"), "impact_energy": ("E_star", "J/m")}


PHYSICAL_KEYS = {"R1", "R2", "B2", "k2", "Omega", "Delta_phi", "F0", "kappa", "V_min", "E1", "nu1", "U0", "alpha1",
                 "lambda1", "a1", "alpha_T", "eta", "K_w", "phi2_0", "omega2_0"}


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def rows_scales(f):
    """Per-row scales computed here from the scene and /inputs (NaN rows for failed maps)."""
    scene = tomllib.loads(text(f.attrs["scene"]))
    names = [text(n) for n in f["inputs/names"][()]]
    x = f["inputs/values"][()]
    out = []
    for i in range(x.shape[0]):
        ph = dict(scene["physical"])
        for k, n in enumerate(names):
            if n in PHYSICAL_KEYS:
                ph[n] = x[i, k]
        out.append((ph, scales(ph), params(ph)))
    return scene, names, out


def converted(f, name, rows_mask=None):
    _, _, rs = rows_scales(f)
    key, unit = FACTOR[name]
    fac = np.array([s["Delta_phi"] / s["t_star"] if key == "omega" else s[key] for _, s, _ in rs])
    v = f[f"samples/{name}"][()] * fac
    ok = f["samples/status"][()] == 0
    if rows_mask is not None:
        ok &= rows_mask
    v = v[ok]
    return v[np.isfinite(v)], unit


def expected_stats(v, levels, level=0.95):
    n = v.size
    m, sd = v.mean(), v.std(ddof=1)
    h = stats.t.ppf((1 + level) / 2, n - 1) * sd / math.sqrt(n)
    return dict(n_valid=n, mean=m, std=sd, mean_ci=[m - h, m + h], quantiles=list(np.quantile(v, levels)))


def run(tribomc, scene, out, sets=()):
    cmd = ["mpiexec", "-n", "2", tribomc, "run", scene, "--out", out, "--quiet", "--force"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, env=ENV)
    check(r.returncode == 0, f"{os.path.basename(scene)} {' '.join(sets)}: tribomc run on 2 ranks exits 0 (got {r.returncode})")


def summary(tribomc, h5, *extra):
    r = subprocess.run([tribomc, "summary", h5, "--units", "physical", *extra], env=ENV, capture_output=True, text=True)
    check(r.returncode == 0, f"summary {os.path.basename(h5)} --units physical {' '.join(extra)} exits 0 {r.stderr[-300:]}")
    return r.stdout


def compare_summary(tribomc, h5, names, what, rows_mask=None):
    """Every statistic of summary --units physical --json against the per-sample conversion here."""
    d = json.loads(summary(tribomc, h5, "--json"))
    check(d["units"] == "physical" and d["conversion"] == "per_sample", f"{what}: JSON says units physical, per_sample")
    check(d["scales_source"] in ("columns", "recomputed"), f"{what}: scales from {d['scales_source']}")
    with h5py.File(h5, "r") as f:
        for name in names:
            v, unit = converted(f, name, rows_mask)
            got = d["scalars"][name]
            exp = expected_stats(v, got["quantile_levels"])
            check(got["unit"] == unit and got["conversion"] == "per_sample", f"{what}: {name} in {unit}, per_sample")
            check(got["n_valid"] == exp["n_valid"], f"{what}: {name} n_valid {got['n_valid']} == {exp['n_valid']}")
            ok = all(close(got[k], exp[k], 1e-11) for k in ("mean", "std"))
            ok = ok and all(close(a, b, 1e-11) for a, b in zip(got["mean_ci"], exp["mean_ci"]))
            ok = ok and len(got["quantiles"]) == len(exp["quantiles"]) > 0
            ok = ok and all(close(a, b, 1e-11) for a, b in zip(got["quantiles"], exp["quantiles"]))
            check(ok, f"{what}: {name} mean {got['mean']:.6g} std {got['std']:.6g}, CI and quantiles equal the h5py "
                      f"per-sample conversion (mean {exp['mean']:.6g}, std {exp['std']:.6g})")
    return d


def png_description(path):
    """The Description tEXt chunk of a PNG (matplotlib's savefig metadata)."""
    data = open(path, "rb").read()
    pos = 8
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"tEXt" and body.startswith(b"Description\0"):
            return body.split(b"\0", 1)[1].decode("latin-1")
        if kind == b"iTXt" and body.startswith(b"Description\0"):
            return body.split(b"\0", 5)[-1].decode("utf-8")
        pos += 12 + n
    return ""


def report(src, h5, out):
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/report.py"), h5, "--out", out], env=ENV,
                       capture_output=True, text=True)
    check(r.returncode == 0, f"report.py {os.path.basename(h5)} exits 0 {r.stderr[-400:]}")
    idx = os.path.join(out, "index.md")
    return open(idx).read() if os.path.exists(idx) else ""


def main():
    tribomc, src, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # 1. The shipped example, small.
    bb = os.path.join(work, "bronze.h5")
    run(tribomc, os.path.join(src, "ensembles/bronze-bush.toml"), bb, ["design.samples=16"])
    with h5py.File(bb, "r") as f:
        scene, names, rs = rows_scales(f)
        x = f["inputs/values"][()]
        check(names == ["Omega", "K_w"], f"/inputs/names = {names}")
        check(x.shape == (16, 2) and np.all((x[:, 0] >= 34) & (x[:, 0] <= 46)) and abs(x[:, 0].mean() - 40) < 1.5,
              f"/inputs Omega in rad/s within the truncnormal's [34, 46] (mean {x[:, 0].mean():.4g})")
        check(np.all((x[:, 1] > 1e-17) & (x[:, 1] < 1e-13)), "/inputs K_w in 1/Pa around 1e-15")
        g = f["inputs_dimensionless"]
        sg = f["physical/scales"]
        check(not any(k in g for k in ("t_star", "P_star")), "the scales are in /physical/scales, not /inputs_dimensionless")
        dn = [text(n) for n in g["names"][()]]
        dv = g["values"][()]
        check(dv.shape == (16, len(dn)) and {"eps", "omega1", "omega0_sq", "eta0", "gamma1", "kw"} <= set(dn),
              f"/inputs_dimensionless names {dn}")
        worst = max(abs(dv[i, c] - rs[i][2][n]) / max(abs(rs[i][2][n]), 1e-300)
                    for i in range(16) for c, n in enumerate(dn) if n in rs[i][2] and rs[i][2][n] != 0)
        check(worst < 1e-12, f"/inputs_dimensionless = eq. 15 of each row of /inputs (worst relative error {worst:.2g})")
        nominal = scales(dict(scene["physical"]))
        units = dict(t_star="s", P_star="Pa", T_star="K", U0="m", V_star="m/s", t_T="s", V0="m/s", f0="1",
                     Delta_phi="rad", E_star="J/m")
        check(text(f.attrs["units"]) == "physical", "root attribute units = physical")
        for k, u in units.items():
            check(close(float(f.attrs[k]), nominal[k]) and text(f.attrs[k + "_unit"]) == u,
                  f"root {k} = {float(f.attrs[k]):.6g} {text(f.attrs[k + '_unit'])} (eq. 15: {nominal[k]:.6g} {u})")
            col = sg[k][()]
            check(text(sg[k].attrs["unit"]) == u and text(sg[k].attrs["units"]) == u
                  and all(close(col[i], rs[i][1][k]) for i in range(16)),
                  f"/physical/scales/{k} [{u}] (units and its alias unit) = each row's own {k}")
        check(close(nominal["P_star"], 4.0384615384615e6, 1e-12) and close(nominal["t_star"], 1.2600635e-4, 1e-7),
              "bronze bush: P* = 4.03846 MPa, t* = 0.126006 ms (hand values)")
        check(np.ptp(sg["t_star"][()]) > 0 and np.ptp(sg["P_star"][()]) == 0,
              "uncertain Omega: t* varies per sample, P* does not")
    out = summary(tribomc, bb)
    print(out)
    table = {}  # the scalar table: the first line of each name (later tables repeat the names)
    for ln in out.splitlines():
        if ln and ln.split()[0] in FACTOR:
            table.setdefault(ln.split()[0], ln.split())
    for name, unit in (("p_max", "Pa"), ("theta_max", "K"), ("wear_final", "m"), ("v_impact_max", "rad/s")):
        with h5py.File(bb, "r") as f:
            v, _ = converted(f, name)
        row = table.get(name, [])
        check(len(row) > 3 and row[1] == unit and close(float(row[3]), v.mean(), 1e-5),
              f"summary table: {name} in {unit}, mean {row[3] if len(row) > 3 else '?'} = {v.mean():.6g}")
    check("t_star = " in out and " s," in out and "each sample converted with its own scales" in out,
          "summary header: scales with units (t_star in s), per-sample conversion")
    compare_summary(tribomc, bb, ["p_max", "theta_max", "wear_final", "v_impact_max", "impact_energy"], "bronze-bush")

    # 2. Scales that vary a lot: Omega and U0 uncertain.
    ps = os.path.join(work, "scales.h5")
    run(tribomc, os.path.join(src, "tests/ensemble/scenes/physical-scales.toml"), ps)
    d = compare_summary(tribomc, ps, ["p_max", "p_mean", "theta_max", "wear_final", "v_impact_max", "impact_energy"],
                        "Omega and U0 uncertain")
    with h5py.File(ps, "r") as f:
        for name, key in (("p_max", "P_star"), ("theta_max", "T_star"), ("v_impact_max", None)):
            nominal_scale = float(f.attrs[key]) if key else float(f.attrs["Delta_phi"]) / float(f.attrs["t_star"])
            naive = nominal_scale * float(f[f"summary/{name}/std"][()])
            got = d["scalars"][name]["std"]
            check(abs(got - naive) > 0.05 * got,
                  f"{name}: per-sample std {got:.4g} is not nominal scale x dimensionless std ({naive:.4g})")
        check(d["scales"]["P_star"]["max"] > 1.5 * d["scales"]["P_star"]["min"], "JSON: the P* range over the samples")
        # Survival in seconds (docs/classes.md §7): P(tau_i * t*_i > t) at t = tau * t*(nominal).
        ok = f["samples/status"][()] == 0
        ts = f["physical/scales/t_star"][()][ok]
        for ev, sv in d.get("survival", {}).items():
            tau = f[f"summary/survival/{ev}/tau"][()]
            t_ev = f[f"samples/tau_{ev}"][()][ok] * ts
            want = [float(np.sum(~(t_ev <= t))) / ok.sum() for t in tau * float(f.attrs["t_star"])]
            check(sv["unit"] == "s" and close(sv["t"][-1], tau[-1] * float(f.attrs["t_star"])) and sv["probability"] == want,
                  f"survival/{ev} in s: each sample's first-passage time converted with its own t*")
        check("contact_lost" in d.get("survival", {}), "summary --units physical --json has the survival curves")
    sal = os.path.join(work, "saltelli.h5")
    run(tribomc, os.path.join(src, "tests/ensemble/scenes/physical-scales.toml"), sal,
        ["design.kind=saltelli", "design.samples=8", "sensitivity.bootstrap=20"])
    with h5py.File(sal, "r") as f:
        n = f["samples/status"].shape[0]
    ab = (np.arange(n) % 4) < 2
    d = compare_summary(tribomc, sal, ["p_max", "theta_max"], "saltelli (A and B rows)", ab)
    check(d["scalars"]["p_max"]["n_valid"] == 16, f"saltelli: 16 of {n} rows count")

    # 3. Replay of one sample.
    r = subprocess.run([tribomc, "solve", ps, "--sample", "5", "--json"], env=ENV, capture_output=True, text=True)
    check(r.returncode == 0, f"solve {os.path.basename(ps)} --sample 5 --json exits 0 {r.stderr[-200:]}")
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    with h5py.File(ps, "r") as f:
        names = [text(n) for n in f["inputs/names"][()]]
        x = f["inputs/values"][5]
        g = f["physical/scales"]
        check(j.get("physical") and all(j["physical"][n] == x[k] for k, n in enumerate(names)),
              "replay: physical holds the sample's own Omega and U0")
        check(j.get("scales") and j["scales"]["t_star"] == g["t_star"][5] and j["scales"]["P_star"] == g["P_star"][5],
              "replay: scales are the sample's own (= /physical/scales/t_star, P_star row 5)")
        sp = j.get("scalars_physical", {})
        check(sp.get("p_max", {}).get("unit") == "Pa" and close(sp["p_max"]["value"], f["samples/p_max"][5] * g["P_star"][5])
              and sp.get("theta_max", {}).get("unit") == "K"
              and close(sp["theta_max"]["value"], f["samples/theta_max"][5] * g["T_star"][5])
              and sp.get("wear_final", {}).get("unit") == "m"
              and close(sp["wear_final"]["value"], f["samples/wear_final"][5] * g["U0"][5]),
              "replay: scalars_physical = the row's scalars x the row's P*, T*, U0")

    # 4. The report in units.
    idx = report(src, ps, os.path.join(work, "report"))
    rep = os.path.join(work, "report")
    for name, unit in (("p_max", "Pa"), ("theta_max", "K"), ("wear_final", "m")):
        desc = png_description(os.path.join(rep, f"hist_{name}.png"))
        check(f"xlabel={name} [{unit}]" in desc, f"hist_{name}.png labelled '{name} [{unit}]' ({desc})")
    desc = png_description(os.path.join(rep, "bands.png"))
    check(all(f"ylabel={n} [{u}]" in desc for n, u in (("p", "Pa"), ("theta", "K"), ("wear", "m"))) and "xlabel=t [s]" in desc,
          f"bands.png: p [Pa], theta [K], wear [m] over t [s] ({desc})")
    check("own scales" in idx and "at its own times t = τ·t*" in idx, "index.md: histograms and bands converted per sample")
    desc = png_description(os.path.join(rep, "regime.png"))
    check("xlabel=Omega [rad/s] ylabel=U0 [m]" in desc, f"regime.png: physical inputs on axes in SI ({desc})")
    with h5py.File(ps, "r") as f:
        v, _ = converted(f, "p_max")
    line = next((ln for ln in idx.splitlines() if ln.startswith("| p_max | Pa |")), "")
    check(line and close(float(line.split("|")[4]), v.mean(), 1e-3), f"index.md physical table: {line}")
    # Without per-sample columns: nominal, and said so; without scales: dimensionless.
    nom = os.path.join(work, "nominal.h5")
    shutil.copy(ps, nom)
    with h5py.File(nom, "a") as f:
        del f["physical/scales/E_star"]
    idx = report(src, nom, os.path.join(work, "report_nominal"))
    check("NOMINAL" in idx and "xlabel=t [s]" in png_description(os.path.join(work, "report_nominal", "bands.png")),
          "report without per-sample scales: bands in s with the NOMINAL scales, said in index.md")
    out = summary(tribomc, nom)
    check("recomputed from /inputs" in out, "summary without per-sample scale columns recomputes them from /inputs")
    d = compare_summary(tribomc, nom, ["p_max", "theta_max", "wear_final"], "scale columns missing")
    check(d.get("scales_source") == "recomputed", f"JSON scales_source = {d.get('scales_source')}")
    # A file written before /physical/scales had its per-sample scales in /inputs_dimensionless: still read.
    old = os.path.join(work, "old_layout.h5")
    shutil.copy(ps, old)
    with h5py.File(old, "a") as f:
        for k in list(f["physical/scales"]):
            f.move(f"physical/scales/{k}", f"inputs_dimensionless/{k}")
        del f["physical"]
    d = compare_summary(tribomc, old, ["p_max", "theta_max", "wear_final"], "scales in the old /inputs_dimensionless")
    check(d.get("scales_source") == "columns", f"old layout: JSON scales_source = {d.get('scales_source')} (columns)")
    idx = report(src, old, os.path.join(work, "report_old"))
    check("NOMINAL" not in idx and "own scales" in idx, "report of the old layout converts with each row's own scales")
    bad = os.path.join(work, "unparsable.h5")
    shutil.copy(ps, bad)
    with h5py.File(bad, "a") as f:
        f.attrs["scene"] = text(f.attrs["scene"]) + "\n[no_such_table]\nx = 1\n"
    out = summary(tribomc, bad)
    with h5py.File(bad, "r") as f:
        naive = float(f.attrs["P_star"]) * float(f["summary/p_max/mean"][()])
    row = next((ln.split() for ln in out.splitlines() if ln.startswith("p_max ")), [])
    check("NOMINAL" in out and len(row) > 3 and close(float(row[3]), naive, 1e-5),
          "a scene that no longer parses: summary says NOMINAL and scales the stored statistics by the nominal P*")
    dim = os.path.join(work, "dimensionless.h5")
    shutil.copy(ps, dim)
    with h5py.File(dim, "a") as f:
        del f.attrs["units"]
    idx = report(src, dim, os.path.join(work, "report_dim"))
    desc = png_description(os.path.join(work, "report_dim", "hist_p_max.png")) + \
        png_description(os.path.join(work, "report_dim", "bands.png"))
    check("xlabel=p_max (dimensionless) ylabel" in desc and "xlabel=τ" in desc and "[Pa]" not in desc and "In physical units" not in idx,
          f"a file without scales stays dimensionless ({desc})")
    # The root scales missing (a run killed before its final phase) but the scene has [physical]:
    # summary takes the nominal scales from the scene and the row scales from /inputs.
    compare_summary(tribomc, dim, ["p_max", "wear_final"], "root scales missing")
    with h5py.File(dim, "a") as f:
        f.attrs["scene"] = "[model]\nk = 0.9\n"
    r = subprocess.run([tribomc, "summary", dim, "--units", "physical"], env=ENV, capture_output=True, text=True)
    check(r.returncode == 2 and "--units" in r.stderr, f"summary --units physical of a file without scales exits 2: {r.stderr.strip()}")

    print(f"{len(FAILS)} failed")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
