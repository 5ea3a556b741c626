// The CUDA SPH backend against the CPU reference. Needs a CUDA device (device 0); run by
// tests/gpu/run.sh, not by CTest. Lines starting with "summary:" are collected by run.sh.
#include "sim/cuda/cuda_solver.h"

#include <cuda_runtime_api.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/cuda/cuda_check.h"
#include "sim/sph/solver.h"
#include "tests/gpu/backend_comparison.h"
#include "tests/sph/obstacle_scenes.h"

namespace fluid {
namespace {

using test::byId;
using test::ById;
using test::deviation;
using test::Deviation;

SphParams damBreak() {
    return test::comparisonDamBreak();
}

Vec3 centreOfMass(const std::vector<Vec3>& x) {
    double sum[3] = {0, 0, 0};
    for (const Vec3& p : x) {
        for (int axis = 0; axis < 3; ++axis) sum[axis] += p[axis];
    }
    const double n = static_cast<double>(std::max<std::size_t>(x.size(), 1));
    return {static_cast<float>(sum[0] / n), static_cast<float>(sum[1] / n),
            static_cast<float>(sum[2] / n)};
}

float frontX(const std::vector<Vec3>& x) {
    float front = 0.0f;
    for (const Vec3& p : x) front = std::max(front, p.x);
    return front;
}

// Both backends take the very same 64 steps of 2^-12 s per frame of 1/64 s (exact in float and
// double): the CPU's stable step stays above maxTimeStep, and substepSafety = 1 makes the CUDA
// backend take exactly the bound.
struct SameStepSolvers {
    SphParams params;
    std::unique_ptr<Solver> cpu;
    std::unique_ptr<CudaSolver> gpu;
};

SameStepSolvers sameStepDamBreak() {
    SameStepSolvers r;
    r.params = damBreak();
    r.params.maxTimeStep = 1.0f / 4096.0f;
    r.cpu = makeCpuSolver(r.params, hardwareThreadCount());
    CudaSolverOptions exact;
    exact.substepSafety = 1.0f;
    r.gpu = makeCudaSolver(r.params, 0, exact);
    return r;
}

// What is left of the same steps are float rounding differences (FMA contraction, powf),
// amplified by the flow over 6 frames (384 substeps, t = 0.094 s).
TEST(CudaSolver, MatchesTheCpuBackendStepForStep) {
    const SameStepSolvers solvers = sameStepDamBreak();
    const SphParams& p = solvers.params;
    Solver* cpu = solvers.cpu.get();
    CudaSolver* gpu = solvers.gpu.get();
    const double frame = 1.0 / 64.0;  // s
    ASSERT_EQ(gpu->particleCount(), 5000u);
    ASSERT_EQ(cpu->particles().size(), gpu->particleCount());
    EXPECT_EQ(gpu->particleMass(), cpu->particleMass());
    EXPECT_EQ(gpu->smoothingRadius(), cpu->smoothingRadius());

    StepStats c, g;
    for (int f = 0; f < 6; ++f) {
        c = cpu->advance(frame);
        g = gpu->advance(frame);
        ASSERT_EQ(c.substeps, 64) << "premise broken: the CPU's stable step fell under "
                                     "maxTimeStep in frame "
                                  << f;
        ASSERT_EQ(g.substeps, 64) << "frame " << f;
        EXPECT_EQ(g.smallestTimeStep, c.smallestTimeStep);
        EXPECT_EQ(g.largestTimeStep, c.largestTimeStep);
    }
    EXPECT_EQ(gpu->time(), cpu->time());
    EXPECT_EQ(gpu->frameRedoCount(), 0);

    const ById a = byId(cpu->particles());
    const ById b = byId(gpu->particles());
    const Deviation x = deviation(a.position, b.position);
    const Deviation v = deviation(a.velocity, b.velocity);
    std::printf(
        "summary: cuda-vs-cpu same steps: position max %.3g m rms %.3g m, "
        "velocity max %.3g m/s rms %.3g m/s\n",
        x.max, x.rms, v.max, v.rms);
    std::printf(
        "summary: cuda-vs-cpu same steps: maxSpeed %.5f vs %.5f m/s, maxDensityError "
        "%.5f vs %.5f, meanDensityError %.5f vs %.5f\n",
        g.maxSpeed, c.maxSpeed, g.maxDensityError, c.maxDensityError, g.meanDensityError,
        c.meanDensityError);
    RecordProperty("positionMaxDeviation", std::to_string(x.max));
    RecordProperty("positionRmsDeviation", std::to_string(x.rms));

    // The dam did break: the front moved more than a particle spacing.
    EXPECT_GT(frontX(a.position), 0.2f + p.particleSpacing);
    // Tolerances (Δx = 0.01 m): a wrong term in either backend moves particles by millimetres
    // in 0.09 s; rounding differences stay orders of magnitude under these.
    EXPECT_LT(x.max, 0.1 * p.particleSpacing);
    EXPECT_LT(x.rms, 0.01 * p.particleSpacing);
    EXPECT_LT(v.rms, 0.005);
    EXPECT_NEAR(g.maxSpeed, c.maxSpeed, 0.01f * c.maxSpeed + 1e-3f);
    EXPECT_NEAR(g.maxDensityError, c.maxDensityError, 2e-3f);
    EXPECT_NEAR(g.meanDensityError, c.meanDensityError, 5e-4f);
}

// Both backends the same fixed steps (frames of 1/64 s in `substeps` steps), as above, for scenes
// with the opt-in accuracy options. Returns the id-matched deviations after `frames`, positions
// as periodic images on periodic axes.
struct SameStepsComparison {
    Deviation position, velocity;  // m, m/s
    ById cpu, gpu;
    ById start;  // the CPU's initial state
};

SameStepsComparison runSameSteps(SphParams p, int frames, const char* label, int substeps = 32) {
    p.maxTimeStep = 1.0f / (64.0f * static_cast<float>(substeps));
    auto cpu = makeCpuSolver(p, hardwareThreadCount());
    CudaSolverOptions exact;
    exact.substepSafety = 1.0f;
    auto gpu = makeCudaSolver(p, 0, exact);
    SameStepsComparison result;
    result.start = byId(cpu->particles());
    for (int f = 0; f < frames; ++f) {
        const StepStats c = cpu->advance(1.0 / 64.0);
        const StepStats g = gpu->advance(1.0 / 64.0);
        EXPECT_EQ(c.substeps, substeps) << label << ": premise broken: the CPU's stable step fell "
                                        << "under maxTimeStep in frame " << f;
        EXPECT_EQ(g.substeps, substeps) << label << ", frame " << f;
    }
    EXPECT_EQ(gpu->frameRedoCount(), 0) << label;
    result.cpu = byId(cpu->particles());
    result.gpu = byId(gpu->particles());
    result.position = deviation(result.cpu.position, result.gpu.position,
                                PeriodicDomain::make(p.domain, p.periodic));
    result.velocity = deviation(result.cpu.velocity, result.gpu.velocity);
    std::printf(
        "summary: cuda-vs-cpu same steps, %s: %zu particles, position max %.3g m rms %.3g m, "
        "velocity max %.3g m/s rms %.3g m/s\n",
        label, result.cpu.position.size(), result.position.max, result.position.rms,
        result.velocity.max, result.velocity.rms);
    return result;
}

// One fluid block per particle column of an nx × ny lattice at spacing dx spanning the domain's
// depth in z, each with velocity(centre of the column) (m/s).
template <class Velocity>
void fillColumns(SphParams& p, int nx, int ny, Velocity&& velocity) {
    const float dx = p.particleSpacing;
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const Vec3 lo{static_cast<float>(i) * dx, static_cast<float>(j) * dx, p.domain.lo.z};
            const Vec3 hi{lo.x + dx, lo.y + dx, p.domain.hi.z};
            p.fluidBlocks.push_back(
                {{lo, hi}, velocity(Vec3{lo.x + 0.5f * dx, lo.y + 0.5f * dx, 0})});
        }
    }
}

double meanSpeed(const std::vector<Vec3>& v) {
    double sum = 0.0;
    for (const Vec3& u : v) sum += length(u);
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// The Taylor–Green validation setup in small: x and y periodic, 4 layers between free-slip z
// walls (Morris viscosity with the walls' mirror images), transport velocity, plus a drift along
// x so that particles cross the periodic seam. 128 steps a frame: at the transport pressure's
// ρ0·c0² the transport velocity's shift (Δt² p_t/ρ0 per unit of ∇W) makes larger steps chaotic.
// Measured on the CPU alone, a 10⁻⁶ relative perturbation of the start velocity grew over 5
// frames to 0.073 m/s rms at 16 steps a frame, 0.012 at 32 (the size of the CUDA–CPU gap seen on
// an H200 at 32) and 2.7·10⁻⁵ at 128; without the transport velocity 2·10⁻⁵ at 32.
TEST(CudaSolver, PeriodicMorrisTransportVelocityMatchesTheCpu) {
    SphParams p;
    const float length = 0.32f, dx = 0.02f;
    p.domain = {{0, 0, 0}, {length, length, 4 * dx}};
    p.periodic = {true, true, false};
    p.particleSpacing = dx;
    p.gravity = {};
    p.speedOfSound = 10.0f;
    p.dynamicViscosity = 1.0f;  // ν = 10⁻³ m²/s: Re = 0.5·0.32/10⁻³ = 160
    p.artificialViscosity = 0.0f;
    p.viscosityModel = ViscosityModel::Morris;
    p.transportVelocityPressure = 1e5f;
    const float k = 2.0f * 3.14159265f / length;  // 1/m
    fillColumns(p, 16, 16, [&](const Vec3& x) {
        return Vec3{0.5f + 0.5f * std::sin(k * x.x) * std::cos(k * x.y),
                    -0.5f * std::cos(k * x.x) * std::sin(k * x.y), 0.0f};
    });
    const SameStepsComparison r = runSameSteps(p, 6, "periodic Morris transport velocity", 128);

    int wrapped = 0;  // particles that crossed the seam at x = 0 / L
    for (std::size_t i = 0; i < r.cpu.position.size(); ++i) {
        if (r.cpu.position[i].x < r.start.position[i].x - 0.5f * length) ++wrapped;
        ASSERT_GE(r.gpu.position[i].x, 0.0f);
        ASSERT_LT(r.gpu.position[i].x, length);
    }
    EXPECT_GT(wrapped, 16) << "the drift should carry a column of particles across the seam";
    // The vortex decayed and the drift stayed (momentum is conserved, no walls along x).
    EXPECT_LT(meanSpeed(r.cpu.velocity), meanSpeed(r.start.velocity));
    EXPECT_LT(r.position.max, 0.1 * dx);
    EXPECT_LT(r.position.rms, 0.01 * dx);
    EXPECT_LT(r.velocity.rms, 0.005);
}

// The same setup as taylor_green.json now runs it: Wendland kernel at h = 3Δx, negative pressure
// and planar motion, the lattice uncompressed. On the GPU the kernel shape, the unclamped Tait
// pressure and the held z motion come from the same host-device code as on the CPU.
TEST(CudaSolver, WendlandPlanarNegativePressureMatchesTheCpu) {
    SphParams p;
    const float length = 0.32f, dx = 0.02f;
    p.domain = {{0, 0, 0}, {length, length, 4 * dx}};
    p.periodic = {true, true, false};
    p.particleSpacing = dx;
    p.smoothingRatio = 3.0f;
    p.kernelShape = KernelShape::Wendland;
    p.negativePressure = true;
    p.planar = true;
    p.gravity = {};
    p.speedOfSound = 10.0f;
    p.dynamicViscosity = 1.0f;
    p.artificialViscosity = 0.0f;
    p.viscosityModel = ViscosityModel::Morris;
    p.transportVelocityPressure = 1e5f;
    const float k = 2.0f * 3.14159265f / length;  // 1/m
    fillColumns(p, 16, 16, [&](const Vec3& x) {
        return Vec3{0.5f * std::sin(k * x.x) * std::cos(k * x.y),
                    -0.5f * std::cos(k * x.x) * std::sin(k * x.y), 0.0f};
    });
    const SameStepsComparison r = runSameSteps(p, 6, "Wendland, planar, negative pressure", 128);

    for (const Vec3& v : r.gpu.velocity) ASSERT_EQ(v.z, 0.0f);
    EXPECT_LT(meanSpeed(r.cpu.velocity), meanSpeed(r.start.velocity));
    EXPECT_LT(r.position.max, 0.1 * dx);
    EXPECT_LT(r.position.rms, 0.01 * dx);
    EXPECT_LT(r.velocity.rms, 0.005);
}

// The Poiseuille validation setup in small: x and z periodic, no-slip wall particles at y = 0
// and y = L, Morris viscosity, a body force along x and a background pressure.
TEST(CudaSolver, WallParticlesWithPeriodicAxesMatchTheCpu) {
    SphParams p;
    const float dx = 0.005f;
    p.domain = {{0, 0, 0}, {16 * dx, 16 * dx, 7 * dx}};
    p.periodic = {true, false, true};
    p.particleSpacing = dx;
    p.gravity = {2.0f, 0.0f, 0.0f};
    p.speedOfSound = 2.0f;
    p.dynamicViscosity = 1.0f;
    p.artificialViscosity = 0.0f;
    p.boundaryModel = BoundaryModel::Particles;
    p.viscosityModel = ViscosityModel::Morris;
    p.backgroundPressure = 0.15f * 1000.0f * 4.0f / 7.0f;
    p.fluidBlocks.push_back({p.domain, {}});
    const SameStepsComparison r = runSameSteps(p, 6, "wall particles, periodic x and z");

    // The force drove a flow that the walls hold back: faster in the middle than at the walls.
    double wallSpeed = 0.0, middleSpeed = 0.0;
    int wallCount = 0, middleCount = 0;
    for (std::size_t i = 0; i < r.cpu.position.size(); ++i) {
        const float y = r.cpu.position[i].y;
        if (y < dx) {
            wallSpeed += r.cpu.velocity[i].x;
            ++wallCount;
        } else if (std::fabs(y - 8 * dx) < dx) {
            middleSpeed += r.cpu.velocity[i].x;
            ++middleCount;
        }
    }
    ASSERT_GT(wallCount, 0);
    ASSERT_GT(middleCount, 0);
    EXPECT_GT(middleSpeed / middleCount, 1.5 * wallSpeed / wallCount);
    EXPECT_GT(middleSpeed / middleCount, 0.0);
    EXPECT_LT(r.position.max, 0.1 * dx);
    EXPECT_LT(r.position.rms, 0.01 * dx);
    EXPECT_LT(r.velocity.rms, 0.005);
}

// The hydrostatic validation options (wall particles, gradient correction) on a breaking dam,
// 4 frames (t = 0.0625 s). Its stable step falls to about 2.7·10⁻⁴ s (the CPU took up to 58 steps
// a frame), so 128 a frame. This flow is chaotic: on the CPU alone, a start velocity of 10⁻⁶ m/s
// ended 3.2·10⁻⁸ m rms apart after 1 frame, 1.4·10⁻⁵ after 4 and 2.5·10⁻⁴ after 6 (velocity
// rms 0.0022 and 0.0165 m/s), as far as the backends were apart after 6 (3.5·10⁻⁴ m, 0.022 m/s,
// H100); without gradient correction it was 1.6·10⁻⁴ m after 6.
TEST(CudaSolver, WallParticlesWithGradientCorrectionMatchTheCpu) {
    SphParams p = damBreak();
    p.boundaryModel = BoundaryModel::Particles;
    p.correctKernelGradient = true;
    const SameStepsComparison r = runSameSteps(p, 4, "wall particles, gradient correction", 128);

    EXPECT_GT(frontX(r.cpu.position), 0.2f + p.particleSpacing);
    EXPECT_LT(r.position.max, 0.1 * p.particleSpacing);
    EXPECT_LT(r.position.rms, 0.01 * p.particleSpacing);
    EXPECT_LT(r.velocity.rms, 0.005);
}

// Fluid dropped onto a block on the floor (tests/sph/obstacle_scenes.h): the block's boundary
// particles beside the closed-form walls, and its faces in the integrate kernel. 12 frames of
// 1/64 s (t = 0.19 s): it lands at 0.09 s and runs off the block's sides.
TEST(CudaSolver, ObstacleMeshMatchesTheCpu) {
    const SphParams p = test::obstacleDrop();
    const SameStepsComparison r = runSameSteps(p, 12, "obstacle drop");
    const float dx = p.particleSpacing;
    EXPECT_EQ(test::particlesInside(r.gpu.position, test::obstacleDropBlock(), 0.0f), 0);
    EXPECT_EQ(test::particlesInside(r.cpu.position, test::obstacleDropBlock(), 0.0f), 0);
    // Landed on the block, not fallen through it: 226 on the CPU, 0 without the block.
    int onTop = 0;
    for (const Vec3& x : r.gpu.position) onTop += x.y > 0.08f && x.y < 0.12f ? 1 : 0;
    EXPECT_GT(onTop, 150);
    EXPECT_LT(r.position.max, 3.0 * dx);
    EXPECT_LT(r.position.rms, 0.2 * dx);
    EXPECT_LT(r.velocity.rms, 0.1);
}

// Default settings: the CPU adapts its step every substep, the CUDA backend takes equal steps
// of substepSafety (0.85) times the frame's first bound, so the trajectories differ at first
// order in Δt. The flow must still be the same: 6 frames of 1/60 s, before the front reaches
// the far wall (at about 3 m/s) and splashes.
TEST(CudaSolver, AgreesWithTheCpuBackendAtDefaultSettings) {
    const SphParams p = damBreak();
    auto cpu = makeCpuSolver(p, hardwareThreadCount());
    auto gpu = makeCudaSolver(p, 0);
    int cpuSubsteps = 0, gpuSubsteps = 0;
    StepStats c, g;
    for (int f = 0; f < 6; ++f) {
        c = cpu->advance(1.0 / 60.0);
        g = gpu->advance(1.0 / 60.0);
        cpuSubsteps += c.substeps;
        gpuSubsteps += g.substeps;
        EXPECT_GE(g.smallestTimeStep, 1e-5) << "frame " << f;
    }
    EXPECT_DOUBLE_EQ(gpu->time(), cpu->time());

    const ById a = byId(cpu->particles());
    const ById b = byId(gpu->particles());
    const Deviation x = deviation(a.position, b.position);
    const Vec3 comCpu = centreOfMass(a.position), comGpu = centreOfMass(b.position);
    std::printf(
        "summary: cuda-vs-cpu default settings: position max %.3g m rms %.3g m, "
        "centre of mass offset %.3g m, front %.4f vs %.4f m, substeps %d vs %d, "
        "redos %d\n",
        x.max, x.rms, length(comGpu - comCpu), frontX(b.position), frontX(a.position), gpuSubsteps,
        cpuSubsteps, gpu->frameRedoCount());
    std::printf(
        "summary: cuda-vs-cpu default settings: maxSpeed %.4f vs %.4f m/s, "
        "maxDensityError %.4f vs %.4f\n",
        g.maxSpeed, c.maxSpeed, g.maxDensityError, c.maxDensityError);

    const float dx = p.particleSpacing;
    EXPECT_LT(x.rms, 0.5 * dx);
    EXPECT_LT(length(comGpu - comCpu), 0.1f * dx);
    EXPECT_NEAR(frontX(b.position), frontX(a.position), dx);
    EXPECT_NEAR(g.maxSpeed, c.maxSpeed, 0.1f * c.maxSpeed);
    EXPECT_NEAR(g.maxDensityError, c.maxDensityError, 0.01f);
    // Equal steps at 0.85 of the first bound: somewhat more substeps than the CPU's.
    EXPECT_GE(gpuSubsteps, cpuSubsteps * 9 / 10);
    EXPECT_LE(gpuSubsteps, cpuSubsteps * 8 / 5);
}

// The CPU hydrostatic test's column and bounds (tests/sph/hydrostatic_test.cpp): 1 s of a
// 0.1 × 0.3 × 0.1 m column released from the lattice.
TEST(CudaSolver, HydrostaticColumnStaysBounded) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.1f, 0.4f, 0.1f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.1f, 0.3f, 0.1f}}, {}});
    auto solver = makeCudaSolver(p, 0);
    StepStats stats;
    for (int frame = 0; frame < 20; ++frame) stats = solver->advance(0.05);
    const ParticleState& s = solver->particles();

    std::vector<float> heights;
    for (const Vec3& x : s.position) heights.push_back(x.y);
    std::sort(heights.begin(), heights.end());
    const float surface = heights[heights.size() * 99 / 100];  // m
    const float h = solver->smoothingRadius();
    double speedSum = 0.0, errorSum = 0.0;
    float maxInteriorError = 0.0f;
    std::size_t interior = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        ASSERT_TRUE(isFinite(s.position[i]) && isFinite(s.velocity[i]));
        speedSum += length(s.velocity[i]);
        if (s.position[i].y > surface - h) continue;
        const float error = std::fabs(s.density[i] / p.restDensity - 1.0f);
        maxInteriorError = std::max(maxInteriorError, error);
        errorSum += error;
        ++interior;
    }
    ASSERT_GT(interior, s.size() / 2);
    const double meanSpeed = speedSum / static_cast<double>(s.size());
    const double meanInteriorError = errorSum / static_cast<double>(interior);
    std::printf(
        "summary: cuda hydrostatic: surface %.4f m, mean speed %.4f m/s, interior "
        "|rho/rho0-1| max %.4f mean %.4f, compressed max %.4f, redos %d\n",
        surface, meanSpeed, maxInteriorError, meanInteriorError, stats.maxDensityError,
        solver->frameRedoCount());
    EXPECT_LT(meanSpeed, 0.2);
    EXPECT_LT(stats.maxDensityError, 0.05f);
    EXPECT_LT(stats.meanDensityError, 0.01f);
    EXPECT_LT(meanInteriorError, 0.02);
    EXPECT_LT(maxInteriorError, 0.15f);
    EXPECT_GT(surface, 0.24f);
    EXPECT_LT(surface, 0.31f);
}

// `render --stats` on the device: one report per substep of the attempt that stood, at the CPU's
// steps (same fixed steps as MatchesTheCpuBackendStepForStep, 2 frames = 128 substeps), with the
// CPU's speeds and density errors up to rounding, and the last report equal to the frame's.
TEST(CudaSolver, SubstepReportsMatchTheCpuBackend) {
    const SameStepSolvers solvers = sameStepDamBreak();
    Solver* cpu = solvers.cpu.get();
    CudaSolver* gpu = solvers.gpu.get();
    const double frame = 1.0 / 64.0;  // s
    std::vector<SubstepStats> cpuReports, gpuReports;
    cpu->setSubstepObserver([&](const SubstepStats& s) { cpuReports.push_back(s); });
    gpu->setSubstepObserver([&](const SubstepStats& s) { gpuReports.push_back(s); });
    for (int f = 0; f < 2; ++f) {
        const std::size_t before = gpuReports.size();
        cpu->advance(frame);
        const StepStats stats = gpu->advance(frame);
        ASSERT_EQ(gpuReports.size() - before, static_cast<std::size_t>(stats.substeps));
        EXPECT_EQ(gpuReports.back().time, gpu->time());
        EXPECT_EQ(gpuReports.back().maxSpeed, stats.maxSpeed);
        EXPECT_EQ(gpuReports.back().maxDensityError, stats.maxDensityError);
        EXPECT_EQ(gpuReports.back().meanDensityError, stats.meanDensityError);
    }
    ASSERT_EQ(gpuReports.size(), cpuReports.size());
    for (std::size_t k = 0; k < gpuReports.size(); ++k) {
        const SubstepStats& g = gpuReports[k];
        const SubstepStats& c = cpuReports[k];
        EXPECT_NEAR(g.time, c.time, 1e-12) << "substep " << k;
        EXPECT_EQ(g.timeStep, c.timeStep) << "substep " << k;
        EXPECT_NEAR(g.maxSpeed, c.maxSpeed, 0.01f * c.maxSpeed + 1e-3f) << "substep " << k;
        EXPECT_NEAR(g.maxDensityError, c.maxDensityError, 2e-3f) << "substep " << k;
        EXPECT_NEAR(g.meanDensityError, c.meanDensityError, 5e-4f) << "substep " << k;
        EXPECT_EQ(g.densityIterations, 0);
    }
    EXPECT_GT(gpuReports.back().maxSpeed, 0.1f);  // the dam is breaking
    gpu->setSubstepObserver({});
    const std::size_t stopped = gpuReports.size();
    gpu->advance(frame);
    EXPECT_EQ(gpuReports.size(), stopped);
}

TEST(CudaSolver, FramesLandOnTheirEndAndKeepEveryParticle) {
    auto solver = makeCudaSolver(damBreak(), 0);
    double expected = 0.0;
    for (int frame = 0; frame < 3; ++frame) {
        const StepStats stats = solver->advance(1.0 / 60.0);
        expected += 1.0 / 60.0;
        EXPECT_EQ(solver->time(), expected);
        EXPECT_GT(stats.substeps, 10);
        EXPECT_DOUBLE_EQ(stats.smallestTimeStep * stats.substeps, 1.0 / 60.0);
        EXPECT_GT(stats.maxSpeed, 0.0f);
        EXPECT_GE(stats.maxDensityError, stats.meanDensityError);
    }
    const StepStats none = solver->advance(0.0);
    EXPECT_EQ(none.substeps, 0);
    EXPECT_EQ(solver->time(), expected);
    EXPECT_THROW(solver->advance(-1.0), std::runtime_error);

    std::vector<std::uint32_t> ids = solver->particles().id;
    ASSERT_EQ(ids.size(), solver->particleCount());
    std::sort(ids.begin(), ids.end());
    for (std::size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i);
}

// What the renderer and the surface extractor read without a host copy.
TEST(CudaSolver, DevicePositionsAreTheDownloadedPositions) {
    auto solver = makeCudaSolver(damBreak(), 0);
    solver->advance(1.0 / 60.0);
    const std::size_t n = solver->particleCount();
    ASSERT_NE(solver->devicePositions(), nullptr);
    ASSERT_NE(solver->stream(), nullptr);

    std::vector<Vec3> direct(n);
    FS_CUDA_CHECK(cudaMemcpy(direct.data(), solver->devicePositions(), n * sizeof(Vec3),
                             cudaMemcpyDeviceToHost));
    Vec3* target = nullptr;
    FS_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&target), n * sizeof(Vec3)));
    solver->copyPositionsTo(target, n);
    std::vector<Vec3> copied(n);
    FS_CUDA_CHECK(cudaStreamSynchronize(solver->stream()));
    FS_CUDA_CHECK(cudaMemcpy(copied.data(), target, n * sizeof(Vec3), cudaMemcpyDeviceToHost));
    EXPECT_THROW(solver->copyPositionsTo(target, n - 1), std::runtime_error);
    FS_CUDA_CHECK(cudaFree(target));

    const std::vector<Vec3>& downloaded = solver->particles().position;
    ASSERT_EQ(downloaded.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(direct[i], downloaded[i]) << i;
        ASSERT_EQ(copied[i], downloaded[i]) << i;
    }
}

// 125 particles thrown at 500 m/s with c0 = 20 m/s: over the 20·c0 runaway limit from the first
// substep, however short. Both backends stop with SimulationError instead of running on.
TEST(CudaSolver, RunawayVelocityStopsWithSimulationError) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.2f, 0.2f, 0.2f}};
    p.particleSpacing = 0.01f;
    p.speedOfSound = 20.0f;
    p.fluidBlocks.push_back({{{0.05f, 0.05f, 0.05f}, {0.1f, 0.1f, 0.1f}}, {500.0f, 0.0f, 0.0f}});
    auto gpu = makeCudaSolver(p, 0);
    try {
        gpu->advance(1e-4);
        FAIL() << "no SimulationError";
    } catch (const SimulationError& error) {
        const std::string message = error.what();
        std::printf("summary: cuda runaway message: %s\n", message.c_str());
        EXPECT_NE(message.find("runaway"), std::string::npos) << message;
        EXPECT_NE(message.find("SPH simulation failed at t = "), std::string::npos) << message;
        // Kernels skip work once a particle failed, so not every broken particle is counted.
        EXPECT_NE(message.find(" particle"), std::string::npos) << message;
    }
    auto cpu = makeCpuSolver(p, 1);
    EXPECT_THROW(cpu->advance(1e-4), SimulationError);
    // The state stays the last good one: finite and at the frame start.
    EXPECT_EQ(gpu->time(), 0.0);
    for (const Vec3& x : gpu->particles().position) ASSERT_TRUE(isFinite(x));
}

// 10 km/s needs a step of 8e-7 s: a frame of 1/60 s would take over 20000 substeps.
TEST(CudaSolver, HugeVelocityStopsAtTheSubstepLimit) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.2f, 0.2f, 0.2f}};
    p.particleSpacing = 0.01f;
    p.speedOfSound = 20.0f;
    p.fluidBlocks.push_back({{{0.05f, 0.05f, 0.05f}, {0.1f, 0.1f, 0.1f}}, {1e4f, 0.0f, 0.0f}});
    auto gpu = makeCudaSolver(p, 0);
    try {
        gpu->advance(1.0 / 60.0);
        FAIL() << "no SimulationError";
    } catch (const SimulationError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("maxSubstepsPerFrame"), std::string::npos) << message;
    }
}

TEST(CudaSolver, AMissingDeviceIsAClearError) {
    EXPECT_THROW(makeCudaSolver(damBreak(), 4096), CudaError);
}

}  // namespace
}  // namespace fluid
