// The thread pool hands each loop to its workers by spinning first and sleeping after
// (parallel_for.h): every index must run exactly once whichever path a worker takes.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "sim/core/parallel_for.h"

namespace fluid {
namespace {

// Runs `loops` loops of `count` indices and checks that each index ran once per loop.
void expectEveryIndexOnce(ThreadPool& pool, int loops, std::size_t count,
                          std::chrono::microseconds pause) {
    std::vector<std::atomic<int>> visits(count);
    for (int loop = 0; loop < loops; ++loop) {
        pool.parallelFor("test loop", count, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) visits[i].fetch_add(1);
        });
        if (pause.count() > 0) std::this_thread::sleep_for(pause);
    }
    int wrong = 0;
    for (const std::atomic<int>& v : visits) wrong += int(v.load() != loops);
    EXPECT_EQ(wrong, 0) << "of " << count << " indices ran other than " << loops << " times";
}

TEST(ThreadPool, BackToBackLoopsRunEveryIndexOnce) {
    for (const int threads : {2, 3, 4}) {
        ThreadPool pool(threads);
        expectEveryIndexOnce(pool, 2000, 1000, std::chrono::microseconds(0));
    }
}

// Pauses far longer than the spin: the workers are asleep when each loop arrives.
TEST(ThreadPool, LoopsAfterIdlePausesWakeTheWorkers) {
    ThreadPool pool(3);
    expectEveryIndexOnce(pool, 20, 5000, std::chrono::microseconds(3000));
}

TEST(ThreadPool, UsesEveryThreadOnLargeLoopsAndNoneOnSmallOnes) {
    ThreadPool pool(2);
    std::atomic<int> calls{0};
    pool.parallelFor("large", 10000, [&](std::size_t, std::size_t) { calls.fetch_add(1); });
    EXPECT_EQ(calls.load(), 2);
    calls = 0;
    pool.parallelFor("small", 100, [&](std::size_t begin, std::size_t end) {
        calls.fetch_add(1);
        EXPECT_EQ(begin, 0u);
        EXPECT_EQ(end, 100u);
    });
    EXPECT_EQ(calls.load(), 1);
}

// Destroying a pool whose workers are spinning or asleep returns (the test would hang).
// A batch index is a chunk of work (a brick, a chunk of particles), so even a short loop of them
// is split: the DFSPH neighbour scan over 27 chunks of 256 particles ran on one thread before.
TEST(ThreadPool, SplitsShortLoopsOfBatchesOverEveryThread) {
    ThreadPool pool(3);
    std::mutex mutex;
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    pool.parallelFor(
        "batches", 27,
        [&](std::size_t begin, std::size_t end) {
            std::lock_guard<std::mutex> lock(mutex);
            ranges.emplace_back(begin, end);
        },
        LoopGrain::Batch);
    std::sort(ranges.begin(), ranges.end());
    ASSERT_EQ(ranges.size(), 3u);
    EXPECT_EQ(ranges[0], std::make_pair(std::size_t{0}, std::size_t{9}));
    EXPECT_EQ(ranges[1], std::make_pair(std::size_t{9}, std::size_t{18}));
    EXPECT_EQ(ranges[2], std::make_pair(std::size_t{18}, std::size_t{27}));
    std::atomic<int> calls{0};
    pool.parallelFor(
        "one batch", 1, [&](std::size_t, std::size_t) { calls.fetch_add(1); }, LoopGrain::Batch);
    EXPECT_EQ(calls.load(), 1);
}

// A range that throws, on a worker or on the caller, fails the loop after every range is done,
// and the pool runs the next loop as before.
TEST(ThreadPool, ExceptionInAnyRangeIsRethrownAfterTheLoop) {
    ThreadPool pool(3);
    for (const std::size_t throwing : {std::size_t{0}, std::size_t{2500}, std::size_t{2999}}) {
        std::atomic<std::size_t> ran{0};
        EXPECT_THROW(pool.parallelFor("throwing loop", 3000,
                                      [&](std::size_t begin, std::size_t end) {
                                          ran.fetch_add(end - begin);
                                          if (begin <= throwing && throwing < end)
                                              throw std::runtime_error("range failed");
                                      }),
                     std::runtime_error)
            << throwing;
        EXPECT_EQ(ran.load(), 3000u) << "every range ran before the loop returned";
        expectEveryIndexOnce(pool, 3, 1000, std::chrono::microseconds(0));
    }
}

TEST(ThreadPool, DestructionStopsSpinningAndSleepingWorkers) {
    { ThreadPool fresh(4); }
    {
        ThreadPool busy(4);
        busy.parallelFor("one loop", 1000, [](std::size_t, std::size_t) {});
    }
    {
        ThreadPool idle(4);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

}  // namespace
}  // namespace fluid
