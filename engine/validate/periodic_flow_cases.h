#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/validate/validation_case.h"

namespace fluid {

// Taylor–Green vortex (periodic in x and y, Re = 100, L = 1 m, U = 1 m/s) and plane Poiseuille
// flow (plates at y = ±d, periodic in x, body force f), on periodic domain axes. Poiseuille runs
// with both solvers; the vortex reports itself "not available" to DFSPH (the .cpp says why).
std::unique_ptr<ValidationCase> makeTaylorGreenCase();

// Particles per side of the Taylor–Green square at each resolution.
int taylorGreenCellsPerSide(Resolution resolution);

// One Taylor–Green run: the decay of the velocity field's projection onto the vortex mode.
struct TaylorGreenRun {
    bool available = false;  // false: the solver cannot run it, unavailableReason says why
    std::string unavailableReason;
    double decayRateError = 0.0;  // |fitted rate / (8π²/Re) − 1| of the mode amplitude, fraction
    double maxSpeedRateError = 0.0;  // the same for the max speed, fraction
    double noise = 0.0;  // RMS of v minus the fitted mode at the end, fraction of the amplitude
    double expectedRate = 0.0;                       // 1/s, 8π²/Re
    double speed = 0.0;                              // m/s, U
    std::vector<double> times, amplitude, maxSpeed;  // s, m/s, m/s
    std::size_t particles = 0;
    long long steps = 0;
    double wallSeconds = 0.0;
    double simulatedSeconds = 0.0;
};

// Runs scenes/validation/taylor_green.json with cellsPerSide particles per side to t = 1 s.
TaylorGreenRun runTaylorGreen(const CaseOptions& options, int cellsPerSide);
std::unique_ptr<ValidationCase> makePoiseuilleCase();

}  // namespace fluid
