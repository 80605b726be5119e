// Stop-on-target batches (issue 5 item 6): the plan, the extensibility of the designs it allows,
// the widths and the stopping decision.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/uq/design.hpp"
#include "tribomc/uq/rng.hpp"

using namespace tribomc;
using namespace tribomc::ensemble;
using Catch::Matchers::WithinAbs;

namespace {
io::Scene scene(const std::string& design, const std::string& target) {
    return io::parse_scene(R"(
[uncertain.k]
distribution = "uniform"
lower = 0.9
upper = 1.0
[uncertain.eps]
distribution = "uniform"
lower = 0.005
upper = 0.015
[design]
)" + design + "\n" + (target.empty() ? "" : "[design.target]\n" + target + "\n"),
                           "<test>");
}
}  // namespace

TEST_CASE("Target batches double the base samples up to the budget, and saltelli batches are whole base indices") {
    const TargetPlan mc = plan_target(scene("kind = \"mc\"\nsamples = 100", "output = \"p_max\"\nci_halfwidth = 0.01\nbudget = 1000"));
    CHECK(mc.enabled);
    CHECK(mc.batches == std::vector<std::int64_t>{100, 200, 400, 800});
    CHECK(mc.total_rows() == 800);
    const TargetPlan sa = plan_target(scene("kind = \"saltelli\"\nsamples = 64", "st_width = 0.1\nbudget = 256"));
    CHECK(sa.rows_per_base == 4);
    CHECK(sa.batches == std::vector<std::int64_t>{64, 128, 256});
    CHECK(sa.rows(1) == 512);
    const io::Scene r = run_scene(scene("kind = \"sobol\"\nsamples = 64", "ci_halfwidth = 0.01\nbudget = 1000"));
    CHECK(r.design.samples == 512);
    const TargetPlan none = plan_target(scene("kind = \"lhs\"\nsamples = 50", ""));
    CHECK_FALSE(none.enabled);
    CHECK(none.batches == std::vector<std::int64_t>{50});
}

TEST_CASE("A target on a design that cannot grow is a ConfigError naming design.target") {
    for (const char* d : {"kind = \"lhs\"\nsamples = 64", "kind = \"sobol\"\nsamples = 64\nreplicates = 4",
                          "kind = \"grid\"\npoints = [8]"}) {
        try {
            plan_target(scene(d, "ci_halfwidth = 0.01\nbudget = 1024"));
            FAIL("no error for " << d);
        } catch (const ConfigError& e) {
            CHECK(e.key() == "design.target");
        }
    }
}

TEST_CASE("The first batch's rows are exactly the rows of the smaller design (mc, sobol, saltelli)") {
    for (const char* kind : {"mc", "sobol", "saltelli"}) {
        const io::Scene small = scene(std::string("kind = \"") + kind + "\"\nsamples = 32\nseed = 5", "");
        io::Scene big = small;
        big.design.samples = 256;
        const uq::Design a(small.design, small.uncertain), b(big.design, big.uncertain);
        std::vector<double> xa(static_cast<std::size_t>(a.size()) * 2), xb(static_cast<std::size_t>(a.size()) * 2);
        a.rows(0, a.size(), xa.data());
        b.rows(0, a.size(), xb.data());
        INFO(kind);
        CHECK(xa == xb);
    }
}

TEST_CASE("Widths: the mean's t half-width, the Wilson half-width, inf while undefined") {
    uq::Moments m;
    CHECK(std::isinf(mean_ci_halfwidth(m, 0.95)));
    for (int i = 0; i < 100; ++i) m.add(i % 2 ? 1.0 : -1.0);
    // s = sqrt(100/99), t_{99, 0.975} = 1.984217
    CHECK_THAT(mean_ci_halfwidth(m, 0.95), WithinAbs(1.984217 * std::sqrt(100.0 / 99.0) / 10.0, 1e-5));
    CHECK(std::isinf(class_ci_halfwidth(0, 0, 0.95)));
    const uq::Interval w = uq::wilson_interval(30, 100, 0.95);
    CHECK(class_ci_halfwidth(30, 100, 0.95) == 0.5 * (w.hi - w.lo));
    std::vector<double> constant(4 * 16, 1.0);
    CHECK(std::isinf(st_ci_width(constant, 2, uq::SobolOptions{})));
}

TEST_CASE("The monitor stops when the width reaches the goal, or at the budget, and stores finite history") {
    const io::Scene s = scene("kind = \"mc\"\nsamples = 100", "output = \"p_max\"\nci_halfwidth = 0.05\nbudget = 1600");
    TargetMonitor t(s.target, plan_target(s));
    CHECK(t.goal() == 0.05);
    // A standard-normal output: half-width ≈ 1.96/√N reaches 0.05 beyond N = 1537, so at 1600.
    uq::Moments m;
    const uq::Philox rng(7, uq::Stream::MC);
    std::int64_t n = 0;
    bool stop = false;
    for (std::int64_t target : {100, 200, 400, 800, 1600}) {
        for (; n < target; ++n) {
            const double u1 = rng.uniform(static_cast<std::uint64_t>(n), 0), u2 = rng.uniform(static_cast<std::uint64_t>(n), 1);
            m.add(std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2));
        }
        stop = t.record(n, mean_ci_halfwidth(m, 0.95), 0.1 * static_cast<double>(n));
        if (stop) break;
    }
    CHECK(stop);
    CHECK(t.batches_done() == 5);
    CHECK(t.met() == (mean_ci_halfwidth(m, 0.95) <= 0.05));
    TargetMonitor never(s.target, plan_target(s));
    for (int b = 0; b < 4; ++b) CHECK_FALSE(never.record(100 << b, std::numeric_limits<double>::infinity(), b));
    CHECK(never.record(1600, 1.0, 5.0));
    CHECK_FALSE(never.met());
    for (const auto& e : never.entries()) CHECK(e.finite());
    bool stop_budget = false;
    for (const auto& e : never.entries())
        if (e.path == "convergence/stop") stop_budget = e.s.at(0) == "budget";
    CHECK(stop_budget);
}

TEST_CASE("The monitor stops as soon as the goal is met, batches before the budget", "[target]") {
    // Budget 6400: batches 100, 200, …, 6400. A standard-normal output's half-width 1.96/√N
    // (t-quantile ≈ 1.96 here) is 0.069 at N = 800 and 0.049 at N = 1600 — the goal 0.05 is met
    // at the fifth batch of seven, and the monitor must stop there, not run on to the budget.
    const io::Scene s = scene("kind = \"mc\"\nsamples = 100", "output = \"p_max\"\nci_halfwidth = 0.05\nbudget = 6400");
    const TargetPlan plan = plan_target(s);
    REQUIRE(plan.batches == std::vector<std::int64_t>{100, 200, 400, 800, 1600, 3200, 6400});
    TargetMonitor t(s.target, plan);
    uq::Moments m;
    const uq::Philox rng(7, uq::Stream::MC);
    std::int64_t n = 0;
    std::vector<bool> stops;
    for (std::int64_t target : plan.batches) {
        for (; n < target; ++n) {
            const double u1 = rng.uniform(static_cast<std::uint64_t>(n), 0), u2 = rng.uniform(static_cast<std::uint64_t>(n), 1);
            m.add(std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2));
        }
        const double w = mean_ci_halfwidth(m, 0.95);
        // t_{0.975, ν} by its Cornish–Fisher expansion in 1/ν (Abramowitz & Stegun 26.7.5), to
        // ~3e-6 at ν = 99: an independent check of the width the monitor is given.
        const double z = 1.959963984540054, nu = static_cast<double>(n - 1);
        const double t975 = z + (z * z * z + z) / (4 * nu) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * nu * nu);
        CHECK(w == Approx(t975 * std::sqrt(m.variance()) / std::sqrt(static_cast<double>(n))).epsilon(1e-5));
        stops.push_back(t.record(n, w, 0.1 * static_cast<double>(n)));
        if (stops.back()) break;
    }
    CHECK(stops == std::vector<bool>{false, false, false, false, true});
    CHECK(n == 1600);
    CHECK(t.batches_done() == 5);
    CHECK(t.met());
    bool stop_met = false;
    for (const auto& e : t.entries())
        if (e.path == "convergence/stop") stop_met = e.s.at(0) == "met";
    CHECK(stop_met);
}
