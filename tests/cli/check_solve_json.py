"""Checks `tribomc solve --json` against DESIGN.md's contract (one object, named fields)."""
import json
import sys

d = json.load(open(sys.argv[1]))
for key in ("params", "effects", "status", "events", "orbit", "series", "scalars", "work"):
    assert key in d, f"missing {key}"
assert d["status"] == "ok", d["status"]
for name in ("eps", "omega1", "omega0_sq", "eta0", "k", "gamma1", "kw", "Bi", "omega_t", "x0", "v0"):
    assert name in d["params"], f"params lacks {name}"
assert d["series"]["tau"] == [1, 2, 3], d["series"]["tau"]
for s in ("phi", "v", "p", "theta", "wear"):
    assert len(d["series"][s]) == 3, s
ev = d["events"][0]
assert ev["kind"] == "impact" and ev["stop"] == 1 and abs(ev["tau"] - 1.980232481780158) < 1e-12, ev
o = d["orbit"]
# Figure 2a to tau = 100: two-impact motion that has not settled, with its drift (docs/classes.md)
assert o["class"] == "P2_slip" and o["settled"] is False and o["pattern"] == "+-", o
assert o["cycle_drift"] < 0 and o["period"] > 0, o
assert o["timeline"] == ["P2_slip"] * 10, o["timeline"]
for s in ("p_max", "p_mean", "p_final", "theta_max", "theta_final", "wear_final", "impacts", "v_impact_max",
          "impact_energy", "stick_fraction", "rest_fraction", "period", "cost", "cycle_drift", "tau_contact_lost",
          "tau_rest", "tau_first_stick"):
    assert s in d["scalars"], s
for s in ("tau_contact_lost", "tau_rest", "tau_first_stick"):  # never reached: null
    assert d["scalars"][s] is None, (s, d["scalars"][s])
for w in ("steps", "rejected_steps", "events", "rhs_evals", "modes", "wall_seconds"):
    assert w in d["work"], w
assert d["work"]["modes"] == 0  # heat off: no modes
print("ok")
