#include "sim/cuda/cuda_particle_transfer.cuh"
#include "sim/cuda/sph_launch.cuh"
#include "sim/cuda/sph_particle_kernels.cuh"
#include "sim/neighbors/neighbor_query.h"
#include "sim/sph/solid_collision.h"

namespace fluid {

namespace {

__global__ void __launch_bounds__(threadsPerBlock)
    integrateKernel(float4* __restrict__ position, float4* __restrict__ velocity,
                    const float4* __restrict__ acceleration, const float4* __restrict__ transport,
                    std::uint32_t n, float dt, BoxBoundary box, TriangleCollider faces,
                    PeriodicDomain domain, bool planar, float runawaySpeedSquared, int substep,
                    StepControl* control) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n || attemptFailed(control)) return;
    const Vec3 before = xyz(position[i]);
    Vec3 v = xyz(velocity[i]) + xyz(acceleration[i]) * dt;
    Vec3 advection = transport != nullptr ? v + xyz(transport[i]) * dt : v;  // m/s
    if (planar) holdPlanar(v, advection);
    Vec3 x = before + advection * dt;
    collideWithSolids(box, faces, before, x, v);
    x = domain.wrap(x);  // after: the faces compare x with the position before
    const float speedSquared = lengthSquared(v);
    if (!isFinite(x) || !isFinite(v) || !(speedSquared <= runawaySpeedSquared)) {
        recordFailure(control, failureRunawayMotion, substep, before.x, before.y, before.z);
    }
    position[i] = withW0(x);
    velocity[i] = withW0(v);
}

__global__ void __launch_bounds__(threadsPerBlock)
    gatherKernel(const std::uint32_t* __restrict__ order, std::uint32_t n,
                 const float4* __restrict__ fromPosition, const float4* __restrict__ fromVelocity,
                 const std::uint32_t* __restrict__ fromId, float4* __restrict__ toPosition,
                 float4* __restrict__ toVelocity, std::uint32_t* __restrict__ toId) {
    const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n) return;
    const std::uint32_t from = order[k];
    toPosition[k] = fromPosition[from];
    toVelocity[k] = fromVelocity[from];
    toId[k] = fromId[from];
}

// The wall particles' share of fluid particle i's density (kg/m³).
__device__ float wallParticleDensity(const DeviceWalls& walls, const WcsphModel& model,
                                     const Vec3& xi) {
    const SphKernels& k = model.constants.forces.kernels;
    float density = 0.0f;
    forEachNeighborCandidate(walls.grid, walls.cellStart, xi, [&](std::uint32_t b) {
        const float r2 = lengthSquared(model.domain.difference(xi, xyz(walls.position[b])));
        if (r2 < k.h2) density += walls.mass[b] * densityKernel(k, r2);
    });
    return density;
}

__global__ void __launch_bounds__(threadsPerBlock)
    densityPressureKernel(const float4* __restrict__ position, std::uint32_t n, GridGeometry grid,
                          const std::uint32_t* __restrict__ cellStart, WcsphModel model,
                          DeviceWalls walls, float* __restrict__ density,
                          float* __restrict__ pressure, const StepControl* control) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n || attemptFailed(control)) return;
    const SphConstants& c = model.constants;
    const Vec3 xi = xyz(position[i]);
    float rho = 0.0f;  // kg/m³
    forEachNeighborCandidate(grid, cellStart, xi, [&](std::uint32_t j) {
        const float r2 = lengthSquared(model.domain.difference(xi, xyz(position[j])));
        if (r2 < c.forces.kernels.h2) rho += densityContribution(c.forces, r2);
    });
    // The walls' closed form or particles, and the obstacles' particles.
    if (!model.wallParticles)
        rho += boxWallDensity(c.boundary, c.forces.kernels, c.equationOfState.restDensity, xi);
    if (walls.count > 0) rho += wallParticleDensity(walls, model, xi);
    density[i] = rho;
    pressure[i] = taitPressure(c.equationOfState, rho);
}

// SphParams::correctKernelGradient: s_i = 3 / tr(Σ_j V_j·(x_j − x_i) ⊗ ∇W_ij), V_j = m/ρ_j for
// fluid neighbours and m_b/ρ0 for wall particles.
__global__ void __launch_bounds__(threadsPerBlock)
    gradientScaleKernel(const float4* __restrict__ position, const float* __restrict__ density,
                        std::uint32_t n, GridGeometry grid,
                        const std::uint32_t* __restrict__ cellStart, WcsphModel model,
                        DeviceWalls walls, float* __restrict__ gradientScale,
                        const StepControl* control) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n || attemptFailed(control)) return;
    const SphKernels& k = model.constants.forces.kernels;
    const float mass = model.constants.particleMass;
    const float restDensity = model.constants.equationOfState.restDensity;
    const Vec3 xi = xyz(position[i]);
    float trace = 0.0f;
    if (walls.count > 0) {
        forEachNeighborCandidate(walls.grid, walls.cellStart, xi, [&](std::uint32_t b) {
            const Vec3 r = model.domain.difference(xi, xyz(walls.position[b]));
            const float r2 = lengthSquared(r);
            if (r2 < k.h2) trace += gradientMomentTrace(k, walls.mass[b] / restDensity, r, r2);
        });
    }
    forEachNeighborCandidate(grid, cellStart, xi, [&](std::uint32_t j) {
        const Vec3 r = model.domain.difference(xi, xyz(position[j]));
        const float r2 = lengthSquared(r);
        if (r2 < k.h2 && j != i) trace += gradientMomentTrace(k, mass / density[j], r, r2);
    });
    gradientScale[i] = gradientScaleFromTrace(trace);
}

// Threads per wall particle in wallPressureKernel. A scene's wall particles are a few thousand,
// a thread each too few to hide the neighbour loop's memory latency; shared among 8 lanes the
// candidates of a particle near the fluid (about 200) take 25 steps instead of 200.
constexpr std::uint32_t wallPressureLanes = 8;
static_assert(32 % wallPressureLanes == 0, "a wall particle's lanes lie in one warp");

// The sums of the lanes of one group, added up across them (each lane gets the total).
__device__ WallPressureSum sumOverLanes(WallPressureSum s, unsigned groupMask) {
    for (std::uint32_t offset = wallPressureLanes / 2; offset > 0; offset /= 2) {
        const auto add = [&](float& x) {
            x += __shfl_xor_sync(groupMask, x, offset, wallPressureLanes);
        };
        add(s.weightedPressure);
        add(s.weightedHead);
        add(s.weightedVelocity.x);
        add(s.weightedVelocity.y);
        add(s.weightedVelocity.z);
        add(s.weight);
    }
    return s;
}

// Pressure and no-slip velocity of every wall particle from the fluid within h of it, each wall
// particle summed by wallPressureLanes threads.
__global__ void __launch_bounds__(threadsPerBlock)
    wallPressureKernel(DeviceWalls walls, const float4* __restrict__ position,
                       const float4* __restrict__ velocity, const float* __restrict__ density,
                       const float* __restrict__ pressure, GridGeometry grid,
                       const std::uint32_t* __restrict__ cellStart, WcsphModel model,
                       const StepControl* control) {
    const std::uint32_t thread = blockIdx.x * blockDim.x + threadIdx.x;
    const std::uint32_t b = thread / wallPressureLanes;
    const std::uint32_t lane = thread % wallPressureLanes;
    // The same for every lane of a group, so a group returns whole and its shuffles below see
    // all of its lanes.
    if (b >= walls.count || attemptFailed(control)) return;
    const unsigned groupMask = ((1u << wallPressureLanes) - 1u)
                               << (threadIdx.x % 32u / wallPressureLanes * wallPressureLanes);
    const SphConstants& c = model.constants;
    const Vec3 xb = xyz(walls.position[b]);
    WallPressureSum sum;
    forEachNeighborCandidateOfLane(
        grid, cellStart, xb, lane, wallPressureLanes, [&](std::uint32_t f) {
            const Vec3 toBoundary = model.domain.difference(xb, xyz(position[f]));
            const float r2 = lengthSquared(toBoundary);
            if (r2 >= c.forces.kernels.h2) return;
            const FluidSample fluid{xyz(position[f]), xyz(velocity[f]), density[f], pressure[f]};
            sum.add(c.forces.kernels, c.gravity, fluid, toBoundary, r2);
        });
    sum = sumOverLanes(sum, groupMask);
    if (lane != 0) return;
    walls.pressure[b] = sum.pressure();
    walls.velocity[b] = withW0(sum.noSlipVelocity());
}

__device__ Vec3 wallParticleAcceleration(const DeviceWalls& walls, const WcsphModel& model,
                                         const FluidSample& self, float gradientScale,
                                         ViscousRate& viscousRate) {
    const ForceModel& forces = model.constants.forces;
    Vec3 sum;
    forEachNeighborCandidate(walls.grid, walls.cellStart, self.position, [&](std::uint32_t b) {
        const Vec3 r = model.domain.difference(self.position, xyz(walls.position[b]));
        const float r2 = lengthSquared(r);
        if (r2 >= forces.kernels.h2) return;
        sum += boundaryPairAcceleration(forces, self, walls.mass[b], walls.pressure[b],
                                        xyz(walls.velocity[b]), r, r2, gradientScale, viscousRate);
    });
    return sum;
}

__global__ void __launch_bounds__(threadsPerBlock)
    forcesKernel(const float4* __restrict__ position, const float4* __restrict__ velocity,
                 const float* __restrict__ density, const float* __restrict__ pressure,
                 const float* __restrict__ gradientScale, std::uint32_t n, GridGeometry grid,
                 const std::uint32_t* __restrict__ cellStart, WcsphModel model, DeviceWalls walls,
                 float4* __restrict__ acceleration, float4* __restrict__ transport,
                 float3* __restrict__ motion, int substep, StepControl* control) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n || attemptFailed(control)) return;
    const SphConstants& c = model.constants;
    const FluidSample self{xyz(position[i]), xyz(velocity[i]), density[i], pressure[i]};
    const float scaleI = gradientScale != nullptr ? gradientScale[i] : 1.0f;
    const FreeSlipMirrors mirrors =
        model.mirrorWalls
            ? FreeSlipMirrors::near(c.boundary.walls, self.position, c.forces.kernels.h)
            : FreeSlipMirrors{};
    Vec3 pairSum, transportSum;
    ViscousRate viscousRate;
    forEachNeighborCandidate(grid, cellStart, self.position, [&](std::uint32_t j) {
        const Vec3 xj = xyz(position[j]);
        const Vec3 r = model.domain.difference(self.position, xj);
        const float r2 = lengthSquared(r);
        if (r2 >= c.forces.kernels.h2) return;
        const FluidSample other{xj, xyz(velocity[j]), density[j], pressure[j]};
        for (int m = 0; m < mirrors.count; ++m)
            pairSum += freeSlipMirrorViscosity(c.forces, self, other, mirrors.axis[m],
                                               mirrors.plane[m], viscousRate);
        if (j == i) return;
        const float scaleJ = gradientScale != nullptr ? gradientScale[j] : 1.0f;
        pairSum +=
            pairAcceleration(c.forces, self, other, r, r2, 0.5f * (scaleI + scaleJ), viscousRate);
        if (transport != nullptr)
            transportSum +=
                transportPairAcceleration(c.forces, model.transportPressure, self, other, r, r2);
    });
    // Along periodic axes only, as on the CPU (cpu_solver.cpp says why).
    transportSum = model.domain.alongPeriodicAxes(transportSum);
    if (transport != nullptr) transport[i] = withW0(transportSum);
    Vec3 wall;
    if (walls.count > 0) wall = wallParticleAcceleration(walls, model, self, scaleI, viscousRate);
    if (!model.wallParticles)
        wall +=
            boxWallPressureAcceleration(c.boundary, c.forces.kernels, c.equationOfState.restDensity,
                                        self.position, self.pressure, self.density);
    const Vec3 a = particleAcceleration(pairSum, wall, c.gravity);
    acceleration[i] = withW0(a);
    if (!isFinite(a) || !isFinite(transportSum) || !isfinite(self.density) ||
        !isfinite(self.pressure)) {
        recordFailure(control, failureNonFiniteForces, substep, self.position.x, self.position.y,
                      self.position.z);
        motion[i] = make_float3(0.0f, 0.0f, 0.0f);
        return;
    }
    // The push moves particles as an acceleration would, so it bounds Δt the same way.
    motion[i] = make_float3(lengthSquared(self.velocity),
                            fmaxf(lengthSquared(a), lengthSquared(transportSum)), viscousRate.sum);
}

__global__ void packPositionsKernel(const float4* __restrict__ position, std::uint32_t n,
                                    Vec3* __restrict__ packed) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) packed[i] = xyz(position[i]);
}

}  // namespace

void launchIntegrate(const DeviceParticles& p, std::uint32_t n, float dt, const WcsphModel& model,
                     const TriangleCollider& faces, float runawaySpeedSquared, int substep,
                     StepControl* control, cudaStream_t stream) {
    if (n == 0) return;
    integrateKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(
        p.position, p.velocity, p.acceleration, p.transport, n, dt, model.constants.boundary, faces,
        model.domain, model.planar, runawaySpeedSquared, substep, control);
    FS_CUDA_CHECK_LAUNCH("integrateKernel");
}

void launchGatherByOrder(const std::uint32_t* order, std::uint32_t n, const DeviceParticles& from,
                         const DeviceParticles& to, cudaStream_t stream) {
    if (n == 0) return;
    gatherKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(
        order, n, from.position, from.velocity, from.id, to.position, to.velocity, to.id);
    FS_CUDA_CHECK_LAUNCH("gatherKernel");
}

void launchDensityPressure(const DeviceParticles& p, std::uint32_t n, const GridGeometry& grid,
                           const std::uint32_t* cellStart, const WcsphModel& model,
                           const DeviceWalls& walls, const StepControl* control,
                           cudaStream_t stream) {
    if (n == 0) return;
    densityPressureKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(
        p.position, n, grid, cellStart, model, walls, p.density, p.pressure, control);
    FS_CUDA_CHECK_LAUNCH("densityPressureKernel");
    if (p.gradientScale == nullptr) return;
    gradientScaleKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(
        p.position, p.density, n, grid, cellStart, model, walls, p.gradientScale, control);
    FS_CUDA_CHECK_LAUNCH("gradientScaleKernel");
}

void launchForces(const DeviceParticles& p, std::uint32_t n, const GridGeometry& grid,
                  const std::uint32_t* cellStart, const WcsphModel& model, const DeviceWalls& walls,
                  float3* motion, int substep, StepControl* control, cudaStream_t stream) {
    if (walls.count > 0) {
        wallPressureKernel<<<blocksFor(walls.count * wallPressureLanes), threadsPerBlock, 0,
                             stream>>>(walls, p.position, p.velocity, p.density, p.pressure, grid,
                                       cellStart, model, control);
        FS_CUDA_CHECK_LAUNCH("wallPressureKernel");
    }
    if (n == 0) return;
    forcesKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(
        p.position, p.velocity, p.density, p.pressure, p.gradientScale, n, grid, cellStart, model,
        walls, p.acceleration, p.transport, motion, substep, control);
    FS_CUDA_CHECK_LAUNCH("forcesKernel");
}

void launchPackPositions(const float4* position, std::uint32_t n, Vec3* packed,
                         cudaStream_t stream) {
    if (n == 0) return;
    packPositionsKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(position, n, packed);
    FS_CUDA_CHECK_LAUNCH("packPositionsKernel");
}

}  // namespace fluid
