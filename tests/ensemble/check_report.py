#!/usr/bin/python3
"""scripts/report.py on small result files of `tribomc run` (issue 5 item 7, issue 18 item 3).

1. ensembles/sensitivity.toml at N = 16 (112 solves, 2 ranks), two exceedance scalars: the default
   report has the summary figures and ONE sensitivity heatmap, no per-output bar charts; --detail
   adds them, each with a y-axis label. Independent truths, read with h5py and numpy:
   - the heatmap's numbers (its PNG's text chunk) and index.md's sensitivity table are /sensitivity/<o>/ST;
   - the exceedance table is numpy's count of /samples/<s> > limit over the A and B rows, with a
     Wilson interval computed here;
   - each class's label in classes.png says numpy's "k of n samples", flagged under 10;
   - bands.png states the mean of /samples/theta_max beside the band;
   - index.html has no http(s) reference and embeds, byte for byte, every PNG index.md shows;
   - headless Chromium's screenshot of index.html shows the figures (their colours).
2. ensembles/bronze-bush.toml (physical, N = 32): the heatmap's input labels carry /inputs/values's units.
3. ensembles/bifurcation-k.toml at 9 points with outputs.events on: the bifurcation diagram.
4. A copy of file 1 with a /convergence group as a stop-on-target run stores it: the convergence figure.
Each PNG must be a PNG of a sensible size, and index.md must show each of them.

usage: check_report.py TRIBOMC SOURCE_DIR WORKDIR
"""
import base64
import math
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np
from PIL import Image

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
fails = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        fails.append(what)


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def description(png):
    return Image.open(png).info.get("Description", "")


def values(png):
    """The `name=value` pairs a figure printed, from its PNG text chunk ("values: a=1; b=2")."""
    desc = description(png)
    tail = desc.split("; values: ", 1)[1] if "; values: " in desc else ""
    return dict(kv.split("=", 1) for kv in tail.split("; ") if "=" in kv)


def wilson(k, n, z=1.959963984540054):
    """Wilson score interval (Wilson 1927), written out here from its formula."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (0.0 if k == 0 else centre - half), (1.0 if k == n else centre + half)


def close(a, b, rel=1e-3):
    return abs(a - b) <= rel * max(abs(b), 1e-12) + 1e-12


def run(tribomc, src, scene, out, sets):
    cmd = ["mpirun", "-q", "-n", "2", tribomc, "run", os.path.join(src, scene), "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, env=ENV)
    check(r.returncode in (0, 3), f"{scene}: tribomc run exits 0 or 3 (got {r.returncode})")


def report(src, h5, out, expect, flags=()):
    r = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/report.py"), h5, "--out", out, *flags], env=ENV,
                       capture_output=True, text=True)
    check(r.returncode == 0, f"report.py {os.path.basename(h5)} {' '.join(flags)} exits 0 {r.stderr[-300:]}")
    index = open(os.path.join(out, "index.md")).read() if os.path.exists(os.path.join(out, "index.md")) else ""
    for name in expect:
        p = os.path.join(out, name)
        ok = os.path.exists(p) and open(p, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and 3000 < os.path.getsize(p) < 400000
        check(ok, f"{name} is a PNG of 3 kB..400 kB")
        check(f"]({name})" in index, f"index.md shows {name}")
    return index


def summary_rows(f):
    """Rows /summary counts for a saltelli file: ok rows of the A and B blocks (i mod (d+2) < 2)."""
    d = f["inputs/names"].shape[0]
    i = np.arange(f["samples/status"].shape[0])
    return (f["samples/status"][()] == 0) & (i % (d + 2) < 2)


def check_heatmap(h5, out, idx):
    shown = values(os.path.join(out, "sensitivity.png"))
    with h5py.File(h5, "r") as f:
        outs = [o for o in f["sensitivity"] if "ST" in f["sensitivity"][o] and o != "cost"]
        check(len(outs) >= 4, f"the file has ST for {len(outs)} outputs")
        for o in outs:
            names = [text(x) for x in f["sensitivity"][o]["names"][()]]
            st = f["sensitivity"][o]["ST"][()]
            got = [shown.get(f"{o}/{n}") for n in names]
            check(all(g is not None and close(float(g), v, 1e-9) for g, v in zip(got, st)),
                  f"heatmap {o}: the cells are /sensitivity/{o}/ST {np.round(st, 4)} (shown {got})")
            table = idx.split("### Sensitivity of each output", 1)[-1].split("###", 1)[0]
            row = next((ln for ln in table.splitlines() if ln.startswith(f"| {o} | ")), "")
            cells = [c.split("±")[0].split("(")[0].strip() for c in row.split("|")[2:2 + len(names)]]
            check(len(cells) == len(names) and all(close(float(c), v, 1e-3) for c, v in zip(cells, st)),
                  f"index.md's sensitivity table, {o}: {cells} = ST to 4 digits")
    check("total Sobol index ST" in description(os.path.join(out, "sensitivity.png")) or
          "total Sobol index ST" in idx, "the heatmap names its method (total Sobol index ST)")


def check_exceedance(h5, idx, limits):
    with h5py.File(h5, "r") as f:
        rows = summary_rows(f)
        for s, lim in limits:
            v = f[f"samples/{s}"][()][rows]
            v = v[np.isfinite(v)]
            k, n = int((v > lim).sum()), v.size
            lo, hi = wilson(k, n)
            line = next((ln for ln in idx.splitlines() if ln.startswith(f"| P({s} > {lim:g}) |")), "")
            c = [x.strip() for x in line.split("|")]
            ok = len(c) > 7 and int(c[3]) == k and int(c[4]) == n and close(float(c[5]), k / n) and \
                c[6] == f"[{lo:.4g}, {hi:.4g}]" and (("too few" in c[7]) == (k < 10))
            check(ok, f"exceedance P({s} > {lim:g}): numpy {k} of {n}, Wilson [{lo:.4g}, {hi:.4g}] = index.md {line}")


def check_classes(h5, out):
    shown = values(os.path.join(out, "classes.png"))
    with h5py.File(h5, "r") as f:
        enum = h5py.check_enum_dtype(f["samples/orbit"].dtype)
        orbit = f["samples/orbit"][()][summary_rows(f)]
        n = orbit.size
        counts = {name: int((orbit == code).sum()) for name, code in enum.items()}
    present = {c: k for c, k in counts.items() if k > 0}
    check(set(shown) == set(present), f"classes.png labels the classes numpy finds {sorted(present)} ({sorted(shown)})")
    rare = 0
    for c, k in present.items():
        label = shown.get(c, "")
        ok = f"{k} of {n} samples" in label and (("too few to rank" in label) == (k < 10)) and \
            label.startswith(f"{k / n:.4g} ")
        rare += k < 10
        check(ok, f"classes.png {c}: '{label}' says {k / n:.4g}, {k} of {n} samples" + (", too few to rank" if k < 10 else ""))
    check(rare > 0, f"the small file has a class under 10 samples to flag ({rare})")


def check_html(out, idx):
    page = open(os.path.join(out, "index.html")).read()
    check(re.search(r"https?:", page) is None, "index.html refers to nothing over http(s)")
    check(re.search(r"""(src|href)=["'](?!data:)""", page) is None, "index.html loads no other file (only data: URIs)")
    shown = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", idx)
    embedded = re.findall(r'<img alt="([^"]+)"[^>]*src="data:image/png;base64,([^"]+)"', page)
    check([n for n, _ in embedded] == shown, f"index.html embeds the {len(shown)} figures of index.md, in order")
    for name, data in embedded:
        check(base64.b64decode(data) == open(os.path.join(out, name), "rb").read(), f"index.html's {name} is the PNG's bytes")
    md_tables = sum(1 for a, b in zip(idx.splitlines(), idx.splitlines()[1:]) if a.startswith("|") and b.startswith("|---"))
    check(page.count("<table>") == md_tables and md_tables >= 5, f"index.html has index.md's {md_tables} tables")


def check_screenshot(out, work):
    """Headless Chromium renders index.html; the figures' colours must be in the picture."""
    shot = os.path.join(work, "screenshot.png")
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    check(exe is not None, "chromium is installed (scripts/install-deps.sh)")
    if exe is None:
        return
    r = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", f"--screenshot={shot}",
                        "--window-size=1200,3000", "file://" + os.path.abspath(os.path.join(out, "index.html"))],
                       capture_output=True, text=True, timeout=120, env=dict(ENV, HOME=work))
    check(r.returncode == 0 and os.path.exists(shot), f"chromium --screenshot exits 0 {r.stderr[-200:]}")
    if not os.path.exists(shot):
        return
    px = np.asarray(Image.open(shot).convert("RGB")).reshape(-1, 3).astype(int)

    blank = float(np.mean(np.all(px == 255, axis=1)))
    check(blank < 0.97, f"the screenshot is not blank ({blank:.1%} white)")
    # Each figure near the top of the page: its most common coloured (not grey) pixel value, read
    # from the PNG file, must cover at least a quarter as many pixels in the screenshot (drawn 1:1).
    for name in ("classes.png", "exceedance.png", "sensitivity.png", "bands.png"):
        fig = np.asarray(Image.open(os.path.join(out, name)).convert("RGB")).reshape(-1, 3).astype(int)
        coloured = fig[fig.max(axis=1) - fig.min(axis=1) > 40]
        values_, counts = np.unique(coloured, axis=0, return_counts=True)
        top, k = values_[counts.argmax()], int(counts.max())
        seen = int(np.sum(np.all(np.abs(px - top) <= 4, axis=1)))
        check(seen >= k / 4, f"the screenshot shows {name}: its colour {tuple(top)} on {seen} pixels (PNG: {k})")


def main():
    tribomc, src, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    sens = os.path.join(work, "sens.h5")
    run(tribomc, src, "ensembles/sensitivity.toml", sens,
        ["design.samples=16", "sensitivity.bootstrap=50", "outputs.exceed={theta_max=[1.0, 1.1], p_max=1.7}"])
    out = os.path.join(work, "sens")
    idx = report(src, sens, out, ["hist_p_max.png", "hist_theta_max.png", "hist_wear_final.png", "classes.png",
                                  "exceedance.png", "motion_over_time.png", "survival.png", "bands.png", "sensitivity.png",
                                  "regime.png"])
    bars = [n for n in os.listdir(out) if n.startswith(("sobol_", "correlations_", "morris_"))]
    check(not bars, f"without --detail no per-output bar chart ({bars})")
    check("| p_max |" in idx and "| orbit class |" in idx and "Sensitivity rankings" in idx and "| exceedance |" in idx,
          "index.md has the scalar, class, exceedance and ranking tables")
    check_heatmap(sens, out, idx)
    check_exceedance(sens, idx, [("theta_max", 1.0), ("theta_max", 1.1), ("p_max", 1.7)])
    check_classes(sens, out)
    with h5py.File(sens, "r") as f:
        mean_max = float(np.nanmean(f["samples/theta_max"][()][summary_rows(f)]))
    gaps = description(os.path.join(out, "bands.png"))
    check(f"mean of theta_max {mean_max:.4g}" in gaps, f"bands.png states the mean of theta_max {mean_max:.4g} ({gaps[-160:]})")
    check_html(out, idx)
    check_screenshot(out, work)

    det = os.path.join(work, "sens_detail")
    idx = report(src, sens, det, ["sensitivity.png", "sobol_p_max.png", "sobol_theta_max.png", "sobol_wear_final.png"],
                 ["--detail"])
    for name in sorted(n for n in os.listdir(det) if n.startswith("sobol_")):
        desc = description(os.path.join(det, name))
        check("ylabel=Sobol index" in desc and "xlabel=uncertain input" in desc, f"--detail {name} has axis labels ({desc[:80]})")

    phys = os.path.join(work, "bronze.h5")
    run(tribomc, src, "ensembles/bronze-bush.toml", phys, [])
    report(src, phys, os.path.join(work, "bronze"), ["sensitivity.png", "bands.png"])
    with h5py.File(phys, "r") as f:
        want = [f"{text(n)} [{text(u)}]" for n, u in zip(f["inputs/names"][()], f["inputs/values"].attrs["units"])]
    got = values(os.path.join(work, "bronze", "sensitivity.png")).get("inputs", "")
    check(got == "|".join(want), f"physical heatmap's inputs in /inputs/values's units: {want} ({got})")

    bif = os.path.join(work, "bif.h5")
    run(tribomc, src, "ensembles/bifurcation-k.toml", bif, ["design.points=9", "outputs.events=true", "solver.horizon=100",
                                                            "classify.window=30"])
    report(src, bif, os.path.join(work, "bif"), ["bifurcation.png"])

    conv = os.path.join(work, "conv.h5")
    shutil.copy(sens, conv)
    with h5py.File(conv, "a") as f:
        n = np.array([64.0, 128, 256, 512])
        f["convergence/n"] = n
        f["convergence/ci_width"] = 0.2 / np.sqrt(n)
        f["convergence/wall_seconds"] = n * 0.01
        f["convergence/target"] = 0.01
        f["convergence/output"] = np.array([b"p_max"], dtype=object)
    report(src, conv, os.path.join(work, "conv"), ["convergence.png"])
    print(f"{len(fails)} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
