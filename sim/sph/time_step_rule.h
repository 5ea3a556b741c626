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

// A particle's viscous rate in 1/s: each viscous coupling adds k·(v_other − v_i) to its
// acceleration with k ≥ 0 (a neighbour, a mirror image, a boundary particle), and the rate is the
// sum of the k. It is half the absolute sum of the particle's row of the explicit viscosity
// operator, whose diagonal outweighs the rest of the row (the other velocity is a neighbour's,
// i's own mirrored, or minus a mean over the fluid). By Gershgorin's theorem forward Euler then
// amplifies no mode while Δt ≤ 1/rate for every particle (stableTimeStep). The lattice's own step
// (viscous_step.h) is below that bound wherever the particles sit about as the lattice does; this
// one takes over where they pack closer, as a viscous column settling under its weight does:
// Morris's weight grows as 1/r between close pairs. The tiny scene as WCSPH with Morris's
// operator at 100 Pa·s reached 1.5 times the lattice step's rate by t = 0.26 s, and particles
// near its floor burst to 3–8 m/s (Müller's operator, whose weight stays finite as r → 0:
// 0.67 m/s).
struct ViscousRate {
    float sum = 0.0f;  // 1/s

    FS_HD void add(float coupling) { sum += coupling; }
};

// Δt ≤ 1/rate for the largest particle viscous rate (1/s, ViscousRate), on top of the lattice's
// viscous step; 0 = no viscosity.
FS_HD inline float viscousRateBound(float dt, float maxViscousRate) {
    return maxViscousRate > 0.0f ? std::fmin(dt, 1.0f / maxViscousRate) : dt;
}

// The largest stable step in s for the fastest particle speed (m/s), the largest acceleration
// (m/s²) and the largest viscous rate (1/s): acoustic CFL, explicit viscosity (viscousTimeStep
// and the rate), force 0.25·sqrt(h/a_max).
FS_HD inline float stableTimeStep(const TimeStepRule& rule, float maxSpeed, float maxAcceleration,
                                  float maxViscousRate) {
    const float h = rule.smoothingRadius;
    float dt = rule.maxTimeStep;
    dt = std::fmin(dt, rule.cflFactor * h / (rule.speedOfSound + maxSpeed));
    if (rule.viscousTimeStep > 0.0f) dt = std::fmin(dt, rule.viscousTimeStep);
    dt = viscousRateBound(dt, maxViscousRate);
    if (maxAcceleration > 0.0f) dt = std::fmin(dt, 0.25f * std::sqrt(h / maxAcceleration));
    return dt;
}

}  // namespace fluid
