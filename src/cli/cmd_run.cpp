// `tribomc run SCENE [--set KEY=VALUE]... [--out FILE.h5] [--resume | --force] [--quiet]`
// (DESIGN.md "Command line"): the MPI ensemble. MPI is initialised here only, so every other
// subcommand works without mpirun; `tribomc run` started without mpirun is a 1-rank MPI program.
#include <mpi.h>

#include <cstdint>
#include <cstdio>
#include <memory>

#include "tribomc/cli/command.hpp"
#include "tribomc/ensemble/run.hpp"
#include "tribomc/model/errors.hpp"

namespace {

int run_command(const tribomc::ensemble::RunOptions& o) {
    int provided = MPI_THREAD_SINGLE, rank = 0, size = 1;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int code = tribomc::cli::kOk;
    try {
        if (size > 1 && provided < MPI_THREAD_MULTIPLE)
            throw std::runtime_error("this MPI library does not provide MPI_THREAD_MULTIPLE, which the "
                                     "scheduler's server thread on rank 0 needs");
        const auto rep = tribomc::ensemble::run_ensemble(MPI_COMM_WORLD, o);
        code = rep.exit_code;
    } catch (const tribomc::ConfigError& e) {
        // Thrown identically on every rank (set-up is collective): one message, exit 2.
        if (rank == 0) std::fprintf(stderr, "error: %s\n", e.what());
        code = tribomc::cli::kBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error (rank %d): %s\n", rank, e.what());
        // Other ranks may be inside a collective call: end them all rather than hang.
        if (size > 1) MPI_Abort(MPI_COMM_WORLD, tribomc::cli::kOther);
        code = tribomc::cli::kOther;
    }
    MPI_Finalize();
    return code;
}

tribomc::cli::Registrar reg(30, [](CLI::App& app) {
    auto o = std::make_shared<tribomc::ensemble::RunOptions>();
    CLI::App* sub = app.add_subcommand(
        "run", "Run the ensemble of a scene (mpirun -n R tribomc run SCENE) into an HDF5 result file");
    sub->add_option("SCENE", o->scene_path, "Scene file (TOML)")->required();
    sub->add_option("--set", o->sets, "Override a scene key: KEY=VALUE with a dotted key (repeatable)");
    sub->add_option("--out", o->out, "Result file (default: the scene's name with .h5, here)");
    CLI::Option* resume = sub->add_flag(
        "--resume", o->resume, "Continue FILE.h5 if it exists (only rows not yet run), else start it");
    CLI::Option* force = sub->add_flag("--force", o->force, "Replace an existing FILE.h5");
    resume->excludes(force);
    sub->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    sub->add_option("--max-chunk", o->chunks.max_chunk,
                    "Largest chunk of samples handed to a rank at once (rows are written per chunk)")
        ->check(CLI::Range(1, 1 << 30));
    sub->add_option("--min-chunk", o->chunks.min_chunk, "Smallest chunk (raise it for very cheap samples on many ranks)")
        ->check(CLI::Range(1, 1 << 30));
    sub->add_option("--events-cap", o->events_cap,
                    "With outputs.events: events stored per sample (the first ones; the rest are counted in "
                    "/events/dropped). Default 1000; a resumed run must use the file's cap")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
    sub->callback([o] { tribomc::cli::set_exit_code(run_command(*o)); });
});

}  // namespace
