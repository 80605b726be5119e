// The pure parts of the scheduler: pending-index intervals and guided chunk sizes (no MPI).
#include <catch2/catch.hpp>

#include <vector>

#include "tribomc/ensemble/scheduler.hpp"

using namespace tribomc::ensemble;

TEST_CASE("IntervalSet::pending compresses a status column into runs of not-yet-run rows") {
    const std::vector<std::int8_t> st = {0, -1, -1, 1, 0, -1, 0, -1, -1, -1};
    const IntervalSet s = IntervalSet::pending(st.data(), static_cast<std::int64_t>(st.size()), 100);
    REQUIRE(s.count() == 6);
    REQUIRE(s.intervals().size() == 3);
    CHECK(s.intervals()[0].begin == 101);
    CHECK(s.intervals()[0].end == 103);
    CHECK(s.intervals()[1].begin == 105);
    CHECK(s.intervals()[2].begin == 107);
    CHECK(s.intervals()[2].end == 110);
}

TEST_CASE("IntervalSet::append merges adjacent blocks and rejects descending ones") {
    IntervalSet s;
    s.append(0, 5);
    s.append(5, 9);
    CHECK(s.intervals().size() == 1);
    CHECK(s.count() == 9);
    CHECK_THROWS_AS(s.append(3, 4), std::invalid_argument);
}

TEST_CASE("IntervalSet::take never spans two intervals and ends empty") {
    IntervalSet s;
    s.append(0, 3);
    s.append(10, 20);
    Chunk a = s.take(5);
    CHECK(a.begin == 0);
    CHECK(a.end == 3);
    Chunk b = s.take(4);
    CHECK(b.begin == 10);
    CHECK(b.end == 14);
    CHECK(s.count() == 6);
    CHECK(s.take(100).size() == 6);
    CHECK(s.take(1).empty());
    CHECK(s.empty());
}

TEST_CASE("ChunkPolicy is guided: remaining/(factor*ranks), clamped to [min_chunk, max_chunk]") {
    ChunkPolicy p;
    p.min_chunk = 2;
    p.max_chunk = 100;
    p.factor = 2.0;
    p.probe = 0;
    p.max_seconds = 0;
    CHECK(p.size(1000, 4) == 100);  // 125 clamped
    CHECK(p.size(400, 4) == 50);
    CHECK(p.size(33, 4) == 5);      // ceil(33/8)
    CHECK(p.size(3, 4) == 2);       // min_chunk
    CHECK(p.size(0, 4) == 2);
    p.target_seconds = 0.1;
    CHECK(p.size(1000, 4, 0.01) == 100);  // max_chunk still caps
    CHECK(p.size(33, 4, 0.01) == 10);     // at least 0.1 s of work at 0.01 s/sample
    CHECK(p.size(33, 4, 1.0) == 5);       // slow samples: guided
    p.max_seconds = 2.0;
    CHECK(p.size(1000, 4, 0.5) == 4);     // at most 2 s of work
}

TEST_CASE("ChunkPolicy probes a rank's cost with a few samples before sizing by time") {
    ChunkPolicy p;  // defaults
    CHECK(p.size(100000, 2) == p.probe);
    CHECK(p.size(100000, 2, 1e-5) == 12500);  // guided 100000/8, between 0.1 s and 1 s of work
    CHECK(p.size(100000, 2, 1e-2) == 100);    // capped at 1 s of work
    CHECK(p.size(100, 2, 1e-3) == 100);       // at least 0.1 s of work (take() stops at the end)
}

TEST_CASE("ChunkDealer hands out every index exactly once, big chunks first") {
    ChunkPolicy p;
    p.min_chunk = 1;
    p.max_chunk = 1000;
    p.probe = 0;
    ChunkDealer d(IntervalSet::range(10000), p, 4);
    std::vector<int> hits(10000, 0);
    std::vector<std::int64_t> sizes;
    for (Chunk c = d.next(); !c.empty(); c = d.next()) {
        sizes.push_back(c.size());
        for (std::int64_t i = c.begin; i < c.end; ++i) ++hits[static_cast<std::size_t>(i)];
    }
    for (int h : hits) REQUIRE(h == 1);
    CHECK(sizes.front() == 625);  // 10000 / (4 · 4)
    CHECK(sizes.back() == 1);
    for (std::size_t k = 1; k < sizes.size(); ++k) CHECK(sizes[k] <= sizes[k - 1]);
    CHECK(d.granted() == static_cast<std::int64_t>(sizes.size()));
    CHECK(d.remaining() == 0);
}
