// Micro-benchmark: chunk grants per second of the scheduler (chunks of one index, no work), so
// every request is a round trip to rank 0's server thread. Rank 0's main thread takes no chunks
// here (it would take them through a mutex, without messages, and hide the server's rate); it
// only waits in finish(). Usage: mpiexec -n 16 --oversubscribe ensemble_grant_rate [N]
#include <mpi.h>

#include <cstdio>
#include <cstdlib>

#include "tribomc/ensemble/scheduler.hpp"

using namespace tribomc::ensemble;

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const std::int64_t N = argc > 1 ? std::atoll(argv[1]) : 200000;
    ChunkPolicy p;
    p.min_chunk = 1;
    p.max_chunk = 1;
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    std::int64_t got = 0, local = 0, served = 0;
    {
        Scheduler s(MPI_COMM_WORLD, IntervalSet::range(N), p);
        if (rank != 0 || size == 1)
            for (Chunk c = s.next(); !c.empty(); c = s.next()) local += c.size();
        s.finish();
        if (rank == 0) served = s.stats().served;
    }
    MPI_Barrier(MPI_COMM_WORLD);
    const double dt = MPI_Wtime() - t0;
    MPI_Reduce(&local, &got, 1, MPI_INT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank == 0)
        std::printf("ranks %d  chunks %lld  seconds %.3f  grants/s %.0f  (messages served %lld)\n", size,
                    static_cast<long long>(got), dt, static_cast<double>(got) / dt, static_cast<long long>(served));
    MPI_Finalize();
    return got == N || rank != 0 ? 0 : 1;
}
