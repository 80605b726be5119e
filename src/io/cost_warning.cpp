// The cost warning of `check` (cost_warning.hpp).
#include "tribomc/io/cost_warning.hpp"

#include <fmt/format.h>

#include <vector>

#include "tribomc/io/physical_io.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/cost_estimate.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/uq/distributions.hpp"

namespace tribomc::io {

std::string cost_warning(const Scene& s, double limit) {
    if (s.problem.params.kind != model::ModelKind::Bush) return "";
    const double H = s.problem.solver.horizon;
    model::Params worst = s.problem.params;
    model::EventRateEstimate est = model::estimate_event_rate(worst);
    std::string where = "at the nominal parameters";
    // The corners of the uncertain inputs' central 99.8 % (2^d of them; d <= 10, else nominal only).
    const std::vector<std::string> names = s.input_names();
    if (!names.empty() && names.size() <= 10) {
        std::vector<double> lo, hi, x(names.size());
        for (const auto& d : s.uncertain) {
            const uq::Distribution dist(d);
            lo.push_back(dist.quantile(0.001));
            hi.push_back(dist.quantile(0.999));
        }
        for (std::size_t c = 0; c < (std::size_t{1} << names.size()); ++c) {
            for (std::size_t i = 0; i < names.size(); ++i) x[i] = (c >> i) & 1u ? hi[i] : lo[i];
            model::Params q;
            if (!sample_params(s, names, x.data(), q).empty()) continue;  // outside the map: fails per sample
            const model::EventRateEstimate e = model::estimate_event_rate(q);
            if (e.per_tau > est.per_tau) est = e, worst = q, where = "at a corner of the uncertain inputs' 0.1 % - 99.9 % range";
        }
    }
    const double events = est.per_tau * H;
    if (!(events > limit)) return "";
    const std::string cycle =
        est.mechanism == "rebound at the stop"
            ? fmt::format("the bush rebounds from a stop at omega1 = {:.3g} and friction returns it within (1 + k)*omega1/h_U "
                          "= {:.3g} tau",
                          worst.omega1, est.cycle)
            : fmt::format("a spring stick-slip cycle of 2*pi/omega0 = {:.3g} tau", est.cycle);
    std::string w = fmt::format("warning: cost: up to about {:.2g} events per sample over solver.horizon = {} ({}: {}, 3 events "
                                "per cycle); solver.max_events = {} ends a sample there as failed",
                                events, format_number(H), where, cycle, s.problem.solver.max_events);
    if (s.physical) {
        const double t_star = model::scales(*s.physical).t_star;
        w += fmt::format(". In SI the cycle is {:.3g} s; a small omega1 = Omega*t_star/Delta_phi often means a unit slip in "
                         "Omega, Delta_phi or an input of t_star (B2, R1, F0, kappa, E1, nu1, U0)",
                         est.cycle * t_star);
    }
    return w;
}

}  // namespace tribomc::io
