// Cost per sample of the Figure 2a scene over τ ∈ [0, 100] on the closed-form and RK paths,
// and events per second (issue 2 item 8). Run: build/bench/bench_mechanics
#include <benchmark/benchmark.h>

#include <cmath>

#include "tribomc/solver/solve.hpp"

using namespace tribomc;

namespace {

solver::Problem fig2a(solver::MechanicsPath path, double rtol, double horizon) {
    solver::Problem pr;
    pr.solver.horizon = horizon;
    pr.solver.path = path;
    pr.solver.rtol = rtol;
    pr.solver.atol = rtol * 1e-2;
    pr.effects.events = true;
    return pr;
}

void run(benchmark::State& st, const solver::Problem& pr) {
    long events = 0, steps = 0;
    for (auto _ : st) {
        auto r = solver::solve(pr);
        benchmark::DoNotOptimize(r.scalars.p_mean);
        events += r.work.events;
        steps += r.work.steps;
    }
    st.counters["events/s"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
    st.counters["events"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kAvgIterations);
    st.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}

void BM_Fig2a_ClosedForm(benchmark::State& st) { run(st, fig2a(solver::MechanicsPath::ClosedForm, 1e-10, 100.0)); }
void BM_Fig2a_RK(benchmark::State& st) {
    run(st, fig2a(solver::MechanicsPath::RK, std::pow(10.0, -static_cast<double>(st.range(0))), 100.0));
}
void BM_Fig2a_ClosedForm_Long(benchmark::State& st) { run(st, fig2a(solver::MechanicsPath::ClosedForm, 1e-10, 1e4)); }

}  // namespace

BENCHMARK(BM_Fig2a_ClosedForm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Fig2a_RK)->Arg(8)->Arg(10)->Arg(12)->Arg(13)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Fig2a_ClosedForm_Long)->Unit(benchmark::kMillisecond);
