// The thread pool hands each loop to its workers by spinning first and sleeping after
// (parallel_for.h): every index must run exactly once whichever path a worker takes.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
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
