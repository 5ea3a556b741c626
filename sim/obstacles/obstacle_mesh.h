#pragma once

#include <vector>

#include "sim/core/vec3.h"

namespace fluid {

// One triangle of an obstacle in world space (m), corners counter-clockwise seen from outside.
struct Triangle {
    Vec3 a, b, c;
};

// A scene mesh that the fluid flows around, placed in the world. It should be closed (a solid
// with an inside); obstacle_solid.h says how gaps and open faces are read.
struct ObstacleMesh {
    std::vector<Triangle> triangles;
};

// Whether all three corners lie on or beyond one face of the walls (m; ±∞ on periodic axes), to
// 10 µm, far below any particle spacing, so that a face put on the floor by hand counts too. Such
// a face (a block's base on the floor, a side against a wall) never meets the fluid: it is not
// surface to sample from, nor a face to collide with, though it still closes the solid.
inline bool liesInWalls(const Triangle& t, const Aabb& walls) {
    constexpr float tolerance = 1e-5f;  // m
    for (int axis = 0; axis < 3; ++axis) {
        const float lo = walls.lo[axis] + tolerance, hi = walls.hi[axis] - tolerance;
        if (t.a[axis] <= lo && t.b[axis] <= lo && t.c[axis] <= lo) return true;
        if (t.a[axis] >= hi && t.b[axis] >= hi && t.c[axis] >= hi) return true;
    }
    return false;
}

}  // namespace fluid
