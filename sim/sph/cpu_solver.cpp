// CPU backend of the SPH solver: the per-particle functions of sph_forces.h, box_boundary.h,
// equation_of_state.h and time_step_rule.h called from ThreadPool loops over cell-sorted arrays.
// The walls are either box_boundary.h's closed forms or boundary particles (WallParticles); the
// obstacles are boundary particles too, and their faces stop particles (triangle_collider.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/stop_request.h"
#include "sim/neighbors/neighbor_query.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/density_stats.h"
#include "sim/sph/dfsph_solver.h"
#include "sim/sph/failure_report.h"
#include "sim/sph/particle_fill.h"
#include "sim/sph/periodic_domain.h"
#include "sim/sph/solid_collision.h"
#include "sim/sph/solver.h"
#include "sim/sph/sph_constants.h"
#include "sim/sph/state_health.h"
#include "sim/sph/substep_schedule.h"
#include "sim/sph/wall_particles.h"

namespace fluid {

namespace {

// A speed this many times c0 means the weakly compressible model has broken down (runaway).
constexpr float runawaySpeedFactor = 20.0f;
// How this solver's failure messages begin (failure_report.h).
constexpr const char* solverName = "SPH simulation";

class CpuSolver final : public Solver {
  public:
    CpuSolver(const SphParams& params, int threadCount)
        : m_params(params),
          m_domain(PeriodicDomain::make(params.domain, params.periodic)),
          m_constants(deriveConstants(params)),
          m_pool(threadCount),
          m_grid(params.domain, m_constants.smoothingRadius, params.periodic),
          m_walls(params, m_constants, m_pool),
          m_obstacleFaces(params.obstacles, m_constants.smoothingRadius,
                          m_constants.boundary.margin, m_constants.boundary.restitution,
                          m_constants.boundary.walls, m_pool),
          m_state(initialParticles(params)) {
        for (Vec3& position : m_state.position) position = m_domain.wrap(position);
        const StateHealth health = refreshDerivedState();
        if (!health.ok()) failRun("the initial state is broken", health, 0.0);
        adoptHealth(health);
    }

    StepStats advance(double duration) override;
    double time() const override { return m_time; }
    const ParticleState& particles() override { return m_state; }
    float particleMass() const override { return m_constants.particleMass; }
    float smoothingRadius() const override { return m_constants.smoothingRadius; }

  private:
    StateHealth integrate(float dt);
    void sortByCell();
    void computeDensityAndPressure();
    void computeGradientScales();
    void computeWallPressures();
    float wallParticleDensity(const Vec3& xi) const;
    float wallGradientMomentTrace(const Vec3& xi) const;
    Vec3 wallParticleAcceleration(const FluidSample& self, float gradientScale,
                                  ViscousRate& viscousRate) const;
    StateHealth computeAccelerations();
    StateHealth refreshDerivedState();
    bool tryStep(float dt, StateHealth& failure);
    void adoptHealth(const StateHealth& health);
    [[noreturn]] void failRun(const std::string& what, const StateHealth& health, double dt) const;
    [[noreturn]] void failTimeStep(const std::string& what, double dt) const;

    SphParams m_params;
    PeriodicDomain m_domain;
    SphConstants m_constants;
    ThreadPool m_pool;
    UniformGrid m_grid;
    WallParticles m_walls;
    TriangleColliderData m_obstacleFaces;
    std::vector<float> m_wallPressure;  // Pa, of the current state
    // SphParams::correctKernelGradient's s_i of the current state; empty when that is off
    std::vector<float> m_gradientScale;
    std::vector<Vec3> m_wallVelocity;  // m/s, the no-slip extrapolation of the current state
    ParticleState m_state;
    std::vector<Vec3> m_acceleration;  // m/s², of the current state
    // m/s², the transport-velocity push of the current state; empty when that is off
    std::vector<Vec3> m_transportAcceleration;
    float m_maxSpeed = 0.0f;         // m/s, of the current state
    float m_maxAcceleration = 0.0f;  // m/s², of the current state
    float m_maxViscousRate = 0.0f;   // 1/s, of the current state (ViscousRate)
    double m_time = 0.0;             // s

    // The state before the running substep, restored when the substep fails.
    ParticleState m_saved;
    std::vector<Vec3> m_savedAcceleration;
    std::vector<Vec3> m_savedTransportAcceleration;
    std::vector<Vec3> m_scratchVectors;
    std::vector<std::uint32_t> m_scratchIds;
};

StepStats CpuSolver::advance(double duration) {
    requireValidDuration(duration);
    StepStats stats;
    const double endTime = m_time + duration;
    while (m_time < endTime) {
        throwIfStopRequested(m_time);
        const double stable =
            stableTimeStep(m_constants.timeStep, m_maxSpeed, m_maxAcceleration, m_maxViscousRate);
        const SubstepRefusal refusal = refuseSubstep(stats, m_params, stable);
        if (!refusal.what.empty()) failTimeStep(refusal.what, refusal.dt);
        StateHealth failure;
        const SubstepPlan step = takeSubstep(
            planSubstep(m_time, endTime, stable), m_params.minTimeStep,
            [&](const SubstepPlan& attempt) {
                return tryStep(static_cast<float>(attempt.dt), failure);
            },
            [&](double dt) { failRun(failure.problem, failure, dt); });
        m_time = step.lands ? endTime : m_time + step.dt;
        countSubstep(stats, step.dt);
        if (observesSubsteps()) {
            reportSubstep(substepStats(m_time, step.dt, m_maxSpeed, m_state.density,
                                       m_constants.equationOfState.restDensity));
        }
    }
    stats.maxSpeed = m_maxSpeed;
    fillDensityStats(stats, m_state.density, m_constants.equationOfState.restDensity);
    return stats;
}

bool CpuSolver::tryStep(float dt, StateHealth& failure) {
    m_saved.position = m_state.position;
    m_saved.velocity = m_state.velocity;
    m_saved.density = m_state.density;
    m_saved.pressure = m_state.pressure;
    m_saved.id = m_state.id;
    m_savedAcceleration = m_acceleration;
    m_savedTransportAcceleration = m_transportAcceleration;

    StateHealth health = integrate(dt);
    if (health.ok()) health = refreshDerivedState();
    if (health.ok()) {
        adoptHealth(health);
        return true;
    }
    m_state.position.swap(m_saved.position);
    m_state.velocity.swap(m_saved.velocity);
    m_state.density.swap(m_saved.density);
    m_state.pressure.swap(m_saved.pressure);
    m_state.id.swap(m_saved.id);
    m_acceleration.swap(m_savedAcceleration);
    m_transportAcceleration.swap(m_savedTransportAcceleration);
    failure = health;
    return false;
}

// Symplectic Euler: v += a·Δt, then x += v·Δt, then the box and the obstacles' faces and the
// periodic wrap; with the transport velocity on,
// x += (v + a_b·Δt)·Δt. A broken particle is reported at its position before the step, the last
// one known to be good.
StateHealth CpuSolver::integrate(float dt) {
    const bool transport = !m_transportAcceleration.empty();
    HealthReduction reduction;
    const float runawaySpeedSquared = runawaySpeedFactor * runawaySpeedFactor *
                                      m_constants.speedOfSound * m_constants.speedOfSound;
    const TriangleCollider faces = m_obstacleFaces.view();
    m_pool.parallelFor("sph integrate", m_state.size(), [&](std::size_t begin, std::size_t end) {
        StateHealth chunk;
        for (std::size_t i = begin; i < end; ++i) {
            Vec3 v = m_state.velocity[i] + m_acceleration[i] * dt;
            Vec3 advection = transport ? v + m_transportAcceleration[i] * dt : v;  // m/s
            if (m_params.planar) holdPlanar(v, advection);
            Vec3 x = m_state.position[i] + advection * dt;
            collideWithSolids(m_constants.boundary, faces, m_state.position[i], x, v);
            x = m_domain.wrap(x);  // after: the faces compare x with the position before
            const float speedSquared = lengthSquared(v);
            if (!isFinite(x) || !isFinite(v) || !(speedSquared <= runawaySpeedSquared)) {
                chunk.broken.add(m_saved.position[i]);
                chunk.problem = "non-finite or runaway velocity (over 20 c0)";
            }
            m_state.position[i] = x;
            m_state.velocity[i] = v;
        }
        reduction.merge(chunk);
    });
    return reduction.total();
}

void CpuSolver::sortByCell() {
    m_grid.build(m_state.position, m_pool);
    const std::vector<std::uint32_t>& order = m_grid.order();
    reorderByCell(m_state.position, order, m_scratchVectors, m_pool);
    reorderByCell(m_state.velocity, order, m_scratchVectors, m_pool);
    reorderByCell(m_state.id, order, m_scratchIds, m_pool);
}

void CpuSolver::computeDensityAndPressure() {
    const std::size_t n = m_state.size();
    m_state.density.resize(n);
    m_state.pressure.resize(n);
    const GridGeometry& grid = m_grid.geometry();
    const std::uint32_t* cellStart = m_grid.cellStart().data();
    const Vec3* position = m_state.position.data();
    const SphConstants& c = m_constants;
    m_pool.parallelFor("sph density", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3 xi = position[i];
            float density = 0.0f;
            forEachNeighborCandidate(grid, cellStart, xi, [&](std::uint32_t j) {
                const float r2 = lengthSquared(m_domain.difference(xi, position[j]));
                if (r2 < c.forces.kernels.h2) density += densityContribution(c.forces, r2);
            });
            // The walls' closed form or particles, and the obstacles' particles.
            if (m_params.boundaryModel == BoundaryModel::AnalyticWalls)
                density +=
                    boxWallDensity(c.boundary, c.forces.kernels, c.equationOfState.restDensity, xi);
            density += wallParticleDensity(xi);
            m_state.density[i] = density;
            m_state.pressure[i] = taitPressure(c.equationOfState, density);
        }
    });
}

// SphParams::correctKernelGradient: s_i = 3 / tr(Σ_j V_j·(x_j − x_i) ⊗ ∇W_ij), V_j = m/ρ_j.
void CpuSolver::computeGradientScales() {
    if (!m_params.correctKernelGradient) return;
    const std::size_t n = m_state.size();
    m_gradientScale.resize(n);
    const GridGeometry& grid = m_grid.geometry();
    const std::uint32_t* cellStart = m_grid.cellStart().data();
    const ParticleState& s = m_state;
    const SphKernels& k = m_constants.forces.kernels;
    const float mass = m_constants.particleMass;
    m_pool.parallelFor("sph gradient scale", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3 xi = s.position[i];
            float trace = wallGradientMomentTrace(xi);
            forEachNeighborCandidate(grid, cellStart, xi, [&](std::uint32_t j) {
                const Vec3 r = m_domain.difference(xi, s.position[j]);
                const float r2 = lengthSquared(r);
                if (r2 < k.h2 && j != i)
                    trace += gradientMomentTrace(k, mass / s.density[j], r, r2);
            });
            m_gradientScale[i] = gradientScaleFromTrace(trace);
        }
    });
}

float CpuSolver::wallGradientMomentTrace(const Vec3& xi) const {
    if (m_walls.empty()) return 0.0f;
    const SphKernels& k = m_constants.forces.kernels;
    const float restDensity = m_constants.equationOfState.restDensity;
    const std::vector<Vec3>& position = m_walls.position();
    const std::vector<float>& mass = m_walls.mass();
    float trace = 0.0f;
    forEachNeighborCandidate(m_walls.grid().geometry(), m_walls.grid().cellStart().data(), xi,
                             [&](std::uint32_t b) {
                                 const Vec3 r = m_domain.difference(xi, position[b]);
                                 const float r2 = lengthSquared(r);
                                 if (r2 < k.h2)
                                     trace += gradientMomentTrace(k, mass[b] / restDensity, r, r2);
                             });
    return trace;
}

void CpuSolver::computeWallPressures() {
    const std::size_t count = m_walls.size();
    m_wallPressure.resize(count);
    m_wallVelocity.resize(count);
    const GridGeometry& grid = m_grid.geometry();
    const std::uint32_t* cellStart = m_grid.cellStart().data();
    const ParticleState& s = m_state;
    const SphConstants& c = m_constants;
    m_pool.parallelFor("sph wall pressure", count, [&](std::size_t begin, std::size_t end) {
        for (std::size_t b = begin; b < end; ++b) {
            const Vec3 xb = m_walls.position()[b];
            WallPressureSum sum;
            forEachNeighborCandidate(grid, cellStart, xb, [&](std::uint32_t f) {
                const Vec3 toBoundary = m_domain.difference(xb, s.position[f]);
                const float r2 = lengthSquared(toBoundary);
                if (r2 >= c.forces.kernels.h2) return;
                const FluidSample fluid{s.position[f], s.velocity[f], s.density[f], s.pressure[f]};
                sum.add(c.forces.kernels, c.gravity, fluid, toBoundary, r2);
            });
            m_wallPressure[b] = sum.pressure();
            m_wallVelocity[b] = sum.noSlipVelocity();
        }
    });
}

float CpuSolver::wallParticleDensity(const Vec3& xi) const {
    if (m_walls.empty()) return 0.0f;
    const ForceModel& model = m_constants.forces;
    const std::vector<Vec3>& position = m_walls.position();
    const std::vector<float>& mass = m_walls.mass();
    float density = 0.0f;  // kg/m³
    forEachNeighborCandidate(
        m_walls.grid().geometry(), m_walls.grid().cellStart().data(), xi, [&](std::uint32_t b) {
            const float r2 = lengthSquared(m_domain.difference(xi, position[b]));
            if (r2 < model.kernels.h2) density += mass[b] * densityKernel(model.kernels, r2);
        });
    return density;
}

Vec3 CpuSolver::wallParticleAcceleration(const FluidSample& self, float gradientScale,
                                         ViscousRate& viscousRate) const {
    if (m_walls.empty()) return {};
    const ForceModel& model = m_constants.forces;
    const std::vector<Vec3>& position = m_walls.position();
    const std::vector<float>& mass = m_walls.mass();
    Vec3 sum;
    forEachNeighborCandidate(m_walls.grid().geometry(), m_walls.grid().cellStart().data(),
                             self.position, [&](std::uint32_t b) {
                                 const Vec3 r = m_domain.difference(self.position, position[b]);
                                 const float r2 = lengthSquared(r);
                                 if (r2 >= model.kernels.h2) return;
                                 sum += boundaryPairAcceleration(
                                     model, self, mass[b], m_wallPressure[b], m_wallVelocity[b], r,
                                     r2, gradientScale, viscousRate);
                             });
    return sum;
}

StateHealth CpuSolver::computeAccelerations() {
    const std::size_t n = m_state.size();
    m_acceleration.resize(n);
    const float transportPressure = m_params.transportVelocityPressure;  // Pa
    const bool transport = transportPressure > 0.0f;
    m_transportAcceleration.resize(transport ? n : 0);
    const GridGeometry& grid = m_grid.geometry();
    const std::uint32_t* cellStart = m_grid.cellStart().data();
    const ParticleState& s = m_state;
    const SphConstants& c = m_constants;
    // Morris viscosity at the free-slip analytic walls sums over mirror images as well
    // (freeSlipMirrorViscosity); Müller's operator and the boundary particles are left as they are.
    const bool mirrorWalls =
        c.forces.morrisViscosity && m_params.boundaryModel == BoundaryModel::AnalyticWalls;
    const Aabb& walls = c.boundary.walls;  // m, ±∞ on periodic axes
    const auto gradientScale = [&](std::size_t i) {
        return m_params.correctKernelGradient ? m_gradientScale[i] : 1.0f;
    };
    HealthReduction reduction;
    m_pool.parallelFor("sph forces", n, [&](std::size_t begin, std::size_t end) {
        StateHealth chunk;
        for (std::size_t i = begin; i < end; ++i) {
            const FluidSample self{s.position[i], s.velocity[i], s.density[i], s.pressure[i]};
            const FreeSlipMirrors mirrors =
                mirrorWalls ? FreeSlipMirrors::near(walls, self.position, c.forces.kernels.h)
                            : FreeSlipMirrors{};
            Vec3 pairSum, transportSum;
            ViscousRate viscousRate;
            forEachNeighborCandidate(grid, cellStart, self.position, [&](std::uint32_t j) {
                const Vec3 r = m_domain.difference(self.position, s.position[j]);
                const float r2 = lengthSquared(r);
                if (r2 >= c.forces.kernels.h2) return;
                const FluidSample other{s.position[j], s.velocity[j], s.density[j], s.pressure[j]};
                for (int m = 0; m < mirrors.count; ++m)
                    pairSum += freeSlipMirrorViscosity(c.forces, self, other, mirrors.axis[m],
                                                       mirrors.plane[m], viscousRate);
                if (j == i) return;
                const float pairScale = 0.5f * (gradientScale(i) + gradientScale(j));
                pairSum += pairAcceleration(c.forces, self, other, r, r2, pairScale, viscousRate);
                if (transport)
                    transportSum +=
                        transportPairAcceleration(c.forces, transportPressure, self, other, r, r2);
            });
            if (transport) {
                // Along periodic axes only: a wall's closed form (or particles) does not balance
                // the push on the rest lattice, and at p_t ≫ p the fluid then sloshes against it
                // (in the Taylor–Green slab, 1.2 m/s RMS across the z walls at U = 1 m/s).
                transportSum = m_domain.alongPeriodicAxes(transportSum);
                m_transportAcceleration[i] = transportSum;
                if (!isFinite(transportSum)) {
                    chunk.broken.add(self.position);
                    chunk.problem = "non-finite transport-velocity acceleration";
                }
            }
            Vec3 wall = wallParticleAcceleration(self, gradientScale(i), viscousRate);
            if (m_params.boundaryModel == BoundaryModel::AnalyticWalls)
                wall += boxWallPressureAcceleration(c.boundary, c.forces.kernels,
                                                    c.equationOfState.restDensity, self.position,
                                                    self.pressure, self.density);
            const Vec3 a = particleAcceleration(pairSum, wall, c.gravity);
            m_acceleration[i] = a;
            if (!isFinite(a) || !std::isfinite(self.density) || !std::isfinite(self.pressure)) {
                chunk.broken.add(self.position);
                chunk.problem = "non-finite density, pressure or acceleration";
                continue;
            }
            chunk.maxSpeedSquared = std::max(chunk.maxSpeedSquared, lengthSquared(self.velocity));
            chunk.maxAccelerationSquared = std::max(chunk.maxAccelerationSquared, lengthSquared(a));
            chunk.maxViscousRate = std::max(chunk.maxViscousRate, viscousRate.sum);
            // The push moves particles as an acceleration would, so it bounds Δt the same way.
            if (transport)
                chunk.maxAccelerationSquared =
                    std::max(chunk.maxAccelerationSquared, lengthSquared(transportSum));
        }
        reduction.merge(chunk);
    });
    return reduction.total();
}

StateHealth CpuSolver::refreshDerivedState() {
    sortByCell();
    computeDensityAndPressure();
    computeGradientScales();
    computeWallPressures();
    return computeAccelerations();
}

void CpuSolver::adoptHealth(const StateHealth& health) {
    m_maxSpeed = std::sqrt(health.maxSpeedSquared);
    m_maxAcceleration = std::sqrt(health.maxAccelerationSquared);
    m_maxViscousRate = health.maxViscousRate;
}

void CpuSolver::failRun(const std::string& what, const StateHealth& health, double dt) const {
    throwBrokenState(solverName, m_time, what, health.broken, m_grid.geometry(), dt);
}

void CpuSolver::failTimeStep(const std::string& what, double dt) const {
    // The fastest and the most accelerated particle set the step; report where they are.
    const FailureRegion region =
        stepCulpritRegion(m_state.position, m_state.velocity, m_acceleration);
    throwTimeStepRefused(
        solverName, m_time, what, dt,
        {m_params.minTimeStep, m_constants.speedOfSound, m_maxSpeed, m_maxAcceleration}, region,
        m_grid.geometry());
}

}  // namespace

std::unique_ptr<Solver> makeCpuSolver(const SphParams& params, int threadCount) {
    if (!(params.transportVelocityPressure >= 0.0f) ||
        !std::isfinite(params.transportVelocityPressure)) {
        throw std::runtime_error("SPH parameters: transportVelocityPressure must be >= 0 Pa");
    }
    if (params.method == PressureSolver::Dfsph) return makeCpuDfsphSolver(params, threadCount);
    return std::make_unique<CpuSolver>(params, threadCount);
}

}  // namespace fluid
