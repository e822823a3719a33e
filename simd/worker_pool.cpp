// SPDX-License-Identifier: MIT
#include "simd/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include <pthread.h>
#include <sched.h>

namespace slr::simd {

WorkerPool::WorkerPool(int workers) : listEnds_(std::make_unique<ListEnds[]>(std::size_t(std::max(workers, 1)))) {
    for (int i = 1; i < workers; ++i) helpers_.emplace_back(&WorkerPool::Helper, this, i);
}

namespace {

// How long a thread spins for the next event before it sleeps on the condition variable.
constexpr auto kSpinTime = std::chrono::microseconds(300);

// Spins (yielding the core, in case the other party shares it) until done() or kSpinTime.
template <class Done>
bool SpinUntil(const Done& done) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; !done(); ++i) {
        std::this_thread::yield();
        if ((i & 63) == 63 && std::chrono::steady_clock::now() - start > kSpinTime) return false;
    }
    return true;
}

}  // namespace

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : helpers_) t.join();
}

void WorkerPool::RunJob(int worker) {
    try {
        (*job_)(worker);
    } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
    }
}

void WorkerPool::Helper(int worker) {
    std::uint32_t seen = 0;
    bool skipSpin = false;
    for (;;) {
        auto ready = [&] {
            return stop_.load() || std::uint32_t(state_.load(std::memory_order_acquire) >> 32) != seen;
        };
        // A helper that spun for its last job and still found it done was off its core while it
        // spun (the machine has more runnable threads than cores): spinning again would take
        // the time of the caller or of another process. (A helper that slept may miss a short
        // job by its wake-up alone: it spins again next time.)
        bool spun = false;
        if (skipSpin ? !ready() : !(spun = SpinUntil(ready))) {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, ready);
        }
        if (stop_) return;
        std::uint64_t s = state_.load(std::memory_order_acquire);
        seen = std::uint32_t(s >> 32);
        bool joined = false;
        while ((s & kOpen) && std::uint32_t(s >> 32) == seen)
            if (state_.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel)) {
                joined = true;
                break;
            }
        skipSpin = !joined && spun;
        if (!joined) continue;  // the caller has done this job without us
        joined_.fetch_add(1, std::memory_order_acq_rel);
        helperRuns_.fetch_add(1, std::memory_order_relaxed);
        RunJob(worker);
        const std::uint64_t before = state_.fetch_sub(1, std::memory_order_acq_rel);
        if ((before & kInsideMask) == 1) {
            std::lock_guard<std::mutex> lock(mutex_);  // (the caller may be between test and wait)
            finished_.notify_one();
        }
    }
}

void WorkerPool::Run(const std::function<void(int)>& job) { Dispatch(job, true); }

void WorkerPool::RunAvailable(const std::function<void(int)>& job) { Dispatch(job, false); }

void WorkerPool::Dispatch(const std::function<void(int)>& job, bool everyWorker) {
    jobs_.fetch_add(1, std::memory_order_relaxed);
    if (helpers_.empty()) {
        job(0);
        return;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &job;
        error_ = nullptr;
        joined_.store(0, std::memory_order_relaxed);
        const std::uint64_t generation = (state_.load(std::memory_order_relaxed) >> 32) + 1;
        state_.store((generation << 32) | kOpen, std::memory_order_release);
    }
    wake_.notify_all();
    RunJob(0);
    const int helpers = int(helpers_.size());
    auto wait = [&](const auto& done) {
        if (!SpinUntil(done)) {
            std::unique_lock<std::mutex> lock(mutex_);
            finished_.wait(lock, done);
        }
    };
    // Run: every helper joins (a helper's finishing notifies; those that joined and have not
    // finished keep the job open until they have).
    if (everyWorker)
        wait([&] {
            return joined_.load(std::memory_order_acquire) == helpers &&
                   (state_.load(std::memory_order_acquire) & kInsideMask) == 0;
        });
    state_.fetch_and(~kOpen, std::memory_order_acq_rel);
    wait([&] { return (state_.load(std::memory_order_acquire) & kInsideMask) == 0; });
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = nullptr;
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void WorkerPool::ParallelFor(std::size_t count, std::size_t chunk,
                             const std::function<void(std::size_t, std::size_t, int)>& body) {
    if (count == 0) return;
    chunk = std::max<std::size_t>(chunk, 1);
    if (helpers_.empty() || count <= chunk) {
        body(0, count, 0);
        return;
    }
    std::atomic<std::size_t> next{0};
    RunAvailable([&](int worker) {
        for (std::size_t begin; (begin = next.fetch_add(chunk, std::memory_order_relaxed)) < count;)
            body(begin, std::min(count, begin + chunk), worker);
    });
}

bool WorkerPool::PinHelpers(const std::vector<int>& cpus) {
    if (cpus.empty()) return false;
    std::atomic<bool> pinned{true};
    Run([&](int worker) {
        if (worker == 0) return;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpus[std::size_t(worker) % cpus.size()], &one);
        if (pthread_setaffinity_np(pthread_self(), sizeof(one), &one) != 0) pinned = false;
    });
    return pinned;
}

void WorkerPool::RunOwned(const std::vector<std::vector<std::uint32_t>>& lists,
                          const std::function<void(int, const NextItem&)>& job) {
    const std::size_t workers = std::size_t(size());
    if (lists.size() != workers) throw std::invalid_argument("WorkerPool::RunOwned: one list per worker");
    for (std::size_t w = 0; w < workers; ++w)
        listEnds_[w].ends.store(std::uint64_t(lists[w].size()) << 32, std::memory_order_relaxed);
    // Takes list w's front or back item, if it has one left.
    auto take = [&](std::size_t w, bool front, std::uint32_t& item) {
        std::atomic<std::uint64_t>& ends = listEnds_[w].ends;
        for (std::uint64_t e = ends.load(std::memory_order_relaxed);;) {
            const std::uint64_t first = e & 0xFFFFFFFFu, last = e >> 32;
            if (first >= last) return false;
            const std::uint64_t taken = front ? (first + 1) | (last << 32) : first | ((last - 1) << 32);
            if (ends.compare_exchange_weak(e, taken, std::memory_order_relaxed)) {
                item = lists[w][front ? first : last - 1];
                return true;
            }
        }
    };
    RunAvailable([&](int worker) {
        const std::size_t self = std::size_t(worker);
        const NextItem next = [&](std::uint32_t& item) {
            if (take(self, true, item)) return true;
            for (std::size_t k = 1; k < workers; ++k)
                if (take((self + k) % workers, false, item)) return true;
            return false;
        };
        job(worker, next);
    });
}

}  // namespace slr::simd
