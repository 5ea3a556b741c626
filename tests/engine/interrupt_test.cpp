// The render's signal handling: the first SIGINT/SIGTERM/SIGHUP asks for a clean stop, a second one
// ends the process (where nothing polls for the stop, e.g. inside a library call, the first
// cannot).
#include "engine/pipeline/interrupt.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

namespace fluid {
namespace {

// In a child process, so the handlers and the signal leave the test process alone.
int exitStatusAfterSignals(int signal, int count) {
    const pid_t child = fork();
    if (child == 0) {
        installInterruptHandlers();
        for (int i = 0; i < count; ++i) std::raise(signal);  // handled before raise returns
        _exit(stopRequested() ? 42 : 0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    return status;
}

TEST(InterruptHandlers, FirstSignalRequestsAStop) {
    for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
        const int status = exitStatusAfterSignals(signal, 1);
        ASSERT_TRUE(WIFEXITED(status)) << "signal " << signal;
        EXPECT_EQ(WEXITSTATUS(status), 42) << "signal " << signal;
    }
}

// SIGTERM after a Ctrl-C (timeout, a process manager) must end it too.
TEST(InterruptHandlers, ADifferentSecondSignalEndsTheProcess) {
    const pid_t child = fork();
    if (child == 0) {
        installInterruptHandlers();
        std::raise(SIGINT);
        std::raise(SIGTERM);
        _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
}

TEST(InterruptHandlers, SecondSignalEndsTheProcess) {
    for (const int signal : {SIGINT, SIGTERM}) {
        const int status = exitStatusAfterSignals(signal, 2);
        ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << signal << " twice left it running";
        EXPECT_EQ(WTERMSIG(status), signal);
    }
}

}  // namespace
}  // namespace fluid
