#pragma once

// Stress suite for both pressure solvers (WCSPH and DFSPH) on any backend: time steps at the
// validation limit, viscosity from 0 to 10⁴× water's, extreme stiffness, overlapping blocks, fluid
// started outside the box, a 100 m/s particle (also into a thin obstacle), an empty scene, a
// single particle. Every frame the
// state must be finite and inside the box; a run that cannot go on must throw SimulationError
// with one line naming the time, the particles and why. FLUIDSIM_STRESS_LARGE=1 runs 8× the
// particles for 4× the frames. Included by exactly one file of each test executable, which
// instantiates StressTest with its backends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "sim/core/stop_request.h"
#include "sim/sph/dfsph_setup.h"
#include "sim/sph/particle_fill.h"
#include "sim/sph/solver.h"
#include "sim/sph/sph_constants.h"
#include "tests/sph/obstacle_scenes.h"

namespace fluid::stress {

inline bool largeRun() {
    const char* value = std::getenv("FLUIDSIM_STRESS_LARGE");
    return value != nullptr && std::string(value) == "1";
}

inline float spacing() {
    return largeRun() ? 0.005f : 0.01f;
}  // m
inline int frames(int small) {
    return largeRun() ? 4 * small : small;
}

// One backend and pressure solver the suite runs on; each test executable instantiates the suite
// with its own (stress_test.cpp: the CPU's, tests/gpu/cuda_stress_test.cpp: CUDA's).
struct StressBackend {
    std::string name;  // test name suffix, e.g. "cpu_dfsph"
    PressureSolver method = PressureSolver::Wcsph;
    std::function<std::unique_ptr<Solver>(const SphParams&)> make;
};

inline std::string stressBackendName(const ::testing::TestParamInfo<StressBackend>& backend) {
    return backend.param.name;
}

// A 0.1 m cube of water in the corner of a 0.2 × 0.2 × 0.1 m tank (1 000 particles at 1 cm).
inline SphParams stressScene(PressureSolver method) {
    SphParams p;
    p.method = method;
    p.domain = {{0, 0, 0}, {0.2f, 0.2f, 0.1f}};
    p.particleSpacing = spacing();
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.1f, 0.1f, 0.1f}}, {}});
    return p;
}

// How a stressed run ended: every frame done, or the SimulationError that stopped it.
struct RunOutcome {
    int framesDone = 0;
    std::optional<std::string> error;
    double smallestTimeStep = 1e30;  // s, over all frames
    double largestTimeStep = 0.0;    // s
    std::vector<StepStats> frames;
};

// Checks the state after construction and after every frame: finite, and inside the domain.
inline void expectHealthy(const SphParams& p, const ParticleState& s, int frame) {
    const float slack = 1e-5f;  // m
    std::size_t broken = 0, outside = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const bool finite = isFinite(s.position[i]) && isFinite(s.velocity[i]) &&
                            std::isfinite(s.density[i]) && std::isfinite(s.pressure[i]);
        if (!finite) ++broken;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(s.position[i][axis] >= p.domain.lo[axis] - slack &&
                  s.position[i][axis] <= p.domain.hi[axis] + slack)) {
                ++outside;
                break;
            }
        }
    }
    EXPECT_EQ(broken, 0u) << "non-finite particles after frame " << frame;
    EXPECT_EQ(outside, 0u) << "particles outside the domain after frame " << frame;
}

// A SimulationError is one line that says when ("t = "), where (particles, or that none was
// identified) and why (after the colon).
inline void expectWellFormedError(const std::string& message) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find("t = "), std::string::npos) << message;
    EXPECT_NE(message.find("particle"), std::string::npos) << message;
    EXPECT_NE(message.find(": "), std::string::npos) << message;
}

// A test's own check of the state after each frame, beside expectHealthy's.
using FrameCheck = std::function<void(const ParticleState& state, int frame)>;

inline RunOutcome runChecked(const StressBackend& backend, const SphParams& p, int frameCount,
                             const FrameCheck& check = {}) {
    RunOutcome outcome;
    std::unique_ptr<Solver> solver = backend.make(p);
    expectHealthy(p, solver->particles(), 0);
    try {
        for (int frame = 1; frame <= frameCount; ++frame) {
            const StepStats stats = solver->advance(1.0 / 60.0);
            expectHealthy(p, solver->particles(), frame);
            if (check) check(solver->particles(), frame);
            EXPECT_TRUE(std::isfinite(stats.maxSpeed) && std::isfinite(stats.maxDensityError))
                << "frame " << frame;
            outcome.smallestTimeStep = std::min(outcome.smallestTimeStep, stats.smallestTimeStep);
            outcome.largestTimeStep = std::max(outcome.largestTimeStep, stats.largestTimeStep);
            outcome.frames.push_back(stats);
            ++outcome.framesDone;
        }
    } catch (const SimulationError& error) {
        outcome.error = error.what();
        expectWellFormedError(*outcome.error);
        expectHealthy(p, solver->particles(), outcome.framesDone);  // the last good state
    }
    return outcome;
}

class StressTest : public ::testing::TestWithParam<StressBackend> {
  protected:
    SphParams scene() const { return stressScene(GetParam().method); }
    bool wcsph() const { return GetParam().method == PressureSolver::Wcsph; }
    std::unique_ptr<Solver> make(const SphParams& p) const { return GetParam().make(p); }
    RunOutcome run(const SphParams& p, int frameCount, const FrameCheck& check = {}) const {
        return runChecked(GetParam(), p, frameCount, check);
    }
    // The stress scene with c0 = 20 m/s and one particle launched at 100 m/s along x from the
    // lattice cell at `corner` (m).
    SphParams withFastParticle(const Vec3& corner) const {
        SphParams p = scene();
        p.speedOfSound = 20.0f;
        const float dx = p.particleSpacing;
        p.fluidBlocks.push_back({{corner, corner + Vec3{dx, dx, dx}}, {100.0f, 0.0f, 0.0f}});
        return p;
    }
};

TEST_P(StressTest, TimeStepFactorOverTheLimitIsRefusedByName) {
    SphParams p = scene();
    p.cflFactor = 4.0f;  // 10× the default 0.4
    p.maxTimeStep = 1.0f;
    try {
        make(p);
        FAIL() << "cflFactor 4 was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("cflFactor"), std::string::npos) << error.what();
    }
}

// The largest accepted CFL factor (2.5× the default) with no cap on the step: the solver must
// still keep the state finite (retrying with smaller steps where a step breaks).
TEST_P(StressTest, LargestAcceptedTimeStepStaysFinite) {
    SphParams p = scene();
    p.cflFactor = 1.0f;
    p.maxTimeStep = 1.0f;
    const RunOutcome outcome = run(p, frames(10));
    EXPECT_FALSE(outcome.error) << *outcome.error;
}

TEST_P(StressTest, ViscosityFromZeroToTenThousandTimesWater) {
    for (const float viscosity : {0.0f, 1e-3f, 1.0f, 10.0f}) {  // Pa·s; water ≈ 1e-3
        SCOPED_TRACE(viscosity);
        SphParams p = scene();
        p.dynamicViscosity = viscosity;
        p.artificialViscosity = viscosity == 0.0f ? 0.0f : p.artificialViscosity;
        const RunOutcome outcome = run(p, frames(6));
        EXPECT_FALSE(outcome.error) << *outcome.error;
        // The explicit viscosity limits the step to what damps the lattice's fastest-damped wave
        // in one step (viscous_step.h): about 0.25·Δx²/ν, half the former 0.125·h²/ν.
        if (viscosity > 0.0f) {
            const SphConstants constants = deriveConstants(p);
            const double viscous = p.method == PressureSolver::Dfsph
                                       ? makeDfsphModel(p, constants).viscousTimeStep
                                       : constants.timeStep.viscousTimeStep;
            const double h = 2.0 * p.particleSpacing;
            EXPECT_LT(viscous, 0.125 * h * h / (viscosity / p.restDensity));
            EXPECT_LE(outcome.largestTimeStep, viscous * 1.001);
        }
    }
}

// Beyond the range above: 100 Pa·s (10⁵× water), with WCSPH's Morris operator, whose pair weight
// grows as 1/r between close particles. A 0.1 × 0.2 × 0.1 m column (2 000 particles) spreading in
// a 0.4 × 0.3 × 0.2 m tank, as the tiny scene: as it settles its particles pack closer than the
// lattice the viscous step is derived on (viscous_step.h), and with that step alone particles
// near the floor burst to 2.1–4.4 m/s from t = 0.28 s. The step must keep within every particle's
// own viscous rate too (ViscousRate, time_step_rule.h): no particle may then move faster than a
// free fall from the top of the column, sqrt(2gH). DFSPH has Müller's operator only.
TEST_P(StressTest, VeryViscousColumnSettlesWithoutBursts) {
    SphParams p = scene();
    p.domain = {{0, 0, 0}, {0.4f, 0.3f, 0.2f}};
    p.fluidBlocks[0].box = {{0, 0, 0}, {0.1f, 0.2f, 0.1f}};
    p.dynamicViscosity = 100.0f;  // Pa·s
    if (wcsph()) p.viscosityModel = ViscosityModel::Morris;
    // 0.4 s at either size: the bursts come at a time, not after a number of steps (the large
    // run's 8× particles take 4× the substeps already: 19 min for 1.6 s on the dev machine).
    const RunOutcome outcome = run(p, 24);
    ASSERT_FALSE(outcome.error) << *outcome.error;
    const float freeFall = std::sqrt(2.0f * 9.81f * 0.2f);  // m/s, from the column's top
    for (std::size_t frame = 0; frame < outcome.frames.size(); ++frame)
        EXPECT_LT(outcome.frames[frame].maxSpeed, freeFall) << "frame " << frame + 1;
}

// c0 = 0.5 m/s, under the 1.4 m/s the falling column reaches: WCSPH compresses a lot but must
// stay finite; DFSPH does not use c0.
TEST_P(StressTest, VerySoftFluidStaysFinite) {
    SphParams p = scene();
    p.speedOfSound = 0.5f;
    const RunOutcome outcome = run(p, frames(10));
    EXPECT_FALSE(outcome.error) << *outcome.error;
}

// c0 = 10⁴ m/s: WCSPH's acoustic step (0.8 µs) would need 20 000 substeps a frame, more than
// maxSubstepsPerFrame (200 here), so it must stop with a clear error; DFSPH does not use c0 and
// runs.
TEST_P(StressTest, VeryStiffFluidRunsOrStopsClearly) {
    SphParams p = scene();
    p.speedOfSound = 1e4f;
    p.maxSubstepsPerFrame = 200;  // the default 2 000 fails the same way, 10× slower
    const RunOutcome outcome = run(p, frames(3));
    if (wcsph()) {
        ASSERT_TRUE(outcome.error);
        EXPECT_NE(outcome.error->find("maxSubstepsPerFrame"), std::string::npos) << *outcome.error;
        EXPECT_EQ(outcome.framesDone, 0);
    } else {
        EXPECT_FALSE(outcome.error) << *outcome.error;
    }
}

// The scene file's whole range of kernel support, h = 1.2Δx (only the 6 face neighbours) to 4Δx
// (~250): each solver must keep the state finite. DFSPH's sweeps blew up at 2.5Δx and beyond
// while their relaxation was fixed at h = 2Δx's (dfsph_setup.cpp).
TEST_P(StressTest, KernelSupportAcrossTheSceneRange) {
    for (const float ratio : {1.2f, 4.0f}) {
        SCOPED_TRACE(ratio);
        SphParams p = scene();
        p.smoothingRatio = ratio;
        const RunOutcome outcome = run(p, frames(6));
        EXPECT_FALSE(outcome.error) << *outcome.error;
    }
}

// Two blocks on exactly the same box: the second adds no particles (no coincident pairs, no
// doubled density) and the run is the single block's.
TEST_P(StressTest, OverlappingBlocksDoNotStackParticles) {
    SphParams p = scene();
    const std::size_t single = fillBlocks(p).size();
    p.fluidBlocks.push_back(p.fluidBlocks[0]);
    auto solver = make(p);
    EXPECT_EQ(solver->particles().size(), single);
    const float densest =
        *std::max_element(solver->particles().density.begin(), solver->particles().density.end());
    EXPECT_LT(densest, 1.01f * p.restDensity);
    const RunOutcome outcome = run(p, frames(3));
    EXPECT_FALSE(outcome.error) << *outcome.error;
}

// A block that reaches past the walls, and one wholly outside: only lattice points inside the
// domain become particles, and they stay inside.
TEST_P(StressTest, FluidStartedOutsideTheBoxIsLeftOut) {
    SphParams p = scene();
    p.fluidBlocks[0].box = {{-0.05f, 0.05f, -0.05f}, {0.05f, 0.15f, 0.05f}};
    p.fluidBlocks.push_back({{{0.5f, 0.5f, 0.5f}, {0.6f, 0.6f, 0.6f}}, {}});
    const float dx = p.particleSpacing;
    const std::size_t expected = static_cast<std::size_t>(
        std::lround(0.05f / dx) * std::lround(0.1f / dx) * std::lround(0.05f / dx));
    auto solver = make(p);
    EXPECT_EQ(solver->particles().size(), expected);
    const RunOutcome outcome = run(p, frames(6));
    EXPECT_FALSE(outcome.error) << *outcome.error;
}

// One particle at 100 m/s among the resting block (c0 given, 20 m/s): the step shrinks to the
// fast particle's CFL limit and grows back once the wall has stopped it.
TEST_P(StressTest, FastParticleShrinksTheStepWhichThenRecovers) {
    const SphParams p = withFastParticle({0.15f, 0.15f, 0.05f});
    const RunOutcome outcome = run(p, frames(8));
    ASSERT_FALSE(outcome.error) << *outcome.error;
    const float h = 2.0f * p.particleSpacing;
    const double fastLimit = p.cflFactor * h / 100.0;  // s, CFL of the launched particle alone
    EXPECT_LE(outcome.frames.front().smallestTimeStep, fastLimit * 1.001);
    EXPECT_GT(outcome.frames.back().largestTimeStep, 3.0 * outcome.frames.front().smallestTimeStep);
    EXPECT_LT(outcome.frames.back().maxSpeed, 10.0f);
}

// The same launch at a plate 2 mm thick across the tank, thinner than the spacing, so it has no
// boundary particles: its face alone must stop the particle, which then slides down it.
TEST_P(StressTest, FastParticleIsStoppedByAThinObstacle) {
    SphParams p = withFastParticle({0.12f, 0.15f, 0.05f});
    const Aabb plate{{0.15f, 0.0f, 0.0f}, {0.152f, 0.2f, 0.1f}};
    p.obstacles.push_back(test::boxMesh(plate));
    int through = 0;
    const RunOutcome outcome = run(p, frames(8), [&](const ParticleState& s, int frame) {
        for (const Vec3& x : s.position) {
            if (x.x < plate.lo.x) continue;
            ADD_FAILURE() << "through the plate in frame " << frame;
            ++through;
        }
    });
    ASSERT_FALSE(outcome.error) << *outcome.error;
    EXPECT_EQ(through, 0);
    EXPECT_LT(outcome.frames.back().maxSpeed, 10.0f);
}

// The same launch alone in the box with the automatic c0, 10× the fastest block: 1 000 m/s.
// WCSPH's acoustic step is then 7 µs even after the wall has stopped the particle, so the first
// frame needs more than maxSubstepsPerFrame: the error must say so and name c0. DFSPH's step
// follows the flow speed only and runs.
TEST_P(StressTest, FastParticleWithAutomaticSpeedOfSound) {
    SphParams p = scene();
    const float dx = p.particleSpacing;
    p.fluidBlocks[0] = {{{0.05f, 0.05f, 0.05f}, {0.05f + dx, 0.05f + dx, 0.05f + dx}},
                        {100.0f, 0.0f, 0.0f}};
    p.maxSubstepsPerFrame = 500;
    const RunOutcome outcome = run(p, frames(4));
    if (wcsph()) {
        ASSERT_TRUE(outcome.error);
        EXPECT_NE(outcome.error->find("maxSubstepsPerFrame"), std::string::npos) << *outcome.error;
        EXPECT_NE(outcome.error->find("c0 1000 m/s"), std::string::npos) << *outcome.error;
        EXPECT_NE(outcome.error->find("1 particle in"), std::string::npos) << *outcome.error;
        return;
    }
    ASSERT_FALSE(outcome.error) << *outcome.error;
    ASSERT_FALSE(outcome.frames.empty());
    // Stopped by the wall: what is left is the fall under gravity (0.65 m/s by the end) and the
    // rebound from the wall's solve, a few % of the launch speed. The rebound grows with the
    // steps the particle takes once it has slowed down: 0.97 and 1.44 m/s measured with the old
    // and the present substep split at a 2 ms step cap, 2.39 m/s at the 5 ms cap.
    EXPECT_LT(outcome.frames.back().maxSpeed, 0.03f * 100.0f);
}

// A stop requested before advance() (Ctrl-C: sim/core/stop_request.h) ends it before its first
// substep; once cleared, the solver goes on from where it was.
TEST_P(StressTest, RequestedStopEndsAdvanceBeforeItsFirstSubstep) {
    auto solver = make(scene());
    requestStop();
    EXPECT_THROW(solver->advance(1.0), Interrupted);
    clearStopRequest();
    EXPECT_EQ(solver->time(), 0.0);
    solver->advance(1.0 / 60.0);
    EXPECT_NEAR(solver->time(), 1.0 / 60.0, 1e-12);
    expectHealthy(scene(), solver->particles(), 1);
}

TEST_P(StressTest, EmptySceneAdvancesTime) {
    SphParams p = scene();
    p.fluidBlocks.clear();
    auto solver = make(p);
    EXPECT_EQ(solver->particles().size(), 0u);
    for (int frame = 0; frame < 3; ++frame) {
        const StepStats stats = solver->advance(1.0 / 60.0);
        EXPECT_GE(stats.substeps, 1);
        EXPECT_EQ(stats.maxSpeed, 0.0f);
        EXPECT_EQ(stats.maxDensityError, 0.0f);
        EXPECT_TRUE(std::isfinite(stats.densitySolveError));
        EXPECT_TRUE(std::isfinite(stats.divergenceSolveError));
    }
    EXPECT_NEAR(solver->time(), 3.0 / 60.0, 1e-12);
}

// One particle dropped from 0.15 m lands on the floor and rests there.
TEST_P(StressTest, SingleParticleFallsAndRests) {
    SphParams p = scene();
    const float dx = p.particleSpacing;
    p.fluidBlocks[0] = {{{0.1f, 0.15f, 0.05f}, {0.1f + dx, 0.15f + dx, 0.05f + dx}}, {}};
    auto probe = make(p);
    ASSERT_EQ(probe->particles().size(), 1u);
    const RunOutcome outcome = run(p, frames(20));
    ASSERT_FALSE(outcome.error) << *outcome.error;
    for (int frame = 0; frame < frames(20); ++frame) probe->advance(1.0 / 60.0);
    EXPECT_LT(probe->particles().position[0].y, 0.01f);
    EXPECT_LT(length(probe->particles().velocity[0]), 0.2f);
}

}  // namespace fluid::stress
