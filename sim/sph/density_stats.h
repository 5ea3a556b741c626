#pragma once

#include <vector>

#include "sim/sph/solver.h"

namespace fluid {

// What the CPU solvers report of their particles' density, per frame and per substep.

// StepStats' maxDensityError and meanDensityError (over the compressed particles) of `density`
// (kg/m³) against `restDensity` (kg/m³).
void fillDensityStats(StepStats& stats, const std::vector<float>& density, float restDensity);

// A substep for the substep observer: the end time and Δt (s), the max speed (m/s) and the density
// errors of the state it ended with; the solve fields are left zero (DFSPH fills them).
SubstepStats substepStats(double time, double dt, float maxSpeed, const std::vector<float>& density,
                          float restDensity);

}  // namespace fluid
