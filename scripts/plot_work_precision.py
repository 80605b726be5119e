#!/usr/bin/python3
"""Work-precision diagram from `tribomc work-precision` output (docs/work-precision.md).

Usage: /usr/bin/python3 scripts/plot_work_precision.py DIR/work_precision.csv OUT.png

Two panels, error of p and of theta(1,.) (the error norm of docs/work-precision.md, max over the output grid) against the
median CPU time per run (WP_TIME=wall_median_s: wall time), log-log, one line per method; the default settings as a star, the
confirming method's difference to the reference as a dotted floor. Runs whose events do not match
the reference's are drawn as open markers at their error.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "colloc": ("colloc_rtol (collocation step)", "tab:cyan", "*"),
    "rk": ("rtol (DOP853 step)", "tab:gray", "o"),
    "modal-none": ("modal, no tail (M)", "tab:red", "v"),
    "modal-quasistatic": ("modal, quasi-static tail (M)", "tab:orange", "^"),
    "modal-memory": ("modal, memory tail (M)", "tab:blue", "s"),
    "pde": ("PDE, Chebyshev points", "tab:green", "D"),
    "direct": ("direct O(N^2), step", "tab:purple", "P"),
    "scipy": ("scipy baseline (Radau), rtol", "k", "x"),
}


# CPU time of the solving thread by default (the machine's cores are shared, wall time is noisy);
# WP_TIME=wall_median_s plots wall time.
TIME = os.environ.get("WP_TIME", "cpu_median_s")


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rows = read(sys.argv[1])
    extra = read(sys.argv[3]) if len(sys.argv) > 3 else []  # optional: bench/scipy_scan.csv
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharex=True)
    for ax, col, name in ((axes[0], "err_p", "p"), (axes[1], "err_theta", "θ(1,τ)")):
        for method, (label, color, marker) in STYLE.items():
            pts = [r for r in rows if r["method"] == method and r["status"] == "ok"]
            if method == "scipy":
                pts = [r for r in extra if r.get("ok", "True") == "True"]
                if pts:  # every scanned (points, rtol) as a marker, no line
                    key = "cpu_s" if TIME == "cpu_median_s" else "wall_s"
                    ax.loglog([float(r[key]) for r in pts], [max(float(r[col]), 1e-16) for r in pts], marker,
                              color=color, label="scipy Radau (scan of points, rtol)", ms=5, ls="none")
                continue
            if not pts:
                continue
            x = [float(r.get(TIME) or r["wall_median_s"]) for r in pts]
            y = [max(float(r[col]), 1e-16) for r in pts]
            ax.loglog(x, y, marker=marker, color=color, label=label, lw=1.2, ms=5)
            for r, xi, yi in zip(pts, x, y):
                if int(r.get("events_unmatched", "0") or 0) > 0:
                    ax.plot([xi], [yi], marker="o", mfc="none", mec="k", ms=10)
        for r in rows:
            if r["method"] == "default":
                ax.loglog([float(r.get(TIME) or r["wall_median_s"])], [max(float(r[col]), 1e-16)], "*", color="k", ms=14,
                          label="default settings")
            if r["method"] == "confirm":
                ax.axhline(max(float(r[col]), 1e-16), color="k", ls=":", lw=1,
                           label="reference vs " + r["knob"].split(":")[0])
        ax.axhline(1e-6, color="0.6", ls="--", lw=0.8)
        ax.set_xlabel("median " + ("CPU" if TIME == "cpu_median_s" else "wall") + " time per run [s]")
        ax.set_ylabel("error of " + name + " (max over the grid)")
        ax.grid(True, which="major", alpha=0.3)
    axes[1].legend(fontsize=7, loc="best")
    fig.suptitle("Work-precision, Figure 3 scene (error against cost, log-log)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
