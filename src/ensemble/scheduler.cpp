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

std::int64_t ChunkPolicy::size(std::int64_t remaining, int ranks, double sps) const {
    const double denom = std::max(1.0, factor * std::max(1, ranks));
    const auto guided = static_cast<std::int64_t>(std::ceil(static_cast<double>(remaining) / denom));
    const std::int64_t lo = std::max<std::int64_t>(1, min_chunk), hi = std::max(lo, max_chunk);
    std::int64_t n = std::clamp<std::int64_t>(guided, lo, hi);
    if (sps <= 0) return probe > 0 ? std::min(n, std::max(lo, probe)) : n;
    auto samples_in = [&](double seconds) {
        return static_cast<std::int64_t>(std::min(static_cast<double>(hi), std::ceil(seconds / sps)));
    };
    if (max_seconds > 0) n = std::min(n, std::max(lo, samples_in(max_seconds)));
    if (target_seconds > 0) n = std::max(n, samples_in(target_seconds));
    return n;
}

ChunkDealer::ChunkDealer(IntervalSet todo, ChunkPolicy policy, int ranks)
    : todo_(std::move(todo)), policy_(policy), ranks_(ranks) {}

Chunk ChunkDealer::next(double sps) {
    const Chunk c = todo_.take(policy_.size(todo_.count(), ranks_, sps));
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
    : record_times_(record_times), prefetch_(policy.prefetch) {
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
    double in[3] = {0, 0, 0};  // done, failed, seconds (counts as doubles: exact below 2^53)
    MPI_Irecv(in, 3, MPI_DOUBLE, MPI_ANY_SOURCE, kTagRequest, comm_, &req);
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
        done_.fetch_add(static_cast<std::int64_t>(in[0]), std::memory_order_relaxed);
        failed_.fetch_add(static_cast<std::int64_t>(in[1]), std::memory_order_relaxed);
        const double sps = in[0] > 0 ? in[2] / in[0] : 0.0;
        backoff.reset();
        Chunk c;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            c = dealer_->next(sps);
        }
        std::int64_t msg[2] = {c.begin, c.end};
        MPI_Send(msg, 2, MPI_INT64_T, st.MPI_SOURCE, kTagGrant, comm_);
        served_.fetch_add(1, std::memory_order_relaxed);
        if (c.empty()) --active;
        if (active > 0) MPI_Irecv(in, 3, MPI_DOUBLE, MPI_ANY_SOURCE, kTagRequest, comm_, &req);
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

Chunk Scheduler::next(std::int64_t done, std::int64_t failed, double seconds) {
    if (told_done_) return {};
    const double t0 = steady_seconds();
    Chunk c;
    if (rank_ == 0) {
        // Rank 0 reports its progress per sample (add_local_progress); here `done` sizes chunks only.
        if (done > 0) sps_ = seconds / static_cast<double>(done);
        std::lock_guard<std::mutex> lock(mutex_);
        c = dealer_->next(sps_);
    } else {
        if (!pending_) {
            post_request(static_cast<double>(done), static_cast<double>(failed), seconds);
        } else {
            // A prefetched request already left; these counts ride on the next one.
            carry_[0] += static_cast<double>(done);
            carry_[1] += static_cast<double>(failed);
            carry_[2] += seconds;
        }
        wait_request(pending_req_, MPI_STATUS_IGNORE);
        pending_ = false;
        c = {grant_[0], grant_[1]};
        if (!c.empty() && prefetch_) {
            post_request(carry_[0], carry_[1], carry_[2]);
            carry_[0] = carry_[1] = carry_[2] = 0;
        }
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

void Scheduler::post_request(double done, double failed, double seconds) {
    if (send_req_ != MPI_REQUEST_NULL) wait_request(send_req_, MPI_STATUS_IGNORE);  // payload reusable
    report_[0] = done;
    report_[1] = failed;
    report_[2] = seconds;
    MPI_Irecv(grant_, 2, MPI_INT64_T, 0, kTagGrant, comm_, &pending_req_);
    MPI_Isend(report_, 3, MPI_DOUBLE, 0, kTagRequest, comm_, &send_req_);
    pending_ = true;
}

void Scheduler::finish() {
    if (finished_) return;
    finished_ = true;
    if (send_req_ != MPI_REQUEST_NULL) wait_request(send_req_, MPI_STATUS_IGNORE);
    if (server_.joinable()) server_.join();
    stats_.served = served_.load();
}

}  // namespace tribomc::ensemble
