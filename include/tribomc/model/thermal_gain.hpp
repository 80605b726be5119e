// The steady-state gain of the thermal loop (docs/runaway.md §1–§3): frictional heat expands the
// shaft, which raises the contact pressure, which raises the heat. At steady state the surface
// temperature is uniform, θ = (γ1/ω̃)·Q/Bi with Q = Ψ(v)·|ω1 − v|·p, so p = h_U − u^w + θ closes as
// p = (h_U − u^w)/(1 − g) with
//   g = γ1·Ψ(v)·|ω1 − v| / (ω̃·Bi).
// g < 1: the pressure settles at (h_U − u^w)/(1 − g); g > 1: it grows without bound (the model's
// seizure, the end state `runaway`). Both gains are distances to seizure a sensitivity ranking can use.
#pragma once

#include "tribomc/model/params.hpp"

namespace tribomc::model {

/// g for a sliding factor s = Ψ(v)·|ω1 − v| (its average over a motion, docs/runaway.md §3).
double thermal_gain(const Params& p, double sliding_factor);
/// g with the bush at rest against the stop (v = 0, the shaft sliding at full speed under it):
/// γ1·Ψ(0)·ω1/(ω̃·Bi), in closed form. 0.5 for the paper's Figure 3 scene; 0 with heat off.
double thermal_gain_rest(const Params& p);

}  // namespace tribomc::model
