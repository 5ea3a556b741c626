#include "sim/core/stop_request.h"

#include <atomic>
#include <cstdio>
#include <string>

namespace fluid {

namespace {
// Lock-free, so a signal handler may set it.
std::atomic<bool> g_stopRequested{false};
static_assert(std::atomic<bool>::is_always_lock_free);
}  // namespace

void requestStop() { g_stopRequested.store(true); }

bool stopRequested() { return g_stopRequested.load(); }

void clearStopRequest() { g_stopRequested.store(false); }

void throwIfStopRequested(double time) {
    if (!stopRequested()) return;
    char when[32];
    std::snprintf(when, sizeof when, "%.4g", time);
    throw Interrupted(std::string("interrupted at t = ") + when + " s");
}

void throwIfStopRequestedWhile(const char* what) {
    if (stopRequested()) throw Interrupted(std::string("interrupted while ") + what);
}

}  // namespace fluid
