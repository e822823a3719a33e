// SPDX-License-Identifier: MIT
// The renderer's thread pool: every index exactly once, every worker used, errors rethrown,
// and no lost wake-up over many short jobs (the spin-then-sleep hand-over); owned lists: every
// item once, a worker's own items first, and a stalled worker's items taken by the others.
#include "simd/worker_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <sched.h>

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

TEST(WorkerPool, OwnedListsHandOutEveryItemOnceOwnFirst) {
    for (int workers : {1, 2, 3, 4}) {
        simd::WorkerPool pool(workers);
        for (std::size_t perList : {std::size_t(0), std::size_t(1), std::size_t(5), std::size_t(300)}) {
            std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(workers));
            std::uint32_t items = 0;
            for (std::size_t w = 0; w < lists.size(); ++w)
                for (std::size_t k = 0; k < perList + w; ++k) lists[w].push_back(items++);  // uneven lengths
            std::vector<std::atomic<int>> hits(items);
            std::vector<std::vector<std::uint32_t>> taken(static_cast<std::size_t>(workers));
            pool.RunOwned(lists, [&](int worker, const simd::WorkerPool::NextItem& next) {
                for (std::uint32_t item; next(item);) ++hits[item], taken[std::size_t(worker)].push_back(item);
            });
            for (std::uint32_t i = 0; i < items; ++i) ASSERT_EQ(hits[i].load(), 1) << workers << " workers, item " << i;
            // What a worker took of its own list is a front part of it, in order; of another's,
            // items from the back towards the front (every item once: together, the whole list).
            for (std::size_t w = 0; w < taken.size(); ++w)
                for (std::size_t v = 0; v < lists.size(); ++v) {
                    std::vector<std::ptrdiff_t> positions;
                    for (std::uint32_t item : taken[w]) {
                        const auto at = std::find(lists[v].begin(), lists[v].end(), item);
                        if (at != lists[v].end()) positions.push_back(at - lists[v].begin());
                    }
                    for (std::size_t k = 0; k < positions.size(); ++k) {
                        if (v == w) {
                            EXPECT_EQ(positions[k], std::ptrdiff_t(k)) << workers << " workers, worker " << w;
                        } else if (k > 0) {
                            EXPECT_LT(positions[k], positions[k - 1]) << workers << " workers, worker " << w;
                        }
                    }
                }
        }
    }
}

TEST(WorkerPool, OwnedListsOfAStalledWorkerAreTakenByTheOthers) {
    simd::WorkerPool pool(2);
    const std::vector<std::vector<std::uint32_t>> lists = {{0, 1, 2, 3}, {4, 5, 6, 7}};
    std::vector<std::vector<std::uint32_t>> taken(2);
    std::atomic<bool> othersDone{false};
    pool.RunOwned(lists, [&](int worker, const simd::WorkerPool::NextItem& next) {
        if (worker == 1) {  // stalls until worker 0 has run out of items
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
            while (!othersDone.load() && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
        }
        for (std::uint32_t item; next(item);) taken[std::size_t(worker)].push_back(item);
        if (worker == 0) othersDone = true;
    });
    // Worker 0 took its own front to back, then worker 1's from the back.
    EXPECT_EQ(taken[0], (std::vector<std::uint32_t>{0, 1, 2, 3, 7, 6, 5, 4}));
    EXPECT_TRUE(taken[1].empty());
    const std::vector<std::vector<std::uint32_t>> oneList = {{0}};  // two workers need two lists
    EXPECT_THROW(pool.RunOwned(oneList, [](int, const simd::WorkerPool::NextItem&) {}), std::invalid_argument);
}

TEST(WorkerPool, PinnedHelpersRunOnTheirCpus) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
    std::vector<int> cpus;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &allowed)) cpus.push_back(c);
    if (cpus.size() < 2) GTEST_SKIP() << "needs two CPUs";
    simd::WorkerPool pool(3);
    // Helper 1 on the last CPU, helper 2 on the first (cpus[w % size] of this list).
    const std::vector<int> order = {cpus.front(), cpus.back()};
    ASSERT_TRUE(pool.PinHelpers(order));
    std::vector<int> seen(3, -1);
    for (int round = 0; round < 20; ++round)
        pool.Run([&](int worker) {
            if (worker > 0) seen[std::size_t(worker)] = sched_getcpu();
        });
    EXPECT_EQ(seen[1], order[1]);
    EXPECT_EQ(seen[2], order[0]);
    EXPECT_FALSE(pool.PinHelpers({}));
}

// A helper without a core (here: on the caller's CPU, which a real-time caller never yields)
// does not hold up RunAvailable or RunOwned: the caller does the work and returns, while Run
// still waits for every worker. The old pool waited for the helper in every job.
TEST(WorkerPool, RunAvailableDoesNotWaitForAHelperWithoutACore) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
    int cpu = -1;
    for (int c = 0; c < CPU_SETSIZE && cpu < 0; ++c)
        if (CPU_ISSET(c, &allowed)) cpu = c;
    simd::WorkerPool pool(2);
    ASSERT_TRUE(pool.PinHelpers({cpu}));
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
    sched_param fifo{};
    fifo.sched_priority = 1;
    if (sched_setscheduler(0, SCHED_FIFO, &fifo) != 0) {
        sched_setaffinity(0, sizeof(allowed), &allowed);
        GTEST_SKIP() << "real-time scheduling refused (needs CAP_SYS_NICE)";
    }
    const auto before = pool.participation();
    std::size_t items = 0;
    for (int job = 0; job < 100; ++job) {
        std::vector<std::vector<std::uint32_t>> lists = {{0, 1}, {2, 3}};
        pool.RunOwned(lists, [&](int, const simd::WorkerPool::NextItem& next) {
            for (std::uint32_t item; next(item);) ++items;
        });
    }
    const auto after = pool.participation();
    sched_param normal{};
    sched_setscheduler(0, SCHED_OTHER, &normal);
    sched_setaffinity(0, sizeof(allowed), &allowed);
    EXPECT_EQ(items, 400u);  // every item done, by the caller
    EXPECT_EQ(after.jobs - before.jobs, 100u);
    // The helper could only run where the caller blocked (on the pool's mutex, rarely).
    EXPECT_LT(after.helperRuns - before.helperRuns, 10u);
    // Run waits for it.
    const auto beforeRun = pool.participation();
    for (int job = 0; job < 20; ++job) pool.Run([](int) {});
    EXPECT_EQ(pool.participation().helperRuns - beforeRun.helperRuns, 20u);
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
