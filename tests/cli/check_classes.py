#!/usr/bin/python3
"""The motion type computed independently from the event list `tribomc solve --json` prints.

This script applies MODEL.md's rule ("Orbit classes — revised"; docs/classes.md) in its own code to
the events of one trajectory: impacts at +1 / -1 (`+`, `-`), stick_begin (`s`), rest_begin (`r`)
give the symbol sequence S of a window; the smallest period q (1..32) with |S| >= 2q + 1 gives the
type from the impacts per stop in one cycle (stick or not, a rest makes it periodic_other); no period
means sparse (|S| < 5) or irregular; the end states at the window's end (contact open, at rest) take
precedence. Settledness: times (and impact velocities) repeat with period q to classify.rtol; the
period is the mean of the last two cycles; the drift the least-squares slope of the last (up to 8)
cycle durations over their mean. The classification window and the classify.timeline windows are
read from `tribomc check --json`. Turning points are not in the event list: a window without any
symbol must be P0_slip or steady_slip (the solver tells them apart by its maxima of phi).

It must agree with the solver's `orbit` (class, settled, pattern, period, cycle_drift, timeline) on
the paper scenes, the default heat-and-wear scene and a few cases that reach stick, rest and loss
of contact.

usage: check_classes.py TRIBOMC SOURCE_DIR
"""
import json
import math
import os
import subprocess
import sys

NO_SYMBOLS = ("P0_slip", "steady_slip")


def run_json(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def symbols(events):
    out = []
    for e in events:
        if e["kind"] == "impact":
            out.append((e["tau"], "+" if e["stop"] == 1 else "-", e["v_before"]))
        elif e["kind"] == "stick_begin":
            out.append((e["tau"], "s", None))  # its value (phi) is not in the event list
        elif e["kind"] == "rest_begin":
            out.append((e["tau"], "r", 1.0))
    return out


def period_of(s):
    n = len(s)
    for q in range(1, 33):
        if 2 * q + 1 > n:
            break
        if all(s[i][1] == s[i + q][1] for i in range(n - q)):
            return q
    return 0


def canonical(cycle):
    for c in "+-":
        if c in cycle:
            k = cycle.index(c)
            return cycle[k:] + cycle[:k]
    return cycle


def cycle_class(cycle):
    if "r" in cycle:
        return "periodic_other"
    np_, nm, stick = cycle.count("+"), cycle.count("-"), "s" in cycle
    if np_ + nm == 0:
        return "P0_stick" if stick else "periodic_other"
    if np_ + nm == 1:
        return "P1_stick" if stick else "P1_slip"
    if np_ == 1 and nm == 1:
        return "P2_stick" if stick else "P2_slip"
    return "periodic_other"


def settled(s, q, rtol):
    n = len(s)
    T = s[n - 1][0] - s[n - 1 - q][0]
    if not T > 0:
        return False
    for i in range(n - q):
        if abs((s[i + q][0] - s[i][0]) - T) > rtol * T:
            return False
        a, b = s[i][2], s[i + q][2]
        if a is not None and b is not None and abs(b - a) > rtol * max(abs(a), 1e-3):
            return False
    return True


def drift(s, q):
    n = len(s)
    m = min((n - 1) // q, 8)
    if m < 3:
        return math.nan
    c = [s[n - 1 - j * q][0] - s[n - 1 - (j + 1) * q][0] for j in range(m)][::-1]
    xm, cm = (m - 1) / 2, sum(c) / m
    slope = sum((j - xm) * (c[j] - cm) for j in range(m)) / sum((j - xm) ** 2 for j in range(m))
    return slope / cm


def state_at(events, t):
    open_, rest = False, False
    for e in events:
        if e["tau"] > t:
            break
        k = e["kind"]
        open_ = True if k == "contact_lost" else False if k == "contact_regained" else open_
        rest = True if k == "rest_begin" else False if k == "rest_end" else rest
    return open_, rest


def window_class(sym, events, t0, t1, rtol):
    """(class, settled, pattern, period, drift) of the window [t0, t1] by MODEL.md's rule."""
    s = [m for m in sym if t0 <= m[0] <= t1]
    if not s:
        cls, st, pat, per, dr = "NO_SYMBOLS", False, "", math.nan, math.nan
    else:
        q = period_of(s)
        if q == 0:
            cls, st, pat, per, dr = ("sparse" if len(s) < 5 else "irregular"), False, "".join(m[1] for m in s[-8:]), math.nan, math.nan
        else:
            cycle = "".join(m[1] for m in s[-q:])
            cls, pat = cycle_class(cycle), canonical(cycle)
            st, per, dr = settled(s, q, rtol), (s[-1][0] - s[-1 - 2 * q][0]) / 2, drift(s, q)
    open_, rest = state_at(events, t1)
    if open_ or rest:
        cls, st, per, dr = ("contact_lost" if open_ else "rest_at_stop"), False, math.nan, math.nan
    return cls, st, pat, per, dr


def same(a, b, rel):
    if a is None or (isinstance(a, float) and math.isnan(a)):
        return b is None
    return b is not None and abs(a - b) <= rel * abs(b)


def check(tribomc, scene, sets, label):
    args = [x for s in sets for x in ("--set", s)]
    c = run_json([tribomc, "check", scene, "--json"] + args)
    d = run_json([tribomc, "solve", scene, "--json"] + args)
    H, rtol, K = float(c["solver"]["horizon"]), float(c["classify"]["rtol"]), int(c["classify"]["timeline"])
    W = float(c["classify"]["window"]) or 0.3 * H
    o, ev = d["orbit"], d["events"]
    sym = symbols(ev)
    bad = []
    if d["status"] != "ok":
        bad.append(f"status {d['status']}: {d['reason']}")
    cls, st, pat, per, dr = window_class(sym, ev, H - min(W, H), H, rtol)
    if cls == "NO_SYMBOLS":
        if o["class"] not in NO_SYMBOLS:
            bad.append(f"class {o['class']}, but the window has no symbol: P0_slip or steady_slip")
    else:
        if o["class"] != cls:
            bad.append(f"class {o['class']} vs {cls} from the events")
        if o["pattern"] != pat:
            bad.append(f"pattern {o['pattern']!r} vs {pat!r}")
        if o["settled"] != st:
            bad.append(f"settled {o['settled']} vs {st}")
        if not same(per, o.get("period"), 1e-12):
            bad.append(f"period {o.get('period')} vs {per}")
        if not same(dr, o.get("cycle_drift"), 1e-9):
            bad.append(f"cycle_drift {o.get('cycle_drift')} vs {dr}")
    tl = []
    for k in range(K):
        t0, t1 = H * k / K, (H * (k + 1) / K if k + 1 < K else H)
        tl.append(window_class(sym, ev, t0, t1, rtol)[0])
    if len(o["timeline"]) != K:
        bad.append(f"timeline of {len(o['timeline'])} windows, not {K}")
    for k, (a, b) in enumerate(zip(o["timeline"], tl)):
        if a != b and not (b == "NO_SYMBOLS" and a in NO_SYMBOLS):
            bad.append(f"timeline window {k}: {a} vs {b}")
    print(f"{'ok  ' if not bad else 'FAIL'} {label}: {o['class']}, settled {o['settled']}, pattern {o['pattern']!r}, "
          f"period {o.get('period')}, drift {o.get('cycle_drift')}, {len(sym)} symbols; timeline {' '.join(o['timeline'])}")
    for b in bad:
        print("     ", b)
    return not bad, o["class"]


def main():
    tribomc, src = sys.argv[1], sys.argv[2]
    e = lambda n: os.path.join(src, "ensembles", n)  # noqa: E731
    no_grid = "outputs.grid={start=0.0,stop=1.0,points=2}"
    cases = [
        (e("paper-fig2a.toml"), [], "Figure 2a, tau = 100"),
        (e("paper-fig2a.toml"), ["solver.horizon=1000", no_grid], "Figure 2a, tau = 1000"),
        (e("paper-fig3.toml"), [], "Figure 3, heat, no wear"),
        (e("paper-fig3.toml"), ["model.kw=0.01"], "Figure 3, heat and wear"),
        (e("default.toml"), [], "default scene (heat and wear), nominal"),
        (e("default.toml"), ["model.kw=0.02"], "default scene, kw = 0.02"),
        (e("default.toml"), ["model.k=0.96", "model.kw=0.006"], "default scene, k = 0.96, kw = 0.006"),
        (e("paper-fig2a.toml"), ["model.omega1=1.5", "model.k=0.99", "solver.horizon=300", no_grid], "stick: omega1 = 1.5"),
        (e("paper-fig2a.toml"), ["model.omega1=1.0", "model.k=0.9", "solver.horizon=60", no_grid], "rest: omega1 = 1, k = 0.9"),
        (e("paper-fig2a.toml"), ["model.omega0_sq=0.0", "model.k=1.0", "solver.horizon=300", no_grid], "stick: omega0_sq = 0"),
        (e("paper-fig2a.toml"), ["model.omega0_sq=1.5", "model.omega1=0.3", "model.k=0.9", "solver.horizon=60", no_grid],
         "stick-slip without impacts"),
        (e("paper-fig2a.toml"), ["model.eps=0.0", "model.omega0_sq=4.0", "model.x0=0.0"], "no stop reached"),
        (e("bifurcation-k.toml"), ["model.k=0.93"], "bifurcation scene, k = 0.93"),
        (e("bifurcation-k.toml"), ["model.k=0.9"], "bifurcation scene, k = 0.9"),
    ]
    results = [check(tribomc, s, sets, label) for s, sets, label in cases]
    fails = sum(1 for ok, _ in results if not ok)
    classes = sorted(set(c for _, c in results))
    print(f"{len(cases)} trajectories, classes seen: {', '.join(classes)}; {fails} disagree")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
