#pragma once

#include <stdexcept>

namespace fluid {

// A request that long simulation loops stop, from any thread or a signal handler (the CLI's
// SIGINT/SIGTERM, engine/pipeline/interrupt.h). The solvers check it before every substep (CUDA
// WCSPH, which queues a frame's substeps at once, before every attempt at a frame) and throw
// Interrupted. Checked between frames and 10 ms chunks of simulated time only, a CPU render of the
// 1 M particle scene answered SIGINT after 201 s and a fine DFSPH column after up to 8 s.
void requestStop();  // async-signal-safe
bool stopRequested();
void clearStopRequest();  // for callers that carry on after a stop, as tests do

class Interrupted : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Throws Interrupted naming the simulated time (s) when a stop was requested.
void throwIfStopRequested(double time);
// Throws Interrupted("interrupted while <what>") when a stop was requested: for the loops that
// prepare a run, over an obstacle's faces or samples, which a mesh that is a soup of overlapping
// triangles makes minutes long.
void throwIfStopRequestedWhile(const char* what);

}  // namespace fluid
