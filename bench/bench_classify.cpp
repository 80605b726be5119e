// What the motion-type classifier costs against the sample it classifies (issue 14: classification
// and the timeline must add at most 5 % to the default scene's per-sample cost). Solves samples of
// ensembles/default.toml (heat and wear) at the corners and centre of its k, eps, kw ranges, keeps
// their traces, and times solve() (which classifies once) against classify() alone on the same
// traces: the classification window plus the classify.timeline = 10 windows (docs/classes.md §8).
// Run: build/bench/bench_classify
#include <benchmark/benchmark.h>

#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/solver/classify.hpp"
#include "tribomc/solver/solve.hpp"

using namespace tribomc;

namespace {

// The default scene's nominal problem with (k, eps, kw) at the centre and the corners of the
// box its distributions mostly cover.
std::vector<solver::Problem> default_samples() {
    const io::Scene s = io::load_scene(TRIBOMC_SOURCE_DIR "/ensembles/default.toml");
    std::vector<solver::Problem> out;
    for (double k : {0.96, 0.987, 0.999})
        for (double eps : {0.008, 0.012})
            for (double kw : {0.006, 0.01, 0.018}) {
                solver::Problem p = s.problem;
                p.params.k = k;
                p.params.eps = eps;
                p.params.kw = kw;
                out.push_back(p);
            }
    return out;
}

const std::vector<solver::Problem>& samples() {
    static const std::vector<solver::Problem> s = default_samples();
    return s;
}

void BM_DefaultScene_Solve(benchmark::State& st) {
    const auto& ps = samples();
    for (auto _ : st)
        for (const auto& p : ps) {
            auto r = solver::solve(p);
            benchmark::DoNotOptimize(r.orbit.cls);
        }
    st.counters["us/sample"] =
        benchmark::Counter(static_cast<double>(ps.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void classify_only(benchmark::State& st, int timeline) {
    const auto& ps = samples();
    std::vector<solver::Trace> traces;
    long marks = 0;
    for (const auto& p : ps) {
        traces.push_back(solver::solve(p).trace);
        marks += static_cast<long>(traces.back().marks.size());
    }
    solver::ClassifyOptions opt = ps.front().classify;
    opt.timeline = timeline;
    const double H = ps.front().solver.horizon;
    for (auto _ : st)
        for (const auto& t : traces) {
            auto o = solver::classify(t, H, opt);
            benchmark::DoNotOptimize(o.cls);
        }
    st.counters["us/sample"] = benchmark::Counter(static_cast<double>(traces.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    st.counters["marks/sample"] = static_cast<double>(marks) / static_cast<double>(traces.size());
}

void BM_DefaultScene_Classify(benchmark::State& st) { classify_only(st, static_cast<int>(st.range(0))); }

}  // namespace

BENCHMARK(BM_DefaultScene_Solve)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefaultScene_Classify)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
