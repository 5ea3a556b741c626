// Obstacle meshes: the inside test and nearest points of their solids, their boundary samples and
// volumes, the face collision, and both CPU solvers keeping fluid out of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "sim/obstacles/obstacle_samples.h"
#include "sim/obstacles/obstacle_solid.h"
#include "sim/obstacles/thin_parts.h"
#include "sim/obstacles/triangle_collider.h"
#include "sim/sph/particle_fill.h"
#include "sim/sph/solid_collision.h"
#include "sim/sph/solver.h"
#include "sim/sph/sph_constants.h"
#include "tests/sph/obstacle_scenes.h"

namespace fluid {
namespace {

constexpr float dx = 0.01f;     // m
constexpr float h = 2.0f * dx;  // m
const Aabb farWalls{{-10, -10, -10}, {10, 10, 10}};

bool strictlyInside(const Aabb& box, const Vec3& x) {
    for (int axis = 0; axis < 3; ++axis) {
        if (!(x[axis] > box.lo[axis] && x[axis] < box.hi[axis])) return false;
    }
    return true;
}

// How many points of a 0.01 m grid over [0, 0.41]³ the solid contains, each checked against the
// box it should be (a failure names the first point that reads wrong).
int pointsOnTheGridInside(const ObstacleSolid& solid, const Aabb& box) {
    int inside = 0;
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j)
            for (int k = 0; k <= 40; ++k) {
                const Vec3 x{0.005f + 0.01f * static_cast<float>(i),
                             0.005f + 0.01f * static_cast<float>(j),
                             0.005f + 0.01f * static_cast<float>(k)};
                if (solid.contains(x) != strictlyInside(box, x)) {
                    ADD_FAILURE() << x.x << " " << x.y << " " << x.z;
                    return -1;
                }
                inside += solid.contains(x) ? 1 : 0;
            }
    return inside;
}

// Points on a 0.01 m grid through and around the box, many of them on lines through its faces'
// diagonals, edges and corners, where a crossing could be counted twice or not at all.
TEST(ObstacleSolid, ClosedBoxContainsExactlyItsInside) {
    const Aabb box{{0.1f, 0.1f, 0.1f}, {0.3f, 0.3f, 0.3f}};
    const ObstacleSolid solid(test::boxMesh(box), h, farWalls);
    EXPECT_EQ(pointsOnTheGridInside(solid, box), 20 * 20 * 20);
    // The centre lies on lines through the diagonals of all six faces.
    EXPECT_TRUE(solid.contains({0.2f, 0.2f, 0.2f}));
    EXPECT_TRUE(solid.contains({0.2f, 0.1f + 1e-4f, 0.2f}));
    EXPECT_FALSE(solid.contains({0.2f, 0.3f + 1e-4f, 0.2f}));
}

// The same box with each face split into 40 × 40 squares (19 200 triangles): its line grids get
// cells about two triangles wide instead of h, and the inside test is still exact, on lines
// through the many shared edges and vertices too.
TEST(ObstacleSolid, FinelyTessellatedBoxContainsExactlyItsInside) {
    const Aabb box{{0.1f, 0.1f, 0.1f}, {0.3f, 0.3f, 0.3f}};
    ObstacleMesh fine;
    constexpr int n = 40;
    for (const Triangle& face : test::boxMesh(box).triangles) {
        // Each coarse triangle is half of a face: split it as a grid of n × n small ones, each
        // corner computed once from its grid indices, so that neighbours share it bit for bit.
        const Vec3 e1 = (face.b - face.a) * (1.0f / n), e2 = (face.c - face.a) * (1.0f / n);
        const auto corner = [&](int i, int j) {
            return face.a + e1 * static_cast<float>(i) + e2 * static_cast<float>(j);
        };
        for (int i = 0; i < n; ++i) {
            for (int j = 0; i + j < n; ++j) {
                fine.triangles.push_back({corner(i, j), corner(i + 1, j), corner(i, j + 1)});
                if (i + j + 1 < n)
                    fine.triangles.push_back(
                        {corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)});
            }
        }
    }
    ASSERT_EQ(fine.triangles.size(), 12u * n * n);
    const ObstacleSolid solid(fine, h, farWalls);
    EXPECT_EQ(pointsOnTheGridInside(solid, box), 20 * 20 * 20);
    // On lines through the small triangles' shared vertices (every 5 mm on the faces).
    for (int i = 1; i < 40; ++i) {
        const float c = 0.1f + 0.005f * static_cast<float>(i);
        EXPECT_TRUE(solid.contains({c, c, 0.2f})) << c;
        EXPECT_TRUE(solid.contains({0.2f, c, c})) << c;
    }
}

// Two blocks sharing a face (a stair of boxes) read as their union, and a block without its
// bottom face (a column on its floor) is still solid: two of the three axes see it closed.
TEST(ObstacleSolid, TouchingBlocksAndAnOpenBottomStillEncloseTheirSolid) {
    ObstacleMesh stair = test::boxMesh({{0.0f, 0.0f, 0.0f}, {0.1f, 0.1f, 0.1f}});
    const ObstacleMesh upper = test::boxMesh({{0.1f, 0.0f, 0.0f}, {0.2f, 0.2f, 0.1f}});
    stair.triangles.insert(stair.triangles.end(), upper.triangles.begin(), upper.triangles.end());
    const ObstacleSolid steps(stair, h, farWalls);
    EXPECT_TRUE(steps.contains({0.05f, 0.05f, 0.05f}));
    EXPECT_TRUE(steps.contains({0.15f, 0.05f, 0.05f}));
    EXPECT_TRUE(steps.contains({0.15f, 0.15f, 0.05f}));
    EXPECT_TRUE(steps.contains({0.1f, 0.05f, 0.05f}));  // on the shared face
    EXPECT_FALSE(steps.contains({0.05f, 0.15f, 0.05f}));
    EXPECT_FALSE(steps.contains({0.25f, 0.05f, 0.05f}));

    const Aabb column{{0.0f, 0.0f, 0.0f}, {0.1f, 0.3f, 0.1f}};
    const ObstacleSolid open(test::boxMesh(column, false), h, farWalls);
    EXPECT_TRUE(open.contains({0.05f, 0.01f, 0.05f}));
    EXPECT_TRUE(open.contains({0.05f, 0.29f, 0.05f}));
    EXPECT_FALSE(open.contains({0.05f, -0.01f, 0.05f}));
    EXPECT_FALSE(open.contains({0.15f, 0.1f, 0.05f}));
}

// A mesh wound inside out, or half of its faces so, faces out again: each face's normal points
// away from the box's centre.
TEST(ObstacleSolid, FacesAreTurnedOutOfTheSolid) {
    const Aabb box{{0.1f, 0.1f, 0.1f}, {0.3f, 0.2f, 0.4f}};
    ObstacleMesh mixed = test::boxMesh(box);
    for (std::size_t t = 0; t < mixed.triangles.size(); t += 2)
        std::swap(mixed.triangles[t].b, mixed.triangles[t].c);
    const ObstacleMesh turned = facingOutward(mixed, h, farWalls);
    ASSERT_EQ(turned.triangles.size(), mixed.triangles.size());
    for (const Triangle& t : turned.triangles) {
        const Vec3 out = (t.a + t.b + t.c) * (1.0f / 3.0f) - box.center();
        EXPECT_GT(dot(cross(t.b - t.a, t.c - t.a), out), 0.0f);
    }
    // An open sheet has no inside: kept as it is.
    ObstacleMesh sheet;
    sheet.triangles.push_back({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}});
    const ObstacleMesh same = facingOutward(sheet, h, farWalls);
    EXPECT_EQ(same.triangles[0].b, sheet.triangles[0].b);
}

TEST(ObstacleSolid, NearestSurfacePointSkipsFacesInTheWalls) {
    const Aabb box{{0.1f, 0.0f, 0.1f}, {0.3f, 0.2f, 0.3f}};
    const ObstacleSolid free(test::boxMesh(box), h, farWalls);
    const std::optional<SurfacePoint> top = free.nearestWithin({0.2f, 0.19f, 0.2f}, h);
    ASSERT_TRUE(top.has_value());
    EXPECT_NEAR(top->distance, 0.01f, 1e-6f);
    EXPECT_NEAR(top->faceNormal.y, 1.0f, 1e-6f);
    EXPECT_FALSE(free.nearestWithin({0.2f, 0.1f, 0.2f}, h).has_value());  // 0.1 m deep
    // On a floor at y = 0 the bottom face is wall, not surface: the side face is nearer then.
    const ObstacleSolid standing(test::boxMesh(box), h, {{0, 0, 0}, {1, 1, 1}});
    const std::optional<SurfacePoint> side = standing.nearestWithin({0.115f, 0.005f, 0.2f}, h);
    ASSERT_TRUE(side.has_value());
    EXPECT_NEAR(side->distance, 0.015f, 1e-6f);
    EXPECT_NEAR(side->faceNormal.x, -1.0f, 1e-6f);
}

// A mesh placed wholly outside the tank (a position in the wrong units, or scenery left with
// "obstacle": true) has no cells in the solid's grids; turning its faces, the fill's carving and
// the sampling asked about it anyway, which read past an empty grid (a crash at scene load).
TEST(ObstacleSolid, MeshWhollyOutsideTheWallsHasNoInsideAndNoNearbySurface) {
    const Aabb walls{{0, 0, 0}, {1, 1, 1}};
    const Aabb away{{0.2f, 0.1f, -100.2f}, {0.4f, 0.3f, -100.0f}};
    const ObstacleSolid solid(test::boxMesh(away), h, walls);
    EXPECT_FALSE(solid.contains(away.center()));
    EXPECT_FALSE(solid.nearestWithin(away.center() + Vec3{0.0f, 0.0f, 0.1f + 0.5f * h}, h));
    EXPECT_EQ(facingOutward(test::boxMesh(away), h, walls).triangles.size(), 12u);
    // Partly inside: answers within the walls are as for the whole box.
    const Aabb across{{0.2f, 0.1f, -0.5f}, {0.4f, 0.3f, 0.5f}};
    const ObstacleSolid straddling(test::boxMesh(across), h, walls);
    EXPECT_TRUE(straddling.contains({0.3f, 0.2f, 0.25f}));
    EXPECT_FALSE(straddling.contains({0.3f, 0.2f, -0.4f})) << "beyond the queried region";
    ThreadPool pool(2);
    EXPECT_TRUE(sampleObstacles({test::boxMesh(away)}, walls, {false, false, false}, dx, h, pool)
                    .samples.empty());
}

// A block 10^9 m away along any axis, more lattice steps than an int counts, has no samples (it
// once overflowed the index range into 2^31 rows to scan, a run that seemed to hang).
TEST(ObstacleSamples, BlockFarBeyondTheBoxHasNoSamples) {
    const Aabb domain{{0, 0, 0}, {0.1f, 0.1f, 0.1f}};
    ThreadPool pool(2);
    for (int axis = 0; axis < 3; ++axis) {
        Vec3 offset{};
        offset[axis] = 1e9f;
        const Aabb far{Vec3{0.02f, 0.02f, 0.02f} + offset, Vec3{0.05f, 0.05f, 0.05f} + offset};
        const InnerSolids inner =
            sampleObstacles({test::boxMesh(far)}, domain, {false, false, false}, dx, h, pool);
        EXPECT_TRUE(inner.samples.empty()) << "axis " << axis;
    }
}

// A block filling one side of the tank is the tank's wall moved in: its particles lie on the
// fluid's lattice, three layers deep, their volumes those of the walls' particles, and the
// lattice in front of it has rest density up to its face, edges and corners.
TEST(ObstacleSamples, BlockAgainstTheWallsIsSampledAsAWall) {
    const Aabb domain{{0, 0, 0}, {0.1f, 0.1f, 0.1f}};
    const Aabb block{{0.06f, 0.0f, 0.0f}, {0.1f, 0.1f, 0.1f}};
    ThreadPool pool(2);
    const InnerSolids inner =
        sampleObstacles({test::boxMesh(block)}, domain, {false, false, false}, dx, h, pool);
    // x = 0.065, 0.075, 0.085 (depths ½, 1½, 2½ Δx; 3½ Δx is past h + Δx), 10 × 10 in y, z.
    ASSERT_EQ(inner.samples.size(), 3u * 10u * 10u);
    for (const BoundarySample& s : inner.samples) {
        EXPECT_NEAR(s.normal.x, -1.0f, 1e-6f);
        EXPECT_NEAR(s.position.x - s.depth, 0.06f, 1e-6f);
    }
    EXPECT_TRUE(inner.contains({0.08f, 0.05f, 0.05f}));
    EXPECT_FALSE(inner.contains({0.05f, 0.05f, 0.05f}));
    // The same block twice, and a mesh without triangles, add no samples.
    const InnerSolids twice =
        sampleObstacles({test::boxMesh(block), ObstacleMesh{}, test::boxMesh(block)}, domain,
                        {false, false, false}, dx, h, pool);
    EXPECT_EQ(twice.samples.size(), inner.samples.size());

    for (const PressureSolver method : {PressureSolver::Dfsph, PressureSolver::Wcsph}) {
        SphParams p;
        p.method = method;
        p.boundaryModel = BoundaryModel::Particles;
        p.domain = domain;
        p.particleSpacing = dx;
        p.fluidBlocks.push_back({{{0, 0, 0}, {0.06f, 0.06f, 0.06f}}, {}});
        p.obstacles.push_back(test::boxMesh(block));
        const BoundaryParticles boundary = sceneBoundaryParticles(p, true, h, pool);
        for (std::size_t b = 0; b < boundary.size(); ++b) {
            const Vec3 x = boundary.position[b];
            if (x.x > 0.06f && x.x < 0.07f && x.y > 0.03f && x.y < 0.07f && x.z > 0.03f &&
                x.z < 0.07f) {
                // The first layer behind a flat face: the fluid's particle volume (to 0.2 %).
                EXPECT_NEAR(boundary.volume[b] / (dx * dx * dx), 1.0f, 2e-3f);
                EXPECT_NEAR(boundary.normal[b].x, -1.0f, 1e-6f);
            }
        }
        // WCSPH's closed-form walls keep only the block's particles, with the volumes they have
        // beside the walls' particles: their sums still see the walls.
        if (method == PressureSolver::Wcsph) {
            const BoundaryParticles blockOnly = sceneBoundaryParticles(p, false, h, pool);
            ASSERT_EQ(blockOnly.size(), inner.samples.size());
            std::size_t matched = 0;
            for (std::size_t b = 0; b < boundary.size(); ++b) {
                for (std::size_t k = 0; k < blockOnly.size(); ++k) {
                    if (!(blockOnly.position[k] == boundary.position[b])) continue;
                    EXPECT_EQ(blockOnly.volume[k], boundary.volume[b]);
                    ++matched;
                }
            }
            EXPECT_EQ(matched, blockOnly.size());
        }
        auto solver = makeCpuSolver(p, 2);
        const ParticleState& s = solver->particles();
        int checked = 0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const Vec3 x = s.position[i];
            if (x.x < 0.06f - h || x.y > 0.06f - h || x.z > 0.06f - h) continue;  // at the block
            // As the box's own walls give it (LatticeBlockInBoxHasRestDensity…: 0.1 %).
            EXPECT_NEAR(s.density[i], p.restDensity, 1e-3f * p.restDensity)
                << (method == PressureSolver::Dfsph ? "DFSPH " : "WCSPH ") << x.x << " " << x.y
                << " " << x.z;
            ++checked;
        }
        EXPECT_EQ(checked, 2 * 4 * 4);
    }
}

// An open square sheet at height y, facing up, split into n × n squares of two triangles each.
ObstacleMesh sheetMesh(float x0, float z0, float side, float y, int n) {
    ObstacleMesh sheet;
    const float cell = side / static_cast<float>(n);
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < n; ++k) {
            const float x = x0 + cell * static_cast<float>(i),
                        z = z0 + cell * static_cast<float>(k);
            const Vec3 a{x, y, z}, b{x, y, z + cell}, c{x + cell, y, z + cell}, d{x + cell, y, z};
            sheet.triangles.push_back({a, b, c});
            sheet.triangles.push_back({a, c, d});
        }
    }
    return sheet;
}

// A prism along z (0.05 to 0.15 m) whose cross-section is the triangle (x0, y0), (x1, y0),
// (xTop, yTop), wound out of the solid.
ObstacleMesh prismMesh(float x0, float x1, float y0, float xTop, float yTop) {
    const float z0 = 0.05f, z1 = 0.15f;
    const Vec3 a0{x0, y0, z0}, b0{x1, y0, z0}, c0{xTop, yTop, z0};
    const Vec3 a1{x0, y0, z1}, b1{x1, y0, z1}, c1{xTop, yTop, z1};
    return ObstacleMesh{{{a0, c0, b0},
                         {a1, b1, c1},
                         {a0, b0, b1},
                         {a0, b1, a1},
                         {b0, c0, c1},
                         {b0, c1, b1},
                         {c0, a0, a1},
                         {c0, a1, c1}}};
}

// Which parts of an obstacle are thinner than the spacing, by area: all of a shelf 0.3Δx thick
// or of an open sheet; none of a shelf one or 1.2Δx thick, of a thin plate lying on a thick
// block (the block is behind it), of a block 0.5Δx tall on the floor (the floor is behind it), or
// of a prism with 60° edges; some of a 20° blade (its edge). Only the domain's part counts, and
// faces lying in a wall or covered by another obstacle have none. The grid is laid per
// triangle, points on edges left out, so a face's measured area is a few % short.
TEST(ThinParts, ShareOfTheSurfaceOnPartsThinnerThanTheSpacing) {
    const Aabb domain{{0, 0, 0}, {0.2f, 0.4f, 0.2f}};
    ThreadPool pool(2);
    const auto surfaces = [&](const std::vector<ObstacleMesh>& meshes) {
        return thinSurfaces(meshes, domain, {false, false, false}, dx, h, pool);
    };
    const auto surface = [&](const ObstacleMesh& mesh) { return surfaces({mesh})[0]; };
    const auto expectArea = [](const ThinSurface& s, double area) {
        EXPECT_NEAR(s.area, area, 0.08 * area);
    };
    // A shelf spanning the domain: its sides lie in the walls; top and bottom, 0.2 × 0.2 m each.
    const ThinSurface thin = surface(test::boxMesh({{0, 0.1f, 0}, {0.2f, 0.103f, 0.2f}}));
    expectArea(thin, 2 * 0.2 * 0.2);
    EXPECT_EQ(thin.thinArea, thin.area);
    EXPECT_EQ(surface(test::boxMesh({{0, 0.1f, 0}, {0.2f, 0.11f, 0.2f}})).thinArea, 0.0);
    EXPECT_EQ(surface(test::boxMesh({{0, 0.1f, 0}, {0.2f, 0.112f, 0.2f}})).thinArea, 0.0);

    const ThinSurface sheet = surface(sheetMesh(0.05f, 0.05f, 0.1f, 0.2f, 1));
    expectArea(sheet, 0.1 * 0.1);
    EXPECT_EQ(sheet.thinArea, sheet.area);

    const Aabb block{{0.05f, 0.0f, 0.05f}, {0.15f, 0.1f, 0.15f}};
    const std::vector<ThinSurface> onBlock = surfaces(
        {test::boxMesh({{0.05f, 0.1f, 0.05f}, {0.15f, 0.103f, 0.15f}}), test::boxMesh(block)});
    ASSERT_EQ(onBlock.size(), 2u);
    // The plate's top has the block behind it; its base and the block's top cover each other.
    expectArea(onBlock[0], 0.1 * 0.1);
    EXPECT_EQ(onBlock[0].thinArea, 0.0);
    EXPECT_EQ(onBlock[1].thinArea, 0.0);
    const ThinSurface plinth =
        surface(test::boxMesh({{0.05f, 0.0f, 0.05f}, {0.15f, 0.005f, 0.15f}}));
    expectArea(plinth, 0.1 * 0.1 + 4 * 0.1 * 0.005);
    EXPECT_EQ(plinth.thinArea, 0.0);

    // 10 spacings wide: the paths behind the points near a 60° edge leave through the side face;
    // a 20° blade is thinner than a spacing over the last 2.75 spacings of its two long faces,
    // 20 % of its area by hand.
    EXPECT_EQ(surface(prismMesh(0.05f, 0.15f, 0.1f, 0.1f, 0.1866f)).thinArea, 0.0);
    const ThinSurface blade = surface(prismMesh(0.05f, 0.15f, 0.1f, 0.15f, 0.1364f));
    EXPECT_NEAR(blade.share(), 0.20f, 0.03f);

    // Half of the shelf beyond x = 0.2: only its part inside counts. All of it is thin but its
    // rim at x = 0.1 (3 mm tall), behind which the shelf runs on.
    const ThinSurface half = surface(test::boxMesh({{0.1f, 0.1f, 0}, {0.3f, 0.103f, 0.2f}}));
    expectArea(half, 2 * 0.1 * 0.2);
    EXPECT_NEAR(half.thinArea, half.area, 0.2 * 0.003);

    // By area, not by triangle: a 10 cm block and a sheet of a tenth of its area made of 3 200
    // triangles, each far under Δx², in one mesh.
    ObstacleMesh blockAndSheet = test::boxMesh({{0.02f, 0.2f, 0.02f}, {0.12f, 0.3f, 0.12f}});
    const ObstacleMesh fine = sheetMesh(0.13f, 0.05f, 0.06f, 0.35f, 40);
    blockAndSheet.triangles.insert(blockAndSheet.triangles.end(), fine.triangles.begin(),
                                   fine.triangles.end());
    const ThinSurface mixed = surface(blockAndSheet);
    expectArea(mixed, 6 * 0.1 * 0.1 + 0.06 * 0.06);
    EXPECT_NEAR(mixed.thinArea, 0.06 * 0.06, 0.08 * 0.06 * 0.06);

    // The points are measured in parallel: each point's verdict is the same on 1 and 3 threads.
    // (Their areas are floats, so their double sums would agree in any order.)
    const std::vector<ObstacleMesh> several = {blockAndSheet,
                                               prismMesh(0.05f, 0.15f, 0.1f, 0.15f, 0.1364f)};
    ThreadPool serial(1), three(3);
    const auto one = thinSurfaces(several, domain, {false, false, false}, dx, h, serial);
    const auto many = thinSurfaces(several, domain, {false, false, false}, dx, h, three);
    for (std::size_t k = 0; k < several.size(); ++k) {
        EXPECT_EQ(one[k].area, many[k].area) << k;
        EXPECT_EQ(one[k].thinArea, many[k].thinArea) << k;
    }
}

// A pool block poured over a rock fills the water around it: lattice points inside the obstacle
// or closer than half a spacing to its faces are left out, and only those (its base on the floor
// is no face the water meets). The rock's faces lie off the lattice's half-spacing planes, so no
// point sits on the threshold.
TEST(ObstacleFill, FluidBlocksAreFilledAroundObstacles) {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.3f, 0.3f, 0.1f}};
    p.particleSpacing = dx;
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.3f, 0.15f, 0.1f}}, {}});
    const Aabb rock{{0.083f, 0.0f, 0.023f}, {0.217f, 0.083f, 0.077f}};
    p.obstacles.push_back(test::boxMesh(rock));
    SphParams open = p;
    open.obstacles.clear();
    const std::vector<Vec3> lattice = fillBlocks(open);
    ASSERT_EQ(lattice.size(), 30u * 15u * 10u);
    std::size_t expected = 0;
    for (const Vec3& x : lattice) {
        const float distance = length(x - minVec(maxVec(x, rock.lo), rock.hi));  // 0 inside
        expected += distance > 0.5f * dx ? 1 : 0;
    }
    const std::vector<Vec3> filled = fillBlocks(p);
    EXPECT_EQ(filled.size(), expected);
    EXPECT_LT(filled.size(), lattice.size());
    for (const Vec3& x : filled) {
        EXPECT_GT(length(x - minVec(maxVec(x, rock.lo), rock.hi)), 0.5f * dx);
    }
}

// Distance from p to the nearest point of the triangle (Ericson 2005, 5.1.5), in double.
double distanceToTriangle(const Vec3& point, const Triangle& t) {
    struct D {
        double x, y, z;
    };
    const auto sub = [](D u, D v) { return D{u.x - v.x, u.y - v.y, u.z - v.z}; };
    const auto dotD = [](D u, D v) { return u.x * v.x + u.y * v.y + u.z * v.z; };
    const auto of = [](const Vec3& v) { return D{v.x, v.y, v.z}; };
    const D p = of(point), a = of(t.a), b = of(t.b), c = of(t.c);
    const D ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
    const auto at = [&](double v, double w) {
        const D q{a.x + ab.x * v + ac.x * w, a.y + ab.y * v + ac.y * w, a.z + ab.z * v + ac.z * w};
        const D r = sub(p, q);
        return std::sqrt(dotD(r, r));
    };
    const double d1 = dotD(ab, ap), d2 = dotD(ac, ap);
    if (d1 <= 0 && d2 <= 0) return at(0, 0);
    const D bp = sub(p, b);
    const double d3 = dotD(ab, bp), d4 = dotD(ac, bp);
    if (d3 >= 0 && d4 <= d3) return at(1, 0);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return at(d1 / (d1 - d3), 0);
    const D cp = sub(p, c);
    const double d5 = dotD(ab, cp), d6 = dotD(ac, cp);
    if (d6 >= 0 && d5 <= d6) return at(0, 1);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return at(0, d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at(1 - w, w);
    }
    const double denominator = 1 / (va + vb + vc);
    return at(vb * denominator, vc * denominator);
}

// A hashed binning's cell lists every face within `grow` of any point of it, each once and in
// index order: 300 faces of 1 mm to 30 cm, tilted every way, against brute force at
// 20 000 points near them, half of them at their cells' corners; and a large tilted face fills a
// slab of cells, far fewer than its box.
TEST(TriangleBins, HashedCellsListEveryFaceWithinTheirReachOnceInOrder) {
    std::uint32_t seed = 777u;
    const auto uniform = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<float>(seed >> 8) / 16777216.0f;
    };
    const auto randomPoint = [&] { return Vec3{uniform(), uniform(), uniform()}; };
    std::vector<Triangle> faces;
    for (int k = 0; k < 300; ++k) {
        const Vec3 a = randomPoint();
        const float size = 0.001f * std::pow(300.0f, uniform());
        const auto corner = [&] {
            return a + Vec3{uniform() - 0.5f, uniform() - 0.5f, uniform() - 0.5f} * size;
        };
        Triangle face{a, corner(), corner()};
        // A third of them in a plane across an axis, as the faces of boxes and steps are: those
        // pass nearest the reach's limit, along the axis, without crossing its cells' box.
        if (k % 3 == 0) face.b[k % 9 / 3] = face.c[k % 9 / 3] = a[k % 9 / 3];
        faces.push_back(face);
    }
    const float cell = 0.01f, grow = 0.01f;
    const Aabb box{{-0.05f, -0.05f, -0.05f}, {1.05f, 1.05f, 1.05f}};
    const TriangleBins bins = binTrianglesHashed(faces, box, cell, grow, 1u << 22);
    ASSERT_GT(bins.slotMask, 0u);
    const std::uint32_t slots = bins.slotMask + 1;
    ASSERT_EQ(bins.cellStart.size(), slots + 1u);
    ASSERT_EQ(bins.slotCell.size(), slots);
    for (std::uint32_t slot = 0; slot < slots; ++slot) {
        if (bins.slotCell[slot] == kEmptySlot) {
            EXPECT_EQ(bins.cellStart[slot], bins.cellStart[slot + 1]) << "empty slot " << slot;
        }
        for (std::uint32_t k = bins.cellStart[slot] + 1; k < bins.cellStart[slot + 1]; ++k)
            ASSERT_LT(bins.triangle[k - 1], bins.triangle[k]) << "slot " << slot;
    }
    int near = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        // Near a random point of a random face, up to 1.2 reaches away along each axis.
        const Triangle& face = faces[trial % faces.size()];
        float u = uniform(), w = uniform();
        if (u + w > 1.0f) u = 1.0f - u, w = 1.0f - w;
        Vec3 x = face.a + (face.b - face.a) * u + (face.c - face.a) * w +
                 Vec3{uniform() - 0.5f, uniform() - 0.5f, uniform() - 0.5f} * (2.4f * grow);
        // Half of them moved onto a corner of their cell, the farthest from the faces around.
        if (trial % 2 == 1) {
            const GridGeometry& g = bins.geometry;
            for (int axis = 0; axis < 3; ++axis) {
                const float cells = (x[axis] - g.origin[axis]) * g.inverseCellSize[axis];
                const float corner = std::floor(cells) + (uniform() < 0.5f ? 1e-3f : 0.999f);
                x[axis] = g.origin[axis] + corner * g.cellSize[axis];
            }
        }
        std::uint32_t begin = 0, end = 0;
        binnedRange(bins.geometry, bins.cellStart.data(), bins.slotCell.data(), bins.slotMask, x,
                    begin, end);
        const std::uint32_t* listed = bins.triangle.data() + begin;
        const std::uint32_t* last = bins.triangle.data() + end;
        for (std::uint32_t t = 0; t < faces.size(); ++t) {
            const double d = distanceToTriangle(x, faces[t]);
            if (d > grow) continue;
            ++near;
            ASSERT_TRUE(std::binary_search(listed, last, t))
                << "face " << t << " at " << d << " m from (" << x.x << ", " << x.y << ", " << x.z
                << ") is not listed for its cell";
        }
    }
    EXPECT_GT(near, 5000) << "premise: faces within reach of the points";

    // A 0.6 m face tilted across all three axes: its box holds 60³ cells, the faces' slab about
    // its area over cell², times the 5 cells of the slab's thickness, and a little more.
    const std::vector<Triangle> tilted = {
        {{0.2f, 0.2f, 0.2f}, {0.8f, 0.5f, 0.35f}, {0.35f, 0.8f, 0.65f}}};
    const TriangleBins slab = binTrianglesHashed(tilted, box, cell, grow, 1u << 22);
    const double area = 0.5 * length(cross(tilted[0].b - tilted[0].a, tilted[0].c - tilted[0].a));
    EXPECT_GT(static_cast<double>(slab.triangle.size()), 3.0 * area / (cell * cell));
    EXPECT_LT(static_cast<double>(slab.triangle.size()), 12.0 * area / (cell * cell));
    std::printf(
        "%d faces within reach of the points; the tilted face in %zu cells (area/cell² = "
        "%.0f)\n",
        near, slab.triangle.size(), area / (cell * cell));
}

ColliderTriangle floorTriangle() {
    // The square [0, 1]² of the plane y = 0.5 (one triangle of it), facing up.
    return {{0.0f, 0.5f, 0.0f}, {0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
}

TEST(TriangleCollider, StopsAParticleAtTheFaceAndRemovesItsNormalVelocity) {
    ThreadPool pool(2);
    const TriangleColliderData data({test::boxMesh({{0.2f, 0.0f, 0.2f}, {0.8f, 0.5f, 0.8f}})},
                                    0.05f, 1e-4f, 0.0f, farWalls, pool);
    const TriangleCollider faces = data.view();
    // Falling onto the top face from 1 cm above, to 1 cm below it.
    Vec3 x{0.5f, 0.49f, 0.5f}, v{0.3f, -2.0f, 0.0f};
    collideWithTriangles(faces, {0.5f, 0.51f, 0.5f}, x, v);
    EXPECT_NEAR(x.y, 0.5f + 1e-4f, 1e-6f);
    EXPECT_FLOAT_EQ(v.y, 0.0f);
    EXPECT_FLOAT_EQ(v.x, 0.3f);  // tangential velocity kept
    // Fast and slanted: it crossed the top face inside it though it ends beside the block.
    x = {0.85f, 0.46f, 0.5f};
    v = {1.0f, -1.0f, 0.0f};
    collideWithTriangles(faces, {0.7f, 0.56f, 0.5f}, x, v);
    EXPECT_NEAR(x.y, 0.5f + 1e-4f, 1e-6f);
    // Moving away, beside it, or from inside (left to the boundary particles): untouched.
    for (const auto& [before, after] :
         {std::pair<Vec3, Vec3>{{0.5f, 0.51f, 0.5f}, {0.5f, 0.52f, 0.5f}},
          {{0.9f, 0.51f, 0.5f}, {0.9f, 0.3f, 0.5f}},
          {{0.5f, 0.4f, 0.5f}, {0.5f, 0.45f, 0.5f}}}) {
        x = after;
        v = {0.0f, -1.0f, 0.0f};
        collideWithTriangles(faces, before, x, v);
        EXPECT_EQ(x, after);
        EXPECT_FLOAT_EQ(v.y, -1.0f);
    }
    EXPECT_TRUE(inTriangle(floorTriangle(), {0.2f, 0.5f, 0.2f}));
    EXPECT_FALSE(inTriangle(floorTriangle(), {0.8f, 0.5f, 0.8f}));
}

// On the floor, beside a block standing on it: the floor's margin puts a resting particle a margin
// behind the block's base, and had that base face caught it, it would have pushed the particle
// under the floor, past the side face, and the floor would have lifted it into the block.
TEST(TriangleCollider, StopsAParticleRunningAlongTheFloorIntoABlockStandingOnIt) {
    SphParams p = test::obstacleDrop();
    const SphConstants c = deriveConstants(p);
    ThreadPool pool(2);
    const TriangleColliderData data(p.obstacles, c.smoothingRadius, c.boundary.margin, 0.0f,
                                    c.boundary.walls, pool);
    const float floor = c.boundary.margin;  // m, where the box keeps a particle on the floor
    const Aabb block = test::obstacleDropBlock();
    Vec3 x{0.09f, floor, block.lo.z + 2e-4f}, v{0.0f, 0.0f, 1.2f};
    collideWithSolids(c.boundary, data.view(), {0.09f, floor, block.lo.z - 1e-3f}, x, v);
    EXPECT_NEAR(x.z, block.lo.z - c.boundary.margin, 1e-6f);
    EXPECT_NEAR(x.y, floor, 1e-7f);
    EXPECT_FLOAT_EQ(v.z, 0.0f);
}

// Into the concave corner of two touching blocks: pushed out of one face, the particle is behind
// the other, and the second pass puts it in front of both.
TEST(TriangleCollider, SettlesAParticleInAConcaveCorner) {
    ObstacleMesh stair = test::boxMesh({{0.0f, 0.0f, 0.0f}, {0.5f, 0.5f, 1.0f}});
    const ObstacleMesh riser = test::boxMesh({{0.5f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}});
    stair.triangles.insert(stair.triangles.end(), riser.triangles.begin(), riser.triangles.end());
    const float margin = 1e-4f;
    ThreadPool pool(2);
    const TriangleColliderData data({stair}, 0.05f, margin, 0.0f, farWalls, pool);
    Vec3 x{0.505f, 0.495f, 0.5f}, v{1.0f, -1.0f, 0.0f};
    collideWithTriangles(data.view(), {0.49f, 0.51f, 0.5f}, x, v);
    EXPECT_LE(x.x, 0.5f - 0.5f * margin);
    EXPECT_GE(x.y, 0.5f + 0.5f * margin);
    EXPECT_LE(v.x, 0.0f);
    EXPECT_GE(v.y, 0.0f);
}

// The finer binnings (hashed cells of h/16 to h/2, each reaching its width) serve the particles
// that moved little; they must stop them exactly as the coarsest (cells of h reaching h) does:
// every face that can act is in the cell they read, in the same order. 40 000 random moves near a
// terrain of 800 small triangles and 30 blocks at random places, with every binning and with the
// coarsest alone, bit for bit.
TEST(TriangleCollider, FinerBinningsStopParticlesAsTheCoarsestDoes) {
    constexpr int side = 20;  // terrain quads per axis, over [0.1, 0.9]² at y ≈ 0.3
    ObstacleMesh scene;
    const auto height = [](float x, float z) {
        return 0.3f + 0.03f * std::sin(17.0f * x) * std::cos(13.0f * z);
    };
    for (int i = 0; i < side; ++i) {
        for (int k = 0; k < side; ++k) {
            const auto at = [](int q) { return 0.1f + 0.8f * static_cast<float>(q) / side; };
            const float x0 = at(i), x1 = at(i + 1), z0 = at(k), z1 = at(k + 1);
            const Vec3 a{x0, height(x0, z0), z0}, b{x1, height(x1, z0), z0};
            const Vec3 c{x1, height(x1, z1), z1}, d{x0, height(x0, z1), z1};
            scene.triangles.push_back({a, d, c});  // counter-clockwise seen from above
            scene.triangles.push_back({a, c, b});
        }
    }
    std::uint32_t seed = 12345u;
    const auto uniform = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<float>(seed >> 8) / 16777216.0f;
    };
    // 30 blocks of 2 to 8 cm at random places above it: their faces' planes lie anywhere
    // across the cells, so a binning that misses faces near a cell's side shows.
    for (int block = 0; block < 30; ++block) {
        const Vec3 lo{0.1f + 0.7f * uniform(), 0.34f + 0.2f * uniform(), 0.1f + 0.7f * uniform()};
        const Vec3 size{0.02f + 0.06f * uniform(), 0.02f + 0.06f * uniform(),
                        0.02f + 0.06f * uniform()};
        const ObstacleMesh mesh = test::boxMesh({lo, lo + size});
        scene.triangles.insert(scene.triangles.end(), mesh.triangles.begin(), mesh.triangles.end());
    }
    const float cell = 0.04f, margin = 1e-4f;
    ThreadPool pool(2);
    const TriangleColliderData data({scene}, cell, margin, 0.0f, farWalls, pool);
    const TriangleCollider all = data.view();
    TriangleCollider coarseOnly = all;
    for (int level = 0; level + 1 < kColliderBinLevels; ++level) {
        // Its cell width, less room for inTriangle's slack on the largest face.
        ASSERT_NEAR(all.bins[level].reach,
                    cell / static_cast<float>(1 << (kColliderBinLevels - 1 - level)), 1e-5f)
            << "premise: level " << level << " was built";
        coarseOnly.bins[level].reach = 0.0f;
    }

    int byLevel[kColliderBinLevels] = {}, stopped = 0, differing = 0;
    for (int trial = 0; trial < 40000; ++trial) {
        Vec3 direction{uniform() - 0.5f, uniform() - 0.5f, uniform() - 0.5f};
        direction = direction * (1.0f / std::max(length(direction), 1e-3f));
        // Log-uniform over the 6 octaves up to the coarsest binning's reach over the room
        // factor: a third of the moves start in the finest binning, a sixth in each of the others.
        const float distance = cell / (64.0f * kColliderRoomFactor) * std::pow(64.0f, uniform());
        // From near a random point of a random face, in front of it or just behind.
        // Half of them from the blocks' faces: their boxes are flat, so a cell that misses one
        // of them shows first there.
        const std::size_t terrain = 2u * side * side;
        const std::size_t first = trial % 2 == 0 ? 0u : terrain;
        const std::size_t count = trial % 2 == 0 ? terrain : scene.triangles.size() - terrain;
        const Triangle& t =
            scene
                .triangles[first + std::min(count - 1, static_cast<std::size_t>(
                                                           uniform() * static_cast<float>(count)))];
        float u = uniform(), w = uniform();
        if (u + w > 1.0f) u = 1.0f - u, w = 1.0f - w;
        const Vec3 normal =
            cross(t.b - t.a, t.c - t.a) * (1.0f / length(cross(t.b - t.a, t.c - t.a)));
        const Vec3 before = t.a + (t.b - t.a) * u + (t.c - t.a) * w +
                            normal * (distance * (1.5f * uniform() - 0.5f));
        const Vec3 after = before + direction * distance;
        Vec3 x = after, v = direction;
        collideWithTriangles(all, before, x, v);
        Vec3 xCoarse = after, vCoarse = direction;
        collideWithTriangles(coarseOnly, before, xCoarse, vCoarse);
        int level = 0;
        while (level + 1 < kColliderBinLevels &&
               !(kColliderRoomFactor * (distance + margin) < all.bins[level].reach))
            ++level;
        ++byLevel[level];
        if (!(xCoarse == after)) ++stopped;
        if (!(x == xCoarse) || !(v == vCoarse)) ++differing;
    }
    EXPECT_EQ(differing, 0);
    for (int level = 0; level < kColliderBinLevels; ++level)
        EXPECT_GT(byLevel[level], 5000) << "of 40000 moves read level " << level;
    EXPECT_GT(stopped, 2000) << "of 40000 moves were stopped at a face";
    std::printf("moves by level: %d, %d, %d, %d, %d; %d of 40000 stopped at a face\n", byLevel[0],
                byLevel[1], byLevel[2], byLevel[3], byLevel[4], stopped);
}

// Two small blocks 400 m apart: the finer binnings would need more than 2^16 cells along x (so
// that a cell found in float is the one the overlap test meant), so h/16 to h/4 are left out,
// their reach 0, and particles are still stopped, through h/2 or the coarsest.
TEST(TriangleCollider, BinningsTooLongForAFloatCellAreLeftOut) {
    ObstacleMesh scene = test::boxMesh({{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}});
    const ObstacleMesh far = test::boxMesh({{400.1f, 0.1f, 0.1f}, {400.2f, 0.2f, 0.2f}});
    scene.triangles.insert(scene.triangles.end(), far.triangles.begin(), far.triangles.end());
    const float cell = 0.02f, margin = 1e-4f;
    ThreadPool pool(2);
    const TriangleColliderData data({scene}, cell, margin, 0.0f,
                                    {{-1000, -1000, -1000}, {1000, 1000, 1000}}, pool);
    const TriangleCollider faces = data.view();
    for (int level = 0; level < 3; ++level) EXPECT_EQ(faces.bins[level].reach, 0.0f) << level;
    EXPECT_NEAR(faces.bins[3].reach, cell / 2.0f, 1e-5f);
    for (const float x0 : {0.15f, 400.15f}) {
        // 0.5 mm a step down onto the top face (reads h/2) and 1.5 cm (the coarsest).
        for (const float step : {5e-4f, 0.015f}) {
            Vec3 x{x0, 0.2f + 0.3f * step - step, 0.15f}, v{0.0f, -1.0f, 0.0f};
            collideWithTriangles(faces, {x0, 0.2f + 0.3f * step, 0.15f}, x, v);
            EXPECT_NEAR(x.y, 0.2f + margin, 1e-5f) << x0 << " " << step;
            EXPECT_EQ(v.y, 0.0f);
        }
    }
}

// The finer binnings are built one level a thread: 1, 2 and 5 threads give the same arrays and
// reaches, for a block (every level built) and for two blocks 400 m apart (h/16 to h/4 left out).
TEST(TriangleCollider, BinningsDoNotDependOnTheThreadCount) {
    const ObstacleMesh block = test::boxMesh({{0.1f, 0.1f, 0.1f}, {0.3f, 0.2f, 0.25f}});
    ObstacleMesh apart = test::boxMesh({{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}});
    const ObstacleMesh far = test::boxMesh({{400.1f, 0.1f, 0.1f}, {400.2f, 0.2f, 0.2f}});
    apart.triangles.insert(apart.triangles.end(), far.triangles.begin(), far.triangles.end());
    const Aabb walls{{-1000, -1000, -1000}, {1000, 1000, 1000}};
    const float cell = 0.02f, margin = 1e-4f;
    for (const auto& [mesh, levelsBuilt] : {std::pair{block, 5}, std::pair{apart, 2}}) {
        ThreadPool serial(1);
        const TriangleColliderData one({mesh}, cell, margin, 0.0f, walls, serial);
        for (int level = 0; level < kColliderBinLevels; ++level)
            ASSERT_EQ(one.view().bins[level].reach > 0.0f,
                      level >= kColliderBinLevels - levelsBuilt)
                << "premise: which levels are built, level " << level;
        for (const int threads : {2, 5}) {
            ThreadPool pool(threads);
            const TriangleColliderData many({mesh}, cell, margin, 0.0f, walls, pool);
            for (int level = 0; level < kColliderBinLevels; ++level) {
                SCOPED_TRACE(testing::Message() << threads << " threads, level " << level);
                EXPECT_EQ(many.bins(level).cellStart, one.bins(level).cellStart);
                EXPECT_EQ(many.bins(level).triangle, one.bins(level).triangle);
                EXPECT_EQ(many.bins(level).slotCell, one.bins(level).slotCell);
                EXPECT_EQ(many.view().bins[level].reach, one.view().bins[level].reach);
            }
        }
    }
}

// 600 particles fall 4 cm onto a block and run off it (0.3 s). Without the obstacle they would
// fall through it to the floor; with it none may end up inside. Both solvers, both wall models.
TEST(ObstacleSolvers, FluidFallingOnABlockStaysOutOfIt) {
    struct Case {
        const char* name;
        PressureSolver method;
        BoundaryModel walls;
    };
    for (const Case& c :
         {Case{"DFSPH", PressureSolver::Dfsph, BoundaryModel::Particles},
          Case{"WCSPH, closed-form walls", PressureSolver::Wcsph, BoundaryModel::AnalyticWalls},
          Case{"WCSPH, wall particles", PressureSolver::Wcsph, BoundaryModel::Particles}}) {
        SphParams p = test::obstacleDrop();
        p.method = c.method;
        p.boundaryModel = c.walls;
        auto solver = makeCpuSolver(p, 2);
        int onTop = 0;
        for (int frame = 0; frame < 18; ++frame) {
            solver->advance(1.0 / 60.0);
            const std::vector<Vec3>& x = solver->particles().position;
            ASSERT_EQ(test::particlesInside(x, test::obstacleDropBlock(), 0.0f), 0)
                << c.name << ", frame " << frame;
            if (frame == 8) {  // 0.15 s: landed on the block's top
                for (const Vec3& xi : x) onTop += xi.y > 0.08f && xi.y < 0.12f ? 1 : 0;
            }
        }
        std::printf("%s: %d on top\n", c.name, onTop);
        EXPECT_GT(onTop, 300) << c.name;
        for (const Vec3& xi : solver->particles().position) {
            ASSERT_TRUE(isFinite(xi)) << c.name;
        }
    }
}

}  // namespace
}  // namespace fluid
