#pragma once

// The per-particle stages of a substep: each kernel is a CPU backend loop of cpu_solver.cpp with
// the same shared FS_HD functions inside, one thread per particle (or per wall particle).
#include <cuda_runtime_api.h>

#include <cstdint>

#include "sim/core/vec3.h"
#include "sim/cuda/sph_step_control.cuh"
#include "sim/neighbors/grid_geometry.h"
#include "sim/obstacles/triangle_collider.h"
#include "sim/sph/periodic_domain.h"
#include "sim/sph/sph_constants.h"

namespace fluid {

// Structure of arrays on the device in cell order; vectors are float4 (w unused) so that a
// neighbour's position or velocity is one 16-byte load.
struct DeviceParticles {
    float4* position = nullptr;      // m
    float4* velocity = nullptr;      // m/s
    std::uint32_t* id = nullptr;     // fill order, follows the sorting
    float* density = nullptr;        // kg/m³
    float* pressure = nullptr;       // Pa
    float4* acceleration = nullptr;  // m/s², of the current state
    // m/s², the transport-velocity push of the current state; null when that is off
    float4* transport = nullptr;
    // SphParams::correctKernelGradient's s_i of the current state; null when that is off
    float* gradientScale = nullptr;
};

// The WCSPH model the kernels run, plain data passed by value: the constants (walls of periodic
// axes open), the periodic axes and the opt-in accuracy options of SphParams.
struct WcsphModel {
    SphConstants constants;
    PeriodicDomain domain;
    // BoundaryModel::Particles (else box_boundary.h's closed forms); DeviceWalls holds the box's
    // particles then, and the obstacles' either way.
    bool wallParticles = false;
    // Morris viscosity at free-slip analytic walls sums over mirror images (cpu_solver.cpp).
    bool mirrorWalls = false;
    float transportPressure = 0.0f;  // Pa, SphParams::transportVelocityPressure, 0 = off
    bool planar = false;             // SphParams::planar: no velocity or motion along z
};

// The walls as static boundary particles (wall_particles.h) on the device, cell-sorted in their
// own grid; count = 0 when the model has none.
struct DeviceWalls {
    const float4* position = nullptr;  // m
    const float* mass = nullptr;       // kg
    float* pressure = nullptr;         // Pa, extrapolated from the current state
    float4* velocity = nullptr;        // m/s, the no-slip velocity of the current state
    std::uint32_t count = 0;
    GridGeometry grid;
    const std::uint32_t* cellStart = nullptr;
};

// Symplectic Euler v += a·Δt, x += (v + a_b·Δt)·Δt with a_b the transport push (0 when off),
// the box and the obstacles' faces (solid_collision.h), then the periodic wrap; records runaway or
// non-finite motion at the position before the step, the last one known to be good.
void launchIntegrate(const DeviceParticles& p, std::uint32_t n, float dt, const WcsphModel& model,
                     const TriangleCollider& faces, float runawaySpeedSquared, int substep,
                     StepControl* control, cudaStream_t stream);

// to.position/velocity/id[k] = from.…[order[k]].
void launchGatherByOrder(const std::uint32_t* order, std::uint32_t n, const DeviceParticles& from,
                         const DeviceParticles& to, cudaStream_t stream);

// Density (neighbours' density kernel plus the walls') and Tait pressure of every particle,
// then, when p.gradientScale is set, the gradient scales from those densities.
void launchDensityPressure(const DeviceParticles& p, std::uint32_t n, const GridGeometry& grid,
                           const std::uint32_t* cellStart, const WcsphModel& model,
                           const DeviceWalls& walls, const StepControl* control,
                           cudaStream_t stream);

// The wall particles' pressure and no-slip velocity from the fluid around them (none: nothing),
// then the acceleration of every particle and (|v|², |a|², viscous rate) per particle for the
// motion reduction; records non-finite density, pressure or acceleration.
void launchForces(const DeviceParticles& p, std::uint32_t n, const GridGeometry& grid,
                  const std::uint32_t* cellStart, const WcsphModel& model, const DeviceWalls& walls,
                  float3* motion, int substep, StepControl* control, cudaStream_t stream);

// Packs float4 positions into the Vec3 array the renderer and the surface extractor read.
void launchPackPositions(const float4* position, std::uint32_t n, Vec3* packed,
                         cudaStream_t stream);

}  // namespace fluid
