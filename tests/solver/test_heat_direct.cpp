// The direct heat method (heat_direct.hpp): its kernels, its convergence order against the modal
// reference with a prescribed flux, and its convergence inside solve().
#include <gsl/gsl_integration.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tribomc/model/errors.hpp"
#include "tribomc/solver/coupling.hpp"
#include "tribomc/solver/heat.hpp"
#include "tribomc/solver/heat_direct.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;
using namespace tribomc::solver;
using namespace tribomc::solver::heat;

namespace {

double rel_err(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]) / std::max(std::fabs(b[i]), 1e-3));
    return e;
}

// A flux with a jump at τ = 0 (switched on), a jump between grid nodes and smooth pieces.
PrescribedFlux test_flux() {
    PrescribedFlux f;
    f.breaks = {0.0, 1.2345};
    f.Q = [](double t) { return t < 1.2345 ? 1.0 + 0.5 * std::sin(3.0 * t) : 2.0 + std::cos(t); };
    return f;
}

Problem fig3_problem(double horizon) {
    Problem p;
    p.params.gamma1 = 0.2;
    p.effects.heat = true;
    p.effects.series = true;
    p.solver.horizon = horizon;
    p.solver.path = MechanicsPath::RK;
    p.outputs.grid_start = 0.0;
    p.outputs.grid_stop = horizon;
    p.outputs.grid_points = static_cast<int>(horizon * 10) + 1;
    p.outputs.series = {"p", "theta"};
    return p;
}

}  // namespace

TEST_CASE("direct kernels: the short-time series and the modal sums agree at the switch time", "[heat_direct]") {
    for (double Bi : {0.1, 10.0, 100.0}) {
        const HeatParams hp{Bi, 0.1, 0.2};
        const StepResponseFunctions f(hp);
        const double ts = f.switch_time();
        const StepResponses a = f.series(ts), b = f.modal(ts);
        INFO("Bi = " << Bi << ", switch at tau = " << ts << ", roots " << f.roots());
        CHECK(std::fabs(a.Gt - b.Gt) <= 1e-12 * b.Gt);
        CHECK(std::fabs(a.Gp - b.Gp) <= 1e-10 * b.Gp);
        // H is anchored there: check one step further, where the modal H carries its own sums.
        const StepResponses c = f.series(1.5 * ts), d = f.modal(1.5 * ts);
        // The anchored modal H subtracts sums of size ~Σc/λ ≈ 0.5/(Bi²ω̃): absolute accuracy is what
        // the product weights (H differences over Δ) need.
        const double scale = 1.0 + 0.5 / (Bi * Bi * hp.omega_t);
        CHECK(std::fabs(c.Ht - d.Ht) <= 1e-13 * scale);
        CHECK(std::fabs(c.Hp - d.Hp) <= 1e-13 * scale);
    }
}

TEST_CASE("direct kernels: G equals eq. 24 summed with many roots and H is its integral", "[heat_direct]") {
    const HeatParams hp{10.0, 0.1, 0.2};
    const StepResponseFunctions f(hp);
    const auto roots = robin_roots(10.0, 3000);
    for (double t : {0.01, 0.1, 1.0, 10.0}) {
        const StepResponses r = f(t);
        CHECK(r.Gt == Approx(G_theta(hp, roots, t)).epsilon(1e-12));
        CHECK(r.Gp == Approx(G_p(hp, roots, t)).epsilon(1e-11));
    }
    // ∫_{0.5}^{2} G by Gauss–Kronrod (G is smooth there) against H(2) − H(0.5).
    gsl_integration_workspace* ws = gsl_integration_workspace_alloc(200);
    struct Ctx {
        const StepResponseFunctions* f;
        bool theta;
    };
    for (bool theta : {true, false}) {
        Ctx ctx{&f, theta};
        gsl_function F{[](double x, void* p) {
                           auto* c = static_cast<Ctx*>(p);
                           const StepResponses r = (*c->f)(x);
                           return c->theta ? r.Gt : r.Gp;
                       },
                       &ctx};
        double val = 0.0, err = 0.0;
        REQUIRE(gsl_integration_qag(&F, 0.5, 2.0, 1e-14, 1e-13, 200, GSL_INTEG_GAUSS61, ws, &val, &err) == 0);
        const double dH = theta ? f(2.0).Ht - f(0.5).Ht : f(2.0).Hp - f(0.5).Hp;
        CHECK(dH == Approx(val).epsilon(1e-11));
    }
    gsl_integration_workspace_free(ws);
    // Steady state: G_θ → 1/Bi, G_p → 0.5/Bi (eq. 24's closed sums).
    CHECK(f(200.0).Gt == Approx(0.1).epsilon(1e-14));
    CHECK(f(200.0).Gp == Approx(0.05).epsilon(1e-14));
}

TEST_CASE("direct method with a prescribed flux converges at second order to the modal reference", "[heat_direct]") {
    const HeatParams hp{10.0, 0.1, 0.2};
    const PrescribedFlux f = test_flux();
    std::vector<double> times;
    for (int i = 1; i <= 40; ++i) times.push_back(0.1 * i);
    ModalOptions mo;
    mo.modes = 400;
    mo.tail = Tail::Memory;
    const HeatSeries ref = kernel_solve(modal_kernel(hp, mo), f, times, 1e-3, 12);
    std::vector<double> ep, et;
    for (double dt : {0.05, 0.025, 0.0125}) {
        DirectOptions o;
        o.step = dt;
        const HeatSeries r = direct_solve(hp, f, times, o);
        REQUIRE(r.p.size() == times.size());
        ep.push_back(rel_err(r.p, ref.p));
        et.push_back(rel_err(r.theta, ref.theta));
    }
    INFO("p errors " << ep[0] << " " << ep[1] << " " << ep[2] << ", theta errors " << et[0] << " " << et[1] << " "
                     << et[2]);
    for (int i = 0; i < 2; ++i) {
        CHECK(ep[i] / ep[i + 1] == Approx(4.0).epsilon(0.12));  // order 2: halving the step quarters the error
        CHECK(et[i] / et[i + 1] == Approx(4.0).epsilon(0.12));
    }
    CHECK(ep[2] < 5e-5);
    CHECK(et[2] < 5e-5);
}

TEST_CASE("direct method inside solve() converges to the PDE reference as direct_step shrinks", "[heat_direct]") {
    Problem ref = fig3_problem(6.0);
    ref.solver.heat = HeatMethod::PDE;
    const SampleResult R = solve(ref);
    REQUIRE(R.ok());
    std::vector<double> ep, et, ev;
    for (double dt : {0.02, 0.01, 0.005}) {
        Problem d = fig3_problem(6.0);
        d.solver.heat = HeatMethod::Direct;
        d.solver.direct_step = dt;
        const SampleResult r = solve(d);
        REQUIRE(r.ok());
        REQUIRE(r.events.size() == R.events.size());
        ep.push_back(rel_err(r.series.p, R.series.p));
        et.push_back(rel_err(r.series.theta, R.series.theta));
        double e = 0.0;
        for (std::size_t i = 0; i < r.events.size(); ++i) e = std::max(e, std::fabs(r.events[i].tau - R.events[i].tau));
        ev.push_back(e);
        CHECK(r.work.modes > 0);
    }
    INFO("p errors " << ep[0] << " " << ep[1] << " " << ep[2] << ", theta errors " << et[0] << " " << et[1] << " "
                     << et[2] << ", event-time errors " << ev[0] << " " << ev[1] << " " << ev[2]);
    // Over two halvings at least order 1.5 (measured: ~2.5-3.5; the grid points just after an
    // impact carry the event-time error, which does not fall monotonically).
    CHECK(ep[2] < ep[0] / 8.0);
    CHECK(et[2] < et[0] / 8.0);
    CHECK(ep[2] < 3e-6);
    CHECK(et[2] < 3e-5);
    CHECK(ev[2] < 2e-6);
}

TEST_CASE("direct_step out of range is a ConfigError naming solver.direct_step", "[heat_direct]") {
    model::Params p;
    p.gamma1 = 0.2;
    model::Effects e;
    e.heat = true;
    SolverOptions o;
    o.heat = HeatMethod::Direct;
    for (double bad : {0.0, -0.01, 2.0}) {
        o.direct_step = bad;
        try {
            (void)make_coupling(p, e, o);
            FAIL("no ConfigError for direct_step = " << bad);
        } catch (const ConfigError& err) {
            CHECK(std::string(err.what()).find("solver.direct_step") != std::string::npos);
        }
    }
    o.direct_step = 0.01;
    CHECK(make_coupling(p, e, o)->size() == 0);  // no ODE states: the history lives outside the RK
}
