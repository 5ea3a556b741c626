#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/neighbors/grid_geometry.h"

namespace fluid {

// Where a step went wrong: how many particles and the box (m) around them.
struct FailureRegion {
    std::size_t particleCount = 0;
    Aabb box{{1e30f, 1e30f, 1e30f}, {-1e30f, -1e30f, -1e30f}};

    void add(const Vec3& position) {
        ++particleCount;
        box.lo = minVec(box.lo, position);
        box.hi = maxVec(box.hi, position);
    }
    void merge(const FailureRegion& other) {
        particleCount += other.particleCount;
        box.lo = minVec(box.lo, other.box.lo);
        box.hi = maxVec(box.hi, other.box.hi);
    }
};

// "12 particles in x [0.1, 0.2] y [..] z [..] m (grid cells (1, 2, 3) to (4, 5, 6))".
std::string describeRegion(const FailureRegion& region, const GridGeometry& grid);

// Where the fastest and the most accelerated particle are, the two that set the CFL time step
// (the first of equals; one particle when it is both; empty without particles).
FailureRegion stepCulpritRegion(const std::vector<Vec3>& position,       // m
                                const std::vector<Vec3>& velocity,       // m/s, as many
                                const std::vector<Vec3>& acceleration);  // m/s², as many

// What bounded the time step, named when a frame cannot take another substep.
struct TimeStepBounds {
    float minTimeStep = 0.0f;           // s
    std::optional<float> speedOfSound;  // m/s, c0, where it bounds Δt (WCSPH's acoustic CFL)
    float maxSpeed = 0.0f;              // m/s
    float maxAcceleration = 0.0f;       // m/s²
};

// The SimulationError of a substep that broke the state at every Δt tried, down to dt (s):
// "<solver> failed at t = <time> s: <what> for <broken>, even with time step <dt> s".
[[noreturn]] void throwBrokenState(const std::string& solver, double time, const std::string& what,
                                   const FailureRegion& broken, const GridGeometry& grid,
                                   double dt);

// The SimulationError of a frame that cannot take another substep (substep_schedule.h's
// SubstepRefusal, Δt dt in s), naming the bounds and where the culprits are.
[[noreturn]] void throwTimeStepRefused(const std::string& solver, double time,
                                       const std::string& what, double dt,
                                       const TimeStepBounds& bounds, const FailureRegion& culprits,
                                       const GridGeometry& grid);

}  // namespace fluid
