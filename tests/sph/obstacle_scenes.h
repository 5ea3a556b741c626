#pragma once

// Obstacle meshes and scenes shared by the CPU obstacle tests and the CUDA backend's.
#include <vector>

#include "sim/obstacles/obstacle_mesh.h"
#include "sim/sph/sph_params.h"

namespace fluid::test {

// The six faces of a box as 12 triangles, counter-clockwise seen from outside (each quad split
// along a diagonal, so that lines through a box's centre meet the faces on shared edges).
// withBottom false leaves out the face at box.lo.y, as a mesh standing on its floor may.
inline ObstacleMesh boxMesh(const Aabb& box, bool withBottom = true) {
    ObstacleMesh mesh;
    const Vec3 centre = box.center();
    const auto corner = [&](int i) {
        return Vec3{(i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y,
                    (i & 4) ? box.hi.z : box.lo.z};
    };
    // Corners of each face in a cycle around it.
    const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
    for (int f = 0; f < 6; ++f) {
        if (!withBottom && f == 2) continue;
        const Vec3 q[4] = {corner(faces[f][0]), corner(faces[f][1]), corner(faces[f][2]),
                           corner(faces[f][3])};
        for (const auto& tri : {Triangle{q[0], q[1], q[2]}, Triangle{q[0], q[2], q[3]}}) {
            const Vec3 outward = (tri.a + tri.b + tri.c) * (1.0f / 3.0f) - centre;
            const bool facesOut = dot(cross(tri.b - tri.a, tri.c - tri.a), outward) > 0.0f;
            mesh.triangles.push_back(facesOut ? tri : Triangle{tri.a, tri.c, tri.b});
        }
    }
    return mesh;
}

// The block an obstacle test drops onto boxMesh(obstacleDropBlock()): a 10 × 10 × 6 cm block
// (Δx = 1 cm, 600 particles) 4 cm above a 14 × 8 × 6 cm block on the floor of a 30 × 30 × 10 cm
// tank, the fluid centred over it.
inline Aabb obstacleDropBlock() {
    return {{0.08f, 0.0f, 0.02f}, {0.22f, 0.08f, 0.08f}};
}

inline SphParams obstacleDrop() {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.3f, 0.3f, 0.1f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0.1f, 0.12f, 0.02f}, {0.2f, 0.22f, 0.08f}}, {}});
    p.obstacles.push_back(boxMesh(obstacleDropBlock()));
    return p;
}

// Particles deeper than `depth` (m) inside the box.
inline int particlesInside(const std::vector<Vec3>& positions, const Aabb& box, float depth) {
    int inside = 0;
    for (const Vec3& x : positions) {
        bool in = true;
        for (int axis = 0; axis < 3; ++axis)
            in = in && x[axis] > box.lo[axis] + depth && x[axis] < box.hi[axis] - depth;
        inside += in ? 1 : 0;
    }
    return inside;
}

}  // namespace fluid::test
