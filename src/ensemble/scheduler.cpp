#include "tribomc/ensemble/scheduler.hpp"

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace tribomc::ensemble {

namespace {
constexpr int kTagRequest = 101;
constexpr int kTagGrant = 102;

// Polling with backoff: yield for the first spins (a reply is usually microseconds away), then
// sleep 10 µs doubling to 200 µs. Bounded latency, and an idle waiter costs almost no CPU, which
// matters on 2 cores (rank 0's server thread must not steal a core from rank 0's samples) and
// when ranks are oversubscribed.
class Backoff {
public:
    void reset() { n_ = 0; }
    void pause() {
        if (++n_ < 64) {
            sched_yield();
            return;
        }
        const long us = std::min<long>(200, 10L << std::min(n_ - 64, 5));
        timespec ts{0, us * 1000};
        nanosleep(&ts, nullptr);
    }

private:
    int n_ = 0;
};

void wait_request(MPI_Request& req, MPI_Status* st) {
    Backoff b;
    int flag = 0;
    for (;;) {
        MPI_Test(&req, &flag, st);
        if (flag) return;
        b.pause();
    }
}
}  // namespace

double steady_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---------------------------------------------------------------------------------------------

IntervalSet IntervalSet::range(std::int64_t n) {
    IntervalSet s;
    if (n > 0) s.append(0, n);
    return s;
}

IntervalSet IntervalSet::pending(const std::int8_t* status, std::int64_t n, std::int64_t offset) {
    IntervalSet s;
    std::int64_t i = 0;
    while (i < n) {
        while (i < n && status[i] >= 0) ++i;
        const std::int64_t b = i;
        while (i < n && status[i] < 0) ++i;
        if (i > b) s.append(offset + b, offset + i);
    }
    return s;
}

void IntervalSet::append(std::int64_t b, std::int64_t e) {
    if (e <= b) return;
    if (!iv_.empty() && iv_.size() > head_) {
        Chunk& last = iv_.back();
        if (b < last.end) throw std::invalid_argument("IntervalSet::append: intervals must be ascending");
        if (b == last.end) {
            last.end = e;
            count_ += e - b;
            return;
        }
    }
    iv_.push_back({b, e});
    count_ += e - b;
}

void IntervalSet::append(const IntervalSet& other) {
    for (std::size_t i = other.head_; i < other.iv_.size(); ++i) append(other.iv_[i].begin, other.iv_[i].end);
}

Chunk IntervalSet::take(std::int64_t n) {
    if (head_ >= iv_.size() || n <= 0) return {};
    Chunk& h = iv_[head_];
    Chunk c{h.begin, std::min(h.end, h.begin + n)};
    h.begin = c.end;
    count_ -= c.size();
    if (h.begin >= h.end) ++head_;
    return c;
}

std::int64_t ChunkPolicy::size(std::int64_t remaining, int ranks) const {
    const double denom = std::max(1.0, factor * std::max(1, ranks));
    const auto guided = static_cast<std::int64_t>(std::ceil(static_cast<double>(remaining) / denom));
    return std::clamp<std::int64_t>(guided, std::max<std::int64_t>(1, min_chunk),
                                    std::max<std::int64_t>(1, std::max(min_chunk, max_chunk)));
}

ChunkDealer::ChunkDealer(IntervalSet todo, ChunkPolicy policy, int ranks)
    : todo_(std::move(todo)), policy_(policy), ranks_(ranks) {}

Chunk ChunkDealer::next() {
    const Chunk c = todo_.take(policy_.size(todo_.count(), ranks_));
    if (!c.empty()) ++granted_;
    return c;
}

// ---------------------------------------------------------------------------------------------

bool Scheduler::thread_level_ok() {
    int level = MPI_THREAD_SINGLE;
    MPI_Query_thread(&level);
    return level >= MPI_THREAD_MULTIPLE;
}

Scheduler::Scheduler(MPI_Comm comm, const IntervalSet& todo, ChunkPolicy policy, bool record_times)
    : record_times_(record_times) {
    MPI_Comm_dup(comm, &comm_);  // private tag space: never mixes with HDF5's or the caller's traffic
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    if (size_ > 1 && !thread_level_ok()) {
        MPI_Comm_free(&comm_);
        throw std::runtime_error(
            "the ensemble scheduler needs MPI_THREAD_MULTIPLE (rank 0 serves chunk requests from a "
            "thread); this MPI library provided less");
    }
    if (rank_ == 0) {
        dealer_ = std::make_unique<ChunkDealer>(todo, policy, size_);
        if (size_ > 1) server_ = std::thread([this] { serve(); });
    }
}

Scheduler::~Scheduler() {
    try {
        finish();
    } catch (...) {
    }
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void Scheduler::serve() {
    int active = size_ - 1;  // workers not yet told "no more work"
    MPI_Request req;
    std::int64_t in[2] = {0, 0};
    MPI_Irecv(in, 2, MPI_INT64_T, MPI_ANY_SOURCE, kTagRequest, comm_, &req);
    Backoff backoff;
    while (active > 0) {
        int flag = 0;
        MPI_Status st;
        MPI_Test(&req, &flag, &st);
        if (!flag) {
            maybe_progress();
            backoff.pause();
            continue;
        }
        done_.fetch_add(in[0], std::memory_order_relaxed);
        failed_.fetch_add(in[1], std::memory_order_relaxed);
        backoff.reset();
        Chunk c;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            c = dealer_->next();
        }
        std::int64_t msg[2] = {c.begin, c.end};
        MPI_Send(msg, 2, MPI_INT64_T, st.MPI_SOURCE, kTagGrant, comm_);
        served_.fetch_add(1, std::memory_order_relaxed);
        if (c.empty()) --active;
        if (active > 0) MPI_Irecv(in, 2, MPI_INT64_T, MPI_ANY_SOURCE, kTagRequest, comm_, &req);
        maybe_progress();
    }
}

void Scheduler::on_progress(std::function<void(std::int64_t, std::int64_t)> f, double interval) {
    std::lock_guard<std::mutex> lock(progress_mutex_);
    progress_ = std::move(f);
    progress_interval_ = interval;
    progress_last_ = steady_seconds();
}

void Scheduler::maybe_progress() {
    if (rank_ != 0) return;
    std::unique_lock<std::mutex> lock(progress_mutex_, std::try_to_lock);
    if (!lock.owns_lock() || !progress_) return;
    const double now = steady_seconds();
    if (now - progress_last_ < progress_interval_) return;
    progress_last_ = now;
    progress_(done_.load(), failed_.load());
}

void Scheduler::add_local_progress(std::int64_t done, std::int64_t failed) {
    done_.fetch_add(done, std::memory_order_relaxed);
    failed_.fetch_add(failed, std::memory_order_relaxed);
    if (size_ == 1) maybe_progress();  // with workers the server thread reports
}

Chunk Scheduler::next(std::int64_t done, std::int64_t failed) {
    if (told_done_) return {};
    const double t0 = steady_seconds();
    Chunk c;
    if (rank_ == 0) {
        if (done || failed) add_local_progress(done, failed);
        std::lock_guard<std::mutex> lock(mutex_);
        c = dealer_->next();
    } else {
        std::int64_t msg[2] = {0, 0};
        std::int64_t progress[2] = {done, failed};
        MPI_Request req;
        MPI_Irecv(msg, 2, MPI_INT64_T, 0, kTagGrant, comm_, &req);
        MPI_Send(progress, 2, MPI_INT64_T, 0, kTagRequest, comm_);
        wait_request(req, MPI_STATUS_IGNORE);
        c = {msg[0], msg[1]};
    }
    const double t1 = steady_seconds();
    stats_.wait_seconds += t1 - t0;
    if (c.empty()) {
        told_done_ = true;
        return c;
    }
    ++stats_.chunks;
    stats_.samples += c.size();
    if (record_times_) stats_.grant_times.push_back(t1);
    return c;
}

void Scheduler::finish() {
    if (finished_) return;
    finished_ = true;
    if (server_.joinable()) server_.join();
    stats_.served = served_.load();
}

}  // namespace tribomc::ensemble
