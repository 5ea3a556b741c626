#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "sim/sph/solver.h"
#include "sim/sph/sph_constants.h"
#include "tests/sph/solver_test_support.h"
#include "tests/sph/sph_energy.h"

namespace fluid {
namespace {

using test::smallDamBreak;

TEST(CpuSolver, ResultsDoNotDependOnTheThreadCount) {
    const ParticleState expected = test::expectIndependentOfThreadCount(smallDamBreak(), 3);
    ASSERT_EQ(expected.size(), 3000u);
    // The dam did start to break, so the comparison is not of a resting state.
    float maxX = 0.0f;
    for (const Vec3& x : expected.position) maxX = std::max(maxX, x.x);
    EXPECT_GT(maxX, 0.17f);
}

TEST(CpuSolver, SubstepsLandExactlyOnTheFrameEnd) {
    auto solver = makeCpuSolver(smallDamBreak(), 2);
    double expected = 0.0;
    for (int frame = 0; frame < 4; ++frame) {
        const StepStats stats = solver->advance(1.0 / 60.0);
        expected += 1.0 / 60.0;
        EXPECT_EQ(solver->time(), expected);
        EXPECT_GT(stats.substeps, 10);
        // No sliver of a step at the end: the remainder is split evenly.
        EXPECT_GT(stats.smallestTimeStep, 0.3 * stats.largestTimeStep);
        EXPECT_GT(stats.maxSpeed, 0.0f);
        EXPECT_GE(stats.maxDensityError, stats.meanDensityError);
    }
    const StepStats none = solver->advance(0.0);
    EXPECT_EQ(none.substeps, 0);
    EXPECT_EQ(solver->time(), expected);
}

TEST(CpuSolver, IdsAreAPermutationOfTheFillOrder) {
    auto solver = makeCpuSolver(smallDamBreak(), 2);
    solver->advance(0.01);
    std::vector<std::uint32_t> ids = solver->particles().id;
    std::sort(ids.begin(), ids.end());
    for (std::size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i);
}

// One particle dropped in the box: with full restitution it bounces without gaining energy,
// with none it comes to rest on the floor.
SphParams singleParticle(float restitution) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.2f, 0.5f, 0.2f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0.1f, 0.3f, 0.1f}, {0.11f, 0.31f, 0.11f}}, {0.5f, 0.0f, 0.2f}});
    p.speedOfSound = 20.0f;
    p.boundaryRestitution = restitution;
    p.dynamicViscosity = 0.0f;
    return p;
}

TEST(CpuSolver, BouncingParticleGainsNoEnergy) {
    const SphParams p = singleParticle(1.0f);
    auto solver = makeCpuSolver(p, 1);
    const double initial = specificEnergy(solver->particles(), p, p.speedOfSound);
    double highest = initial;
    for (int frame = 0; frame < 180; ++frame) {  // 3 s, several floor and wall hits
        solver->advance(1.0 / 60.0);
        highest = std::max(highest, specificEnergy(solver->particles(), p, p.speedOfSound));
    }
    EXPECT_LE(highest, initial * 1.005);
    // Still bouncing: elastic hits keep the energy within 3 %.
    EXPECT_GE(specificEnergy(solver->particles(), p, p.speedOfSound), initial * 0.97);
}

TEST(CpuSolver, InelasticWallStopsTheParticle) {
    const SphParams p = singleParticle(0.0f);
    auto solver = makeCpuSolver(p, 1);
    for (int frame = 0; frame < 60; ++frame) solver->advance(1.0 / 60.0);
    const ParticleState& s = solver->particles();
    EXPECT_LT(std::fabs(s.velocity[0].y), 1e-3f);
    EXPECT_LT(s.position[0].y, 0.001f);
    EXPECT_GE(s.position[0].y, p.domain.lo.y);
}

TEST(CpuSolver, RestingBlockGainsNoEnergy) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.2f, 0.3f, 0.1f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.2f, 0.1f, 0.1f}}, {}});
    auto solver = makeCpuSolver(p, 2);
    const float c0 = deriveConstants(p).speedOfSound;
    const double initial = specificEnergy(solver->particles(), p, c0);
    double highest = initial;
    for (int frame = 0; frame < 30; ++frame) {
        solver->advance(1.0 / 60.0);
        highest = std::max(highest, specificEnergy(solver->particles(), p, c0));
    }
    // Kinetic + potential + elastic energy only decreases (viscosity, inelastic walls); 0.1 %
    // is allowed for the time integration's error (measured: it never rose).
    EXPECT_LE(highest, initial * 1.001);
    EXPECT_LT(specificEnergy(solver->particles(), p, c0), initial);
    for (const Vec3& x : solver->particles().position) {
        ASSERT_GE(x.y, 0.0f);
        ASSERT_LE(x.y, 0.12f);
    }
}

// The calibrated mass and the wall layers put the initial lattice at rest density everywhere
// below the free surface: inside, against the walls, along edges and in corners.
TEST(CpuSolver, InitialLatticeIsAtRestDensity) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.1f, 0.2f, 0.1f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.1f, 0.1f, 0.1f}}, {}});
    auto solver = makeCpuSolver(p, 1);
    const ParticleState& s = solver->particles();
    const float h = solver->smoothingRadius();
    float interiorError = 0.0f, faceError = 0.0f, edgeError = 0.0f;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec3 x = s.position[i];
        if (x.y > 0.1f - h) continue;  // the free surface is under-dense
        const float error = std::fabs(s.density[i] / p.restDensity - 1.0f);
        const int walls =
            int(x.x < h || x.x > 0.1f - h) + int(x.z < h || x.z > 0.1f - h) + int(x.y < h);
        float& worst = walls == 0 ? interiorError : walls == 1 ? faceError : edgeError;
        worst = std::max(worst, error);
    }
    std::printf("initial lattice: max |rho/rho0-1| interior %.2e, faces %.2e, edges/corners %.2e\n",
                interiorError, faceError, edgeError);
    EXPECT_LT(interiorError, 1e-5f);
    EXPECT_LT(faceError, 0.004f);
    EXPECT_LT(edgeError, 0.012f);
}

TEST(CpuSolver, TooManySubstepsIsASimulationError) {
    SphParams p = smallDamBreak();
    p.maxSubstepsPerFrame = 3;
    auto solver = makeCpuSolver(p, 1);
    try {
        solver->advance(0.1);
        FAIL() << "expected SimulationError";
    } catch (const SimulationError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("maxSubstepsPerFrame"), std::string::npos) << message;
        EXPECT_NE(message.find("t = "), std::string::npos) << message;
        EXPECT_NE(message.find("grid cells"), std::string::npos) << message;
    }
}

TEST(CpuSolver, TimeStepUnderTheMinimumIsASimulationError) {
    SphParams p = smallDamBreak();
    p.minTimeStep = 1e-3f;  // the CFL step of this scene is about 4e-4 s
    auto solver = makeCpuSolver(p, 1);
    try {
        solver->advance(0.1);
        FAIL() << "expected SimulationError";
    } catch (const SimulationError& e) {
        EXPECT_NE(std::string(e.what()).find("minTimeStep"), std::string::npos) << e.what();
    }
}

// WCSPH's broken substep is undone and retried at half the step (substep_schedule.h). A layer on
// the floor of a channel periodic in x and z is pushed along x at 400 m/s², starting at just
// under the runaway speed, 20·c0: every step brings it closer, steps break and are retried, and
// the run ends when halving no longer helps. Replaying the accepted steps, one advance() each from
// the same start, must give the same particles bit for bit: a retry leaves nothing of the broken
// attempt behind (positions, velocities, densities, pressures, accelerations, order).
TEST(CpuSolver, RetriedSubstepsLeaveTheStateTheAcceptedStepsMake) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.1f, 0.1f, 0.1f}};
    p.periodic = {true, false, true};
    p.particleSpacing = 0.01f;
    p.speedOfSound = 2.0f;  // m/s: runaway above 40 m/s
    p.gravity = {400.0f, -9.81f, 0.0f};
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.1f, 0.04f, 0.1f}}, {39.9f, 0.0f, 0.0f}});

    std::vector<double> acceptedSteps;  // s
    std::string error;
    auto retried = makeCpuSolver(p, 2);
    retried->setSubstepObserver(
        [&](const SubstepStats& s) { acceptedSteps.push_back(s.timeStep); });
    try {
        retried->advance(0.01);
    } catch (const SimulationError& e) {
        error = e.what();
    }
    EXPECT_NE(error.find("runaway velocity"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    // The CFL step changes by a few per cent a step; a halving is a retry that was accepted.
    int halvings = 0;
    for (std::size_t i = 1; i < acceptedSteps.size(); ++i)
        if (acceptedSteps[i] <= 0.5 * acceptedSteps[i - 1]) ++halvings;
    ASSERT_GE(halvings, 1) << acceptedSteps.size() << " accepted steps";

    auto reference = makeCpuSolver(p, 2);
    for (const double step : acceptedSteps)
        ASSERT_EQ(reference->advance(step).substeps, 1) << "premise: accepted steps do not break";
    EXPECT_EQ(retried->time(), reference->time());
    const ParticleState& a = retried->particles();
    const ParticleState& b = reference->particles();
    const std::string trace = std::to_string(acceptedSteps.size()) + " accepted steps, " +
                              std::to_string(halvings) + " of them retried";
    EXPECT_TRUE(test::bitIdentical(a.id, b.id)) << trace;
    EXPECT_TRUE(test::bitIdentical(a.position, b.position)) << trace;
    EXPECT_TRUE(test::bitIdentical(a.velocity, b.velocity)) << trace;
    EXPECT_TRUE(test::bitIdentical(a.density, b.density)) << trace;
    EXPECT_TRUE(test::bitIdentical(a.pressure, b.pressure)) << trace;
}

TEST(CpuSolver, ReportsMassAndRadius) {
    auto solver = makeCpuSolver(smallDamBreak(), 1);
    // ρ0·Δx³ over the lattice's poly6 sum Σ W·Δx³ = 1.009775 at h = 2Δx.
    EXPECT_NEAR(solver->particleMass(), 1000.0f * 1e-6f / 1.009775f, 1e-9f);
    EXPECT_FLOAT_EQ(solver->smoothingRadius(), 0.02f);
    EXPECT_EQ(solver->time(), 0.0);
    EXPECT_THROW(solver->advance(-1.0), std::runtime_error);
}

}  // namespace
}  // namespace fluid
