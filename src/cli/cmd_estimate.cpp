// `tribomc estimate --x X [--set ...] [--json]`: the paper's closed-form k and T (eqs. 27–30),
// as printed and as corrected (MODEL.md "Periodic orbits"). x < −1 selects the two-impact formulas.
#include <cmath>
#include <initializer_list>
#include <cstdio>
#include <string>
#include <vector>

#include "tribomc/cli/command.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/estimate.hpp"

namespace {

using namespace tribomc;

struct EstimateArgs {
    double x = -1.0;
    std::vector<std::string> sets;
    bool json = false;
};

void run_estimate(const EstimateArgs& a) {
    // Parameters: the paper's defaults with --set applied and validated like any scene.
    for (const auto& kv : a.sets)
        if (kv.rfind("model.", 0) != 0)
            throw ConfigError("--set", kv, "model.NAME=VALUE only: the estimates depend on the model parameters alone");
    const io::Scene sc = io::parse_scene("[model]\n", "<estimate>", a.sets);
    const auto& p = sc.problem.params;
    if (p.kind != model::ModelKind::Bush)
        throw ConfigError("model.kind", p.kind == model::ModelKind::Ishigami ? "\"ishigami\"" : "\"gfunction\"",
                          "\"bush\": eqs. 27-30 estimate the bush model's orbits");
    // A huge |x| overflows the estimates (sqrt(2(1 - x)) = inf, then inf - inf): bad input, not NaN output.
    auto finite = [&](std::initializer_list<std::pair<const char*, double>> vs) {
        for (const auto& [name, v] : vs)
            if (!std::isfinite(v))
                throw ConfigError("--x", format_number(a.x),
                                  "-1 <= x < 1 (one impact) or x < -1 (two impacts), with |x| small enough that every "
                                  "estimate is a finite number",
                                  std::string(name) + " = " + format_number(v));
    };
    if (a.x >= -1.0) {
        const auto e = model::estimate_one_impact(a.x, p);
        finite({{"tau20", e.tau20}, {"k", e.k}, {"T (eq. 28)", e.T_printed}, {"T (first order)", e.T_first_order}});
        if (a.json) {
            io::JsonWriter w;
            w.begin_object().field("orbit", "one impact per period (type i)").field("x", e.x).field("tau20", e.tau20);
            w.field("k_eq27", e.k).field("T_eq28_printed", e.T_printed).field("T_first_order", e.T_first_order);
            w.field("T_exact_eps0", e.T_exact_eps0).field("eps", p.eps).field("omega0_sq", p.omega0_sq).end_object();
            std::printf("%s\n", w.str().c_str());
        } else {
            std::printf("one impact per period (type i), turning point x = %.10g, eps = %g, omega0_sq = %g\n", e.x, p.eps,
                        p.omega0_sq);
            std::printf("  tau20 = sqrt(2(1 - x))                       = %.6f\n", e.tau20);
            std::printf("  k  (eq. 27)  1 - (2 tau20/3) eps              = %.6f\n", e.k);
            std::printf("  T  (eq. 28 as printed) 2 tau20 - tau20^3 w0^2/12 = %.6f\n", e.T_printed);
            std::printf("  T  (first-order expansion, corrected) 2 tau20 + w0^2 tau20 (5x+1)/6 = %.6f\n",
                        e.T_first_order);
            std::printf("  T  (exact, eps = 0, k = 1)                    = %.6f\n", e.T_exact_eps0);
            std::printf("  the solver confirms the first-order expansion (README, 'Paper misprints')\n");
        }
    } else {
        const auto e = model::estimate_two_impacts(a.x, p);
        finite({{"tau20", e.tau20}, {"tau10", e.tau10_printed}, {"k (eq. 29)", e.k_printed}, {"k", e.k_consistent},
                {"v(0) (eq. 30)", e.v0_printed}, {"v(0)", e.v0_consistent}});
        if (a.json) {
            io::JsonWriter w;
            w.begin_object().field("orbit", "two impacts per period (type iii)").field("x", e.x).field("tau20", e.tau20);
            w.field("tau10_printed", e.tau10_printed).field("tau10_consistent", e.tau10_consistent);
            w.field("k_eq29_printed", e.k_printed).field("k_eq29_consistent", e.k_consistent);
            w.field("v0_eq30_printed", e.v0_printed).field("v0_eq30_consistent", e.v0_consistent);
            w.field("eps", p.eps).field("omega0_sq", p.omega0_sq).end_object();
            std::printf("%s\n", w.str().c_str());
        } else {
            std::printf("two impacts per period (type iii), virtual turning point x = %.10g, eps = %g, omega0_sq = %g\n",
                        e.x, p.eps, p.omega0_sq);
            std::printf("  tau20 = sqrt(2(1 - x)) = %.6f\n", e.tau20);
            std::printf("                  %-22s %-22s\n", "as printed", "consistent");
            std::printf("  tau10           %-22.6f %-22.6f   (sqrt(-(1+x)) | sqrt(-2(1+x)))\n", e.tau10_printed,
                        e.tau10_consistent);
            std::printf("  k   (eq. 29)    %-22.6f %-22.6f\n", e.k_printed, e.k_consistent);
            std::printf("  v(0) (eq. 30)   %-22.6f %-22.6f   with phi(0) = -1\n", e.v0_printed, e.v0_consistent);
        }
    }
    std::fflush(stdout);
    cli::set_exit_code(cli::kOk);
}

const cli::Registrar reg(25, [](CLI::App& app) {
    static EstimateArgs args;
    CLI::App* cmd = app.add_subcommand("estimate", "The paper's closed-form restitution and period estimates (eqs. 27-30)");
    cmd->add_option("--x", args.x, "turning point x: -1 <= x < 1 one impact per period; x < -1 two impacts")->required();
    cmd->add_option("--set", args.sets, "override a model parameter: model.eps=0.02 (repeatable)");
    cmd->add_flag("--json", args.json, "print one JSON object");
    cmd->callback([] { run_estimate(args); });
});

}  // namespace
