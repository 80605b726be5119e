// How many events a sample of the bush model will meet, estimated from its parameters before it
// runs (issue 15; docs/scenes.md "Cost estimate"), so that a scene whose samples would take a
// minute each (a unit slip that makes omega1 tiny) is flagged at `check`.
//
// The fastest cycle the motion can settle into at a stop: the bush, carried by the shaft (stick,
// v = omega1), hits the stop, rebounds with -k*omega1, and the friction force Psi*p ~ h_U brings
// it back to omega1 within (1 + k)*omega1/h_U; three events per cycle (impact, stick begin, stick
// end). The spring gives a second bound: a self-excited stick-slip cycle of period 2*pi/omega0 at
// most. Both are upper estimates of the event rate; the real rate may be far lower (a sample that
// never reaches the stop within its horizon, a chatter sequence summed in closed form).
#pragma once

#include <string>

#include "tribomc/model/params.hpp"

namespace tribomc::model {

struct EventRateEstimate {
    double per_tau = 0.0;    // events per unit tau
    double cycle = 0.0;      // the cycle it comes from, in tau
    std::string mechanism;   // "rebound at the stop" or "spring stick-slip"
};
/// The estimate for the bush model's parameters (MODEL.md names).
EventRateEstimate estimate_event_rate(const Params& p);

}  // namespace tribomc::model
