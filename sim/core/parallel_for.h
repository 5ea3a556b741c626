#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fluid {

// What one index of a parallel loop stands for; decides whether a short loop is worth handing to
// the workers.
enum class LoopGrain {
    Element,  // one particle, sample or pair: nanoseconds each, so short loops stay serial
    Batch,    // a chunk of particles, a brick or an image row: microseconds each, always split
};

// A fixed set of worker threads running named parallel loops. Work is split into contiguous
// index ranges; every index is computed by exactly one thread with no shared accumulators, so
// results never depend on the thread count (the CPU backend is bit-identical for any --threads).
class ThreadPool {
  public:
    explicit ThreadPool(int threadCount);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int threadCount() const { return static_cast<int>(m_workers.size()) + 1; }

    // Calls body(begin, end) over disjoint ranges covering [0, count). `name` labels the loop
    // for profiling and error messages. Blocks until all ranges are done; then rethrows the
    // exception a range threw (the first to be caught, where several did), so a worker that
    // throws (out of memory) fails the loop instead of the program.
    void parallelFor(const char* name, std::size_t count,
                     const std::function<void(std::size_t begin, std::size_t end)>& body,
                     LoopGrain grain = LoopGrain::Element);

  private:
    void workerLoop(int workerIndex);
    // Runs one range of the loop, keeping the exception it throws for parallelFor.
    void runRange(const std::function<void(std::size_t, std::size_t)>& body, std::size_t begin,
                  std::size_t end);

    std::vector<std::thread> m_workers;
    // A loop is handed over by bumping m_generation after m_body and m_count are set; its end by
    // m_pending reaching 0. Both sides spin a little before they sleep on the condition
    // variables: solvers run loops back to back (DFSPH: five per Jacobi sweep), and waking a
    // sleeping thread costs tens of µs on a virtual machine, a third of a small DFSPH step.
    std::chrono::microseconds m_spinTime;  // how long to spin before sleeping
    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::condition_variable m_done;
    const std::function<void(std::size_t, std::size_t)>* m_body = nullptr;
    std::size_t m_count = 0;
    std::atomic<std::size_t> m_generation{0};
    std::atomic<int> m_pending{0};
    std::atomic<bool> m_stop{false};
    std::exception_ptr m_failure;  // under m_mutex: the first exception a range of the loop threw
};

// Number of hardware threads, at least 1.
int hardwareThreadCount();

}  // namespace fluid
