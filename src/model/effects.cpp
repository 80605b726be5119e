#include "tribomc/model/effects.hpp"

#include "tribomc/model/params.hpp"

namespace tribomc::model {

std::string Effects::describe() const {
    std::string s;
    auto add = [&](bool on, const char* name) {
        if (!on) return;
        if (!s.empty()) s += ' ';
        s += name;
    };
    add(impacts, "impacts");
    add(stick, "stick");
    add(heat, "heat");
    add(wear, "wear");
    add(events, "events");
    add(series, "series");
    return s;
}

Effects implied_effects(const Params& p) {
    Effects e;
    e.heat = p.gamma1 != 0.0;
    e.wear = p.kw != 0.0;
    return e;
}

}  // namespace tribomc::model
