#pragma once

#include "sim/core/stop_request.h"

namespace fluid {

// SIGINT/SIGTERM/SIGHUP request a stop (sim/core/stop_request.h) that long loops poll (stopRequested():
// the frame loops, and the solvers before every substep), so they unwind with Interrupted:
// destructors then delete temporary outputs instead of leaving half-written files. A second
// signal ends the process at once (the default action).
void installInterruptHandlers();

}  // namespace fluid
