#pragma once

#include <cmath>

#include "sim/core/host_device.h"

namespace fluid {

// What limits the explicit time step of weakly compressible SPH.
struct TimeStepRule {
    float cflFactor = 0.4f;        // Δt ≤ cfl·h/(c0 + v_max)
    float smoothingRadius = 0.0f;  // m, h
    float speedOfSound = 0.0f;     // m/s, c0
    // s: the explicit viscosity's step limit for WCSPH's operator on the lattice (viscous_step.h,
    // sph_constants.cpp); 0 without viscosity. DFSPH has its own, DfsphModel::viscousTimeStep.
    float viscousTimeStep = 0.0f;
    float maxTimeStep = 5e-3f;  // s
    // m/s, sqrt(g·H) for the height H of the tallest fluid block: what DFSPH's step resolves
    // (dfsphStableTimeStep); WCSPH's c0 is larger.
    float hydrostaticSpeed = 0.0f;
};

// The largest stable step in s for the fastest particle speed (m/s) and the largest
// acceleration (m/s²): acoustic CFL, explicit viscosity (viscousTimeStep), force
// 0.25·sqrt(h/a_max).
FS_HD inline float stableTimeStep(const TimeStepRule& rule, float maxSpeed, float maxAcceleration) {
    const float h = rule.smoothingRadius;
    float dt = rule.maxTimeStep;
    dt = std::fmin(dt, rule.cflFactor * h / (rule.speedOfSound + maxSpeed));
    if (rule.viscousTimeStep > 0.0f) dt = std::fmin(dt, rule.viscousTimeStep);
    if (maxAcceleration > 0.0f) dt = std::fmin(dt, 0.25f * std::sqrt(h / maxAcceleration));
    return dt;
}

}  // namespace fluid
