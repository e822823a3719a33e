// SPDX-License-Identifier: MIT
// The renderer's thread pool: every index exactly once, every worker used, errors rethrown,
// and no lost wake-up over many short jobs (the spin-then-sleep hand-over).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "simd/worker_pool.h"

namespace slr::test {
namespace {

TEST(WorkerPool, ParallelForVisitsEveryIndexOnce) {
    for (int workers : {1, 2, 3, 4}) {
        simd::WorkerPool pool(workers);
        EXPECT_EQ(pool.size(), workers);
        for (std::size_t count :
             {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(512), std::size_t(10007)}) {
            std::vector<std::atomic<int>> hits(count);
            std::atomic<int> badWorker{0};
            pool.ParallelFor(count, 16, [&](std::size_t begin, std::size_t end, int worker) {
                if (worker < 0 || worker >= workers) ++badWorker;
                for (std::size_t i = begin; i < end; ++i) ++hits[i];
            });
            EXPECT_EQ(badWorker.load(), 0);
            for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << workers << " workers, index " << i;
        }
    }
}

TEST(WorkerPool, RunUsesEveryWorkerAtOnce) {
    simd::WorkerPool pool(3);
    std::vector<std::atomic<int>> ran(3);
    std::atomic<int> arrived{0};
    pool.Run([&](int worker) {
        ++ran[std::size_t(worker)];
        ++arrived;
        // Every worker waits for all: passes only if the three run concurrently.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (arrived.load() < 3 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    });
    EXPECT_EQ(arrived.load(), 3);
    for (auto& r : ran) EXPECT_EQ(r.load(), 1);
}

TEST(WorkerPool, ManyShortJobsAndSleepsLoseNoWakeUp) {
    simd::WorkerPool pool(2);
    std::atomic<long> total{0};
    for (int job = 0; job < 20000; ++job) {
        pool.Run([&](int worker) { total += worker + 1; });
        // Now and then long enough for the helper to stop spinning and sleep.
        if (job % 2000 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_EQ(total.load(), 20000L * 3);
}

TEST(WorkerPool, AnExceptionInAJobIsRethrown) {
    simd::WorkerPool pool(2);
    EXPECT_THROW(pool.Run([](int worker) {
        if (worker == 1) throw std::runtime_error("helper failed");
    }),
                 std::runtime_error);
    std::atomic<int> after{0};
    pool.Run([&](int) { ++after; });  // still usable
    EXPECT_EQ(after.load(), 2);
}

}  // namespace
}  // namespace slr::test
