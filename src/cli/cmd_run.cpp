// `tribomc run SCENE [--set KEY=VALUE]... [--out FILE.h5] [--resume | --force] [--quiet]`, or
// `tribomc run FILE.h5 --resume` (the scene stored in the file)
// (DESIGN.md "Command line"): the MPI ensemble. MPI is initialised here only, so every other
// subcommand works without mpirun; `tribomc run` started without mpirun is a 1-rank MPI program.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tribomc/cli/command.hpp"
#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/ensemble/run.hpp"
#include "tribomc/io/h5.hpp"
#include "tribomc/model/errors.hpp"

namespace {

// How a failed run is reported (issue 6): an error every rank meets (a bad scene, an output
// file that cannot be created, a full disk) is printed once, by rank 0, and every rank exits with
// the same code; an error only some ranks meet is still printed, by the rank that met it.
//
// Each failing rank sends its message and exit code to rank 0 on a communicator of its own (so
// nothing can match the run's messages; point-to-point, as the other ranks may be anywhere,
// e.g. inside a collective call). Rank 0, once it has failed too, collects the reports for up to
// kCollect seconds and acknowledges each (the sender stays silent), then prints its message once
// (plus any other rank's of a different cause). When every rank has reported bad input
// (ConfigError: found collectively before anything was written), all ranks leave through
// MPI_Finalize with exit code 2. Otherwise rank 0 ends the job with MPI_Abort(code), which mpirun
// returns as its exit code: ranks that did not fail may be stuck in a collective call, and after a
// failed HDF5 close (a full disk) HDF5's own shutdown inside MPI_Finalize would crash on the
// half-closed file. A rank whose report is not acknowledged within kAckWait seconds (rank 0 is
// still running) prints its own message, marked with its rank, and calls MPI_Abort.
constexpr double kCollect = 2.0;
constexpr double kAckWait = 4.0;
constexpr int kTagReport = 1, kTagAck = 2;
enum Ack : int { kAckFinalize = 1, kAckAbort = 2 };

struct Failure {
    int code = tribomc::cli::kOther;
    std::string message;  // what() of the exception, one line
    std::string cause;    // what two ranks' messages are compared by (the H5Error cause, else the message)
};

double now() { return MPI_Wtime(); }
void nap() { std::this_thread::sleep_for(std::chrono::milliseconds(5)); }

void print(int rank, const std::string& msg, bool mark_rank) {
    if (mark_rank) std::fprintf(stderr, "error (rank %d): %s\n", rank, msg.c_str());
    else std::fprintf(stderr, "error: %s\n", msg.c_str());
    std::fflush(stderr);
}

// Rank != 0: report to rank 0; returns the exit code to leave with (after MPI_Finalize) or aborts.
int report_to_rank0(MPI_Comm ec, int rank, const Failure& f) {
    std::string buf = std::to_string(f.code) + "\n" + f.cause + "\n" + f.message;
    MPI_Request send, recv;
    MPI_Isend(buf.data(), static_cast<int>(buf.size()), MPI_CHAR, 0, kTagReport, ec, &send);
    int ack[2] = {0, 0};
    MPI_Irecv(ack, 2, MPI_INT, 0, kTagAck, ec, &recv);
    int done = 0;
    for (const double t0 = now(); !done && now() - t0 < kAckWait; nap()) MPI_Test(&recv, &done, MPI_STATUS_IGNORE);
    if (!done) {  // rank 0 has not failed: this failure is ours alone
        print(rank, f.message, true);
        MPI_Abort(MPI_COMM_WORLD, f.code);
    }
    MPI_Wait(&send, MPI_STATUS_IGNORE);
    if (ack[0] == kAckFinalize) return ack[1];
    // kAckAbort: rank 0 has printed and is ending the job; wait for it (and end it ourselves if not).
    for (const double t0 = now(); now() - t0 < 10.0;) nap();
    MPI_Abort(MPI_COMM_WORLD, ack[1]);
    return ack[1];
}

// Rank 0: collect the other ranks' reports, print once, and finalize or abort.
int collect_on_rank0(MPI_Comm ec, int size, const Failure& f) {
    std::vector<int> reported;
    std::vector<Failure> others;
    for (const double t0 = now(); static_cast<int>(reported.size()) < size - 1 && now() - t0 < kCollect;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, ec, &flag, &st);
        if (!flag) {
            nap();
            continue;
        }
        int n = 0;
        MPI_Get_count(&st, MPI_CHAR, &n);
        std::string buf(static_cast<std::size_t>(n), '\0');
        MPI_Recv(buf.data(), n, MPI_CHAR, st.MPI_SOURCE, kTagReport, ec, MPI_STATUS_IGNORE);
        Failure o;
        const std::size_t a = buf.find('\n'), b = buf.find('\n', a + 1);
        o.code = std::atoi(buf.substr(0, a).c_str());
        o.cause = buf.substr(a + 1, b - a - 1);
        o.message = buf.substr(b + 1);
        reported.push_back(st.MPI_SOURCE);
        others.push_back(o);
    }
    bool all = static_cast<int>(reported.size()) == size - 1 && f.code == tribomc::cli::kBadInput;
    for (const auto& o : others) all = all && o.code == tribomc::cli::kBadInput;
    print(0, f.message, false);
    for (std::size_t i = 0; i < others.size(); ++i) {
        bool seen = others[i].cause == f.cause;
        for (std::size_t j = 0; j < i && !seen; ++j) seen = others[j].cause == others[i].cause;
        if (!seen) print(reported[i], others[i].message, true);
    }
    const int ack[2] = {all ? kAckFinalize : kAckAbort, f.code};
    for (int r : reported) MPI_Send(ack, 2, MPI_INT, r, kTagAck, ec);
    if (!all) MPI_Abort(MPI_COMM_WORLD, f.code);
    return f.code;
}

/// `run`'s options; the sizes stay text until MPI is up, so that a bad one is reported once.
struct RunArgs {
    tribomc::ensemble::RunOptions o;
    std::string max_output, max_memory;  // --max-output, --max-memory (empty: not given)
};

int run_command(const RunArgs& args) {
    tribomc::ensemble::RunOptions o = args.o;
    int provided = MPI_THREAD_SINGLE, rank = 0, size = 1;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    MPI_Comm ec = MPI_COMM_NULL;  // failure reports only
    MPI_Comm_dup(MPI_COMM_WORLD, &ec);
    int code = tribomc::cli::kOk;
    bool failed = false;
    Failure f;
    try {
        if (size > 1 && provided < MPI_THREAD_MULTIPLE)
            throw std::runtime_error("this MPI library does not provide MPI_THREAD_MULTIPLE, which the "
                                     "scheduler's server thread on rank 0 needs");
        if (o.chunks.min_chunk > o.chunks.max_chunk)  // the same on every rank: one message
            throw tribomc::ConfigError("--min-chunk", std::to_string(o.chunks.min_chunk),
                                       "--min-chunk <= --max-chunk = " + std::to_string(o.chunks.max_chunk),
                                       "larger than --max-chunk");
        if (!args.max_output.empty()) o.max_output = tribomc::ensemble::parse_size(args.max_output, "--max-output");
        if (!args.max_memory.empty()) o.max_memory = tribomc::ensemble::parse_size(args.max_memory, "--max-memory");
        const auto rep = tribomc::ensemble::run_ensemble(MPI_COMM_WORLD, o);
        code = rep.exit_code;
    } catch (const tribomc::ConfigError& e) {
        failed = true;
        f = {tribomc::cli::kBadInput, e.what(), e.what()};
    } catch (const tribomc::io::H5Error& e) {
        failed = true;
        f = {tribomc::cli::kOther, e.what(), e.cause().empty() ? e.what() : e.cause()};
    } catch (const std::exception& e) {
        failed = true;
        f = {tribomc::cli::kOther, e.what(), e.what()};
    }
    if (failed) {
        if (size == 1) {
            print(0, f.message, false);
            // Not MPI_Finalize after a failed HDF5 call: HDF5's shutdown inside it may crash on a
            // file whose close failed. A single process has nobody to wait for.
            if (f.code != tribomc::cli::kBadInput) std::_Exit(f.code);
            code = f.code;
        } else {
            code = rank == 0 ? collect_on_rank0(ec, size, f) : report_to_rank0(ec, rank, f);
        }
    }
    MPI_Comm_free(&ec);
    MPI_Finalize();
    return code;
}

tribomc::cli::Registrar reg(30, [](CLI::App& app) {
    auto args = std::make_shared<RunArgs>();
    tribomc::ensemble::RunOptions* o = &args->o;
    CLI::App* sub = app.add_subcommand(
        "run", "Run the ensemble of a scene (mpirun -n R tribomc run SCENE) into an HDF5 result file");
    sub->add_option("SCENE", o->scene_path,
                    "Scene file (TOML), or a result file FILE.h5: its stored scene (run FILE.h5 --resume continues it)")
        ->required();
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
    CLI::Option* cap = sub->add_option("--events-cap", o->events_cap,
                    "With outputs.events: events stored per sample (the first ones; the rest are counted in "
                    "/events/dropped). Default 1000, or the file's cap when resuming")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
    // Pre-flight (issue 19; docs/preflight.md): `tribomc check SCENE --out FILE` prints the same numbers.
    sub->add_option("--max-output", args->max_output,
                    "Refuse the run (exit 2, nothing written) when its peak disk use would exceed SIZE (e.g. 500GB, "
                    "1.5TiB); it is refused anyway beyond 0.9 x the free space");
    sub->add_flag("--allow-large", o->allow_large,
                  "Run even when the peak disk use exceeds --max-output or 0.9 x the free space (a filesystem that grows)");
    sub->add_option("--max-memory", args->max_memory,
                    "Peak memory per rank (e.g. 4GB): rows are buffered and the post-pass reads in blocks that fit; a "
                    "scene whose single sample cannot fit is refused. Default: a quarter of the machine's memory / "
                    "ranks on the node");
    sub->callback([args, cap] {
        args->o.events_cap_given = cap->count() > 0;
        tribomc::cli::set_exit_code(run_command(*args));
    });
});

}  // namespace
