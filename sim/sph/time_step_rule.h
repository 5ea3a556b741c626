#pragma once

#include <cmath>

#include "sim/core/host_device.h"

namespace fluid {

// What limits the explicit time step of weakly compressible SPH.
struct TimeStepRule {
    float cflFactor = 0.4f;           // Δt ≤ cfl·h/(c0 + v_max)
    float smoothingRadius = 0.0f;     // m, h
    float speedOfSound = 0.0f;        // m/s, c0
    float kinematicViscosity = 0.0f;  // m²/s, ν = μ/ρ0
    float maxTimeStep = 5e-3f;        // s
    // m/s, sqrt(g·H) for the height H of the tallest fluid block: what DFSPH's step resolves
    // (dfsphStableTimeStep); WCSPH's c0 is larger.
    float hydrostaticSpeed = 0.0f;
};

// The largest stable step in s for the fastest particle speed (m/s) and the largest
// acceleration (m/s²): acoustic CFL, viscous diffusion 0.125·h²/ν, force 0.25·sqrt(h/a_max).
FS_HD inline float stableTimeStep(const TimeStepRule& rule, float maxSpeed, float maxAcceleration) {
    const float h = rule.smoothingRadius;
    float dt = rule.maxTimeStep;
    dt = std::fmin(dt, rule.cflFactor * h / (rule.speedOfSound + maxSpeed));
    if (rule.kinematicViscosity > 0.0f)
        dt = std::fmin(dt, 0.125f * h * h / rule.kinematicViscosity);
    if (maxAcceleration > 0.0f) dt = std::fmin(dt, 0.25f * std::sqrt(h / maxAcceleration));
    return dt;
}

}  // namespace fluid
