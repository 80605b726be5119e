// The ensemble accuracy–cost study (ensemble_precision.hpp; docs/work-precision.md
// "The ensemble study").
#include "tribomc/ensemble/ensemble_precision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/solver/solve.hpp"
#include "tribomc/uq/paired_bias.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> modal(int modes, const char* tail, const char* colloc_rtol) {
    return {"solver.heat=modal", "solver.heat_step=collocation", "solver.modes=" + std::to_string(modes),
            std::string("solver.tail=") + tail, std::string("solver.colloc_rtol=") + colloc_rtol};
}

}  // namespace

std::string PrecisionSetting::label() const {
    std::string s;
    for (const auto& x : sets) s += (s.empty() ? "" : " ") + x;
    return s;
}

std::vector<PrecisionSetting> precision_ladder(const std::string& which) {
    if (which != "default" && which != "direct" && which != "rtol")
        throw ConfigError("--ladder", which, "default, direct, rtol");
    if (which == "rtol") {  // a scene without heat: only the DOP853 step's tolerance is a knob
        std::vector<PrecisionSetting> L;
        for (const char* r : {"1e-12", "1e-4", "1e-6", "1e-8", "1e-10"}) {
            char ab[32];
            std::snprintf(ab, sizeof ab, "%.0e", std::atof(r) * 1e-2);
            L.push_back({{std::string("solver.rtol=") + r, std::string("solver.atol=") + ab}});
        }
        return L;
    }
    if (which == "direct") {
        std::vector<PrecisionSetting> L = {{modal(200, "memory", "1e-10")}};
        for (const char* h : {"0.025", "0.0125", "0.00625"})
            L.push_back({{"solver.heat=direct", std::string("solver.direct_step=") + h, "solver.rtol=1e-10",
                          "solver.atol=1e-12"}});
        return L;
    }
    // Tight: 200 modes with the memory tail at colloc_rtol 1e-10 (the per-sample study's
    // reference family; docs/work-precision.md). Each sweep varies one knob around the solver's
    // defaults (60 modes, memory tail, colloc_rtol 1e-6), from below the rule to above it.
    std::vector<PrecisionSetting> L = {{modal(200, "memory", "1e-10")}};
    for (int m : {5, 10, 20, 40}) L.push_back({modal(m, "quasistatic", "1e-6")});
    for (int m : {10, 30, 60}) L.push_back({modal(m, "memory", "1e-6")});
    for (const char* r : {"1e-3", "1e-4", "1e-5", "1e-7", "1e-8"}) L.push_back({modal(60, "memory", r)});
    for (int n : {12, 24, 48})
        L.push_back({{"solver.heat=pde", "solver.heat_step=collocation", "solver.pde_points=" + std::to_string(n),
                      "solver.colloc_rtol=1e-6"}});
    for (const char* r : {"1e-4", "1e-6", "1e-8"}) {
        const double a = std::atof(r) * 1e-2;  // atol 1e-2 of rtol, as the per-sample study
        char ab[32];
        std::snprintf(ab, sizeof ab, "%.0e", a);
        L.push_back({{"solver.heat=modal", "solver.heat_step=rk", "solver.modes=60", "solver.tail=memory",
                      std::string("solver.rtol=") + r, std::string("solver.atol=") + ab}});
    }
    return L;
}

std::vector<std::int64_t> pilot_rows(const Sampler& sampler, std::int64_t n) {
    const uq::Design& d = sampler.design();
    std::int64_t block = 1;  // rows that belong together: a Saltelli base index, a Morris trajectory
    if (d.kind() == uq::DesignKind::Saltelli) block = d.dim() + 2;
    if (d.kind() == uq::DesignKind::Morris) block = d.dim() + 1;
    const std::int64_t rows = (n + block - 1) / block * block;
    if (n < 2)
        throw ConfigError("--pilot", std::to_string(n), "2 <= pilot <= " + std::to_string(sampler.rows()),
                          "the bias intervals need two rows at least");
    if (rows > sampler.rows())
        throw ConfigError("--pilot", std::to_string(n), "2 <= pilot <= " + std::to_string(sampler.rows()),
                          "larger than the scene's design (" + std::to_string(sampler.rows()) + " rows)");
    std::vector<std::int64_t> out(static_cast<std::size_t>(rows));
    for (std::int64_t i = 0; i < rows; ++i) out[static_cast<std::size_t>(i)] = i;
    return out;
}

PilotSolves solve_pilot(MPI_Comm comm, const io::Scene& scene, const std::vector<std::int64_t>& rows) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const Sampler sampler(run_scene(scene));
    const std::vector<std::string> names = sampler.names();
    PilotSolves p;
    p.scalars = io::output_names(scene.problem.params.kind);
    const std::size_t n = rows.size(), S = p.scalars.size();
    // One buffer per rank, zero where another rank solves: the sum over ranks is exact, so the
    // gathered values are the same on any number of ranks.
    std::vector<double> buf(n * (S + 2) + 1, 0.0), x(static_cast<std::size_t>(sampler.d()));
    for (std::size_t k = static_cast<std::size_t>(rank); k < n; k += static_cast<std::size_t>(size)) {
        const auto t0 = std::chrono::steady_clock::now();
        sampler.row(rows[k], x.data());
        solver::Problem pr = scene.problem;
        const std::string unmapped = io::sample_params(scene, names, x.data(), pr.params);
        solver::SampleResult r;
        r.status = solver::Status::Failed;
        if (unmapped.empty()) {
            try {
                r = solver::solve(pr);
            } catch (const std::exception& e) {  // as `run`: the sample fails, the study goes on
                r.status = solver::Status::Failed;
                r.reason = std::string("exception: ") + e.what();
            }
        }
        const bool ok = unmapped.empty() && r.ok();
        for (std::size_t c = 0; c < S; ++c) buf[k * S + c] = ok ? solver::get_scalar(r.scalars, p.scalars[c]) : kNaN;
        buf[n * S + k] = static_cast<double>(ok ? r.orbit.cls : solver::OrbitClass::failed);
        buf[n * (S + 1) + k] = static_cast<double>(r.work.steps + r.work.events);
        buf[n * (S + 2)] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    MPI_Allreduce(MPI_IN_PLACE, buf.data(), static_cast<int>(buf.size()), MPI_DOUBLE, MPI_SUM, comm);
    p.values.assign(buf.begin(), buf.begin() + static_cast<long>(n * S));
    for (std::size_t k = 0; k < n; ++k) {
        p.cls.push_back(static_cast<int>(buf[n * S + k]));
        p.work.push_back(buf[n * (S + 1) + k]);
    }
    p.rank_seconds = buf[n * (S + 2)];
    return p;
}

double PrecisionRow::ratio() const {
    const double m = std::max(std::fabs(lo), std::fabs(hi));
    if (std::isnan(halfwidth)) return kNaN;
    if (std::isnan(m)) return std::numeric_limits<double>::infinity();
    if (halfwidth <= 0) return m == 0 ? 0.0 : std::numeric_limits<double>::infinity();
    return m / halfwidth;
}

}  // namespace tribomc::ensemble
