#include "sim/core/parallel_for.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace fluid {

namespace {
// Range of chunk `index` of `parts` equal chunks of [0, count).
void chunkRange(std::size_t count, int parts, int index, std::size_t& begin, std::size_t& end) {
    begin = count * static_cast<std::size_t>(index) / static_cast<std::size_t>(parts);
    end = count * static_cast<std::size_t>(index + 1) / static_cast<std::size_t>(parts);
}

// How long a thread spins for the next loop (a worker) or for the others to finish (the caller)
// before it sleeps: long enough to bridge the serial code between back-to-back loops, short
// enough that an idle pool gives its cores back at once.
constexpr std::chrono::microseconds spinTime{100};

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// Spins until done() holds or `time` has passed; returns done().
template <class Done>
bool spinUntil(Done&& done, std::chrono::microseconds time) {
    const auto until = std::chrono::steady_clock::now() + time;
    for (;;) {
        for (int i = 0; i < 64; ++i) {
            if (done()) return true;
            cpuRelax();
        }
        if (std::chrono::steady_clock::now() >= until) return done();
    }
}
}  // namespace

int hardwareThreadCount() {
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threadCount)
    // More threads than cores: a spinning thread holds the core another needs (64 threads on 2
    // cores took 3.5 times as long as 2), so they sleep at once.
    : m_spinTime(threadCount > hardwareThreadCount() ? std::chrono::microseconds(0) : spinTime) {
    const int workers = std::max(1, threadCount) - 1;
    m_workers.reserve(workers);
    for (int i = 0; i < workers; ++i) m_workers.emplace_back([this, i] { workerLoop(i + 1); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_stop.store(true);
    }
    m_wake.notify_all();
    for (auto& worker : m_workers) worker.join();
}

void ThreadPool::parallelFor(const char* /*name*/, std::size_t count,
                             const std::function<void(std::size_t, std::size_t)>& body,
                             LoopGrain grain) {
    if (count == 0) return;
    const int parts = threadCount();
    // Loops of fewer elements than this are not worth waking the workers for.
    constexpr std::size_t minParallelElements = 256;
    if (parts == 1 || count == 1 || (grain == LoopGrain::Element && count < minParallelElements)) {
        body(0, count);
        return;
    }
    m_body = &body;
    m_count = count;
    m_pending.store(parts - 1);
    {
        // Under the mutex, so that a worker between its check and its sleep cannot miss it.
        std::lock_guard<std::mutex> lock(m_mutex);
        m_generation.fetch_add(1, std::memory_order_release);
    }
    m_wake.notify_all();
    std::size_t begin = 0, end = 0;
    chunkRange(count, parts, 0, begin, end);
    runRange(body, begin, end);
    const auto allDone = [this] { return m_pending.load(std::memory_order_acquire) == 0; };
    if (!spinUntil(allDone, m_spinTime)) {
        std::unique_lock<std::mutex> lock(m_mutex);
        m_done.wait(lock, allDone);
    }
    m_body = nullptr;
    std::exception_ptr failure;
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        failure = std::exchange(m_failure, nullptr);
    }
    if (failure) std::rethrow_exception(failure);
}

void ThreadPool::runRange(const std::function<void(std::size_t, std::size_t)>& body,
                          std::size_t begin, std::size_t end) {
    try {
        body(begin, end);
    } catch (...) {
        std::lock_guard<std::mutex> lock(m_mutex);
        if (!m_failure) m_failure = std::current_exception();
    }
}

void ThreadPool::workerLoop(int workerIndex) {
    std::size_t seenGeneration = 0;
    const auto woken = [&] {
        return m_stop.load(std::memory_order_acquire) ||
               m_generation.load(std::memory_order_acquire) != seenGeneration;
    };
    for (;;) {
        if (!spinUntil(woken, m_spinTime)) {
            std::unique_lock<std::mutex> lock(m_mutex);
            m_wake.wait(lock, woken);
        }
        if (m_stop.load(std::memory_order_acquire)) return;
        seenGeneration = m_generation.load(std::memory_order_acquire);
        std::size_t begin = 0, end = 0;
        chunkRange(m_count, threadCount(), workerIndex, begin, end);
        runRange(*m_body, begin, end);
        if (m_pending.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            // As above: the caller is either still spinning or asleep, never in between.
            std::lock_guard<std::mutex> lock(m_mutex);
            m_done.notify_one();
        }
    }
}

}  // namespace fluid
