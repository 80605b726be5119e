// Effects: simulate only what the scene calls for (DESIGN.md "Effects").
#pragma once

#include <string>

namespace tribomc::model {

struct Params;

/// The physics a run includes. Heat is on when gamma1 ≠ 0 (or gamma1 is uncertain), wear when
/// kw ≠ 0 (or kw is uncertain), unless a scene switches them explicitly. With heat off no Bessel
/// roots are computed and no modal state exists; with wear off there is no wear state.
struct Effects {
    bool impacts = true;   // clearance stops at φ = ±1 (off: the bush is unbounded; for studies of P0 motion)
    bool stick = true;     // Filippov stick at v = ω1 (off: v = ω1 is crossed as a kink)
    bool heat = false;     // frictional heating and thermal expansion (eqs. 19–24)
    bool wear = false;     // Archard wear (eq. 12)
    bool events = true;    // record the event log
    bool series = false;   // record time series on the output grid

    std::string describe() const;  // "impacts stick heat" etc.
};

/// Effects implied by the model values alone (heat iff gamma1 ≠ 0, wear iff kw ≠ 0).
Effects implied_effects(const Params& p);

}  // namespace tribomc::model
