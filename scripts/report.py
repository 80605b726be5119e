#!/usr/bin/python3
"""Report of a tribomc result file: PNG figures, index.md with the tables, and a self-contained index.html.

index.html holds the same content in one page, every figure embedded as a base64 data: URI (nothing
else to fetch, nothing from the network).

usage: /usr/bin/python3 scripts/report.py FILE.h5 --out DIR [--detail]

Figures (each written when the file has the data for it; index.md lists what was made; every axis
names its quantity and unit, read from the file's `units` attributes; docs/sensitivity.md "The report"):
  classes.png              motion-type probabilities with their 95 % Wilson intervals on a log axis,
                           each bar labelled (value, interval, "k of n samples", settled share);
                           under 10 samples: too few to rank (/summary/orbit)
  exceedance.png           P(output > limit) with its Wilson interval per limit of outputs.exceed
  sensitivity.png          ONE heatmap outputs x inputs: ST (saltelli), else |PRCC|, else Morris mu*
                           scaled, values printed in the cells (/sensitivity); cost only with --detail
  bands.png                p, theta(1, tau) and wear over time: mean, 25-75 % and 5-95 % bands on the
                           output grid, and beside each the per-sample p_max, theta_max, wear_final
  hist_<scalar>.png        histograms of p_max, theta_max, wear_final (/summary/<scalar>/histogram_*)
  motion_over_time.png     the timeline windows' class probabilities stacked, and each with its band
  survival.png             P(contact still closed at tau), P(no rest yet), P(no stick yet)
  sobol_<output>.png       --detail only: S1 and ST with their CIs per input; for other designs
                           correlations_<output>.png (Spearman and PRCC) or morris_<output>.png
  regime.png               most likely orbit class over the two [regime] inputs (/regime)
  bifurcation.png          impact speeds of the settled motion against the swept input (/bifurcation)
  convergence.png          CI width against N and wall time of a stop-on-target run (/convergence)

A file of a scene with [physical] (root attribute units = "physical", issue 7) gets the histograms,
the bands and a scalar table in physical units (Pa, K, m, s, ...): each sample is converted with its
own scales (/physical/scales/<scale>, which differ from the nominal root attributes when an
uncertain input enters them, e.g. Omega through f0 into t*). The bands convert each sample's series
and its time axis (t = tau*t_star of that sample) and interpolate linearly onto a common time grid up
to the shortest sample horizon; a file without per-sample scales (or one too big to hold its series
in memory) gets the stored bands times the nominal scales, and the caption says so. Every PNG
carries its axis labels in its "Description" text chunk. Files without scales stay dimensionless.
index.md also has the exceedance table of outputs.exceed (a limit with a unit, "12 K", was compared
in SI by the run), the class-conditional means (in SI for a physical file) and, for a physical file,
P(runaway) said as P(seizure) with the time to seizure in s (issue 15, docs/runaway.md).
Debian's python3 with h5py, numpy and matplotlib (Agg backend: no display needed).
"""
import argparse
import base64
import html
import os
import re
import sys

import h5py
import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HIST_SCALARS = ["p_max", "theta_max", "wear_final"]
BAND_SERIES = [("p", "contact pressure p"), ("theta", "surface temperature θ(1, τ)"), ("wear", "wear u^w")]
BAND_PHYSICAL = {"p": "contact pressure P", "theta": "surface temperature rise T1(R1, t)", "wear": "wear depth U^w"}
DPI = 80
# Largest N*T of series converted sample by sample (doubles held at once); above it: nominal scales.
MAX_SERIES_VALUES = 20_000_000

# Result quantity -> (scale, unit); the physical value is scale * dimensionless value. Mirrors
# model::result_unit (include/tribomc/model/physical.hpp); "Delta_phi/t_star" is an angular speed.
UNITS = {
    "p_max": ("P_star", "Pa"), "p_mean": ("P_star", "Pa"), "p_final": ("P_star", "Pa"), "p": ("P_star", "Pa"),
    "theta_max": ("T_star", "K"), "theta_final": ("T_star", "K"), "theta": ("T_star", "K"),
    "wear_final": ("U0", "m"), "wear": ("U0", "m"),
    "period": ("t_star", "s"), "tau": ("t_star", "s"),
    "tau_contact_lost": ("t_star", "s"), "tau_rest": ("t_star", "s"), "tau_first_stick": ("t_star", "s"),
    "tau_runaway": ("t_star", "s"), "runaway_rate": ("1/t_star", "1/s"),
    "v_impact_max": ("Delta_phi/t_star", "rad/s"), "v": ("Delta_phi/t_star", "rad/s"),
    "phi": ("Delta_phi", "rad"), "impact_energy": ("E_star", "J/m"),
}
RARE = 10  # fewer samples than this in a class or an exceedance: too few to rank (issue 18)


def input_units(f):
    """Unit of each input column, from /inputs/values's `units` (an array of d strings; docs/result-file.md)."""
    u = f["inputs/values"].attrs.get("units") if "inputs/values" in f else None
    names = strings(f["inputs/names"]) if "inputs/names" in f else []
    if u is None or np.ndim(u) == 0:
        return {n: "1" for n in names}
    return {n: _text(x) for n, x in zip(names, u)}


def with_unit(name, unit):
    """An axis label: the quantity and its unit, "dimensionless" for unit 1, nothing for no unit."""
    if unit in ("", None):
        return name
    return f"{name} (dimensionless)" if unit == "1" else f"{name} [{unit}]"


def input_label(f, name):
    return with_unit(name, input_units(f).get(name, ""))


def result_unit(f, name, ph):
    """Unit of result `name` as shown: the SI unit of its scale for a physical file (the root
    attribute <scale>_unit, e.g. P_star_unit = Pa), else the dataset's own `units` attribute."""
    if ph is not None and name in UNITS:
        return ph.unit(name)
    for path in (f"samples/{name}", f"series/{name}"):
        if path in f and "units" in f[path].attrs:
            return _text(f[path].attrs["units"])
    return "1"


def description(f, name):
    """The file's own words for result `name` (the `description` attribute of /samples or /series)."""
    for path in (f"samples/{name}", f"series/{name}"):
        if path in f and "description" in f[path].attrs:
            return _text(f[path].attrs["description"])
    return ""


SCALE_NAMES = ["t_star", "P_star", "T_star", "U0", "V_star", "t_T", "V0", "f0", "Delta_phi", "E_star"]


class Physical:
    """The scales of a file of a scene with [physical]: nominal (root attributes) and, when the
    file has them, per sample (/physical/scales/<scale>; /inputs_dimensionless/<scale> in files
    written before that group)."""

    def __init__(self, f):
        self.nominal = {n: float(f.attrs[n]) for n in SCALE_NAMES if n in f.attrs}
        self.units = {n: _text(f.attrs[n + "_unit"]) for n in SCALE_NAMES if n + "_unit" in f.attrs}
        g = f.get("physical/scales", f.get("inputs_dimensionless"))
        need = [n for n in SCALE_NAMES if n in self.nominal and np.isfinite(self.nominal[n])]
        self.per_sample = g is not None and all(n in g for n in need)
        self.rows = {n: g[n][()] for n in need} if self.per_sample else {}

    def _scale(self, key, nominal):
        src = self.nominal if nominal else self.rows
        if key == "Delta_phi/t_star":
            return src["Delta_phi"] / src["t_star"]
        if key == "1/t_star":  # a rate per unit tau
            return 1.0 / src["t_star"]
        return src[key]

    def unit(self, name):
        """SI unit of result `name`: its scale's root attribute <scale>_unit (the table's as fallback)."""
        key, unit = UNITS[name]
        if key == "Delta_phi/t_star" and "Delta_phi" in self.units and "t_star" in self.units:
            return f"{self.units['Delta_phi']}/{self.units['t_star']}"
        if key == "1/t_star" and "t_star" in self.units:
            return f"1/{self.units['t_star']}"
        return self.units.get(key, unit)

    def factor(self, name, nominal=False):
        """Scale of result `name`: per sample (an N array) unless nominal or the file has none."""
        return self._scale(UNITS[name][0], nominal or not self.per_sample), self.unit(name)


def _text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def physical(f):
    return Physical(f) if _text(f.attrs.get("units", b"")) == "physical" else None


def summary_rows(f):
    """Rows that /summary counts: ok rows that are draws of the input distribution (all rows of mc,
    lhs, sobol, grid; the A and B blocks of saltelli, rows i with i mod (d+2) < 2; none of morris)."""
    ok = f["samples/status"][()] == 0
    design = _text(f.attrs.get("design", b""))
    i = np.arange(ok.size)
    if design == "saltelli":
        d = f["inputs/names"].shape[0]
        ok &= (i % (d + 2)) < 2
    elif design == "morris":
        ok &= False
    return ok


def strings(ds):
    return [x.decode() if isinstance(x, bytes) else str(x) for x in ds[()]]


def save(fig, out, name, made, caption, extra=""):
    path = os.path.join(out, name)
    # The axis labels (and the numbers printed on the figure, `extra`) in the PNG's text chunk:
    # what a test, or a reader's script, can check against the file.
    labels = "; ".join(f"xlabel={ax.get_xlabel()} ylabel={ax.get_ylabel()}" for ax in fig.axes if ax.get_label() != "<colorbar>")
    labels += f"; values: {extra}" if extra else ""
    fig.savefig(path, dpi=DPI, bbox_inches="tight", metadata={"Description": labels})
    plt.close(fig)
    made.append((name, caption))


def fmt(x):
    return "-" if x is None or not np.isfinite(x) else f"{x:.4g}"


def histograms(f, out, made, ph=None):
    for s in HIST_SCALARS:
        base = f"summary/{s}"
        if f"{base}/histogram_edges" not in f:
            continue
        e, c = f[f"{base}/histogram_edges"][()], f[f"{base}/histogram_counts"][()]
        mean = float(f[f"{base}/mean"][()]) if f"{base}/mean" in f else None
        label, how = with_unit(s, result_unit(f, s, None)), ""
        if ph is not None and f"samples/{s}" in f:
            # Each valid sample converted with its own scale, binned like /summary (same bin count).
            fac, unit = ph.factor(s)
            v = (f[f"samples/{s}"][()] * fac)[summary_rows(f)]
            v = v[np.isfinite(v)]
            if v.size:
                c, e = np.histogram(v, bins=len(c), range=(v.min(), v.max()) if v.max() > v.min() else None)
                mean = float(v.mean())
            label = with_unit(s, unit)
            how = (" Physical units: each sample converted with its own scale (/physical/scales)." if ph.per_sample
                   else " Physical units: converted with the nominal scale (the file has no per-sample scales).")
        fig, ax = plt.subplots(figsize=(5, 3.2))
        ax.stairs(c, e, fill=True, alpha=0.6)
        if mean is not None:
            ax.axvline(mean, color="k", lw=1, label="mean")
            ax.legend()
        ax.set_xlabel(label)
        ax.set_ylabel("samples")
        ax.set_title(f"{s}: {int(f[base + '/n_valid'][()])} valid samples", fontsize=10)
        what = description(f, s)
        save(fig, out, f"hist_{s}.png", made,
             f"Histogram of {label}" + (f", the {what}," if what else "") + f" over the valid samples of the design.{how}")


# The classes that have a settledness (docs/classes.md §3): the pattern classes with a symbol period.
PERIODIC = ("P1_slip", "P1_stick", "P2_slip", "P2_stick", "P0_slip", "P0_stick", "periodic_other")


# One colour per class name, the same in every figure (by name, never by enum position: a file
# written before the motion types has its own list, with `drifting`). Motion in strong colours,
# "cannot tell" in greys, the end states in red/brown/black.
CLASS_COLOURS = {
    "P1_slip": "#1f77b4", "P1_stick": "#aec7e8", "P2_slip": "#ff7f0e", "P2_stick": "#ffbb78", "P0_slip": "#2ca02c",
    "P0_stick": "#98df8a", "steady_slip": "#bcbd22", "periodic_other": "#e377c2", "sparse": "#c7c7c7",
    "irregular": "#7f7f7f", "rest_at_stop": "#8c564b", "contact_lost": "#d62728", "runaway": "#9467bd",
    "failed": "#000000", "none": "#f7f7f7", "drifting": "#9edae5"}


def class_colour(name):
    return CLASS_COLOURS.get(name, "#17becf")


def count_note(k, n):
    """"3 of 2000 samples", with the flag of a count too small to rank (under RARE)."""
    return f"{int(k)} of {int(n)} samples" + (" — too few to rank" if k < RARE else "")


def classes(f, out, made):
    """Horizontal bars on a log axis, so that a 0.0015 bar shows as plainly as a 0.9 one; each bar
    labelled with its probability, Wilson interval, count and settled share (docs/classes.md §3)."""
    if "summary/orbit/probability" not in f:
        return
    names = strings(f["summary/orbit/classes"])
    p, ci = f["summary/orbit/probability"][()], f["summary/orbit/probability_ci"][()]
    cnt = f["summary/orbit/counts"][()]
    total = max(int(cnt.sum()), 1)
    settled = f["summary/orbit/settled_counts"][()] if "summary/orbit/settled_counts" in f else None
    keep = [k for k in range(len(names)) if cnt[k] > 0] or list(range(len(names)))
    keep.sort(key=lambda k: -p[k])
    y = np.arange(len(keep))[::-1]
    lowest = min([ci[k, 0] for k in keep if ci[k, 0] > 0] + [p[k] for k in keep if p[k] > 0] + [0.5 / total])
    left = 10 ** np.floor(np.log10(lowest) - 0.3)
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(keep) + 1.2))
    ax.barh(y, [p[k] - left if p[k] > left else 0 for k in keep], left=left,
            color=[class_colour(names[k]) for k in keep], edgecolor="k", lw=0.5)
    ax.errorbar([max(p[k], left) for k in keep], y, xerr=[[max(p[k], left) - max(ci[k, 0], left) for k in keep],
                [ci[k, 1] - max(p[k], left) for k in keep]], fmt="none", ecolor="k", capsize=3, lw=0.8)
    labels = []
    for yy, k in zip(y, keep):
        st = ""
        if settled is not None and names[k] in PERIODIC:
            st = f", {int(settled[k])} settled"
        text = f"{fmt(p[k])} [{fmt(ci[k, 0])}, {fmt(ci[k, 1])}]: {count_note(cnt[k], total)}{st}"
        labels.append(f"{names[k]}={text}")
        ax.text(ci[k, 1] * 1.15, yy, text, va="center", fontsize=7, color="firebrick" if cnt[k] < RARE else "k")
    ax.set_xscale("log")
    ax.set_xlim(left, 30)  # room right of 1 for the labels
    ax.axvline(1, color="k", lw=0.5)
    ax.set_yticks(y, [names[k] for k in keep])
    ax.set_xlabel("probability (log scale; bars start at %s)" % fmt(left))
    ax.set_ylabel("motion type")
    ax.set_title(f"motion types ({total} samples; 95 % Wilson intervals)", fontsize=10)
    how = ("" if settled is None else " Each label says how many of the class's samples settled (event times and"
           " values repeating to classify.rtol over the window; periodic classes only).")
    save(fig, out, "classes.png", made,
         "Probability of each motion type in the classification window, with its 95 % Wilson interval, on a log"
         f" axis so that rare classes show; a class with fewer than {RARE} samples is too few to rank (red label)." + how,
         extra="; ".join(labels))


def steps(edges, y):
    """A piecewise-constant curve over the windows: (x, y) with each value held across its window."""
    return np.repeat(edges, 2)[1:-1], np.repeat(y, 2)


def motion_over_time(f, out, made, ph=None):
    g = f.get("summary/orbit_timeline")
    if g is None or "probability" not in g:
        return
    names = strings(f["summary/orbit/classes"])
    e, p, ci = g["window_edges"][()], g["probability"][()], g["probability_ci"][()]
    keep = [k for k in range(len(names)) if p[:, k].max() > 0]
    scale, unit = (ph.nominal["t_star"], "t [s]") if ph is not None else (1.0, "τ (dimensionless time t/t*)")
    x = e * scale
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5.4), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    xs = steps(x, p[:, 0])[0]
    a1.stackplot(xs, [steps(x, p[:, k])[1] for k in keep], labels=[names[k] for k in keep],
                 colors=[class_colour(names[k]) for k in keep], alpha=0.85)
    a1.set_ylim(0, 1)
    a1.set_xlim(x[0], x[-1])
    a1.set_ylabel("probability (stacked)")
    a1.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    n = int(g["n"][()]) if "n" in g else None
    a1.set_title(f"motion type over time ({len(e) - 1} windows" + (f", {n} samples)" if n else ")"), fontsize=10)
    for k in keep:
        c = class_colour(names[k])
        a2.fill_between(*steps(x, ci[:, k, 0]), steps(x, ci[:, k, 1])[1], color=c, alpha=0.25, lw=0)
        a2.plot(*steps(x, p[:, k]), color=c, lw=1.2)
    a2.set_ylim(0, 1)
    a2.set_ylabel("probability, 95 % CI")
    a2.set_xlabel(unit)
    how = "" if ph is None else f" Windows in τ, shown at the nominal t* = {fmt(ph.nominal['t_star'])} s."
    save(fig, out, "motion_over_time.png", made,
         "The motion type in each window of the timeline ([classify] timeline windows tiling the horizon): the"
         " classes' probabilities stacked (top) and each with its 95 % Wilson interval (bottom; shaded)." + how)


def wilson(k, n, z=1.959963984540054):
    """Wilson score interval of k successes in n (arrays), as the C++ (uq::wilson_interval)."""
    k, n = np.asarray(k, float), np.asarray(n, float)
    p = np.where(n > 0, k / np.maximum(n, 1), np.nan)
    z2n = z * z / np.maximum(n, 1)
    centre = (p + 0.5 * z2n) / (1 + z2n)
    half = z / (1 + z2n) * np.sqrt(p * (1 - p) / np.maximum(n, 1) + 0.25 * z2n / np.maximum(n, 1))
    return np.where(k == 0, 0.0, np.maximum(0, centre - half)), np.where(k == n, 1.0, np.minimum(1, centre + half))


def survival_physical(f, ph, event, tau):
    """P(t_event > t) with t = tau*t_star of each sample (its own scale), at t = tau*t_star(nominal),
    with the pointwise Wilson interval; None without per-sample scales."""
    col = f"samples/tau_{event}"
    if not ph.per_sample or col not in f:
        return None
    rows = summary_rows(f)
    t_ev = (f[col][()] * ph.rows["t_star"])[rows]
    t = tau * ph.nominal["t_star"]
    alive = np.array([np.sum(~(t_ev <= x)) for x in t])  # NaN (never reached) survives
    lo, hi = wilson(alive, rows.sum())
    return t, alive / max(rows.sum(), 1), lo, hi


def survival(f, out, made, ph=None):
    g = f.get("summary/survival")
    if g is None:
        return
    labels = {"contact_lost": "contact still closed", "rest": "no rest at a stop yet", "first_stick": "no stick yet",
              "runaway": "no thermal runaway yet"}
    colours = {"contact_lost": "tab:red", "rest": "tab:green", "first_stick": "tab:purple", "runaway": "tab:orange"}
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    lowest, per_sample, never = 1.0, False, []
    for ev in g:
        s = g[ev]
        if "probability" not in s:  # no ok sample: nothing estimated (the post-pass stores no NaN)
            continue
        tau, p, ci = s["tau"][()], s["probability"][()], s["probability_ci"][()]
        if np.all(p == 1.0):  # no sample reached it: one line at 1 would hide the others
            never.append(labels.get(ev, ev).replace(" yet", ""))
            continue
        band = s["band_simultaneous"][()] if "band_simultaneous" in s else None
        x = tau
        conv = survival_physical(f, ph, ev, tau) if ph is not None else None
        if conv is not None:
            x, p, lo, hi = conv
            ci = np.stack([lo, hi], axis=1)
            band, per_sample = None, True  # the stored band is for the dimensionless curve
        elif ph is not None:
            x = tau * ph.nominal["t_star"]
        c = colours.get(ev, "k")
        ax.plot(x, p, color=c, lw=1.5, label=labels.get(ev, ev))
        ax.fill_between(x, ci[:, 0], ci[:, 1], color=c, alpha=0.25, lw=0)
        if band is not None:
            ax.plot(x, band[:, 0], color=c, lw=0.8, ls="--")
            ax.plot(x, band[:, 1], color=c, lw=0.8, ls="--")
        lowest = min(lowest, float(np.nanmin(band[:, 0] if band is not None else ci[:, 0])))
    ax.set_ylim(max(0.0, lowest - 0.05 * (1 - lowest) - 0.01), 1.005)
    ax.set_xlabel("τ (dimensionless time t/t*)" if ph is None else "t [s]")
    ax.set_ylabel("P(not reached by τ)" if ph is None else "P(not reached by t)")
    if not ax.get_legend_handles_labels()[0]:  # no sample reached any event: the table says P = 1
        plt.close(fig)
        return
    ax.legend(fontsize=8, loc="lower left")
    n = max((int(g[ev]["n"][()]) for ev in g if "n" in g[ev]), default=0)
    ax.set_title(f"survival of the first-passage times ({n} samples with status ok)", fontsize=10)
    if never:
        ax.text(0.99, 0.02, "P = 1 throughout (no sample reached it):\n" + ", ".join(never), transform=ax.transAxes,
                ha="right", va="bottom", fontsize=7)
    how = ("" if ph is None else
           " Physical units: each sample's first-passage time converted with its own t* (the band then pointwise only)."
           if per_sample else f" Physical units: τ times the nominal t* = {fmt(ph.nominal['t_star'])} s.")
    save(fig, out, "survival.png", made,
         "Survival curves P(event not reached by τ) over the samples with status ok: shaded, the 95 % Wilson interval"
         " at each τ (pointwise: for reading one time); dashed, the 95 % band that holds for the whole curve at once"
         " (simultaneous: DKW at α/2 intersected with Bonferroni-Wilson at α/2T, docs/classes.md §7)." + how)


def physical_bands(f, ph, names):
    """Per-sample conversion of the series `names`: each row's values times its own scale, its
    time t = tau*t_star of that row, linearly interpolated onto a common time grid from the
    latest start to the earliest end over the rows. Returns (t, {name: (mean, {level: q})}) or
    None when the file has no per-sample scales or the series would not fit in memory."""
    tau = f["series/tau"][()]
    rows = summary_rows(f)
    if not ph.per_sample or not rows.any() or rows.sum() * tau.size * 2 > MAX_SERIES_VALUES:
        return None
    ts = ph.rows["t_star"][rows]
    t = np.linspace(tau[0] * ts.max(), tau[-1] * ts.min(), tau.size)
    levels = (0.05, 0.25, 0.5, 0.75, 0.95)
    out = {}
    for n in names:
        y = f[f"series/{n}"][()][rows]
        fac = ph.factor(n)[0][rows]
        z = np.empty((y.shape[0], t.size))
        for i in range(y.shape[0]):
            z[i] = np.interp(t / ts[i], tau, y[i]) * fac[i]
        with np.errstate(all="ignore"):
            out[n] = (np.nanmean(z, axis=0), {lv: np.nanquantile(z, lv, axis=0) for lv in levels})
    return t, out


# The per-sample statistic drawn beside each band: the solver's own maximum (or end value) of
# the series, located by its dense output and not limited to the output grid (issue 18).
BAND_EXTREME = {"p": ("p_max", "per-sample max"), "theta": ("theta_max", "per-sample max"),
                "wear": ("wear_final", "at the end")}


def band_extreme(f, n, ph):
    """(column, mean, {level: quantile}) of the per-sample statistic of series n: from /summary for a
    dimensionless file (nothing row-sized read), from /samples converted per sample for a physical one."""
    col = BAND_EXTREME.get(n, (None,))[0]
    levels = (0.05, 0.25, 0.75, 0.95)
    if col is None:
        return None
    if ph is None:
        g = f.get(f"summary/{col}")
        if g is None or "quantiles" not in g:
            return None
        lv = list(np.round(g["quantile_levels"][()], 6))
        if not all(x in lv for x in levels):
            return None
        return col, float(g["mean"][()]), {x: g["quantiles"][lv.index(x)] for x in levels}
    if f"samples/{col}" not in f:
        return None
    v = (f[f"samples/{col}"][()] * ph.factor(col)[0])[summary_rows(f)]
    v = v[np.isfinite(v)]
    return (col, float(v.mean()), dict(zip(levels, np.quantile(v, levels)))) if v.size else None


def draw_extreme(ax, col, mean, q, label):
    ax.fill_between([0, 1], [q[0.05]] * 2, [q[0.95]] * 2, color="tab:red", alpha=0.2, lw=0)
    ax.fill_between([0, 1], [q[0.25]] * 2, [q[0.75]] * 2, color="tab:red", alpha=0.35, lw=0)
    ax.plot([0, 1], [mean] * 2, color="k", lw=1.5)
    ax.set_xticks([0.5], [f"{col}\n{label}"], fontsize=7)
    ax.set_xlim(0, 1)
    ax.tick_params(axis="y", labelleft=False)


def band_data(f, n, ph, conv):
    """(x, mean, levels, quantiles, ylabel, title) of the band of series n."""
    lab = dict(BAND_SERIES)[n]
    if conv is not None:  # per-sample conversion
        mean, qd = conv[1][n]
        return conv[0], mean, list(qd), [qd[k] for k in qd], with_unit(n, ph.unit(n)), BAND_PHYSICAL[n]
    g = f[f"summary/series/{n}"]
    lv, q, mean = list(np.round(g["quantile_levels"][()], 6)), g["quantiles"][()], g["mean"][()]
    x, ylabel = f["series/tau"][()], with_unit(n, result_unit(f, n, None))
    if ph is not None:  # nominal scales: a positive constant commutes with mean and quantiles
        fac, unit = ph.factor(n, nominal=True)
        q, mean, x = q * fac, mean * fac, x * ph.nominal["t_star"]
        ylabel, lab = with_unit(n, unit), BAND_PHYSICAL[n]
    return x, mean, lv, q, ylabel, lab


def bands(f, out, made, ph=None):
    have = [n for n, _ in BAND_SERIES if f"summary/series/{n}/mean" in f]
    if not have or "series/tau" not in f:
        return
    tau = f["series/tau"][()]
    conv = physical_bands(f, ph, have) if ph is not None else None
    fig, axes = plt.subplots(len(have), 2, figsize=(7, 2.3 * len(have)), squeeze=False, sharey="row",
                             gridspec_kw={"width_ratios": [7, 1], "wspace": 0.05, "hspace": 0.5})
    gaps = []
    for (ax, side), n in zip(axes, have):
        x, mean, lv, q, ylabel, lab = band_data(f, n, ph, conv)
        for lo, hi, a in ((0.05, 0.95, 0.2), (0.25, 0.75, 0.35)):
            if lo in lv and hi in lv:
                ax.fill_between(x, q[lv.index(lo)], q[lv.index(hi)], alpha=a, color="tab:blue",
                                label=f"{int(lo * 100)}-{int(hi * 100)} %")
        ax.plot(x, mean, color="k", lw=1, label="mean")
        ax.set_ylabel(ylabel)
        ax.set_xlim(x[0], x[-1])
        ax.set_title(lab, fontsize=9)
        ext = band_extreme(f, n, ph)
        if ext is None:
            side.set_visible(False)
        else:
            draw_extreme(side, *ext, BAND_EXTREME[n][1])
            if BAND_EXTREME[n][1] == "per-sample max":
                gaps.append(f"{n}: highest mean on the grid {fmt(np.nanmax(mean))}, mean of {ext[0]} {fmt(ext[1])}")
    for ax in axes[:-1, 0]:
        ax.tick_params(labelbottom=False)
    axes[0, 0].legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("τ (dimensionless time t/t*)" if ph is None else "t [s]")
    step = (tau[-1] - tau[0]) / max(tau.size - 1, 1)
    save(fig, out, "bands.png", made, bands_caption(have, tau, step, gaps, ph, conv), extra="; ".join(gaps))


def bands_caption(have, tau, step, gaps, ph, conv):
    text = ("Mean and 25-75 % / 5-95 % bands over time of " + ", ".join(have) + f", sampled on the output grid"
            f" ({tau.size} times, every {fmt(step)} in τ: outputs.grid). Beside each band, in red, the same"
            " statistics of the per-sample quantity the solver locates exactly between grid times (the maximum of p"
            " and θ, the final wear): the mean of the maxima is above the highest mean of the band where samples"
            " peak at different times or between grid points (" + "; ".join(gaps) + ").")
    if ph is None:
        return text
    if conv is not None:
        return text + (" Physical units, per sample: each sample's series times its own scales (/physical/scales) at"
                       " its own times t = τ·t*, linearly interpolated onto a common time grid up to the shortest sample"
                       f" horizon ({fmt(conv[0][-1])} s).")
    why = "the file has no per-sample scales" if not ph.per_sample else "its series are too large to convert per sample"
    return text + (f" Physical units with the NOMINAL scales ({why}): t = τ·t* with t* = {fmt(ph.nominal['t_star'])} s,"
                   f" P* = {fmt(ph.nominal['P_star'])} Pa, T* = {fmt(ph.nominal.get('T_star'))} K, U0 = {fmt(ph.nominal['U0'])} m;"
                   " exact only when no uncertain input enters the scales.")


def bar_with_ci(ax, x, v, ci, width, label, color):
    ax.bar(x, v, width, label=label, color=color, alpha=0.75)
    if ci is not None:
        ax.errorbar(x, v, yerr=[v - ci[:, 0], ci[:, 1] - v], fmt="none", ecolor="k", capsize=3)


# Outputs that are solver work, not physics: in the heatmap only under --detail (issue 18).
WORK_OUTPUTS = ("cost",)
METHOD_LABEL = {"ST": "total Sobol index ST", "abs_prcc": "|PRCC| (partial rank correlation)",
                "abs_spearman": "|Spearman| rank correlation", "mu_star": "Morris μ* / largest μ* of the output"}


def file_method(groups):
    """One method for the whole heatmap: ST where the design gives Sobol indices, else |PRCC|, else
    |Spearman|, else Morris μ* (the first that any output has)."""
    for method, key in (("ST", "ST"), ("abs_prcc", "prcc"), ("abs_spearman", "spearman"), ("mu_star", "mu_star")):
        if any(key in g for g in groups):
            return method
    return None


def sensitivity_score(g, method):
    """(scores, CI half-widths or None) of one /sensitivity/<output> group by `method`; None when
    the output has no such index (e.g. no PRCC where too few samples define the output)."""
    key = {"ST": "ST", "abs_prcc": "prcc", "abs_spearman": "spearman", "mu_star": "mu_star"}[method]
    if key not in g:
        return None, None
    v = g[key][()]
    half = (g[key + "_ci"][()][:, 1] - g[key + "_ci"][()][:, 0]) / 2 if key + "_ci" in g else None
    if method == "mu_star":
        top = np.nanmax(v) if np.any(np.isfinite(v)) and np.nanmax(v) > 0 else 1.0
        return v / top, None
    return (np.abs(v) if method != "ST" else v), half


def output_count(f, o, g):
    """Samples behind output o: its class count for orbit:<class>, else the rows its indices used."""
    if o.startswith("orbit:") and "summary/orbit/counts" in f:
        names = strings(f["summary/orbit/classes"])
        c = o.split(":", 1)[1]
        return int(f["summary/orbit/counts"][()][names.index(c)]) if c in names else None
    for key in ("sobol_n_used", "correlation_n"):
        if key in g:
            return int(np.ravel(g[key][()])[0])
    return None


def sensitivity_matrix(f, detail):
    """The heatmap: (method, [(output, scores, half-widths, note)], input names). An output without
    the method's index gets NaN scores; one whose index is NaN throughout (never defined, e.g.
    tau_runaway without a runaway) is left out."""
    groups = {o: f["sensitivity"][o] for o in sorted(f["sensitivity"]) if "names" in f["sensitivity"][o]
              and (detail or o not in WORK_OUTPUTS)}
    method = file_method(groups.values())
    if method is None:
        return None, [], []
    inputs = strings(next(iter(groups.values()))["names"])
    rows, n = [], int(summary_rows(f).sum())
    for o, g in groups.items():
        score, half = sensitivity_score(g, method)
        k = output_count(f, o, g)
        if k == 0 or (score is None and (k is None or k >= RARE)):
            continue
        if score is not None and not np.any(np.isfinite(score)):
            continue
        note = f"{k} of {n} samples: too few to rank" if k is not None and k < RARE else ""
        rows.append((o, np.full(len(inputs), np.nan) if score is None else score, half, note))
    return method, rows, inputs


def sensitivity_heatmap(f, out, made, detail):
    if "sensitivity" not in f:
        return
    method, rows, inputs = sensitivity_matrix(f, detail)
    if not rows:
        return
    z = np.ma.masked_invalid(np.array([np.clip(r[1], 0, 1) if not r[3] else np.full(len(inputs), np.nan)
                                       for r in rows], dtype=float))
    cmap = matplotlib.colormaps["Blues"].copy()
    cmap.set_bad("#eeeeee")  # too few samples, or no index: no colour to compare
    fig, ax = plt.subplots(figsize=(1.3 * len(inputs) + 4.5, 0.32 * len(rows) + 1.6))
    im = ax.imshow(z, cmap=cmap, vmin=0, vmax=1, aspect="auto")
    cells = []
    for i, (o, score, half, note) in enumerate(rows):
        for j, v in enumerate(score):
            off = np.isfinite(v) and (v < 0 or v > 1)  # an index outside [0, 1]: sampling error
            text = "-" if not np.isfinite(v) else f"{v:.2f}" + ("!" if off else "")
            ax.text(j, i, text, ha="center", va="center", fontsize=8,
                    color="grey" if note else ("white" if np.isfinite(v) and v > 0.6 else "black"))
            cells.append(f"{o}/{inputs[j]}={'nan' if not np.isfinite(v) else repr(float(v))}")
    ax.set_xticks(range(len(inputs)), [input_label(f, n) for n in inputs], rotation=20, ha="right")
    ax.set_yticks(range(len(rows)), [r[0] + (f"  ({r[3]})" if r[3] else "") for r in rows], fontsize=8)
    for t, r in zip(ax.get_yticklabels(), rows):
        t.set_color("firebrick" if r[3] else "black")
    ax.set_xlabel("uncertain input")
    ax.set_ylabel("output")
    ax.set_title(f"sensitivity of each output to each input: {METHOD_LABEL[method]}", fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.04, pad=0.02, label=METHOD_LABEL[method])
    columns = "inputs=" + "|".join(input_label(f, n) for n in inputs)
    save(fig, out, "sensitivity.png", made, heatmap_caption(method, detail), extra="; ".join([columns] + cells))


def heatmap_caption(method, detail):
    what = {"ST": "the total Sobol index ST (the share of the output's variance that involves the input, its"
                  " interactions included)",
            "abs_prcc": "|PRCC|, the partial rank correlation with the other inputs' ranks removed (a design without"
                        " Sobol indices)",
            "abs_spearman": "|Spearman|, the rank correlation", "mu_star": "Morris μ* scaled by the output's largest μ*"}
    return ("Sensitivity of each output (row) to each input (column), the number in each cell: "
            + what[method] + " (docs/sensitivity.md). A value marked ! lies outside [0, 1]:"
            " sampling error of the estimator (its CI half-width is in the sensitivity table below). Rows in red rest on"
            f" fewer than {RARE} samples: too few to rank." + ("" if detail else " The solver's work (cost) is left"
            " out; --detail adds it and the per-output bar charts."))


def sensitivity_table(f, detail):
    """The heatmap's numbers as a table (with the CI half-width), so they can be read and copied."""
    if "sensitivity" not in f:
        return []
    method, rows, inputs = sensitivity_matrix(f, detail)
    if not rows:
        return []
    md = [f"### Sensitivity of each output to each input: {METHOD_LABEL[method]} (the heatmap's numbers, ± the CI"
          " half-width)\n", "| output | " + " | ".join(inputs) + " | note |", "|---|" + "---|" * len(inputs) + "---|"]
    for o, score, half, note in rows:
        cells = [fmt(v) + (f" ± {fmt(h)}" if half is not None and np.isfinite(h) else "") +
                 (" (outside [0, 1]: sampling error)" if np.isfinite(v) and (v < 0 or v > 1) else "")
                 for v, h in zip(score, half if half is not None else [np.nan] * len(score))]
        md.append(f"| {o} | " + " | ".join(cells) + f" | {note} |")
    return md + [""]


def value_labels(ax, x, v, ci=None):
    """Each bar's value printed above its CI's upper end (below the lower end for a negative bar)."""
    for i, (xx, vv) in enumerate(zip(x, v)):
        if np.isfinite(vv):
            top = vv if ci is None else (max(vv, ci[i, 1]) if vv >= 0 else min(vv, ci[i, 0]))
            ax.annotate(f"{vv:.2f}", (xx, top), xytext=(0, 2 if vv >= 0 else -8), textcoords="offset points",
                        ha="center", fontsize=6)


def sensitivity(f, out, made):
    """The per-output bar charts (--detail only): S1 and ST, Spearman and PRCC, or Morris."""
    if "sensitivity" not in f:
        return
    for o in sorted(f["sensitivity"]):
        g = f["sensitivity"][o]
        names = strings(g["names"])
        x = np.arange(len(names))
        safe = o.replace(":", "_")
        labels = [input_label(f, n) for n in names]
        if "S1" in g and "ST" in g:
            fig, ax = plt.subplots(figsize=(max(4, 0.8 * len(names) + 2), 3.2))
            bar_with_ci(ax, x - 0.2, g["S1"][()], g["S1_ci"][()] if "S1_ci" in g else None, 0.4, "S1", "tab:blue")
            bar_with_ci(ax, x + 0.2, g["ST"][()], g["ST_ci"][()] if "ST_ci" in g else None, 0.4, "ST", "tab:orange")
            value_labels(ax, x - 0.2, g["S1"][()], g["S1_ci"][()] if "S1_ci" in g else None)
            value_labels(ax, x + 0.2, g["ST"][()], g["ST_ci"][()] if "ST_ci" in g else None)
            ax.axhline(0, color="k", lw=0.5)
            ax.set_xticks(x, labels, rotation=20, ha="right")
            ax.set_xlabel("uncertain input")
            ax.set_ylabel("Sobol index (share of variance)")
            ax.set_ylim(-0.25, 1.25)  # an index's range; a wider CI runs off the axis (its ends: the table)
            ax.legend(fontsize=8)
            ax.set_title(f"Sobol indices of {o}")
            save(fig, out, f"sobol_{safe}.png", made, f"First-order (S1) and total (ST) Sobol indices of {o} with their"
                 " CIs (the axis shows [-0.25, 1.25]; a longer interval runs off it).")
        elif "mu_star" in g:
            fig, ax = plt.subplots(figsize=(4.5, 3.2))
            ax.scatter(g["mu_star"][()], g["sigma"][()] if "sigma" in g else np.zeros(len(names)))
            for i, nm in enumerate(names):
                ax.annotate(nm, (g["mu_star"][i], g["sigma"][i] if "sigma" in g else 0))
            ax.set_xlabel(f"μ* of {o} (mean |elementary effect|)")
            ax.set_ylabel("σ (spread of the elementary effects)")
            ax.set_title(f"Morris screening of {o}")
            save(fig, out, f"morris_{safe}.png", made, f"Morris μ* (importance) against σ (interaction/non-linearity) for {o}.")
        elif "prcc" in g or "spearman" in g:
            fig, ax = plt.subplots(figsize=(max(4, 0.8 * len(names) + 2), 3.2))
            for key, dx, lab, col in (("spearman", -0.2, "Spearman", "tab:green"), ("prcc", 0.2, "PRCC", "tab:purple")):
                if key in g:
                    bar_with_ci(ax, x + dx, g[key][()], g[key + "_ci"][()] if key + "_ci" in g else None, 0.4, lab, col)
                    value_labels(ax, x + dx, g[key][()], g[key + "_ci"][()] if key + "_ci" in g else None)
            ax.axhline(0, color="k", lw=0.5)
            ax.set_xticks(x, labels, rotation=20, ha="right")
            ax.set_xlabel("uncertain input")
            ax.set_ylabel("rank correlation with the output")
            ax.set_ylim(-1.1, 1.1)
            ax.legend(fontsize=8)
            k = output_count(f, o, g)
            ax.set_title(f"rank correlations of {o}" + (f" ({count_note(k, summary_rows(f).sum())})" if k is not None
                                                          and k < RARE else ""), fontsize=9)
            save(fig, out, f"correlations_{safe}.png", made, f"Spearman and partial rank correlation of {o} with each input.")


def regime(f, out, made):
    if "regime/most_likely" not in f:
        return
    ins = strings(f["regime/inputs"])
    cls = strings(f["regime/classes"])
    ex, ey = f[f"regime/edges_{ins[0]}"][()], f[f"regime/edges_{ins[1]}"][()]
    ml = f["regime/most_likely"][()]
    pr = f["regime/probability"][()]
    present = sorted(set(int(c) for c in ml.ravel() if c >= 0))
    rgba = np.ones(ml.shape + (4,))
    for c in present:
        rgba[ml == c] = matplotlib.colors.to_rgba(class_colour(cls[c]))
    rgba[..., 3] = np.where(ml >= 0, 0.25 + 0.75 * pr, 0.0)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.imshow(np.transpose(rgba, (1, 0, 2)), origin="lower", aspect="auto", extent=(ex[0], ex[-1], ey[0], ey[-1]),
              interpolation="nearest")
    for c in present:
        ax.scatter([], [], color=class_colour(cls[c]), marker="s", label=cls[c])
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set_xlabel(input_label(f, ins[0]))
    ax.set_ylabel(input_label(f, ins[1]))
    ax.set_title("most likely orbit class (opacity: its probability)", fontsize=9)
    save(fig, out, "regime.png", made, f"Most likely orbit class in each ({ins[0]}, {ins[1]}) bin; opacity shows its probability.")


def bifurcation_from_events(f, inp, max_impacts=64):
    import tomllib
    scene = tomllib.loads(f.attrs["scene"].decode() if isinstance(f.attrs["scene"], bytes) else f.attrs["scene"])
    horizon = float(scene.get("solver", {}).get("horizon", 100.0))
    window = float(scene.get("classify", {}).get("window", 0.0)) or 0.3 * horizon
    names = strings(f["inputs/names"])
    x = f["inputs/values"][()][:, names.index(inp)]
    st, ob = f["samples/status"][()], f["samples/orbit"][()]
    eo = f["events/offsets"][()]
    tau, vb = f["events/tau"][()], f["events/v_before"][()]
    kinds = f["events/kind"][()]
    impact = h5py.check_enum_dtype(f["events/kind"].dtype)["impact"]
    failed = h5py.check_enum_dtype(f["samples/orbit"].dtype)["failed"]  # by name: files differ in their enum
    ks, os_, off, vs = [], [], [0], []
    for i in range(st.size):
        if st[i] < 0:
            continue
        ks.append(x[i])
        os_.append(ob[i] if st[i] == 0 else failed)
        if st[i] == 0:
            sl = slice(eo[i], eo[i + 1])
            m = (kinds[sl] == impact) & (tau[sl] >= horizon - window) & np.isfinite(vb[sl])
            vs.extend(np.abs(vb[sl][m])[-max_impacts:])
        off.append(len(vs))
    return np.array(ks), np.array(os_), np.array(off), np.array(vs)


def bifurcation(f, out, made):
    if "bifurcation/input" not in f:
        return
    inp = strings(f["bifurcation/input"])[0]
    src = strings(f["bifurcation/source"])[0]
    k = f[f"bifurcation/{inp}"][()]
    off = f["bifurcation/offsets"][()]
    v = f["bifurcation/v_impact"][()]
    orbit = f["bifurcation/orbit"][()]
    if src != "events" and "events/offsets" in f:
        # /bifurcation was computed before the file's /events were assembled: take the impacts of
        # the classify window from /events here (the same rule as the post-pass).
        k, orbit, off, v = bifurcation_from_events(f, inp)
        src = "events"
    try:
        enum = h5py.check_enum_dtype(f["samples/orbit"].dtype)
        names = {val: nm for nm, val in enum.items()}
    except Exception:
        names = {}
    xs = np.repeat(k, np.diff(off))
    cs = np.repeat(orbit, np.diff(off))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for c in sorted(set(cs.tolist())):
        m = cs == c
        ax.scatter(xs[m], v[m], s=4, color=class_colour(names.get(c, str(c))), label=names.get(c, str(c)))
    ax.set_xlabel(input_label(f, inp))
    ax.set_ylabel(with_unit("impact speed |v⁻|", result_unit(f, "v_impact_max", physical(f))))
    ax.legend(fontsize=7, markerscale=3)
    ax.set_title(f"bifurcation diagram ({'settled-motion impacts' if src == 'events' else 'v_impact_max per sample'})",
                 fontsize=9)
    save(fig, out, "bifurcation.png", made,
         f"Impact speeds of the settled motion against {inp} (source: {src}), coloured by orbit class.")


def convergence(f, out, made):
    if "convergence/n" not in f:
        return
    n, w, t = f["convergence/n"][()], f["convergence/ci_width"][()], f["convergence/wall_seconds"][()]
    target = float(f["convergence/target"][()]) if "convergence/target" in f else None
    outname = strings(f["convergence/output"])[0] if "convergence/output" in f else ""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 3.2))
    for ax, xv, xl in ((a1, n, "N (samples)"), (a2, t, "wall seconds")):
        ax.loglog(xv, w, "o-")
        if target:
            ax.axhline(target, color="r", ls="--", lw=1, label="target")
            ax.legend(fontsize=8)
        ax.set_xlabel(xl)
        ax.set_ylabel(with_unit(f"CI half-width of {outname}", result_unit(f, outname, None) if outname else ""))
    if len(n) >= 2:
        ref = w[0] * (n / n[0]) ** -0.5
        a1.loglog(n, ref, "k:", lw=1)
    for ax in (a1, a2):  # minor tick labels of a log axis overlap
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    fig.subplots_adjust(wspace=0.45)
    a1.set_title(f"{outname}: CI vs N (dotted: N^-1/2)", fontsize=9)
    a2.set_title("what the accuracy costs", fontsize=9)
    save(fig, out, "convergence.png", made, f"Half-width of the {outname} CI against N and against wall time, batch by batch.")


def class_table(f):
    """The motion-type table: counts (settled, unsettled), probability, Wilson interval, rare flag."""
    md = ["### Motion types (the classification window at the end of the horizon)\n"]
    names = strings(f["summary/orbit/classes"])
    cnt, p, ci = f["summary/orbit/counts"][()], f["summary/orbit/probability"][()], f["summary/orbit/probability_ci"][()]
    st = f["summary/orbit/settled_counts"][()] if "summary/orbit/settled_counts" in f else None
    md.append("| orbit class | count |" + (" settled | unsettled |" if st is not None else "") + " probability | 95 % Wilson CI | note |")
    md.append("|---|---|" + ("---|---|" if st is not None else "") + "---|---|---|")
    for k, nm in enumerate(names):
        if cnt[k] > 0:
            sc = "" if st is None else (f" {st[k]} | {cnt[k] - st[k]} |" if nm in PERIODIC else " - | - |")
            rare = f"{cnt[k]} of {int(cnt.sum())} samples: too few to rank" if cnt[k] < RARE else ""
            md.append(f"| {nm} | {cnt[k]} |{sc} {fmt(p[k])} | [{fmt(ci[k, 0])}, {fmt(ci[k, 1])}] | {rare} |")
    return md + [""]


def timeline_tables(f):
    """The motion type per timeline window and the survival curves at four times."""
    md = []
    names = strings(f["summary/orbit/classes"])
    g = f.get("summary/orbit_timeline")
    if g is not None and "probability" in g:
        e, tp = g["window_edges"][()], g["probability"][()]
        keep = [k for k in range(len(names)) if tp[:, k].max() > 0]
        md.append("Motion type over time (probability per window; intervals in /summary/orbit_timeline/probability_ci):\n")
        md.append("| window τ | " + " | ".join(names[k] for k in keep) + " |")
        md.append("|---|" + "---|" * len(keep))
        for w in range(len(e) - 1):
            md.append(f"| [{fmt(e[w])}, {fmt(e[w + 1])}] | " + " | ".join(fmt(tp[w, k]) for k in keep) + " |")
        md.append("")
    s = f.get("summary/survival")
    if s is not None and len(s):
        md.append("Survival P(not reached by τ) with the 95 % pointwise Wilson interval:\n")
        md.append("| event | τ | P | 95 % CI |")
        md.append("|---|---|---|---|")
        for ev in s:
            if "probability" not in s[ev]:
                continue
            tau, pr, pc = s[ev]["tau"][()], s[ev]["probability"][()], s[ev]["probability_ci"][()]
            for q in (0.25, 0.5, 0.75, 1.0):
                i = int(np.argmin(np.abs(tau - (tau[0] + q * (tau[-1] - tau[0])))))
                md.append(f"| {ev} | {fmt(tau[i])} | {fmt(pr[i])} | [{fmt(pc[i, 0])}, {fmt(pc[i, 1])}] |")
        md.append("")
    return md


def top_tables(f):
    """What a reader wants first: the run, P(seizure), the motion types and the exceedances."""
    md = [run_line(f)]
    if "summary/orbit/counts" in f:
        md += seizure_text(f, physical(f)) + class_table(f)
    return md + exceed_table(f)


def run_line(f):
    attrs = f.attrs
    return (f"design `{_text(attrs.get('design', b''))}`, {int(attrs['n_samples'])} samples, seed {int(attrs['seed'])},"
            f" {int(attrs['n_ranks'])} ranks, {float(attrs['wall_seconds']):.3g} s, complete = {int(attrs['complete'])}\n")


def tables(f, detail=False):
    """The tables after the figures: scalars, timeline and survival, class-conditional means, sensitivity."""
    md = ["### Scalar outputs\n"]
    if "run/scalars" in f:
        if physical(f) is not None:
            md.append("In the solver's dimensionless units (the same in SI below):\n")
        md.append("| scalar | n | mean | std | mean 95 % CI | q05 | median | q95 |")
        md.append("|---|---|---|---|---|---|---|---|")
        for s in strings(f["run/scalars"]):
            g = f.get(f"summary/{s}")
            if g is None or "mean" not in g:
                continue
            lv = list(np.round(g["quantile_levels"][()], 6)) if "quantile_levels" in g else []
            q = g["quantiles"][()] if "quantiles" in g else []

            def qq(p):
                return q[lv.index(p)] if p in lv else None
            ci = g["mean_ci"][()] if "mean_ci" in g else [np.nan, np.nan]
            std = float(g["std"][()]) if "std" in g else None
            md.append(f"| {s} | {int(g['n_valid'][()])} | {fmt(float(g['mean'][()]))} | {fmt(std)} | "
                      f"[{fmt(ci[0])}, {fmt(ci[1])}] | {fmt(qq(0.05))} | {fmt(qq(0.5))} | {fmt(qq(0.95))} |")
        md.append("")
    ph = physical(f)
    if ph is not None and "run/scalars" in f:
        md.append("In physical units" + (" (each sample converted with its own scales, /physical/scales):" if ph.per_sample
                                           else " (nominal scales: the file has no per-sample scales):") + "\n")
        md.append("| scalar | unit | n | mean | std | q05 | median | q95 |")
        md.append("|---|---|---|---|---|---|---|---|")
        rows = summary_rows(f)
        for s in strings(f["run/scalars"]):
            if s not in UNITS or f"samples/{s}" not in f:
                continue
            fac, unit = ph.factor(s)
            v = (f[f"samples/{s}"][()] * fac)[rows]
            v = v[np.isfinite(v)]
            if v.size == 0:
                md.append(f"| {s} | {unit} | 0 | - | - | - | - | - |")
                continue
            q05, q50, q95 = np.quantile(v, [0.05, 0.5, 0.95])
            sd = float(v.std(ddof=1)) if v.size > 1 else None
            md.append(f"| {s} | {unit} | {v.size} | {fmt(float(v.mean()))} | {fmt(sd)} | {fmt(q05)} | {fmt(q50)} | {fmt(q95)} |")
        md.append("")
    if "summary/orbit/counts" in f:
        md += timeline_tables(f)
    md += conditional_table(f, ph)
    md += sensitivity_table(f, detail)
    if "sensitivity" in f:
        md.append("### Sensitivity rankings (most influential first)\n")
        md.append("| output | ranked by | ranking |")
        md.append("|---|---|---|")
        for o in sorted(f["sensitivity"]):
            g = f["sensitivity"][o]
            if "ranking" not in g:
                continue
            names = strings(g["names"])
            method = strings(g["ranking_method"])[0]
            key = {"ST": "ST", "mu_star": "mu_star", "abs_prcc": "prcc"}[method]
            sc = g[key][()] if key in g else None
            parts = [f"{names[i]} ({fmt(sc[i])})" if sc is not None else names[i] for i in g["ranking"][()]]
            md.append(f"| {o} | {method} | " + ", ".join(parts) + " |")
        md.append("")
    return md


def seizure_text(f, ph):
    """For a physical file, P(runaway) as P(seizure) in words (issue 15; docs/runaway.md §4)."""
    if ph is None or "summary/orbit/classes" not in f:
        return []
    names = strings(f["summary/orbit/classes"])
    if "runaway" not in names:
        return []
    k = names.index("runaway")
    cnt, p, ci = f["summary/orbit/counts"][()], f["summary/orbit/probability"][()], f["summary/orbit/probability_ci"][()]
    n = int(cnt.sum())
    words = (f"**P(seizure) = {fmt(p[k])}** [{fmt(ci[k, 0])}, {fmt(ci[k, 1])}] (95 % Wilson): "
             f"{'none' if cnt[k] == 0 else int(cnt[k])} of {n} samples seized within the horizon — thermal runaway, "
             "the contact pressure rising without bound through solver.p_runaway (docs/runaway.md).")
    if cnt[k] > 0 and "samples/tau_runaway" in f:
        fac, _ = ph.factor("tau_runaway")
        t = (f["samples/tau_runaway"][()] * fac)[summary_rows(f)]
        t = t[np.isfinite(t)]
        if t.size:
            q05, q50, q95 = np.quantile(t, [0.05, 0.5, 0.95])
            words += f" Time to seizure: median {fmt(q50)} s (5–95 %: {fmt(q05)} to {fmt(q95)} s)."
    return [words, ""]


def exceedances(f):
    """Each limit of outputs.exceed: (scalar, limit as written, unit or None, k, n, p, ci)
    from /summary/<scalar>/exceed/<limit>/ (a limit with a unit was compared in SI by the run)."""
    rows = []
    for s in strings(f["run/scalars"]) if "run/scalars" in f else []:
        g = f.get(f"summary/{s}/exceed")
        for lim in (sorted(g) if g is not None else []):
            e = g[lim]
            unit = strings(e["unit"])[0] if "unit" in e else None
            rows.append((s, lim, unit, int(np.ravel(e["exceed"][()])[0]), int(np.ravel(e["n"][()])[0]),
                         float(e["probability"][()]), e["ci"][()]))
    return rows


def exceed_table(f):
    """P(scalar > limit) of outputs.exceed with its Wilson interval and the count behind it (issue 15)."""
    rows = [f"| P({s} > {lim}) | {'SI' if unit else 'dimensionless'} | {k} | {n} | {fmt(p)} | "
            f"[{fmt(ci[0])}, {fmt(ci[1])}] |{' too few to rank' if k < RARE else ''} |"
            for s, lim, unit, k, n, p, ci in exceedances(f)]
    if not rows:
        return []
    return ["### Exceedance of the limits (outputs.exceed)\n",
            "| exceedance | limit in | exceed | of n | probability | 95 % Wilson CI | note |", "|---|---|---|---|---|---|---|"] + rows + [""]


def exceedance_figure(f, out, made):
    rows = exceedances(f)
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(rows) + 1.2))
    y = np.arange(len(rows))[::-1]
    labels = []
    for yy, (s, lim, unit, k, n, p, ci) in zip(y, rows):
        ax.errorbar([p], [yy], xerr=[[p - ci[0]], [ci[1] - p]], fmt="o", color="tab:red", ecolor="k", capsize=4)
        text = f"{fmt(p)} [{fmt(ci[0])}, {fmt(ci[1])}]: {k} of {n} samples" + (" — too few to rank" if k < RARE else "")
        ax.text(min(ci[1] + 0.02, 0.62), yy + 0.22, text, fontsize=7, va="bottom")
        labels.append(f"P({s} > {lim})={text}")
    ax.set_yticks(y, [f"P({s} > {lim})" for s, lim, *_ in rows])
    ax.set_ylim(-0.6, len(rows) - 0.3)
    ax.set_xlim(0, 1)
    ax.set_xlabel("probability of exceeding the limit (95 % Wilson interval)")
    ax.set_ylabel("output and limit")
    ax.set_title("exceedance of the outputs.exceed limits", fontsize=10)
    save(fig, out, "exceedance.png", made,
         "P(output > limit) for each limit of outputs.exceed, with its 95 % Wilson interval (the interval for a"
         " binomial proportion that stays inside [0, 1] and keeps its coverage near 0 and 1). A limit with a unit"
         f" (\"12 K\") was compared with each sample's value in SI. Fewer than {RARE} exceeding samples: too few to rank.",
         extra="; ".join(labels))


def conditional_table(f, ph):
    """Means of the scalars given the orbit class (/summary/conditional), in SI for a physical file:
    recomputed from /samples with each sample's own scales, classes read by the file's enum names."""
    if "summary/conditional" not in f or "samples/orbit" not in f:
        return []
    classes = sorted(f["summary/conditional"])
    if not classes:
        return []
    enum = h5py.check_enum_dtype(f["samples/orbit"].dtype) or {}
    code = f["samples/orbit"][()]
    rows = summary_rows(f)
    md = ["### Mean of each scalar given the motion type\n", "| mean given class | unit | " + " | ".join(classes) + " |", "|---|---|" + "---|" * len(classes)]
    for s in strings(f["run/scalars"]):
        if s not in f[f"summary/conditional/{classes[0]}"]:
            continue
        unit, cells = "", []
        for c in classes:
            g = f[f"summary/conditional/{c}"].get(s)
            mean = float(g["mean"][()]) if g is not None and "mean" in g else np.nan
            if ph is not None and s in UNITS and c in enum:
                fac, unit = ph.factor(s)
                v = (f[f"samples/{s}"][()] * fac)[rows & (code == enum[c])]
                mean = float(v.mean()) if v.size else np.nan
            cells.append(fmt(mean))
        md.append(f"| {s} | {unit or ('1' if ph is not None else '')} | " + " | ".join(cells) + " |")
    return md + [""]


def inline(text):
    """Markdown's inline marks that index.md uses (`code`, **bold**, ![alt](file)) as HTML; the
    images embedded as base64 data: URIs, so that index.html needs no other file and no network."""
    out = html.escape(text, quote=False)
    out = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", out)
    return re.sub(r"`(.+?)`", r"<code>\1</code>", out)


def image_tag(name, folder):
    with open(os.path.join(folder, name), "rb") as fh:
        data = base64.b64encode(fh.read()).decode("ascii")
    return f'<p><img alt="{html.escape(name)}" title="{html.escape(name)}" src="data:image/png;base64,{data}"></p>'


def table_html(lines):
    cells = [[c.strip() for c in ln.strip().strip("|").split("|")] for ln in lines]
    head, body = cells[0], cells[2:]
    rows = ["<tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>"]
    rows += ["<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>" for r in body]
    return "<table>\n" + "\n".join(rows) + "\n</table>"


def markdown_html(md_text, folder, title):
    """index.md as one self-contained HTML page: the same headings, paragraphs, tables and figures."""
    parts, block = [], []
    for ln in md_text.split("\n") + [""]:
        if ln.startswith("|"):
            block.append(ln)
            continue
        if block:
            parts.append(table_html(block))
            block = []
        img = re.fullmatch(r"!\[[^\]]*\]\(([^)]+)\)", ln.strip())
        head = re.match(r"(#+) (.*)", ln)
        if img:
            parts.append(image_tag(img.group(1), folder))
        elif head:
            parts.append(f"<h{len(head.group(1))}>{inline(head.group(2))}</h{len(head.group(1))}>")
        elif ln.strip():
            parts.append(f"<p>{inline(ln)}</p>")
    style = ("body{font-family:sans-serif;max-width:75em;margin:1em auto;padding:0 1em}table{border-collapse:collapse;"
             "margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}img{max-width:100%}")
    return (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{style}</style></head><body>\n" + "\n".join(parts) + "\n</body></html>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file")
    ap.add_argument("--out", required=True)
    ap.add_argument("--detail", action="store_true",
                    help="also one bar chart per output (Sobol, rank correlations or Morris) and the solver's cost")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    made = []
    with h5py.File(a.file, "r") as f:
        ph = physical(f)
        # The answers first (motion types, exceedances, what matters), then the distributions.
        classes(f, a.out, made)
        exceedance_figure(f, a.out, made)
        sensitivity_heatmap(f, a.out, made, a.detail)
        bands(f, a.out, made, ph)
        histograms(f, a.out, made, ph)
        motion_over_time(f, a.out, made, ph)
        survival(f, a.out, made, ph)
        if a.detail:
            sensitivity(f, a.out, made)
        for step in (regime, bifurcation, convergence):
            step(f, a.out, made)
        title = f"Report: {os.path.basename(a.file)}"
        md = [f"# {title}\n"] + top_tables(f) + ["## Figures\n"]
        for name, cap in made:
            md.append(f"![{name}]({name})\n\n{cap}\n")
        md += ["## Tables\n"] + tables(f, a.detail)
    text = "\n".join(md)
    with open(os.path.join(a.out, "index.md"), "w") as fh:
        fh.write(text)
    with open(os.path.join(a.out, "index.html"), "w") as fh:
        fh.write(markdown_html(text, a.out, title))
    print(f"report: {len(made)} figures, index.md and index.html in {a.out}: " + ", ".join(n for n, _ in made))
    return 0


if __name__ == "__main__":
    sys.exit(main())
