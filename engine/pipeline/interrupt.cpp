#include "engine/pipeline/interrupt.h"

#include <csignal>

namespace fluid {

namespace {
extern "C" void onInterruptSignal(int) {
    requestStop();
}
}  // namespace

void installInterruptHandlers() {
    std::signal(SIGINT, onInterruptSignal);
    std::signal(SIGTERM, onInterruptSignal);
}

}  // namespace fluid
