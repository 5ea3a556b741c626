#include "engine/pipeline/interrupt.h"

#include <csignal>

namespace fluid {

namespace {
// One-shot for all three: after the first, any of them gets the default action (sigaction is
// async-signal-safe), so SIGTERM after a Ctrl-C ends the process too.
extern "C" void onInterruptSignal(int) {
    requestStop();
    struct sigaction fallback = {};
    fallback.sa_handler = SIG_DFL;
    for (const int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &fallback, nullptr);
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
    // SIGHUP too: a closed terminal should stop a render as cleanly as Ctrl-C does.
    for (const int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

}  // namespace fluid
