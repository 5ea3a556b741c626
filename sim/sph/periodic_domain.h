#pragma once

#include <array>
#include <cmath>

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"
#include "sim/sph/box_boundary.h"

namespace fluid {

// The domain's periodic axes: on such an axis the faces at min and max are the same plane, a
// particle leaving through one comes back through the other, and neighbours are found across it
// by the minimum-image convention. Plain data, so a CUDA backend can copy it as it is.
struct PeriodicDomain {
    Aabb box;                                  // m
    bool periodic[3] = {false, false, false};  // x, y, z

    static PeriodicDomain make(const Aabb& box, const std::array<bool, 3>& periodic) {
        PeriodicDomain domain;
        domain.box = box;
        for (int axis = 0; axis < 3; ++axis) domain.periodic[axis] = periodic[axis];
        return domain;
    }

    FS_HD bool any() const { return periodic[0] || periodic[1] || periodic[2]; }

    // x_i − x_j in m, taking the nearer image on periodic axes. Positions lie in [min, max), so
    // one correction by the length suffices; the result is exactly antisymmetric in i and j,
    // which keeps pair forces momentum-conserving.
    FS_HD Vec3 difference(const Vec3& xi, const Vec3& xj) const {
        Vec3 d = xi - xj;
        for (int axis = 0; axis < 3; ++axis) {
            if (!periodic[axis]) continue;
            const float length = box.hi[axis] - box.lo[axis];
            if (d[axis] > 0.5f * length) {
                d[axis] -= length;
            } else if (d[axis] < -0.5f * length) {
                d[axis] += length;
            }
        }
        return d;
    }

    // v with its components along the walled axes zeroed (m/s, m/s², any vector).
    FS_HD Vec3 alongPeriodicAxes(Vec3 v) const {
        for (int axis = 0; axis < 3; ++axis)
            if (!periodic[axis]) v[axis] = 0.0f;
        return v;
    }

    // Brings a position back into [min, max) on periodic axes (any distance outside, in case a
    // fast particle crossed the whole box in one step). A non-finite coordinate stays non-finite
    // so that the health check still sees it.
    FS_HD Vec3 wrap(Vec3 position) const {
        for (int axis = 0; axis < 3; ++axis) {
            if (!periodic[axis]) continue;
            const float lo = box.lo[axis];
            const float hi = box.hi[axis];
            if (position[axis] >= lo && position[axis] < hi) continue;
            float offset = std::fmod(position[axis] - lo, hi - lo);
            if (offset < 0.0f) offset += hi - lo;
            float wrapped = lo + offset;
            // Rounding of lo + offset can land on hi, which belongs to the other face.
            if (wrapped >= hi) wrapped = lo;
            position[axis] = wrapped;
        }
        return position;
    }
};

// Where the domain's walls are (m): its box with the periodic axes opened to ±∞.
FS_HD inline Aabb wallBox(const PeriodicDomain& domain) {
    Aabb walls = domain.box;
    for (int axis = 0; axis < 3; ++axis) {
        if (!domain.periodic[axis]) continue;
        walls.lo[axis] = -INFINITY;
        walls.hi[axis] = INFINITY;
    }
    return walls;
}

// The box boundary with the periodic axes opened: their walls move to infinity, so they add no
// wall density or pressure and clamp nothing (the wrap keeps those coordinates in the box).
FS_HD inline BoxBoundary openPeriodicWalls(BoxBoundary boundary, const PeriodicDomain& domain) {
    boundary.walls = wallBox(domain);
    return boundary;
}

}  // namespace fluid
