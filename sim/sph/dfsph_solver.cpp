// CPU backend of DFSPH: the per-particle functions of dfsph_math.h called from ThreadPool loops
// over cell-sorted arrays, with the box walls as boundary particles (boundary_particles.h). A
// substep, starting from a divergence-free state with neighbour lists, density, α and
// non-pressure accelerations known: Δt from the CFL condition, predict v* = v + Δt·a_nonpressure,
// constant-density solve, x += Δt·v, box clamp; then at the new positions: neighbour lists (with
// m·∇W of every fluid pair and of every fluid-boundary pair, which all sweeps of both solves
// reuse; the boundary particles near the fluid get the transposed lists), density, α,
// divergence-free solve, non-pressure accelerations. Across a periodic axis neighbours are found
// by the minimum image and particles wrap; that axis has no walls.
#include "sim/sph/dfsph_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/stop_request.h"
#include "sim/neighbors/neighbor_query.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/obstacles/obstacle_samples.h"
#include "sim/sph/boundary_particles.h"
#include "sim/sph/density_stats.h"
#include "sim/sph/dfsph_math.h"
#include "sim/sph/dfsph_setup.h"
#include "sim/sph/dfsph_solve_result.h"
#include "sim/sph/failure_report.h"
#include "sim/sph/particle_fill.h"
#include "sim/sph/solid_collision.h"
#include "sim/sph/sph_constants.h"
#include "sim/sph/state_health.h"
#include "sim/sph/substep_schedule.h"

namespace fluid {

namespace {

// A speed this many times the reference c0 (10·sqrt(2gH)) means the solve has broken down.
constexpr float runawaySpeedFactor = 20.0f;
// How this solver's failure messages begin (failure_report.h).
constexpr const char* solverName = "SPH simulation (DFSPH)";
// Error sums add fixed chunks of particles in index order, so they do not depend on how the
// thread pool splits the loop.
constexpr std::size_t sumChunkSize = 4096;

// Particles per chunk of the neighbour scan (see computeDensityAndFactor).
constexpr std::size_t neighbourChunkSize = 256;

// The neighbour rows of one chunk of particles, back to back.
struct NeighbourRows {
    std::vector<std::uint32_t> neighbour;
    std::vector<Vec3> massGradient;  // kg/m⁴
    // The boundary particles within h: index, m·∇W_ib (kg/m⁴) and m·W_ib (kg/m³, the density the
    // fluid particle gives the boundary particle).
    std::vector<std::uint32_t> boundary;
    std::vector<Vec3> boundaryMassGradient;
    std::vector<float> boundaryDensity;
    std::vector<std::uint32_t> kept;  // scratch of the scan: the candidates within h
};

// One row of the transposed fluid-boundary lists: a fluid particle next to a boundary particle.
struct BoundaryPair {
    std::uint32_t fluid = 0;
    Vec3 massGradient;     // kg/m⁴, m·∇W_ib for r = x_i − x_b
    float density = 0.0f;  // kg/m³, m·W_ib
};

double chunkedSum(const std::vector<float>& values, std::vector<double>& partial,
                  ThreadPool& pool) {
    const std::size_t chunks = (values.size() + sumChunkSize - 1) / sumChunkSize;
    partial.assign(chunks, 0.0);
    pool.parallelFor("dfsph error sum", chunks, [&](std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c) {
            const std::size_t last = std::min(values.size(), (c + 1) * sumChunkSize);
            double sum = 0.0;
            for (std::size_t i = c * sumChunkSize; i < last; ++i) sum += values[i];
            partial[c] = sum;
        }
    });
    double total = 0.0;
    for (const double sum : partial) total += sum;
    return total;
}

class DfsphSolver final : public Solver {
  public:
    DfsphSolver(const SphParams& params, int threadCount)
        : m_params(params),
          m_constants(deriveConstants(params)),
          m_model(makeDfsphModel(params, m_constants)),
          m_pool(threadCount),
          m_grid(params.domain, m_constants.smoothingRadius, params.periodic),
          m_boundary(sceneBoundaryParticles(params, true, m_constants.smoothingRadius, m_pool)),
          m_boundaryGrid(boundaryGridBox(params.domain, m_boundary), m_constants.smoothingRadius,
                         params.periodic),
          m_state(initialParticles(params)),
          m_obstacleFaces(params.obstacles, m_constants.smoothingRadius,
                          m_constants.boundary.margin, m_constants.boundary.restitution,
                          m_constants.boundary.walls, m_pool) {
        m_boundaryGrid.build(m_boundary.position, m_pool);
        reorderByCell(m_boundary.position, m_boundaryGrid.order(), m_scratchVectors, m_pool);
        reorderByCell(m_boundary.volume, m_boundaryGrid.order(), m_scratchFloats, m_pool);
        reorderByCell(m_boundary.normal, m_boundaryGrid.order(), m_scratchVectors, m_pool);
        m_boundarySelfDensity = boundarySelfDensity(m_boundary, m_boundaryGrid, m_model, m_pool);
        m_boundaryPressure.assign(m_boundary.size(), 0.0f);
        m_activeIndex.assign(m_boundary.size(), noActiveIndex);
        SolveResult divergence;
        const StateHealth health = refreshDerivedState(divergence);
        if (!health.ok()) failRun("the initial state is broken", health, 0.0);
        adoptHealth(health);
    }

    StepStats advance(double duration) override;
    double time() const override { return m_time; }
    const ParticleState& particles() override { return m_state; }
    float particleMass() const override { return m_model.particleMass; }
    float smoothingRadius() const override { return m_constants.smoothingRadius; }

  private:
    enum class Constraint { Divergence, Density };

    bool tryStep(const SubstepPlan& attempt, StateHealth& failure, SolveResult& density,
                 SolveResult& divergence);
    StateHealth refreshDerivedState(SolveResult& divergence);
    void sortByCell();
    void computeDensityAndFactor();
    void computeBoundaryRows();
    void computeGradientCorrection();
    void computeWallVelocities();
    StateHealth computeNonPressureAccelerations();
    SolveResult solve(Constraint constraint, float dt);
    float computeResiduals(Constraint constraint, float dt, float weight);
    void applyStiffnessIncrements(Constraint constraint);
    void reportPressure();
    StateHealth integrate(float dt);
    void restoreSavedState();
    void adoptHealth(const StateHealth& health);
    [[noreturn]] void failRun(const std::string& what, const StateHealth& health, double dt) const;
    [[noreturn]] void failTimeStep(const std::string& what, double dt) const;

    SphParams m_params;
    SphConstants m_constants;
    DfsphModel m_model;
    ThreadPool m_pool;
    UniformGrid m_grid;
    BoundaryParticles m_boundary;  // cell-sorted in m_boundaryGrid
    UniformGrid m_boundaryGrid;
    ParticleState m_state;
    TriangleColliderData m_obstacleFaces;
    // Fluid neighbours j ≠ i within h of the current positions, compressed rows: particle i owns
    // [m_neighbourStart[i], m_neighbourStart[i + 1]) of m_neighbour and of m_massGradient (m·∇W_ij,
    // kg/m⁴).
    std::vector<std::uint32_t> m_neighbourStart;
    std::vector<std::uint32_t> m_neighbour;
    std::vector<Vec3> m_massGradient;
    std::vector<NeighbourRows> m_chunkRows;  // where the scan writes the rows first
    // The boundary particles within h of fluid particle i, as above: [m_boundaryRowStart[i],
    // m_boundaryRowStart[i + 1]) of m_boundaryNeighbour (indices into m_active) and of
    // m_boundaryMassGradient (m·∇W_ib, kg/m⁴).
    std::vector<std::uint32_t> m_boundaryRowStart;
    std::vector<BoundaryGradientLengths> m_boundaryGradientLengths;  // per fluid particle
    std::vector<std::uint32_t> m_boundaryNeighbour;
    std::vector<Vec3> m_boundaryMassGradient;
    std::vector<float> m_boundaryPairDensity;  // m·W_ib, kg/m³
    // The boundary particles with fluid within h ("active"): their indices and, transposed, their
    // fluid neighbours, active particle a owning [m_activeStart[a], m_activeStart[a + 1]) of
    // m_activePairs.
    static constexpr std::uint32_t noActiveIndex = 0xffffffffu;
    std::vector<std::uint32_t> m_active;
    std::vector<std::uint32_t> m_activeIndex;  // per boundary particle, its a or noActiveIndex
    std::vector<std::uint32_t> m_activeStart;
    std::vector<BoundaryPair> m_activePairs;
    std::vector<float> m_boundarySelfDensity;  // per boundary particle, kg/m³ (see above)
    std::vector<Vec3> m_activeWallVelocity;    // per active boundary particle, no-slip v_b, m/s
    std::vector<float> m_boundaryPressure;     // per boundary particle, Pa: the warm start
    std::vector<float> m_savedBoundaryPressure;
    std::vector<float> m_savedWarmStartPressure;
    // Per active boundary particle.
    std::vector<float> m_activeDensity;            // kg/m³, ρ_b
    std::vector<float> m_activeFactor;             // α_b, m⁸/kg²
    std::vector<float> m_activeDivergenceFactor;   // α_b of the divergence solve (normal part)
    std::vector<std::uint8_t> m_activeJoins;       // 1 = enough neighbours for the divergence solve
    std::vector<float> m_activeStiffness;          // s_b, m⁵/(kg·s), total so far
    std::vector<float> m_activeIncrement;          // s_b of this sweep
    std::vector<float> m_previousIncrement;        // the last sweep's, for the Chebyshev step
    std::vector<float> m_activePreviousIncrement;  // the same per active boundary particle
    // Per particle, of the current positions.
    std::vector<float> m_factor;                  // α, m⁸/kg²
    std::vector<Vec3> m_wallGradient;             // ∇f_wall of the boundary particles, 1/m
    std::vector<float> m_pressureScale;           // solved over physical pressure (dfsph_math.h)
    std::vector<std::uint8_t> m_joinsDivergence;  // 1 = enough neighbours for that solve
    // Per particle: the density solve's pressure (Pa), read by reportPressure only (not kept in
    // cell order), and that over its scale, which warm-starts the next solve (the new positions'
    // scale converts it back).
    std::vector<float> m_solvedPressure;
    std::vector<float> m_warmStartPressure;
    std::vector<Vec3> m_nonPressureAcceleration;  // m/s², viscosity + gravity
    // DfsphModel::closedDomain only, of the current positions: L_i per particle; per row entry
    // L_i·m∇W_ij, what the solves' divergence reads in place of m_massGradient, and L_j·m∇W_ij,
    // the neighbour's share of the velocity change (correctedPressureVelocityChange).
    std::vector<GradientCorrection> m_gradientCorrection;
    std::vector<Vec3> m_correctedGradient;
    std::vector<Vec3> m_neighbourCorrectedGradient;
    float m_densityTarget = 0.0f;  // kg/m³, of the running density solve
    // Per particle, of the running solve.
    std::vector<float> m_stiffness;  // s, m⁵/(kg·s), total so far
    std::vector<float> m_increment;  // s of this sweep
    std::vector<float> m_residual;   // |residual rate| as counted by the error, kg/(m³·s)
    std::vector<double> m_partialSums;
    float m_maxSpeed = 0.0f;         // m/s, of the current state
    float m_maxAcceleration = 0.0f;  // m/s², non-pressure, of the current state
    float m_maxViscousRate = 0.0f;   // 1/s, of the current state (ViscousRate)
    double m_time = 0.0;             // s

    // The state before the running substep, restored when the substep fails.
    ParticleState m_saved;
    std::vector<Vec3> m_scratchVectors;
    std::vector<float> m_scratchFloats;
    std::vector<std::uint32_t> m_scratchIds;
};

StepStats DfsphSolver::advance(double duration) {
    requireValidDuration(duration);
    StepStats stats;
    const double endTime = m_time + duration;
    while (m_time < endTime) {
        throwIfStopRequested(m_time);
        const double stable = dfsphSubstepBound(m_model, m_constants.timeStep, m_maxSpeed,
                                                m_maxAcceleration, m_maxViscousRate);
        const SubstepRefusal refusal = refuseSubstep(stats, m_params, stable);
        if (!refusal.what.empty()) failTimeStep(refusal.what, refusal.dt);
        StateHealth failure;
        SolveResult density, divergence;
        const SubstepPlan step = takeSubstep(
            planSubstep(m_time, endTime, stable), m_params.minTimeStep,
            [&](const SubstepPlan& attempt) {
                return tryStep(attempt, failure, density, divergence);
            },
            [&](double dt) { failRun(failure.problem, failure, dt); });
        const double dt = step.dt;
        m_time = step.lands ? endTime : m_time + dt;
        countSubstep(stats, dt);
        countSolves(stats, density, divergence);
        if (observesSubsteps()) {  // --stats (solver.h); a pass over the particles, so only then
            SubstepStats substep =
                substepStats(m_time, dt, m_maxSpeed, m_state.density, m_model.restDensity);
            recordSolves(substep, density, divergence);
            reportSubstep(substep);
        }
    }
    stats.maxSpeed = m_maxSpeed;
    fillDensityStats(stats, m_state.density, m_model.restDensity);
    return stats;
}

bool DfsphSolver::tryStep(const SubstepPlan& attempt, StateHealth& failure, SolveResult& density,
                          SolveResult& divergence) {
    const float dt = static_cast<float>(attempt.dt);
    m_saved.position = m_state.position;
    m_saved.velocity = m_state.velocity;
    m_saved.pressure = m_state.pressure;
    m_saved.id = m_state.id;
    m_savedBoundaryPressure = m_boundaryPressure;
    m_savedWarmStartPressure = m_warmStartPressure;

    m_pool.parallelFor("dfsph predict velocity", m_state.size(),
                       [&](std::size_t begin, std::size_t end) {
                           for (std::size_t i = begin; i < end; ++i)
                               m_state.velocity[i] += m_nonPressureAcceleration[i] * dt;
                       });
    density = solve(Constraint::Density, dt);
    // Only the frame's end state is read (particles()), and a step that does not land is
    // followed by one that does: a pass over every pair saved on all other substeps.
    if (attempt.lands) reportPressure();
    StateHealth health = integrate(dt);
    if (health.ok()) health = refreshDerivedState(divergence);
    if (health.ok()) {
        adoptHealth(health);
        return true;
    }
    restoreSavedState();
    failure = health;
    return false;
}

// The saved arrays are in cell order already, so the grid build leaves them in place and the
// derived state comes out as it was (the divergence solve already ran on these velocities).
void DfsphSolver::restoreSavedState() {
    m_state.position.swap(m_saved.position);
    m_state.velocity.swap(m_saved.velocity);
    m_state.pressure.swap(m_saved.pressure);
    m_state.id.swap(m_saved.id);
    m_boundaryPressure.swap(m_savedBoundaryPressure);
    m_warmStartPressure.swap(m_savedWarmStartPressure);
    m_grid.build(m_state.position, m_pool);
    computeDensityAndFactor();
    computeNonPressureAccelerations();
}

StateHealth DfsphSolver::refreshDerivedState(SolveResult& divergence) {
    sortByCell();
    computeDensityAndFactor();
    divergence = solve(Constraint::Divergence, 0.0f);
    return computeNonPressureAccelerations();
}

void DfsphSolver::sortByCell() {
    m_grid.build(m_state.position, m_pool);
    const std::vector<std::uint32_t>& order = m_grid.order();
    reorderByCell(m_state.position, order, m_scratchVectors, m_pool);
    reorderByCell(m_state.velocity, order, m_scratchVectors, m_pool);
    reorderByCell(m_state.pressure, order, m_scratchFloats, m_pool);
    reorderByCell(m_warmStartPressure, order, m_scratchFloats, m_pool);
    reorderByCell(m_state.id, order, m_scratchIds, m_pool);
}

// One scan of the grid finds each particle's neighbours and everything summed over them:
// density (fluid and boundary particles), α and the boundary gradient. The rows are written into
// fixed chunks of particles (so their place does not depend on the thread count), then copied
// into the flat arrays once the offsets are known: a copy is cheaper than a second scan.
void DfsphSolver::computeDensityAndFactor() {
    const std::size_t n = m_state.size();
    m_state.density.resize(n);
    m_state.pressure.resize(n, 0.0f);
    m_warmStartPressure.resize(n, 0.0f);
    m_factor.resize(n);
    m_wallGradient.resize(n);
    m_pressureScale.resize(n);
    m_joinsDivergence.resize(n);
    m_neighbourStart.resize(n + 1);
    m_boundaryRowStart.resize(n + 1);
    m_boundaryGradientLengths.resize(n);
    const std::size_t chunks = (n + neighbourChunkSize - 1) / neighbourChunkSize;
    if (m_chunkRows.size() < chunks) m_chunkRows.resize(chunks);
    const GridGeometry& grid = m_grid.geometry();
    const std::uint32_t* cellStart = m_grid.cellStart().data();
    const GridGeometry& boundaryGrid = m_boundaryGrid.geometry();
    const std::uint32_t* boundaryCellStart = m_boundaryGrid.cellStart().data();
    const Vec3* position = m_state.position.data();
    const Vec3* boundaryPosition = m_boundary.position.data();
    const float* boundaryVolume = m_boundary.volume.data();
    const Vec3* boundaryNormal = m_boundary.normal.data();
    const DfsphModel& model = m_model;
    // The scan is the hottest loop outside the solves: without periodic axes it takes the plain
    // difference, which the minimum image's per-axis tests made 14 % slower (perf, bench_sph).
    const auto scan = [&](const auto& difference) {
        m_pool.parallelFor(
            "dfsph neighbours, density and factor", chunks,
            [&](std::size_t cBegin, std::size_t cEnd) {
                for (std::size_t c = cBegin; c < cEnd; ++c) {
                    NeighbourRows& rows = m_chunkRows[c];
                    rows.neighbour.clear();
                    rows.massGradient.clear();
                    rows.boundary.clear();
                    rows.boundaryMassGradient.clear();
                    rows.boundaryDensity.clear();
                    const std::size_t last = std::min(n, (c + 1) * neighbourChunkSize);
                    for (std::size_t i = c * neighbourChunkSize; i < last; ++i) {
                        const Vec3 xi = position[i];
                        // Branch-free compaction of the candidates within h (most are not, and a
                        // branch per candidate mispredicts), then the sums over those kept.
                        std::vector<std::uint32_t>& kept = rows.kept;
                        std::size_t keptCount = 0;
                        forEachNeighborCandidate(grid, cellStart, xi, [&](std::uint32_t j) {
                            if (keptCount == kept.size()) kept.resize(2 * kept.size() + 64);
                            kept[keptCount] = j;
                            const float r2 = lengthSquared(difference(xi, position[j]));
                            keptCount +=
                                static_cast<std::size_t>((r2 < model.kernels.h2) & (j != i));
                        });
                        float density = dfsphDensityContribution(model, 0.0f);
                        float momentTrace = 0.0f;
                        FactorSum sum;
                        for (std::size_t k = 0; k < keptCount; ++k) {
                            const std::uint32_t j = kept[k];
                            const Vec3 r = difference(xi, position[j]);
                            const float r2 = lengthSquared(r);
                            density += dfsphDensityContribution(model, std::sqrt(r2));
                            const Vec3 g = massGradient(model, r, r2);
                            momentTrace += momentTraceShare(r, g, 1.0f / model.restDensity);
                            addFactorNeighbour(sum, g);
                            rows.neighbour.push_back(j);
                            rows.massGradient.push_back(g);
                        }
                        BoundaryFraction wall;
                        BoundaryGradientLengths boundaryLengths;
                        std::uint32_t boundaryCount = 0;
                        if (!m_boundary.position.empty()) {
                            forEachNeighborCandidate(
                                boundaryGrid, boundaryCellStart, xi, [&](std::uint32_t b) {
                                    const Vec3 r = difference(xi, boundaryPosition[b]);
                                    const float r2 = lengthSquared(r);
                                    if (r2 >= model.kernels.h2) return;
                                    addBoundaryNeighbour(model, wall, r, r2, boundaryVolume[b]);
                                    const Vec3 gb = massGradient(model, r, r2);
                                    momentTrace += momentTraceShare(
                                        r, gb, boundaryVolume[b] / model.particleMass);
                                    rows.boundary.push_back(b);
                                    rows.boundaryMassGradient.push_back(gb);
                                    rows.boundaryDensity.push_back(
                                        dfsphDensityContribution(model, std::sqrt(r2)));
                                    addBoundaryGradientLength(boundaryLengths, gb,
                                                              boundaryNormal[b]);
                                    ++boundaryCount;
                                });
                        }
                        m_boundaryRowStart[i + 1] = boundaryCount;
                        m_boundaryGradientLengths[i] = boundaryLengths;
                        m_neighbourStart[i + 1] = static_cast<std::uint32_t>(sum.neighbours);
                        m_state.density[i] = density + model.restDensity * wall.value;
                        m_wallGradient[i] = wall.gradient;
                        m_pressureScale[i] = solvedPressureScale(momentTrace);
                        m_factor[i] = dfsphFactor(model, sum, wall.gradient);
                        m_joinsDivergence[i] =
                            joinsDivergenceSolve(model, sum.neighbours, wall.value);
                    }
                }
            },
            LoopGrain::Batch);
    };
    if (model.domain.any()) {
        scan([&model](const Vec3& a, const Vec3& b) { return model.domain.difference(a, b); });
    } else {
        scan([](const Vec3& a, const Vec3& b) { return a - b; });
    }
    m_neighbourStart[0] = 0;
    m_boundaryRowStart[0] = 0;
    for (std::size_t i = 0; i < n; ++i) {
        m_neighbourStart[i + 1] += m_neighbourStart[i];
        m_boundaryRowStart[i + 1] += m_boundaryRowStart[i];
    }
    m_neighbour.resize(m_neighbourStart[n]);
    m_massGradient.resize(m_neighbourStart[n]);
    m_boundaryNeighbour.resize(m_boundaryRowStart[n]);
    m_boundaryMassGradient.resize(m_boundaryRowStart[n]);
    m_boundaryPairDensity.resize(m_boundaryRowStart[n]);
    m_pool.parallelFor(
        "dfsph neighbour copy", chunks,
        [&](std::size_t cBegin, std::size_t cEnd) {
            for (std::size_t c = cBegin; c < cEnd; ++c) {
                const NeighbourRows& rows = m_chunkRows[c];
                const std::uint32_t offset = m_neighbourStart[c * neighbourChunkSize];
                std::copy(rows.neighbour.begin(), rows.neighbour.end(),
                          m_neighbour.begin() + offset);
                std::copy(rows.massGradient.begin(), rows.massGradient.end(),
                          m_massGradient.begin() + offset);
                const std::uint32_t boundaryOffset = m_boundaryRowStart[c * neighbourChunkSize];
                std::copy(rows.boundary.begin(), rows.boundary.end(),
                          m_boundaryNeighbour.begin() + boundaryOffset);
                std::copy(rows.boundaryMassGradient.begin(), rows.boundaryMassGradient.end(),
                          m_boundaryMassGradient.begin() + boundaryOffset);
                std::copy(rows.boundaryDensity.begin(), rows.boundaryDensity.end(),
                          m_boundaryPairDensity.begin() + boundaryOffset);
            }
        },
        LoopGrain::Batch);
    if (m_model.closedDomain) computeGradientCorrection();
    computeBoundaryRows();
}

// DfsphModel::closedDomain: L_i, the corrected row gradients (L_i·m∇W_ij, and L_j·m∇W_ij once
// every L is known) and α from the first (dfsph_math.h). A closed domain has no walls, so the
// wall gradient in α is zero.
void DfsphSolver::computeGradientCorrection() {
    const std::size_t n = m_state.size();
    m_gradientCorrection.resize(n);
    m_correctedGradient.resize(m_massGradient.size());
    m_pool.parallelFor("dfsph gradient correction", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            MomentMatrix moment;
            for (std::uint32_t k = m_neighbourStart[i]; k < m_neighbourStart[i + 1]; ++k) {
                const std::uint32_t j = m_neighbour[k];
                const Vec3 r = m_model.domain.difference(m_state.position[i], m_state.position[j]);
                addMomentNeighbour(moment, m_massGradient[k], r, m_state.density[j]);
            }
            const GradientCorrection L = invertMoment(moment);
            m_gradientCorrection[i] = L;
            FactorSum sum;
            for (std::uint32_t k = m_neighbourStart[i]; k < m_neighbourStart[i + 1]; ++k) {
                m_correctedGradient[k] = corrected(L, m_massGradient[k]);
                addFactorNeighbour(sum, m_correctedGradient[k]);
            }
            m_factor[i] = dfsphFactor(m_model, sum, m_wallGradient[i]);
        }
    });
    m_neighbourCorrectedGradient.resize(m_massGradient.size());
    m_pool.parallelFor("dfsph neighbour correction", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            for (std::uint32_t k = m_neighbourStart[i]; k < m_neighbourStart[i + 1]; ++k) {
                m_neighbourCorrectedGradient[k] =
                    corrected(m_gradientCorrection[m_neighbour[k]], m_massGradient[k]);
            }
        }
    });
}

// The active boundary particles, their transposed rows, density and α. One serial pass in
// fluid order (a counting sort), so the rows and the density sums do not depend on the thread
// count; the fluid rows' boundary indices become active indices.
void DfsphSolver::computeBoundaryRows() {
    const std::size_t n = m_state.size();
    for (const std::uint32_t b : m_active) m_activeIndex[b] = noActiveIndex;
    m_active.clear();
    m_activeStart.assign(1, 0);
    for (const std::uint32_t b : m_boundaryNeighbour) {
        if (m_activeIndex[b] == noActiveIndex) {
            m_activeIndex[b] = static_cast<std::uint32_t>(m_active.size());
            m_active.push_back(b);
            m_activeStart.push_back(0);
        }
        ++m_activeStart[m_activeIndex[b] + 1];
    }
    const std::size_t active = m_active.size();
    for (std::size_t a = 0; a < active; ++a) m_activeStart[a + 1] += m_activeStart[a];
    m_activePairs.resize(m_boundaryNeighbour.size());
    m_activeDensity.resize(active);
    for (std::size_t a = 0; a < active; ++a)
        m_activeDensity[a] = m_boundarySelfDensity[m_active[a]];
    m_scratchIds.assign(m_activeStart.begin(), m_activeStart.end() - 1);  // next free slot
    std::vector<std::uint32_t>& next = m_scratchIds;
    for (std::size_t i = 0; i < n; ++i) {
        for (std::uint32_t k = m_boundaryRowStart[i]; k < m_boundaryRowStart[i + 1]; ++k) {
            const std::uint32_t a = m_activeIndex[m_boundaryNeighbour[k]];
            m_boundaryNeighbour[k] = a;
            m_activePairs[next[a]++] = {static_cast<std::uint32_t>(i), m_boundaryMassGradient[k],
                                        m_boundaryPairDensity[k]};
            m_activeDensity[a] += m_boundaryPairDensity[k];
        }
    }
    m_activeFactor.resize(active);
    m_activeDivergenceFactor.resize(active);
    m_activeJoins.resize(active);
    const DfsphModel& model = m_model;
    m_pool.parallelFor("dfsph boundary factor", active, [&](std::size_t begin, std::size_t end) {
        for (std::size_t a = begin; a < end; ++a) {
            const Vec3 normal = m_boundary.normal[m_active[a]];
            float squaredGradient = 0.0f, squaredNormalGradient = 0.0f;
            float coupling = 0.0f, normalCoupling = 0.0f;  // kg²/m⁸, cappedBoundaryFactor's
            for (std::uint32_t k = m_activeStart[a]; k < m_activeStart[a + 1]; ++k) {
                const BoundaryPair& pair = m_activePairs[k];
                const Vec3 g = pair.massGradient;
                const BoundaryGradientLengths& fluidLengths = m_boundaryGradientLengths[pair.fluid];
                squaredGradient += lengthSquared(g);
                squaredNormalGradient += lengthSquared(wallNormalPart(g, normal));
                coupling += length(g) * fluidLengths.whole;
                normalCoupling += std::fabs(dot(normal, g)) * fluidLengths.normal;
            }
            m_activeFactor[a] =
                cappedBoundaryFactor(model, dfsphBoundaryFactor(model, squaredGradient), coupling);
            m_activeDivergenceFactor[a] = cappedBoundaryFactor(
                model, dfsphBoundaryFactor(model, squaredNormalGradient), normalCoupling);
            const auto fluidNeighbours = static_cast<int>(m_activeStart[a + 1] - m_activeStart[a]);
            m_activeJoins[a] = joinsDivergenceSolve(
                model, fluidNeighbours, m_boundarySelfDensity[m_active[a]] / model.restDensity);
        }
    });
}

// The no-slip velocity of every active boundary particle (m/s): v_b = −ṽ_b, ṽ_b the fluid's
// Shepard-mean velocity at x_b, so that the fluid's profile continues antisymmetrically into the
// wall and vanishes on its face (sph_forces.h says why for WCSPH: with v_b = 0 the first layer
// sees half the wall's shear at h = 2Δx).
void DfsphSolver::computeWallVelocities() {
    m_activeWallVelocity.resize(m_active.size());
    const Vec3* velocity = m_state.velocity.data();
    m_pool.parallelFor(
        "dfsph wall velocity", m_active.size(), [&](std::size_t begin, std::size_t end) {
            for (std::size_t a = begin; a < end; ++a) {
                Vec3 weighted;
                float weight = 0.0f;
                for (std::uint32_t k = m_activeStart[a]; k < m_activeStart[a + 1]; ++k) {
                    const BoundaryPair& pair = m_activePairs[k];
                    weighted += velocity[pair.fluid] * pair.density;
                    weight += pair.density;
                }
                m_activeWallVelocity[a] = weight > 0.0f ? weighted * (-1.0f / weight) : Vec3{};
            }
        });
}

StateHealth DfsphSolver::computeNonPressureAccelerations() {
    const std::size_t n = m_state.size();
    m_nonPressureAcceleration.resize(n);
    const ParticleState& s = m_state;
    const DfsphModel& model = m_model;
    const Vec3 gravity = m_constants.gravity;
    const bool wallShear = model.noSlipWalls && model.dynamicViscosity > 0.0f;
    if (wallShear) computeWallVelocities();
    HealthReduction reduction;
    m_pool.parallelFor("dfsph viscosity", n, [&](std::size_t begin, std::size_t end) {
        StateHealth chunk;
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3 xi = s.position[i];
            const Vec3 vi = s.velocity[i];
            Vec3 a = gravity;
            ViscousRate viscousRate;
            if (model.dynamicViscosity > 0.0f) {
                for (std::uint32_t k = m_neighbourStart[i]; k < m_neighbourStart[i + 1]; ++k) {
                    const std::uint32_t j = m_neighbour[k];
                    a += viscosityAcceleration(
                        model, vi - s.velocity[j], s.density[i] * s.density[j], model.particleMass,
                        length(model.domain.difference(xi, s.position[j])), viscousRate);
                }
            }
            if (wallShear) {
                for (std::uint32_t k = m_boundaryRowStart[i]; k < m_boundaryRowStart[i + 1]; ++k) {
                    const std::uint32_t active = m_boundaryNeighbour[k];
                    const std::uint32_t b = m_active[active];
                    a += viscosityAcceleration(
                        model, vi - m_activeWallVelocity[active], s.density[i] * s.density[i],
                        model.restDensity * m_boundary.volume[b],
                        length(model.domain.difference(xi, m_boundary.position[b])), viscousRate);
                }
            }
            m_nonPressureAcceleration[i] = a;
            if (!isFinite(a) || !isFinite(vi) || !std::isfinite(s.density[i]) ||
                !std::isfinite(m_factor[i])) {
                chunk.broken.add(xi);
                chunk.problem = "non-finite density, velocity or acceleration";
                continue;
            }
            chunk.maxSpeedSquared = std::max(chunk.maxSpeedSquared, lengthSquared(vi));
            chunk.maxAccelerationSquared = std::max(chunk.maxAccelerationSquared, lengthSquared(a));
            chunk.maxViscousRate = std::max(chunk.maxViscousRate, viscousRate.sum);
        }
        reduction.merge(chunk);
    });
    return reduction.total();
}

// Chebyshev-accelerated Jacobi sweeps until the mean error of the fluid particles is at most the
// tolerance. The density solve starts from the last step's pressure, the boundary particles' too
// (warm start: s = p·Δt/ρ², which hydrostatic pressure keeps valid from step to step) and
// keeps its pressure for reportPressure; the divergence solve starts from zero.
SolveResult DfsphSolver::solve(Constraint constraint, float dt) {
    const std::size_t n = m_state.size();
    const std::size_t active = m_active.size();
    m_stiffness.assign(n, 0.0f);
    m_increment.assign(n, 0.0f);
    m_residual.resize(n);
    m_activeStiffness.assign(active, 0.0f);
    m_activeIncrement.assign(active, 0.0f);
    const bool density = constraint == Constraint::Density;
    if (density) {
        // A closed domain keeps its mean density (DfsphModel::closedDomain).
        m_densityTarget =
            m_model.closedDomain && n > 0
                ? static_cast<float>(chunkedSum(m_state.density, m_partialSums, m_pool) /
                                     static_cast<double>(n))
                : m_model.restDensity;
        // The warm start is clamped at 0 in a closed domain too, though its pressure is signed:
        // taken signed, the Taylor–Green case at ci went from 0.89 to 8.0 % (velocity noise 5.2 →
        // 13.8 %) and from 14 to 27 s (CPU, 2026-12-24).
        m_pool.parallelFor("dfsph warm start", n, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const float rho = m_state.density[i];
                const float solved = std::max(m_warmStartPressure[i], 0.0f) * m_pressureScale[i];
                m_increment[i] = solved * dt / (rho * rho);
            }
        });
        for (std::size_t a = 0; a < active; ++a) {
            const float rho = m_activeDensity[a];
            m_activeIncrement[a] =
                std::max(m_boundaryPressure[m_active[a]], 0.0f) * dt / (rho * rho);
        }
        applyStiffnessIncrements(constraint);
    }
    const float tolerance =
        density ? m_params.densityErrorTolerance : m_params.divergenceErrorTolerance;
    SolveResult result;
    m_previousIncrement.assign(n, 0.0f);
    m_activePreviousIncrement.assign(active, 0.0f);
    float weight = 1.0f;
    for (;;) {
        // The sweep's increments come out as Chebyshev steps already (as on CUDA); when the solve
        // stops here, they are not applied.
        const float nextWeight = chebyshevWeight(m_model, result.iterations, weight);
        result.error = computeResiduals(constraint, dt, nextWeight);
        const bool done =
            result.iterations >= m_params.minPressureIterations && result.error <= tolerance;
        if (done || n == 0) break;
        if (result.iterations == m_params.maxPressureIterations) {
            result.converged = false;
            break;
        }
        weight = nextWeight;
        applyStiffnessIncrements(constraint);
        ++result.iterations;
    }
    if (density) {
        m_solvedPressure.resize(n);
        m_pool.parallelFor("dfsph pressure", n, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const float rho = m_state.density[i];
                m_solvedPressure[i] = m_stiffness[i] * rho * rho / dt;
                m_warmStartPressure[i] = m_solvedPressure[i] / m_pressureScale[i];
            }
        });
        std::fill(m_boundaryPressure.begin(), m_boundaryPressure.end(), 0.0f);
        for (std::size_t a = 0; a < active; ++a) {
            const float rho = m_activeDensity[a];
            m_boundaryPressure[m_active[a]] = m_activeStiffness[a] * rho * rho / dt;
        }
    }
    return result;
}

// ParticleState::pressure: each particle's Shepard mean of the solved pressure (dfsph_math.h), on
// the rows of the positions the density solve ran on.
void DfsphSolver::reportPressure() {
    const DfsphModel& model = m_model;
    const ParticleState& s = m_state;
    m_pool.parallelFor(
        "dfsph reported pressure", s.size(), [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const Vec3 xi = s.position[i];
                PressureMean mean;
                addPressureSample(mean, m_solvedPressure[i],
                                  dfsphDensityContribution(model, 0.0f) / s.density[i]);
                for (std::uint32_t k = m_neighbourStart[i]; k < m_neighbourStart[i + 1]; ++k) {
                    const std::uint32_t j = m_neighbour[k];
                    const float r = length(model.domain.difference(xi, s.position[j]));
                    addPressureSample(mean, m_solvedPressure[j],
                                      dfsphDensityContribution(model, r) / s.density[j]);
                }
                for (std::uint32_t k = m_boundaryRowStart[i]; k < m_boundaryRowStart[i + 1]; ++k) {
                    const std::uint32_t b = m_active[m_boundaryNeighbour[k]];
                    addPressureSample(
                        mean, m_boundaryPressure[b],
                        m_boundaryPairDensity[k] * m_boundary.volume[b] / model.particleMass);
                }
                m_state.pressure[i] = reportedPressure(mean, m_pressureScale[i]);
            }
        });
}

// Residual rate of every particle and the next sweep's increments, as Chebyshev steps of weight ω
// (dfsph_math.h); returns the fluid particles' mean error in the tolerance's units (density:
// predicted |ρ*/ρ0 − 1|, divergence: |Dρ/Dt|/ρ0 in 1/s).
float DfsphSolver::computeResiduals(Constraint constraint, float dt, float weight) {
    const std::size_t n = m_state.size();
    const ParticleState& s = m_state;
    const DfsphModel& model = m_model;
    const bool density = constraint == Constraint::Density;
    const std::uint32_t* start = m_neighbourStart.data();
    const std::uint32_t* neighbour = m_neighbour.data();
    const Vec3* gradient = model.closedDomain ? m_correctedGradient.data() : m_massGradient.data();
    const Vec3* velocity = s.velocity.data();
    m_pool.parallelFor("dfsph residuals", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3 vi = velocity[i];
            float rate = wallDensityRate(model, m_wallGradient[i], vi);  // kg/(m³·s)
            for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
                rate += densityRateContribution(vi - velocity[neighbour[k]], gradient[k]);
            }
            // Density: (ρ* − ρ_target)/Δt with ρ* = ρ + Δt·Dρ/Dt, the density this velocity
            // predicts.
            float residual = rate;
            if (density) {
                residual += (s.density[i] - m_densityTarget) / dt;
            } else if (m_joinsDivergence[i] == 0) {
                residual = 0.0f;
            }
            if (model.closedDomain) {
                m_increment[i] = signedStiffnessIncrement(model, residual, m_factor[i]);
                signedChebyshevStep(weight, m_increment[i], m_previousIncrement[i]);
                m_residual[i] = std::fabs(residual);
            } else {
                m_increment[i] = stiffnessIncrement(model, m_stiffness[i], residual, m_factor[i]);
                chebyshevStep(weight, m_stiffness[i], m_increment[i], m_previousIncrement[i]);
                m_residual[i] = residualMagnitude(m_stiffness[i], residual);
            }
        }
    });
    // A boundary particle at rest: Dρ_b/Dt = Σ_i m·∇W_ib·v_i.
    m_pool.parallelFor(
        "dfsph boundary residuals", m_active.size(), [&](std::size_t begin, std::size_t end) {
            for (std::size_t a = begin; a < end; ++a) {
                const Vec3 normal = m_boundary.normal[m_active[a]];
                float rate = 0.0f;  // kg/(m³·s)
                for (std::uint32_t k = m_activeStart[a]; k < m_activeStart[a + 1]; ++k) {
                    const BoundaryPair& pair = m_activePairs[k];
                    const Vec3 g =
                        density ? pair.massGradient : wallNormalPart(pair.massGradient, normal);
                    rate += dot(g, velocity[pair.fluid]);
                }
                float residual = rate;
                if (density) {
                    residual += (m_activeDensity[a] - model.restDensity) / dt;
                } else if (m_activeJoins[a] == 0) {
                    residual = 0.0f;
                }
                m_activeIncrement[a] = boundaryStiffnessIncrement(
                    model, m_activeStiffness[a], residual,
                    density ? m_activeFactor[a] : m_activeDivergenceFactor[a]);
                chebyshevStep(weight, m_activeStiffness[a], m_activeIncrement[a],
                              m_activePreviousIncrement[a]);
            }
        });
    if (n == 0) return 0.0f;
    const double mean = chunkedSum(m_residual, m_partialSums, m_pool) / static_cast<double>(n);
    const double scale = density ? dt / model.restDensity : 1.0 / model.restDensity;
    return static_cast<float>(mean * scale);
}

// v_i += Δv_i for this sweep's increments (dfsph_math.h); reads only increments and the
// neighbour lists, so updating velocities in place is safe.
void DfsphSolver::applyStiffnessIncrements(Constraint constraint) {
    const bool density = constraint == Constraint::Density;
    const std::size_t n = m_state.size();
    const DfsphModel& model = m_model;
    const std::uint32_t* start = m_neighbourStart.data();
    const std::uint32_t* neighbour = m_neighbour.data();
    const Vec3* gradient = m_massGradient.data();
    if (model.closedDomain && n > 0) {
        // The pressure's mean is free in a closed domain (DfsphModel::closedDomain).
        const auto mean = static_cast<float>(chunkedSum(m_increment, m_partialSums, m_pool) /
                                             static_cast<double>(n));
        for (float& increment : m_increment) increment -= mean;
    }
    const float* increment = m_increment.data();
    const float* boundaryIncrement = m_activeIncrement.data();
    m_pool.parallelFor("dfsph pressure velocity", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const float si = increment[i];
            Vec3 change = wallPressureVelocityChange(model, si, m_wallGradient[i]);
            for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
                const std::uint32_t j = neighbour[k];
                change +=
                    model.closedDomain
                        ? correctedPressureVelocityChange(si, increment[j], m_correctedGradient[k],
                                                          m_neighbourCorrectedGradient[k])
                        : pressureVelocityChange(si, increment[j], gradient[k]);
            }
            for (std::uint32_t k = m_boundaryRowStart[i]; k < m_boundaryRowStart[i + 1]; ++k) {
                const std::uint32_t a = m_boundaryNeighbour[k];
                const Vec3 g = density ? m_boundaryMassGradient[k]
                                       : wallNormalPart(m_boundaryMassGradient[k],
                                                        m_boundary.normal[m_active[a]]);
                change += boundaryParticleVelocityChange(boundaryIncrement[a], g);
            }
            m_state.velocity[i] += change;
            m_stiffness[i] += si;
        }
    });
    for (std::size_t a = 0; a < m_active.size(); ++a) m_activeStiffness[a] += boundaryIncrement[a];
}

// x += v·Δt (v + Δt·a_transport with the transport velocity, DfsphModel), then the box and the
// obstacles' faces (solid_collision.h) and the periodic wrap. A broken particle is reported at its
// position before the step.
StateHealth DfsphSolver::integrate(float dt) {
    HealthReduction reduction;
    const float runawaySpeedSquared = runawaySpeedFactor * runawaySpeedFactor *
                                      m_constants.speedOfSound * m_constants.speedOfSound;
    const TriangleCollider faces = m_obstacleFaces.view();
    m_pool.parallelFor("dfsph integrate", m_state.size(), [&](std::size_t begin, std::size_t end) {
        StateHealth chunk;
        for (std::size_t i = begin; i < end; ++i) {
            Vec3 v = m_state.velocity[i];
            Vec3 advection = v;  // m/s
            if (m_model.transportVelocityPressure > 0.0f) {
                Vec3 a;  // m/s²
                for (std::uint32_t k = m_neighbourStart[i]; k < m_neighbourStart[i + 1]; ++k) {
                    a += transportAcceleration(m_model, m_state.density[i],
                                               m_state.density[m_neighbour[k]], m_massGradient[k]);
                }
                advection += m_model.domain.alongPeriodicAxes(a) * dt;
            }
            Vec3 x = m_state.position[i] + advection * dt;
            collideWithSolids(m_constants.boundary, faces, m_state.position[i], x, v);
            x = m_model.domain.wrap(x);
            if (!isFinite(x) || !isFinite(v) || !(lengthSquared(v) <= runawaySpeedSquared)) {
                chunk.broken.add(m_saved.position[i]);
                chunk.problem =
                    "non-finite or runaway velocity (over 20 c0) after the density solve";
            }
            m_state.position[i] = x;
            m_state.velocity[i] = v;
        }
        reduction.merge(chunk);
    });
    return reduction.total();
}

void DfsphSolver::adoptHealth(const StateHealth& health) {
    m_maxSpeed = std::sqrt(health.maxSpeedSquared);
    m_maxAcceleration = std::sqrt(health.maxAccelerationSquared);
    m_maxViscousRate = health.maxViscousRate;
}

void DfsphSolver::failRun(const std::string& what, const StateHealth& health, double dt) const {
    throwBrokenState(solverName, m_time, what, health.broken, m_grid.geometry(), dt);
}

void DfsphSolver::failTimeStep(const std::string& what, double dt) const {
    // The fastest and the most accelerated particle set the step; report where they are.
    const FailureRegion region =
        stepCulpritRegion(m_state.position, m_state.velocity, m_nonPressureAcceleration);
    throwTimeStepRefused(solverName, m_time, what, dt,
                         {m_params.minTimeStep, std::nullopt, m_maxSpeed, m_maxAcceleration},
                         region, m_grid.geometry());
}

}  // namespace

std::unique_ptr<Solver> makeCpuDfsphSolver(const SphParams& params, int threadCount) {
    return std::make_unique<DfsphSolver>(params, threadCount);
}

}  // namespace fluid
