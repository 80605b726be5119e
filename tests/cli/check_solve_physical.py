"""`tribomc solve --json` of a scene in physical units (issue 7; DESIGN.md `check --json` names
`physical` and `scales`): the same `physical`, `scales`, `units` objects as `check --json`, and
`scalars_physical` = each scalar times its scale (Pa, K, m, s, rad/s, J/m). A dimensionless scene
has them null and no `scalars_physical`.

usage: check_solve_physical.py SOLVE.json CHECK.json SOLVE_DIMENSIONLESS.json
"""
import json
import math
import sys

solve = json.load(open(sys.argv[1]))
check = json.load(open(sys.argv[2]))
dimless = json.load(open(sys.argv[3]))

for key in ("params", "effects", "status", "events", "orbit", "series", "scalars", "work", "physical", "scales", "units",
            "scalars_physical"):
    assert key in solve, f"solve --json lacks {key}"
assert solve["status"] == "ok", solve["status"]
assert solve["physical"] == check["physical"], "physical differs from check --json"
assert solve["scales"] == check["scales"], "scales differ from check --json"
assert solve["units"] == check["units"], "units differ from check --json"
assert solve["params"] == check["params"], "params differ from check --json"

# The bronze bush's scales by hand (ensembles/bronze-bush.toml): P* = E1*U0/((1-2nu1)(1+nu1)R1),
# T* = U0/(alpha1(1+nu1)R1), t* = sqrt(B2*Dphi/(f0*2pi*R1^2*P*)) with f0 = F0 - kappa*Omega*R1.
P = 210e9 * 0.2e-6 / (0.4 * 1.3 * 0.02)
T = 0.2e-6 / (12e-6 * 1.3 * 0.02)
t = math.sqrt(6.285e-3 * 2e-3 / ((0.08 - 2.5e-3 * 0.8) * 2 * math.pi * 0.02 ** 2 * P))
sc = solve["scales"]
for name, hand in (("P_star", P), ("T_star", T), ("t_star", t), ("U0", 0.2e-6)):
    assert abs(sc[name] - hand) <= 1e-12 * hand, (name, sc[name], hand)
sp = solve["scalars_physical"]
s = solve["scalars"]
for name, scale, unit in (("p_max", P, "Pa"), ("p_mean", P, "Pa"), ("theta_max", T, "K"), ("wear_final", 0.2e-6, "m"),
                          ("v_impact_max", 2e-3 / t, "rad/s"), ("impact_energy", 6.285e-3 * (2e-3 / t) ** 2, "J/m"),
                          ("impacts", 1.0, "1")):
    assert sp[name]["unit"] == unit, (name, sp[name])
    assert abs(sp[name]["value"] - s[name] * scale) <= 1e-12 * abs(s[name] * scale), (name, sp[name], s[name] * scale)
assert sp["period"]["unit"] == "s"
# Sensible engineering magnitudes: ~4 MPa, ~1 K, wear well below a micrometre.
assert 3e6 < sp["p_max"]["value"] < 6e6 and 0.1 < sp["theta_max"]["value"] < 10 and 0 < sp["wear_final"]["value"] < 1e-9, sp

assert dimless["physical"] is None and dimless["scales"] is None and dimless["units"] is None, "dimensionless: nulls"
assert "scalars_physical" not in dimless
print("ok: p_max = %.6g Pa, theta_max = %.4g K, wear_final = %.4g m" % (sp["p_max"]["value"], sp["theta_max"]["value"],
                                                                       sp["wear_final"]["value"]))
