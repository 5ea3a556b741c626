#pragma once

#include <stdexcept>

namespace fluid {

// A request that long simulation loops stop, from any thread or a signal handler (the CLI's
// SIGINT/SIGTERM, engine/pipeline/interrupt.h). The solvers check it before every substep (CUDA
// WCSPH, which queues a frame's substeps at once, before every attempt at a frame) and throw
// Interrupted: a fine validation run's 10 ms of simulated time took up to 8 s of a DFSPH column
// (CPU), and a frame of the 1 M particle scene most of a second on an H200, between checks before.
void requestStop();  // async-signal-safe
bool stopRequested();
void clearStopRequest();  // for callers that carry on after a stop, as tests do

class Interrupted : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Throws Interrupted naming the simulated time (s) when a stop was requested.
void throwIfStopRequested(double time);

}  // namespace fluid
