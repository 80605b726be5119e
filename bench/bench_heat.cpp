// Cost per sample of the Figure 3 scene (τ ∈ [0, 40], gamma1 0.2, Bi 10, omega_t 0.1) with the
// modal and PDE heat methods, with and without wear, and what switching heat or wear off saves
// (issue 3 items 7 and 8). Run: build/bench/bench_heat (or build/bench_heat, per generator).
#include <benchmark/benchmark.h>

#include <cmath>

#include "tribomc/solver/solve.hpp"

using namespace tribomc;

namespace {

solver::Problem fig3(bool heat, double kw, solver::HeatMethod m) {
    solver::Problem pr;
    pr.params.gamma1 = heat ? 0.2 : 0.0;
    pr.params.Bi = 10.0;
    pr.params.omega_t = 0.1;
    pr.params.kw = kw;
    pr.effects.heat = heat;
    pr.effects.wear = kw > 0.0;
    pr.effects.events = true;
    pr.solver.horizon = 40.0;
    pr.solver.heat = m;
    return pr;
}

void run(benchmark::State& st, const solver::Problem& pr) {
    long steps = 0, rejected = 0, events = 0;
    for (auto _ : st) {
        auto r = solver::solve(pr);
        benchmark::DoNotOptimize(r.scalars.p_max);
        if (!r.ok()) st.SkipWithError(r.reason.c_str());
        steps += r.work.steps;
        rejected += r.work.rejected_steps;
        events += r.work.events;
    }
    st.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
    st.counters["rejected"] = benchmark::Counter(static_cast<double>(rejected), benchmark::Counter::kAvgIterations);
    st.counters["events"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kAvgIterations);
}

void BM_Fig3_Modal(benchmark::State& st) { run(st, fig3(true, 0.0, solver::HeatMethod::Modal)); }
void BM_Fig3_PDE(benchmark::State& st) { run(st, fig3(true, 0.0, solver::HeatMethod::PDE)); }
void BM_Fig3_Modal_Wear(benchmark::State& st) { run(st, fig3(true, 0.01, solver::HeatMethod::Modal)); }
void BM_Fig3_PDE_Wear(benchmark::State& st) { run(st, fig3(true, 0.01, solver::HeatMethod::PDE)); }
// Heat off: wear only (RK path, one extra state), and neither (closed form, p = 1).
void BM_Fig3_WearOnly(benchmark::State& st) { run(st, fig3(false, 0.01, solver::HeatMethod::Modal)); }
void BM_Fig3_Mechanics(benchmark::State& st) { run(st, fig3(false, 0.0, solver::HeatMethod::Modal)); }
// Heat switched on with gamma1 = 0: the thermal solver's overhead at zero heating.
void BM_Fig3_HeatOnGamma0(benchmark::State& st) {
    auto pr = fig3(true, 0.0, solver::HeatMethod::Modal);
    pr.params.gamma1 = 0.0;
    run(st, pr);
}
// The per-sample set-up of the heat coupling (Bessel roots, memory tail, kernel tables): the
// Figure 3 scene over a horizon of 1e-3 only.
void BM_Fig3_Setup(benchmark::State& st) {
    auto pr = fig3(true, 0.0, solver::HeatMethod::Modal);
    pr.solver.horizon = 1e-3;
    run(st, pr);
}
// Modes: the default 60 and fewer (each with the memory tail).
void BM_Fig3_Modal_Modes(benchmark::State& st) {
    auto pr = fig3(true, 0.0, solver::HeatMethod::Modal);
    pr.solver.modes = static_cast<int>(st.range(0));
    run(st, pr);
}

// The two heat-coupling steps at their defaults and other tolerances, without and with p and θ on the
// 401-point grid of the scipy comparison (docs/work-precision.md).
void BM_Fig3_Step(benchmark::State& st) {
    auto pr = fig3(true, 0.0, solver::HeatMethod::Modal);
    pr.solver.heat_step = st.range(0) ? solver::HeatStep::Collocation : solver::HeatStep::RK;
    // range(1): −log10 of the tolerance (DOP853's rtol, atol = rtol/100), 0: the defaults
    if (st.range(1)) {
        const double tol = std::pow(10.0, -static_cast<double>(st.range(1)));
        pr.solver.rtol = tol;
        pr.solver.atol = tol / 100.0;
        pr.solver.colloc_rtol = tol;
    }
    if (st.range(2)) {  // p and θ(1, ·) on the 401-point grid of the scipy comparison
        pr.outputs.grid_start = 0.0;
        pr.outputs.grid_stop = 40.0;
        pr.outputs.grid_points = 401;
        pr.outputs.series = {"p", "theta"};
    }
    run(st, pr);
}

}  // namespace

BENCHMARK(BM_Fig3_Step)->ArgNames({"colloc", "tol_exp", "grid"})->Args({0, 0, 0})->Args({0, 9, 0})->Args({0, 9, 1})->Args({1, 0, 0})->Args({1, 0, 1})->Args({1, 5, 0})->Args({1, 5, 1})->Args({1, 7, 0})->Args({1, 8, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_Modal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_PDE)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_Modal_Wear)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_PDE_Wear)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_WearOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_Mechanics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_HeatOnGamma0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_Setup)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig3_Modal_Modes)->Arg(20)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond);
