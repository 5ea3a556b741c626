#include "engine/pipeline/interrupt.h"

#include <csignal>

namespace fluid {

namespace {
extern "C" void onInterruptSignal(int) {
    requestStop();
}
}  // namespace

void installInterruptHandlers() {
    struct sigaction action = {};
    action.sa_handler = onInterruptSignal;
    sigemptyset(&action.sa_mask);
    // One-shot: the first signal asks for a clean stop; a second one, where nothing polls for
    // the stop (a mesh import, a stuck library call), gets the default action and ends the
    // process at once.
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

}  // namespace fluid
