// SPDX-License-Identifier: MIT
// The renderer's threads: started once, woken per parallel stage of a frame.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace slr::simd {

// Scope: a fixed set of threads that run one job at a time, together with the calling thread
// (worker 0). A frame has several parallel stages (vertex lighting, triangle set-up, tiles); a
// pool pays a wake-up per stage where spawning threads would pay their creation. Jobs decide
// their own split (a shared counter, so that any thread count gives the same result); an
// exception in a job is rethrown after all workers that ran it have finished.
// Between jobs the helpers spin (yielding) for a while before they sleep: a frame's stages come
// a fraction of a millisecond apart, and a sleeping thread takes tens of microseconds to wake.
// On a machine busy with other work a helper may not get a core for milliseconds; the jobs of
// RunAvailable, ParallelFor and RunOwned then do not wait for it: the caller does what the
// helper has not started, and a helper that found its job already done sleeps at once next
// time instead of spinning on a core that others need.
class WorkerPool {
public:
    explicit WorkerPool(int workers);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int size() const { return int(helpers_.size()) + 1; }
    // Runs job(worker) for every worker in [0, size()) at once; returns when all have returned.
    void Run(const std::function<void(int worker)>& job);
    // Runs job(0) on the caller and job(w) on each helper w that starts before job(0) has
    // returned; returns when those have. For jobs that hand out their work dynamically, so that
    // the caller alone completes it.
    void RunAvailable(const std::function<void(int worker)>& job);
    // Jobs begun (Run, RunAvailable and what calls them), and the helpers' runs of them: with
    // every helper in every job, runs == jobs * (size() - 1).
    struct Participation {
        std::uint64_t jobs = 0, helperRuns = 0;
    };
    Participation participation() const { return {jobs_.load(), helperRuns_.load()}; }
    // [0, count) in chunks of `chunk` taken from a shared counter: body(begin, end, worker).
    void ParallelFor(std::size_t count, std::size_t chunk,
                     const std::function<void(std::size_t begin, std::size_t end, int worker)>& body);

    // Helper w (1 .. size() - 1) to run only on CPU cpus[w % cpus.size()] from now on; worker 0
    // is the caller's thread, which pins itself if it wants. False if the system refused.
    bool PinHelpers(const std::vector<int>& cpus);

    // Hands out a job's items: false when none is left for this worker.
    using NextItem = std::function<bool(std::uint32_t& item)>;
    // Work lists, one per worker (lists.size() == size()): worker w takes the items of lists[w]
    // from the front (a caller that gives it the same items every frame finds their data in its
    // cache); a worker whose own list is done takes the others' items from their backs, so that
    // a slower core does not hold up the rest (the VM's cores differ in speed, and which is the
    // slower changes: docs/performance.md). job(worker, next) runs on every worker.
    void RunOwned(const std::vector<std::vector<std::uint32_t>>& lists,
                  const std::function<void(int worker, const NextItem& next)>& job);

private:
    void Helper(int worker);
    void RunJob(int worker);
    void Dispatch(const std::function<void(int)>& job, bool everyWorker);

    std::mutex mutex_;
    std::condition_variable wake_, finished_;
    const std::function<void(int)>* job_ = nullptr;
    // The current job: its generation (high 32 bits, changed under mutex_, read by spinners),
    // whether helpers may still join it (kOpen) and how many are in it (the low bits). A helper
    // joins by one compare-and-swap while it is open; the caller closes it when its own part is
    // done (RunAvailable) or when every helper has joined (Run), then waits for those inside.
    static constexpr std::uint64_t kOpen = std::uint64_t{1} << 31, kInsideMask = kOpen - 1;
    std::atomic<std::uint64_t> state_{0};
    std::atomic<int> joined_{0};  // helpers that joined the current job
    std::atomic<std::uint64_t> jobs_{0}, helperRuns_{0};
    std::atomic<bool> stop_{false};
    std::exception_ptr error_;
    std::vector<std::thread> helpers_;
    // RunOwned's list ends, per worker: front in the low half, back in the high half, one
    // compare-and-swap per item taken; each on its own cache line (its owner takes from it).
    struct alignas(64) ListEnds {
        std::atomic<std::uint64_t> ends{0};
    };
    std::unique_ptr<ListEnds[]> listEnds_;
};

}  // namespace slr::simd
