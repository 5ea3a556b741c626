// CUDA backend of the SPH solver: cpu_solver.cpp's algorithm with every stage a kernel on one
// stream. A frame runs n equal substeps with no host synchronisation; the device records whether
// any of them broke, the host reads that once at the end of the frame and, when one did, restores
// the frame's first state and redoes the frame with more substeps.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/stop_request.h"
#include "sim/cuda/cuda_check.h"
#include "sim/cuda/cuda_particle_transfer.cuh"
#include "sim/cuda/cuda_solver.h"
#include "sim/cuda/device_obstacle_faces.cuh"
#include "sim/cuda/sph_cell_grid.cuh"
#include "sim/cuda/sph_device_memory.cuh"
#include "sim/cuda/sph_particle_kernels.cuh"
#include "sim/cuda/sph_stage_timer.cuh"
#include "sim/cuda/sph_step_control.cuh"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/failure_report.h"
#include "sim/sph/particle_fill.h"
#include "sim/sph/sph_constants.h"
#include "sim/sph/wall_particles.h"

namespace fluid {

namespace {
constexpr const char* solverName = "SPH simulation";

// As in the CPU backend: a speed of 20·c0 means the weakly compressible model has broken down.
constexpr float runawaySpeedFactor = 20.0f;
// Relative slack when counting substeps, so that a frame which is an exact multiple of the
// stable step does not get one substep more from rounding.
constexpr double substepCountSlack = 1e-6;

// Which per-particle arrays a set of buffers holds: the gather target needs only the sorted
// ones, the optional ones exist only when their option is on.
struct BufferLayout {
    bool derived = true;
    bool transport = false;      // SphParams::transportVelocityPressure > 0
    bool gradientScale = false;  // SphParams::correctKernelGradient
};

// One set of particle arrays on the device.
struct ParticleBuffers {
    ParticleBuffers(std::size_t n, const BufferLayout& layout)
        : position(n),
          velocity(n),
          id(n),
          hasTransport(layout.derived && layout.transport),
          hasGradientScale(layout.derived && layout.gradientScale) {
        if (!layout.derived) return;
        density.reserve(n);
        pressure.reserve(n);
        acceleration.reserve(n);
        if (hasTransport) transport.reserve(n);
        if (hasGradientScale) gradientScale.reserve(n);
    }

    DeviceParticles view() {
        return {position.data(),
                velocity.data(),
                id.data(),
                density.data(),
                pressure.data(),
                acceleration.data(),
                hasTransport ? transport.data() : nullptr,
                hasGradientScale ? gradientScale.data() : nullptr};
    }

    // The arrays the gather writes; the others are recomputed after every sort.
    void swapSorted(ParticleBuffers& other) {
        position.swap(other.position);
        velocity.swap(other.velocity);
        id.swap(other.id);
    }

    DeviceBuffer<float4> position;
    DeviceBuffer<float4> velocity;
    DeviceBuffer<std::uint32_t> id;
    DeviceBuffer<float> density;
    DeviceBuffer<float> pressure;
    DeviceBuffer<float4> acceleration;
    DeviceBuffer<float4> transport;
    DeviceBuffer<float> gradientScale;
    bool hasTransport;
    bool hasGradientScale;
};

void copyAllArrays(ParticleBuffers& to, const ParticleBuffers& from, std::size_t n,
                   cudaStream_t stream) {
    copyDeviceArray(to.position, from.position, n, stream);
    copyDeviceArray(to.velocity, from.velocity, n, stream);
    copyDeviceArray(to.id, from.id, n, stream);
    copyDeviceArray(to.density, from.density, n, stream);
    copyDeviceArray(to.pressure, from.pressure, n, stream);
    copyDeviceArray(to.acceleration, from.acceleration, n, stream);
    // The push is part of the state the next integration starts from; the gradient scales are
    // recomputed from the positions after every sort.
    if (to.hasTransport) copyDeviceArray(to.transport, from.transport, n, stream);
}

WcsphModel makeWcsphModel(const SphParams& params) {
    WcsphModel model;
    model.constants = deriveConstants(params);
    model.domain = PeriodicDomain::make(params.domain, params.periodic);
    model.wallParticles = params.boundaryModel == BoundaryModel::Particles;
    model.mirrorWalls = model.constants.forces.morrisViscosity && !model.wallParticles;
    model.transportPressure = params.transportVelocityPressure;
    model.planar = params.planar;
    return model;
}

// The wall particles (the box's and the obstacles') on the device: built on the host
// (WallParticles, as the CPU backend does)
// and uploaded once; pressure and velocity are recomputed from the fluid every substep.
class DeviceWallParticles {
  public:
    DeviceWallParticles(const SphParams& params, const SphConstants& constants,
                        cudaStream_t stream) {
        ThreadPool pool(hardwareThreadCount());
        const WallParticles walls(params, constants, pool);
        m_count = checkedDeviceCount(walls.size(), "wall particles");
        m_grid = walls.grid().geometry();
        uploadArray(m_position, toFloat4(walls.position()), stream);
        uploadArray(m_mass, walls.mass(), stream);
        uploadArray(m_cellStart, walls.grid().cellStart(), stream);
        m_pressure.reserve(m_count);
        m_velocity.reserve(m_count);
        // The host vectors die with this constructor.
        FS_CUDA_CHECK(cudaStreamSynchronize(stream));
    }

    DeviceWalls view() {
        return {m_position.data(), m_mass.data(), m_pressure.data(), m_velocity.data(),
                m_count,           m_grid,        m_cellStart.data()};
    }

  private:
    std::uint32_t m_count = 0;
    GridGeometry m_grid;
    DeviceBuffer<float4> m_position;
    DeviceBuffer<float> m_mass;
    DeviceBuffer<std::uint32_t> m_cellStart;
    DeviceBuffer<float> m_pressure;
    DeviceBuffer<float4> m_velocity;
};

float floatFromOrdered(std::uint32_t ordered) {
    const std::uint32_t bits = floatBitsFromOrdered(ordered);
    float value = 0.0f;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

const char* describeFailure(std::uint32_t failures) {
    if ((failures & failureRunawayMotion) != 0) {
        return "non-finite or runaway velocity (over 20 c0)";
    }
    if ((failures & failureNonFiniteForces) != 0) {
        return "non-finite density, pressure or acceleration";
    }
    return "the stable time step kept shrinking within the frame";
}

BufferLayout bufferLayout(const SphParams& params) {
    BufferLayout layout;
    layout.transport = params.transportVelocityPressure > 0.0f;
    layout.gradientScale = params.correctKernelGradient;
    return layout;
}

class CudaSolverImpl final : public CudaSolver {
  public:
    CudaSolverImpl(const SphParams& params, int cudaDevice, const CudaSolverOptions& options);

    StepStats advance(double duration) override;
    double time() const override { return m_time; }
    const ParticleState& particles() override;
    float particleMass() const override { return m_model.constants.particleMass; }
    float smoothingRadius() const override { return m_model.constants.smoothingRadius; }

    const Vec3* devicePositions() const override { return m_packedPositions.data(); }
    std::size_t particleCount() const override { return m_count; }
    cudaStream_t stream() const override { return m_stream.get(); }
    int device() const override { return m_device; }
    void copyPositionsTo(Vec3* deviceDestination, std::size_t capacity) override;
    int frameRedoCount() const override { return m_redos; }
    CudaStageTimes measureStages(int substeps) override;

  private:
    void upload(const ParticleState& state);
    void substep(float dt, int index, float nextDt, SphStageTimer* timer);
    void refreshDerivedState(float nextDt, int substepIndex, SphStageTimer* timer);
    const StepControl& runAttempt(int substeps, float dt);
    void reportSubsteps(int substeps, double duration);
    const StepControl& readReport();
    void packPositions();
    long substepCount(double duration, double bound) const;
    long redoSubstepCount(long substeps, double duration, const StepControl& failed) const;
    void fillStats(StepStats& stats) const;
    [[noreturn]] void failRun(const std::string& what, const StepControl& report, double dt);
    [[noreturn]] void failTimeStep(const std::string& what, double dt);

    SphParams m_params;
    CudaSolverOptions m_options;
    WcsphModel m_model;
    GridGeometry m_geometry;
    int m_device;
    ParticleState m_host;  // the initial particles first, then the latest download
    std::uint32_t m_count;
    float m_runawaySpeedSquared;  // m²/s²
    CudaStream m_stream;
    DeviceWallParticles m_walls;
    DeviceObstacleFaces m_obstacleFaces;
    DeviceCellGrid m_grid;
    ParticleBuffers m_current;
    ParticleBuffers m_sorted;
    ParticleBuffers m_frameStart;  // restored when an attempt at a frame fails
    DeviceBuffer<float3> m_motion;
    DeviceBuffer<Vec3> m_packedPositions;
    DeviceBuffer<StepControl> m_control;
    PinnedHostValue<StepControl> m_report;
    MotionReduction m_motionReduction;
    DensityErrorReduction m_densityErrors;
    // What each substep of the running attempt leaves, kept on the device only while an observer
    // watches (render --stats): the attempt is read back once, and reported only if it stands.
    struct SubstepRecord {
        float3 maxMotion;  // as StepControl::maxMotion
        DensityErrorSummary densityErrors;
    };
    DeviceBuffer<SubstepRecord> m_substepRecords;
    std::vector<SubstepRecord> m_hostSubstepRecords;
    StepControl m_state{};  // the control of the current state, read at the end of its frame
    bool m_hostCurrent = true;
    double m_time = 0.0;  // s
    int m_redos = 0;
};

CudaSolverImpl::CudaSolverImpl(const SphParams& params, int cudaDevice,
                               const CudaSolverOptions& options)
    : m_params(params),
      m_options(options),
      m_model(makeWcsphModel(params)),
      m_geometry(UniformGrid(params.domain, m_model.constants.smoothingRadius, params.periodic)
                     .geometry()),
      m_device(selectCudaDevice(cudaDevice)),
      m_host(initialParticles(params)),
      m_count(checkedDeviceCount(m_host.size(), "particles")),
      m_runawaySpeedSquared(runawaySpeedFactor * runawaySpeedFactor *
                            m_model.constants.speedOfSound * m_model.constants.speedOfSound),
      m_walls(params, m_model.constants, m_stream.get()),
      m_obstacleFaces(params.obstacles, m_model.constants.boundary,
                      m_model.constants.smoothingRadius, m_stream.get()),
      m_grid(m_geometry),
      m_current(m_count, bufferLayout(params)),
      m_sorted(m_count, BufferLayout{false}),
      m_frameStart(m_count, bufferLayout(params)),
      m_motion(m_count),
      m_packedPositions(m_count),
      m_control(1) {
    if (!(options.substepSafety > 0.0f && options.substepSafety <= 1.0f) ||
        options.maxFrameRedos < 0) {
        throw std::runtime_error(
            "CUDA backend: substepSafety must be in (0, 1] and maxFrameRedos >= 0");
    }
    for (Vec3& position : m_host.position) position = m_model.domain.wrap(position);
    upload(m_host);
    launchBeginAttempt(m_control.data(), make_float3(0.0f, 0.0f, 0.0f), m_params.maxTimeStep,
                       stream());
    refreshDerivedState(0.0f, 0, nullptr);
    m_densityErrors.run(m_current.density.data(), m_count,
                        m_model.constants.equationOfState.restDensity,
                        &m_control.data()->densityErrors, stream());
    const StepControl& report = readReport();
    if (report.failures != 0) failRun("the initial state is broken", report, 0.0);
    m_state = report;
    packPositions();
    m_hostCurrent = false;  // m_host is in fill order, the device state in cell order
}

// Copies on the solver's stream: it is non-blocking, so it would not wait for work that plain
// cudaMemcpy/cudaMemset queue on the legacy default stream.
void CudaSolverImpl::upload(const ParticleState& state) {
    const std::vector<float4> position = toFloat4(state.position);
    const std::vector<float4> velocity = toFloat4(state.velocity);
    const std::size_t n = state.size();
    const cudaStream_t s = stream();
    FS_CUDA_CHECK(cudaMemcpyAsync(m_current.position.data(), position.data(), n * sizeof(float4),
                                  cudaMemcpyHostToDevice, s));
    FS_CUDA_CHECK(cudaMemcpyAsync(m_current.velocity.data(), velocity.data(), n * sizeof(float4),
                                  cudaMemcpyHostToDevice, s));
    FS_CUDA_CHECK(cudaMemcpyAsync(m_current.id.data(), state.id.data(), n * sizeof(std::uint32_t),
                                  cudaMemcpyHostToDevice, s));
    FS_CUDA_CHECK(cudaMemsetAsync(m_current.acceleration.data(), 0, n * sizeof(float4), s));
    // The host vectors die with this function.
    FS_CUDA_CHECK(cudaStreamSynchronize(s));
}

StepStats CudaSolverImpl::advance(double duration) {
    if (!(duration >= 0.0) || !std::isfinite(duration)) {
        std::ostringstream message;
        message << "SPH solver: advance() needs a finite duration >= 0 s (got " << duration << ")";
        throw std::runtime_error(message.str());
    }
    StepStats stats;
    fillStats(stats);
    if (duration == 0.0) return stats;
    FS_CUDA_CHECK(cudaSetDevice(m_device));
    m_hostCurrent = false;

    const double bound = m_state.timeStepBound;
    if (!(bound >= m_params.minTimeStep)) {
        failTimeStep("the stable time step fell below minTimeStep", bound);
    }
    long substeps = substepCount(duration, bound);
    copyAllArrays(m_frameStart, m_current, m_count, stream());
    for (int redo = 0;; ++redo) {
        throwIfStopRequested(m_time);
        if (substeps > m_params.maxSubstepsPerFrame) {
            std::ostringstream what;
            what << "a frame needs more than maxSubstepsPerFrame = " << m_params.maxSubstepsPerFrame
                 << " substeps";
            if (redo > 0) {
                what << " after " << describeFailure((*m_report).failures) << " (redo " << redo
                     << ")";
            }
            failTimeStep(what.str(), duration / static_cast<double>(substeps));
        }
        const double dt = duration / static_cast<double>(substeps);
        const StepControl& result = runAttempt(static_cast<int>(substeps), static_cast<float>(dt));
        if (result.failures == 0) {
            stats.substeps = static_cast<int>(substeps);
            stats.smallestTimeStep = dt;
            stats.largestTimeStep = dt;
            if (observesSubsteps()) reportSubsteps(static_cast<int>(substeps), duration);
            break;
        }
        ++m_redos;
        copyAllArrays(m_current, m_frameStart, m_count, stream());
        if (redo == m_options.maxFrameRedos) {
            std::ostringstream what;
            what << describeFailure(result.failures) << " in " << redo + 1 << " attempts";
            if ((result.failures & (failureRunawayMotion | failureNonFiniteForces)) != 0) {
                failRun(what.str(), result, dt);
            }
            failTimeStep(what.str(), static_cast<double>(result.smallestBound));
        }
        substeps = redoSubstepCount(substeps, duration, result);
        if (duration / static_cast<double>(substeps) < m_params.minTimeStep) {
            failRun(describeFailure(result.failures), result, dt);
        }
    }
    m_state = *m_report;
    m_time += duration;
    packPositions();
    FS_CUDA_CHECK(cudaStreamSynchronize(stream()));
    fillStats(stats);
    return stats;
}

const StepControl& CudaSolverImpl::runAttempt(int substeps, float dt) {
    launchBeginAttempt(m_control.data(), m_state.maxMotion, m_state.timeStepBound, stream());
    const bool recording = observesSubsteps();
    if (recording) m_substepRecords.reserve(static_cast<std::size_t>(substeps));
    const float restDensity = m_model.constants.equationOfState.restDensity;
    for (int k = 0; k < substeps; ++k) {
        substep(dt, k, k + 1 < substeps ? dt : 0.0f, nullptr);
        if (!recording) continue;
        SubstepRecord* record = m_substepRecords.data() + k;
        FS_CUDA_CHECK(cudaMemcpyAsync(&record->maxMotion, &m_control.data()->maxMotion,
                                      sizeof(float3), cudaMemcpyDeviceToDevice, stream()));
        m_densityErrors.run(m_current.density.data(), m_count, restDensity, &record->densityErrors,
                            stream());
    }
    m_densityErrors.run(m_current.density.data(), m_count,
                        m_model.constants.equationOfState.restDensity,
                        &m_control.data()->densityErrors, stream());
    return readReport();
}

// One SubstepStats per substep of the attempt that stood, from m_substepRecords. Substep k ends
// at m_time + (k + 1)·dt, the last one exactly where the frame does.
void CudaSolverImpl::reportSubsteps(int substeps, double duration) {
    const double dt = duration / static_cast<double>(substeps);
    m_hostSubstepRecords.resize(static_cast<std::size_t>(substeps));
    FS_CUDA_CHECK(cudaMemcpyAsync(m_hostSubstepRecords.data(), m_substepRecords.data(),
                                  substeps * sizeof(SubstepRecord), cudaMemcpyDeviceToHost,
                                  stream()));
    FS_CUDA_CHECK(cudaStreamSynchronize(stream()));
    const double frameEnd = m_time + duration;
    for (int k = 0; k < substeps; ++k) {
        const SubstepRecord& record = m_hostSubstepRecords[static_cast<std::size_t>(k)];
        SubstepStats stats;
        stats.time = k + 1 == substeps ? frameEnd : m_time + dt * (k + 1);
        stats.timeStep = dt;
        stats.maxSpeed = std::sqrt(record.maxMotion.x);
        stats.maxDensityError = record.densityErrors.largest;
        stats.meanDensityError = meanDensityError(record.densityErrors);
        reportSubstep(stats);
    }
}

void CudaSolverImpl::substep(float dt, int index, float nextDt, SphStageTimer* timer) {
    launchIntegrate(m_current.view(), m_count, dt, m_model, m_obstacleFaces.view(),
                    m_runawaySpeedSquared, index, m_control.data(), stream());
    if (timer != nullptr) timer->endStage(SphStage::integrate);
    refreshDerivedState(nextDt, index, timer);
}

// Sort, density and pressure, accelerations and the stable step of the new state, which is
// checked against nextDt, the step the next substep will take from it (0: none).
void CudaSolverImpl::refreshDerivedState(float nextDt, int substepIndex, SphStageTimer* timer) {
    m_grid.build(m_current.position.data(), m_count, stream(), timer);
    launchGatherByOrder(m_grid.order(), m_count, m_current.view(), m_sorted.view(), stream());
    m_current.swapSorted(m_sorted);
    if (timer != nullptr) timer->endStage(SphStage::reorder);
    const DeviceWalls walls = m_walls.view();
    launchDensityPressure(m_current.view(), m_count, m_geometry, m_grid.cellStart(), m_model, walls,
                          m_control.data(), stream());
    if (timer != nullptr) timer->endStage(SphStage::density);
    launchForces(m_current.view(), m_count, m_geometry, m_grid.cellStart(), m_model, walls,
                 m_motion.data(), substepIndex, m_control.data(), stream());
    if (timer != nullptr) timer->endStage(SphStage::forces);
    m_motionReduction.run(m_motion.data(), m_count, m_control.data(), m_model.constants.timeStep,
                          nextDt, substepIndex, stream());
    if (timer != nullptr) timer->endStage(SphStage::reduction);
}

const StepControl& CudaSolverImpl::readReport() {
    FS_CUDA_CHECK(cudaMemcpyAsync(m_report.get(), m_control.data(), sizeof(StepControl),
                                  cudaMemcpyDeviceToHost, stream()));
    FS_CUDA_CHECK(cudaStreamSynchronize(stream()));
    return *m_report;
}

void CudaSolverImpl::packPositions() {
    launchPackPositions(m_current.position.data(), m_count, m_packedPositions.data(), stream());
}

long CudaSolverImpl::substepCount(double duration, double bound) const {
    const double count =
        std::ceil(duration / (m_options.substepSafety * bound) * (1.0 - substepCountSlack));
    // Past the limit is past the limit; the clamp only keeps the conversion defined.
    const double limit = static_cast<double>(m_params.maxSubstepsPerFrame) + 1.0;
    return static_cast<long>(std::clamp(count, 1.0, limit));
}

// Broken values: halve the step, as the CPU backend does. A shrinking bound: enough substeps
// for the smallest bound the attempt saw, and at least a quarter more than before.
long CudaSolverImpl::redoSubstepCount(long substeps, double duration,
                                      const StepControl& failed) const {
    if ((failed.failures & (failureRunawayMotion | failureNonFiniteForces)) != 0) {
        return 2 * substeps;
    }
    const double smallest = failed.smallestBound;
    const long fromBound = smallest > 0.0 ? substepCount(duration, smallest) : 2 * substeps;
    return std::max(fromBound, substeps + (substeps + 3) / 4);
}

void CudaSolverImpl::fillStats(StepStats& stats) const {
    stats.maxSpeed = std::sqrt(m_state.maxMotion.x);
    const DensityErrorSummary& errors = m_state.densityErrors;
    stats.maxDensityError = errors.largest;
    stats.meanDensityError = meanDensityError(errors);
}

const ParticleState& CudaSolverImpl::particles() {
    if (m_hostCurrent) return m_host;
    FS_CUDA_CHECK(cudaSetDevice(m_device));
    downloadParticleState(
        {m_current.position.data(), m_current.velocity.data(), m_current.density.data(),
         m_current.pressure.data(), m_current.id.data()},
        m_count, stream(), m_host);
    m_hostCurrent = true;
    return m_host;
}

void CudaSolverImpl::copyPositionsTo(Vec3* deviceDestination, std::size_t capacity) {
    FS_CUDA_CHECK(cudaSetDevice(m_device));
    copyPackedPositions(m_packedPositions.data(), m_count, deviceDestination, capacity, stream());
}

CudaStageTimes CudaSolverImpl::measureStages(int substeps) {
    FS_CUDA_CHECK(cudaSetDevice(m_device));
    const float dt = m_options.substepSafety * m_state.timeStepBound;
    copyAllArrays(m_frameStart, m_current, m_count, stream());
    launchBeginAttempt(m_control.data(), m_state.maxMotion, m_state.timeStepBound, stream());
    SphStageTimer timer(stream());
    for (int k = 0; k < substeps; ++k) substep(dt, k, 0.0f, &timer);
    const CudaStageTimes times = timer.collect(substeps, static_cast<int>(m_count));
    const std::uint32_t failures = readReport().failures;
    copyAllArrays(m_current, m_frameStart, m_count, stream());
    FS_CUDA_CHECK(cudaStreamSynchronize(stream()));
    if (failures != 0) {
        throw SimulationError(std::string("CUDA backend: the instrumented pass broke: ") +
                              describeFailure(failures));
    }
    return times;
}

void CudaSolverImpl::failRun(const std::string& what, const StepControl& report, double dt) {
    FailureRegion region;
    region.particleCount = report.failedParticles;
    for (int axis = 0; axis < 3; ++axis) {
        region.box.lo[axis] = floatFromOrdered(report.failedLo[axis]);
        region.box.hi[axis] = floatFromOrdered(report.failedHi[axis]);
    }
    const int substep = std::max(0, report.firstFailedSubstep);
    throwBrokenState(solverName, m_time + substep * dt, what, region, m_geometry, dt);
}

void CudaSolverImpl::failTimeStep(const std::string& what, double dt) {
    // The fastest and the most accelerated particle set the step; report where they are.
    const ParticleState& s = particles();
    std::vector<float4> acceleration(m_count);
    FS_CUDA_CHECK(cudaMemcpyAsync(acceleration.data(), m_current.acceleration.data(),
                                  acceleration.size() * sizeof(float4), cudaMemcpyDeviceToHost,
                                  stream()));
    FS_CUDA_CHECK(cudaStreamSynchronize(stream()));
    throwTimeStepRefused(solverName, m_time, what, dt,
                         {m_params.minTimeStep, m_model.constants.speedOfSound,
                          std::sqrt(m_state.maxMotion.x), std::sqrt(m_state.maxMotion.y)},
                         stepCulpritRegion(s.position, s.velocity, toVec3(acceleration)),
                         m_geometry);
}

}  // namespace

std::unique_ptr<CudaSolver> makeCudaSolver(const SphParams& params, int cudaDevice,
                                           const CudaSolverOptions& options) {
    // The kernels implement WCSPH; DFSPH would be silently wrong.
    if (params.method != PressureSolver::Wcsph) {
        throw std::runtime_error("CUDA backend: only the WCSPH solver is implemented");
    }
    if (!(params.transportVelocityPressure >= 0.0f) ||
        !std::isfinite(params.transportVelocityPressure)) {
        throw std::runtime_error("SPH parameters: transportVelocityPressure must be >= 0 Pa");
    }
    return std::make_unique<CudaSolverImpl>(params, cudaDevice, options);
}

}  // namespace fluid
