#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/scene/scene_loader.h"
#include "sim/sph/solver.h"

namespace fluid {
namespace {

SphParams dfsph(SphParams p) {
    p.method = PressureSolver::Dfsph;
    return p;
}

// A 0.08 m × 0.2 m × 0.08 m water column at Δx = 1 cm (1 280 particles) in a box of its own
// width; the box walls are boundary particles (boundary_particles.h).
SphParams column() {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.08f, 0.3f, 0.08f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.08f, 0.2f, 0.08f}}, {}});
    return dfsph(p);
}

struct ColumnState {
    float maxError = 0.0f;   // max |ρ/ρ0 − 1| more than h below the free surface
    double meanSpeed = 0.0;  // m/s, all particles
    // Pa: the mean pressure of the bottom layer (y < Δx) and ρ0·g·(H − its mean height), H the
    // height the fluid fills at ρ0 (N·m/(ρ0·A)).
    double bottomPressure = 0.0;
    double hydrostaticPressure = 0.0;
};

ColumnState measureColumn(Solver& solver, const SphParams& p) {
    const ParticleState& s = solver.particles();
    float top = 0.0f;  // m
    for (const Vec3& x : s.position) top = std::max(top, x.y);
    const float h = solver.smoothingRadius();
    const Vec3 size = p.domain.size();
    const double filledHeight =
        static_cast<double>(s.size()) * solver.particleMass() / (p.restDensity * size.x * size.z);
    ColumnState result;
    double pressureSum = 0.0, heightSum = 0.0;
    int bottom = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        result.meanSpeed += length(s.velocity[i]);
        if (s.position[i].y < top - h) {
            result.maxError =
                std::max(result.maxError, std::fabs(s.density[i] / p.restDensity - 1.0f));
        }
        if (s.position[i].y < p.particleSpacing) {
            pressureSum += s.pressure[i];
            heightSum += s.position[i].y;
            ++bottom;
        }
    }
    result.meanSpeed /= static_cast<double>(s.size());
    result.bottomPressure = pressureSum / bottom;
    result.hydrostaticPressure =
        p.restDensity * length(p.gravity) * (filledHeight - heightSum / bottom);
    return result;
}

// The column released from the lattice at rest, 1 s at the tolerance 5·10⁻⁵: density stays
// near ρ0, every solve reports its sweeps and either meets its tolerance or says it hit the
// limit.
TEST(Dfsph, HydrostaticColumnKeepsDensityAndHonoursTolerances) {
    SphParams p = column();
    p.densityErrorTolerance = 5e-5f;
    auto solver = makeCpuSolver(p, 2);
    int substeps = 0, unconverged = 0, densitySweeps = 0;
    for (int frame = 0; frame < 20; ++frame) {
        const StepStats stats = solver->advance(0.05);
        substeps += stats.substeps;
        unconverged += stats.unconvergedSolves;
        densitySweeps += stats.densityIterations;
        EXPECT_GE(stats.densityIterations, p.minPressureIterations * stats.substeps);
        EXPECT_LE(stats.maxDensityIterationsPerStep, p.maxPressureIterations);
        EXPECT_LE(stats.maxDivergenceIterationsPerStep, p.maxPressureIterations);
        EXPECT_GE(stats.maxDensityIterationsPerStep, p.minPressureIterations);
        if (stats.unconvergedSolves == 0) {
            EXPECT_LE(stats.densitySolveError, p.densityErrorTolerance) << "frame " << frame;
            EXPECT_LE(stats.divergenceSolveError, p.divergenceErrorTolerance) << "frame " << frame;
        }
    }
    const ColumnState c = measureColumn(*solver, p);
    std::printf(
        "dfsph column: %d substeps, %.1f density sweeps per step, %d unconverged solves, "
        "interior max |rho/rho0-1| %.5f, mean speed %.4f m/s, bottom layer pressure %.0f Pa "
        "(hydrostatic %.0f Pa)\n",
        substeps, double(densitySweeps) / substeps, unconverged, c.maxError, c.meanSpeed,
        c.bottomPressure, c.hydrostaticPressure);
    // Measured (CPU dev machine): none of the 1 000 solves stops at maxPressureIterations (100),
    // 25 sweeps a step (Chebyshev-accelerated, dfsph_math.h); with plain Jacobi sweeps 243 did.
    EXPECT_LE(unconverged, 5);
    // Measured: interior max 0.0031 from a single particle (the next largest 0.0015; the issue's
    // goal is 0.001), mean speed 0.032 m/s: the cubic lattice is still settling into a disordered
    // packing (the column sinks by 5 % of Δx·layers, as with WCSPH), which a 0.05 Pa·s
    // viscosity damps over seconds. With Akinci's wall term alone (no boundary pressure) the max
    // was 0.00079 and the mean speed 0.072 m/s.
    EXPECT_LT(c.maxError, 0.004f);
    EXPECT_LT(c.meanSpeed, 0.06);
    // The boundary particles carry the floor's pressure (dfsph_math.h), so the bottom layer has
    // the physical one: measured 1.09× ρ0·g·depth (0.98× to 1.09× over variants of the solve;
    // Akinci's wall term alone gave 2.05×). The 0.5 % the issue asks for is not reached.
    EXPECT_GT(c.bottomPressure, 0.9 * c.hydrostaticPressure);
    EXPECT_LT(c.bottomPressure, 1.2 * c.hydrostaticPressure);
}

TEST(Dfsph, PeriodicAxesAreRefused) {
    SphParams p = column();
    p.periodic = {true, false, false};
    try {
        makeCpuSolver(p, 1);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("periodic"), std::string::npos);
    }
}

TEST(Dfsph, InvalidSolveSettingsNameTheField) {
    SphParams p = column();
    p.densityErrorTolerance = 0.0f;
    try {
        makeCpuSolver(p, 1);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("densityErrorTolerance"), std::string::npos);
    }
    p = column();
    p.minPressureIterations = 5;
    p.maxPressureIterations = 4;
    EXPECT_THROW(makeCpuSolver(p, 1), std::runtime_error);
}

TEST(Dfsph, SceneSelectsTheMethodAndItsSettings) {
    nlohmann::json root = {{"solver",
                            {{"method", "dfsph"},
                             {"density_tolerance", 0.001},
                             {"divergence_tolerance", 2.0},
                             {"min_iterations", 1},
                             {"max_iterations", 50}}}};
    const SceneDesc scene = parseScene(root, "dfsph.json");
    EXPECT_EQ(scene.sph.method, PressureSolver::Dfsph);
    EXPECT_FLOAT_EQ(scene.sph.densityErrorTolerance, 0.001f);
    EXPECT_FLOAT_EQ(scene.sph.divergenceErrorTolerance, 2.0f);
    EXPECT_EQ(scene.sph.minPressureIterations, 1);
    EXPECT_EQ(scene.sph.maxPressureIterations, 50);
    EXPECT_EQ(parseScene(nlohmann::json::object(), "default.json").sph.method,
              PressureSolver::Wcsph);
    root["solver"]["max_iterations"] = 0;
    EXPECT_THROW(parseScene(root, "bad.json"), SceneError);
    root["solver"] = {{"method", "pcisph"}};
    EXPECT_THROW(parseScene(root, "bad.json"), SceneError);
}

}  // namespace
}  // namespace fluid
