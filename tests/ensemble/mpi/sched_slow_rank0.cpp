// MPI test: other ranks keep getting chunks while rank 0 is inside a long sample.
// Rank 0's first item sleeps SLOW seconds; every other item sleeps 1 ms. Checks that (a) every
// worker received at least MIN_GRANTS grants inside rank 0's slow item, (b) every index was handed
// out exactly once. Exit 0 on success, 1 with a message otherwise.
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "tribomc/ensemble/scheduler.hpp"

using namespace tribomc::ensemble;

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const double slow = 1.5;
    const std::int64_t N = 4000;
    const int min_grants = 20;
    ChunkPolicy policy;
    policy.min_chunk = 1;
    policy.max_chunk = 16;
    int rc = 0;
    double t_slow0 = 0, t_slow1 = 0;
    std::vector<std::int64_t> mine;  // begin, end pairs
    {
        Scheduler s(MPI_COMM_WORLD, IntervalSet::range(N), policy, /*record_times=*/true);
        bool first = true;
        for (Chunk c = s.next(); !c.empty(); c = s.next(c.size(), 0)) {
            mine.push_back(c.begin);
            mine.push_back(c.end);
            for (std::int64_t i = c.begin; i < c.end; ++i) {
                if (rank == 0 && first) {
                    t_slow0 = steady_seconds();
                    std::this_thread::sleep_for(std::chrono::duration<double>(slow));
                    t_slow1 = steady_seconds();
                    first = false;
                } else {
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
                }
            }
        }
        s.finish();
        double window[2] = {t_slow0, t_slow1};
        MPI_Bcast(window, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        int inside = 0;
        for (double t : s.stats().grant_times)
            if (t > window[0] && t < window[1]) ++inside;
        std::vector<int> all(static_cast<std::size_t>(size));
        MPI_Gather(&inside, 1, MPI_INT, all.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
        if (rank == 0) {
            for (int r = 1; r < size; ++r) {
                std::printf("rank %d: %d grants while rank 0 was in its %.1f s sample\n", r, all[static_cast<std::size_t>(r)], slow);
                if (all[static_cast<std::size_t>(r)] < min_grants) {
                    std::printf("FAIL: rank %d got fewer than %d grants: the scheduler stalled\n", r, min_grants);
                    rc = 1;
                }
            }
            std::printf("server sent %lld grants\n", static_cast<long long>(s.stats().served));
        }
    }
    // Coverage: gather every chunk and check [0, N) is covered exactly once.
    int n = static_cast<int>(mine.size());
    std::vector<int> lens(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
    MPI_Gather(&n, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    int total = 0;
    if (rank == 0)
        for (int r = 0; r < size; ++r) {
            displs[static_cast<std::size_t>(r)] = total;
            total += lens[static_cast<std::size_t>(r)];
        }
    std::vector<std::int64_t> chunks(static_cast<std::size_t>(total));
    MPI_Gatherv(mine.data(), n, MPI_INT64_T, chunks.data(), lens.data(), displs.data(), MPI_INT64_T, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        std::vector<int> hits(static_cast<std::size_t>(N), 0);
        for (std::size_t k = 0; k + 1 < chunks.size(); k += 2)
            for (std::int64_t i = chunks[k]; i < chunks[k + 1]; ++i) ++hits[static_cast<std::size_t>(i)];
        for (std::int64_t i = 0; i < N; ++i)
            if (hits[static_cast<std::size_t>(i)] != 1) {
                std::printf("FAIL: index %lld handed out %d times\n", static_cast<long long>(i), hits[static_cast<std::size_t>(i)]);
                rc = 1;
                break;
            }
        if (rc == 0) std::printf("PASS: %lld indices each handed out once over %zu chunks\n", static_cast<long long>(N), chunks.size() / 2);
    }
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return rc;
}
