#!/usr/bin/python3
"""Ensemble work-precision figure from `tribomc work-precision SCENE --ensemble` (docs/work-precision.md,
"The ensemble study").

Usage: /usr/bin/python3 scripts/plot_ensemble_precision.py DIR OUT.png

Reads DIR/ensemble_precision.csv and DIR/settings.csv. One panel per sweep of the ladder, one line per statistic:
max(|bias_ci_low|, |bias_ci_high|) over the projected sampling half-width against the cost per sample
(rank-milliseconds), log y; the 0.1 line of the rule drawn, the recommended settings marked. The statistics that bind somewhere (above
0.1 at some setting other than the reference) are coloured and named, the others grey. Indicators that never flipped
are left out of the lines (their ±3/n bound is one horizontal level, named in the title).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FLOOR = 1e-4  # ratios of 0 (no bias at all) are drawn here


def families(setting):
    """The sweeps a setting belongs to (the solver defaults' point, 60 modes with the memory tail at
    colloc_rtol 1e-6, is on two)."""
    kv = dict(x.split("=", 1) for x in setting.split())
    if kv.get("solver.heat_step") == "rk":
        return ["DOP853 step: rtol"]
    if kv.get("solver.heat") == "pde":
        return ["PDE: points"]
    out = []
    if kv.get("solver.tail") == "quasistatic":
        out.append("modes, quasi-static tail")
    if kv.get("solver.tail") == "memory" and kv.get("solver.colloc_rtol") == "1e-6":
        out.append("modes, memory tail")
    if kv.get("solver.modes") == "60" and kv.get("solver.tail") == "memory":
        out.append("colloc_rtol (60 modes, memory)")
    return out


def grid_figure(d, settings, out):
    """A grid design has no sampling half-width: its rule is the class-change rate, drawn against cost."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for s in settings:
        c, r = 1e3 * float(s["seconds_per_sample"]), float(s["class_change_rate"])
        ax.plot([c], [r], "o", color="tab:green" if s["recommended"] == "1" else "tab:blue")
        ax.annotate(s["setting"], (c, r), fontsize=7, rotation=30)
    ax.set_xlabel("cost per sample [rank-ms]")
    ax.set_ylabel("class-change rate against the tight setting")
    ax.set_title("%s: a grid design; the rule is a class-change rate of 0 (green: recommended)" %
                 os.path.basename(os.path.normpath(d)), fontsize=10)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def main(d, out):
    rows = list(csv.DictReader(open(os.path.join(d, "ensemble_precision.csv"))))
    settings = list(csv.DictReader(open(os.path.join(d, "settings.csv"))))
    if all(math.isnan(float(r["halfwidth"])) for r in rows):
        return grid_figure(d, settings, out)
    ref = settings[0]["setting"]
    cost = {s["setting"]: 1e3 * float(s["seconds_per_sample"]) for s in settings}
    rec = [s["setting"] for s in settings if s["recommended"] == "1"][0]
    alt = [s for s in settings[1:] if s["passes_flip_free"] == "1"]
    alt = min(alt, key=lambda s: float(s["seconds_per_sample"]))["setting"] if alt else None
    fams = ["modes, quasi-static tail", "modes, memory tail", "colloc_rtol (60 modes, memory)", "PDE: points",
            "DOP853 step: rtol"]
    lines = {f: {} for f in fams}
    flip_free_bound = None
    for r in rows:
        if r["setting"] == ref:
            continue
        hw = float(r["halfwidth"])
        m = max(abs(float(r["bias_ci_low"])), abs(float(r["bias_ci_high"])))
        if not hw > 0:
            continue  # grid designs, constants
        if r["statistic"].startswith("P(") and float(r["bias"]) == 0 and m > 0 and \
                abs(float(r["bias_ci_low"]) + float(r["bias_ci_high"])) < 1e-15:
            flip_free_bound = m  # an indicator that never flipped: ±3/n
            continue
        for f in families(r["setting"]):
            lines[f].setdefault(r["statistic"], []).append((cost[r["setting"]], max(m / hw, FLOOR), r["setting"]))
    worst = {}
    for f in fams:
        for k, v in lines[f].items():
            worst[k] = max(worst.get(k, 0), max(y for _, y, _ in v))
    named = [k for k, y in sorted(worst.items(), key=lambda kv: -kv[1]) if y > 0.1][:8]
    colours = dict(zip(named, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    fig, axes = plt.subplots(1, len(fams), figsize=(17, 5.2), sharey=True)
    for ax, f in zip(axes, fams):
        for k, v in lines[f].items():
            v.sort()
            xs, ys, _ = zip(*v)
            if k in named:
                ax.plot(xs, ys, "o-", lw=1.5, ms=4, color=colours[k], label=k)
            else:
                ax.plot(xs, ys, ".-", color="0.75", lw=0.6, ms=2, zorder=0)
        ax.axhline(0.1, color="k", ls="--", lw=1.2)
        pts = sorted({(c, st) for v in lines[f].values() for c, _, st in v})
        for c, st in pts:
            kv = dict(x.split("=", 1) for x in st.split())
            lab = kv.get("solver.rtol") or kv.get("solver.pde_points") or (
                kv["solver.colloc_rtol"] if f.startswith("colloc") else kv.get("solver.modes"))
            ax.annotate(lab, (c, 1.5 * FLOOR), fontsize=7, rotation=90, ha="center", va="bottom")
            if st == rec:
                ax.axvline(c, color="tab:green", lw=1.2, ls=":")
            if st == alt:
                ax.axvline(c, color="tab:purple", lw=1.2, ls="-.")
        ax.set_yscale("log")  # x linear: the costs of one sweep differ by a factor of a few at most
        ax.set_title(f, fontsize=10)
        ax.set_xlabel("cost per sample [rank-ms]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("max(|bias CI ends|) / projected half-width")
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=colours[k], marker="o", label=k) for k in named]
    handles += [Line2D([], [], color="0.75", label="every other statistic"),
                Line2D([], [], color="k", ls="--", label="the rule: 0.1"),
                Line2D([], [], color="tab:purple", ls="-.", label="cheapest passing, never-flipped indicators aside")]
    fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=8)
    title = "Solver bias against sampling error: %s (%d statistics, %d settings; numbers: the knob's value)" % (
        os.path.basename(os.path.normpath(d)), len(worst), len(settings) - 1)
    if flip_free_bound:
        title += ". Indicators that never flipped: bias bounded by 3/n = %.3g (not drawn)" % flip_free_bound
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
