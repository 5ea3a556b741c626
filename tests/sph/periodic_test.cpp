// Periodic domain axes: the minimum image and wrap, the wrapping neighbour grid, and both
// solvers seeing no wall across a periodic seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene/scene_loader.h"
#include "sim/neighbors/neighbor_query.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/periodic_domain.h"
#include "sim/sph/solver.h"
#include "tests/sph/solver_test_support.h"
#include "tests/support/scene_error.h"

namespace fluid {
namespace {

using test::bitIdentical;

const Aabb unitBox{{0, 0, 0}, {1, 1, 1}};

TEST(PeriodicDomain, DifferenceTakesTheNearerImageOnPeriodicAxesOnly) {
    const PeriodicDomain domain = PeriodicDomain::make(unitBox, {true, false, false});
    const Vec3 d = domain.difference({0.95f, 0.95f, 0.5f}, {0.05f, 0.05f, 0.5f});
    EXPECT_NEAR(d.x, -0.1f, 1e-6f);  // across the x seam
    EXPECT_NEAR(d.y, 0.9f, 1e-6f);   // y has walls: no image
    const Vec3 back = domain.difference({0.05f, 0.05f, 0.5f}, {0.95f, 0.95f, 0.5f});
    EXPECT_EQ(back.x, -d.x);
    EXPECT_EQ(back.y, -d.y);
}

TEST(PeriodicDomain, WrapKeepsPositionsInTheHalfOpenBox) {
    const PeriodicDomain domain =
        PeriodicDomain::make({{-1, 0, 0}, {1, 1, 1}}, {true, true, false});
    EXPECT_NEAR(domain.wrap({1.25f, 0.5f, 0.5f}).x, -0.75f, 1e-6f);
    EXPECT_NEAR(domain.wrap({-1.25f, 0.5f, 0.5f}).x, 0.75f, 1e-6f);
    EXPECT_NEAR(domain.wrap({7.5f, 0.5f, 0.5f}).x, -0.5f, 1e-5f);  // several lengths away
    EXPECT_EQ(domain.wrap({1.0f, 0.5f, 0.5f}).x, -1.0f);           // max is min's plane
    EXPECT_NEAR(domain.wrap({0.0f, -0.25f, 0.5f}).y, 0.75f, 1e-6f);
    EXPECT_EQ(domain.wrap({0.0f, 0.5f, 3.0f}).z, 3.0f);  // z has walls
    const float tiny = -1e-9f;                           // rounds onto max: must become min
    const float wrapped = domain.wrap({tiny - 1.0f, 0.5f, 0.5f}).x;
    EXPECT_GE(wrapped, -1.0f);
    EXPECT_LT(wrapped, 1.0f);
    EXPECT_TRUE(std::isnan(domain.wrap({NAN, 0.5f, 0.5f}).x));
}

TEST(PeriodicGrid, CellsTileAPeriodicLengthThatIsNoMultipleOfTheRadius) {
    const UniformGrid grid({{0, 0, 0}, {1.0f, 1.0f, 1.3f}}, 0.3f, {true, false, true});
    const GridGeometry& g = grid.geometry();
    EXPECT_EQ(g.nx, 3);  // 1.0 / 0.3 = 3.33: three cells of 0.333 m
    EXPECT_NEAR(g.cellSize.x * static_cast<float>(g.nx), 1.0f, 1e-6f);
    EXPECT_GE(g.cellSize.x, 0.3f);
    EXPECT_EQ(g.nz, 4);  // 1.3 / 0.3 = 4.33
    EXPECT_NEAR(g.cellSize.z * static_cast<float>(g.nz), 1.3f, 1e-6f);
    EXPECT_EQ(g.ny, 4);  // walls: cells of the radius, the last one sticking out
    EXPECT_TRUE(g.periodic[0]);
    EXPECT_FALSE(g.periodic[1]);
    try {
        UniformGrid tooShort({{0, 0, 0}, {1.0f, 1.0f, 0.5f}}, 0.2f, {false, false, true});
        FAIL() << "a periodic axis of 2.5 radii was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("periodic axis z"), std::string::npos)
            << error.what();
    }
}

// Brute-force neighbour sets under the minimum image equal the grid's, in a box periodic on x
// and z with a length that the cells do not divide evenly.
TEST(PeriodicGrid, NeighbourSetsEqualBruteForceWithTheMinimumImage) {
    const Aabb box{{-0.3f, 0.0f, 0.1f}, {0.7f, 0.5f, 0.9f}};
    const std::array<bool, 3> periodic{true, false, true};
    const PeriodicDomain domain = PeriodicDomain::make(box, periodic);
    const float radius = 0.07f;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Vec3> positions(1500);
    for (Vec3& p : positions) {
        p = domain.wrap({box.lo.x + u(rng) * box.size().x, box.lo.y + u(rng) * box.size().y,
                         box.lo.z + u(rng) * box.size().z});
    }
    positions.push_back(box.lo);
    positions.push_back(domain.wrap({box.hi.x - 1e-6f, 0.25f, box.hi.z - 1e-6f}));

    ThreadPool pool(2);
    UniformGrid grid(box, radius, periodic);
    grid.build(positions, pool);
    const std::vector<std::uint32_t>& order = grid.order();
    std::vector<Vec3> sorted(positions.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = positions[order[k]];

    std::size_t seamPairs = 0;
    for (std::size_t k = 0; k < sorted.size(); ++k) {
        std::vector<std::uint32_t> expected, found;
        for (std::size_t j = 0; j < sorted.size(); ++j) {
            const Vec3 d = domain.difference(sorted[k], sorted[j]);
            if (lengthSquared(d) < radius * radius)
                expected.push_back(static_cast<std::uint32_t>(j));
            if (lengthSquared(d) < radius * radius &&
                lengthSquared(sorted[k] - sorted[j]) >= radius * radius) {
                ++seamPairs;
            }
        }
        forEachNeighborCandidate(grid.geometry(), grid.cellStart().data(), sorted[k],
                                 [&](std::uint32_t j) {
                                     const Vec3 d = domain.difference(sorted[k], sorted[j]);
                                     if (lengthSquared(d) < radius * radius) found.push_back(j);
                                 });
        const std::size_t visited = found.size();
        std::sort(found.begin(), found.end());
        EXPECT_EQ(std::unique(found.begin(), found.end()), found.end()) << "visited twice";
        EXPECT_EQ(visited, expected.size());
        ASSERT_EQ(found, expected)
            << "particle at " << sorted[k].x << ", " << sorted[k].y << ", " << sorted[k].z;
    }
    EXPECT_GT(seamPairs, 100u);  // the seams were really crossed
}

// A lattice filling a fully periodic box: every particle, at the seam or inside, has the same
// number of neighbours.
TEST(PeriodicGrid, NeighbourCountsAcrossTheSeamEqualThoseInside) {
    const float dx = 0.02f;
    const Aabb box{{0, 0, 0}, {0.2f, 0.22f, 0.18f}};
    const std::array<bool, 3> periodic{true, true, true};
    const PeriodicDomain domain = PeriodicDomain::make(box, periodic);
    std::vector<Vec3> positions;
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 11; ++j)
            for (int i = 0; i < 10; ++i)
                positions.push_back({(static_cast<float>(i) + 0.5f) * dx,
                                     (static_cast<float>(j) + 0.5f) * dx,
                                     (static_cast<float>(k) + 0.5f) * dx});
    const float radius = 2.0f * dx;
    ThreadPool pool(1);
    UniformGrid grid(box, radius, periodic);
    grid.build(positions, pool);
    std::vector<Vec3> sorted(positions.size());
    for (std::size_t k = 0; k < sorted.size(); ++k) sorted[k] = positions[grid.order()[k]];
    int fewest = 1 << 30, most = 0;
    for (const Vec3& x : sorted) {
        int count = 0;
        forEachNeighborCandidate(grid.geometry(), grid.cellStart().data(), x, [&](std::uint32_t j) {
            if (lengthSquared(domain.difference(x, sorted[j])) < radius * radius * 0.999f) ++count;
        });
        fewest = std::min(fewest, count);
        most = std::max(most, count);
    }
    EXPECT_EQ(fewest, most);
    // Lattice points closer than 2Δx: itself, 6 at Δx, 12 at √2·Δx, 8 at √3·Δx.
    EXPECT_EQ(most, 27);
}

SphParams periodicBox(std::array<bool, 3> periodic, Vec3 gravity,
                      PressureSolver method = PressureSolver::Wcsph) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.2f, 0.2f, 0.2f}};
    p.periodic = periodic;
    p.gravity = gravity;
    p.particleSpacing = 0.02f;
    p.speedOfSound = 10.0f;
    p.method = method;
    p.fluidBlocks.push_back({p.domain, {}});
    return p;
}

float densitySpread(const ParticleState& s) {
    const auto [lo, hi] = std::minmax_element(s.density.begin(), s.density.end());
    return (*hi - *lo) / 1000.0f;
}

// The same seams for both pressure solvers.
class PeriodicSolver : public ::testing::TestWithParam<PressureSolver> {};

INSTANTIATE_TEST_SUITE_P(BothSolvers, PeriodicSolver,
                         ::testing::Values(PressureSolver::Wcsph, PressureSolver::Dfsph),
                         [](const ::testing::TestParamInfo<PressureSolver>& solver) {
                             return solver.param == PressureSolver::Wcsph ? "wcsph" : "dfsph";
                         });

TEST_P(PeriodicSolver, UniformFluidStaysUniformAcrossTheSeams) {
    auto solver = makeCpuSolver(periodicBox({true, true, true}, {}, GetParam()), 2);
    ASSERT_EQ(solver->particles().size(), 1000u);
    EXPECT_LT(densitySpread(solver->particles()), 1e-5f);
    // DFSPH calibrates a fluid that fills its domain on the densest shear of the lattice
    // (dfsph_setup.cpp), so its resting lattice reads 0.1 % light.
    const float restingDensity = GetParam() == PressureSolver::Dfsph ? 998.97f : 1000.0f;
    EXPECT_NEAR(solver->particles().density[0], restingDensity, 0.01f);
    for (int frame = 0; frame < 3; ++frame) solver->advance(1.0 / 60.0);
    const ParticleState& s = solver->particles();
    EXPECT_LT(densitySpread(s), 1e-5f);
    float fastest = 0.0f;
    for (const Vec3& v : s.velocity) fastest = std::max(fastest, length(v));
    EXPECT_LT(fastest, 1e-5f);  // no wall pushes anything anywhere
}

// A fully periodic block moving as a whole keeps its velocity and its lattice: every particle
// crosses the seams, and nothing there pushes it.
TEST_P(PeriodicSolver, UniformMotionAcrossTheSeamsIsKept) {
    SphParams p = periodicBox({true, true, true}, {}, GetParam());
    p.fluidBlocks[0].velocity = {0.3f, -0.2f, 0.1f};
    auto solver = makeCpuSolver(p, 2);
    for (int frame = 0; frame < 6; ++frame) solver->advance(1.0 / 60.0);
    const ParticleState& s = solver->particles();
    EXPECT_LT(densitySpread(s), 1e-4f);
    float worst = 0.0f;
    for (const Vec3& v : s.velocity) worst = std::max(worst, length(v - Vec3{0.3f, -0.2f, 0.1f}));
    EXPECT_LT(worst, 1e-4f);
}

// Periodic in x and z, a floor and ceiling in y under gravity: each layer's density is the same
// at the seams as in the middle, so there is no wall on the periodic faces. DFSPH solves to a
// tight tolerance here, so that what is left of its solve's error stays below the bound.
TEST_P(PeriodicSolver, NoWallEffectAtThePeriodicFaces) {
    SphParams p = periodicBox({true, false, true}, {0.0f, -9.81f, 0.0f}, GetParam());
    p.fluidBlocks[0].box.hi.y = 0.1f;
    p.densityErrorTolerance = 1e-6f;
    p.maxPressureIterations = 1000;
    auto solver = makeCpuSolver(p, 2);
    solver->advance(1.0 / 60.0);
    const ParticleState& s = solver->particles();
    float worst = 0.0f;
    for (std::size_t i = 0; i < s.size(); ++i) {
        for (std::size_t j = 0; j < s.size(); ++j) {
            if (std::fabs(s.position[i].y - s.position[j].y) > 1e-4f) continue;
            worst = std::max(worst, std::fabs(s.density[i] - s.density[j]) / 1000.0f);
        }
    }
    EXPECT_LT(worst, 1e-4f);
}

TEST_P(PeriodicSolver, ParticleCrossingTheSeamWrapsWithoutABounce) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.3f, 0.3f, 0.3f}};
    p.periodic = {true, false, false};
    p.gravity = {};
    p.particleSpacing = 0.02f;
    p.speedOfSound = 10.0f;
    p.method = GetParam();
    p.fluidBlocks.push_back({{{0.27f, 0.14f, 0.14f}, {0.29f, 0.16f, 0.16f}}, {1.0f, 0.0f, 0.0f}});
    auto solver = makeCpuSolver(p, 1);
    ASSERT_EQ(solver->particles().size(), 1u);
    EXPECT_NEAR(solver->particles().position[0].x, 0.28f, 1e-6f);
    solver->advance(0.05);
    const ParticleState& s = solver->particles();
    EXPECT_NEAR(s.position[0].x, 0.03f, 1e-5f);  // 0.28 + 0.05 m − 0.3 m
    EXPECT_NEAR(s.velocity[0].x, 1.0f, 1e-6f);
    EXPECT_NEAR(s.position[0].y, 0.15f, 1e-6f);
}

TEST_P(PeriodicSolver, ResultsDoNotDependOnTheThreadCount) {
    SphParams p = periodicBox({true, false, true}, {0.0f, -9.81f, 0.0f}, GetParam());
    p.fluidBlocks[0] = {{{0.0f, 0.0f, 0.0f}, {0.1f, 0.12f, 0.2f}}, {0.5f, 0.0f, 0.0f}};
    auto reference = makeCpuSolver(p, 1);
    for (int frame = 0; frame < 3; ++frame) reference->advance(1.0 / 60.0);
    auto solver = makeCpuSolver(p, 3);
    for (int frame = 0; frame < 3; ++frame) solver->advance(1.0 / 60.0);
    EXPECT_TRUE(bitIdentical(solver->particles().position, reference->particles().position));
    EXPECT_TRUE(bitIdentical(solver->particles().velocity, reference->particles().velocity));
    EXPECT_TRUE(bitIdentical(solver->particles().density, reference->particles().density));
    float lowest = 1.0f;
    for (const Vec3& x : reference->particles().position) lowest = std::min(lowest, x.x);
    EXPECT_GE(lowest, 0.0f);
}

// The scene key domain/periodic, and the rules that the solver would otherwise enforce late.
TEST(PeriodicScene, DomainPeriodicKeyIsReadAndChecked) {
    const auto parse = [](const char* text) {
        return parseScene(nlohmann::json::parse(text), "scene.json");
    };
    const SceneDesc scene = parse(
        R"({"domain": {"min": [0, 0, 0], "max": [1, 1, 1], "periodic": [true, false, true]}})");
    EXPECT_TRUE(scene.sph.periodic[0]);
    EXPECT_FALSE(scene.sph.periodic[1]);
    EXPECT_TRUE(scene.sph.periodic[2]);
    EXPECT_FALSE(parse("{}").sph.periodic[0]);
    const auto message = [](const char* text) {
        return test::sceneErrorOf(nlohmann::json::parse(text), "scene.json");
    };
    EXPECT_EQ(message(R"({"domain": {"min": [0, 0, 0], "max": [1, 1, 1], "periodic": [true]}})"),
              "scene.json: /domain/periodic: must be an array of 3 booleans (x, y, z)");
    EXPECT_EQ(
        message(R"({"domain": {"min": [0, 0, 0], "max": [1, 1, 1], "periodic": [true, 1, true]}})"),
        "scene.json: /domain/periodic/1: must be true or false");
    EXPECT_TRUE(parse(R"({"domain": {"min": [0, 0, 0], "max": [1, 1, 1],
                                    "periodic": [false, false, true]},
                         "solver": {"method": "dfsph"}})")
                    .sph.periodic[2]);  // both solvers take them
    EXPECT_NE(message(R"({"domain": {"min": [0, 0, 0], "max": [1, 1, 0.1],
                                     "periodic": [false, false, true]},
                          "solver": {"spacing": 0.02}})")
                  .find("/domain/periodic/2: the domain's z length must be at least 3 smoothing"),
              std::string::npos);
}

}  // namespace
}  // namespace fluid
