#pragma once

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"
#include "sim/obstacles/triangle_collider.h"
#include "sim/sph/box_boundary.h"

namespace fluid {

// The box's walls and the obstacles' faces stop a particle that moved from `before` to
// `position` this step, in that order: a particle the floor catches beside an obstacle must be
// tested against the obstacle where the floor put it (tested first, it crossed the obstacle's
// side below the floor, outside the face, and the floor then lifted it into the obstacle). The
// box goes again last, for a face that pushed the particle out of it. Without obstacles this is
// collideWithBox alone. The periodic wrap comes after: the faces compare the position with the
// one before the step (the box's clamp and the wrap act on different axes).
FS_HD inline void collideWithSolids(const BoxBoundary& box, const TriangleCollider& faces,
                                    const Vec3& before, Vec3& position, Vec3& velocity) {
    collideWithBox(box, position, velocity);
    if (faces.triangle == nullptr) return;
    collideWithTriangles(faces, before, position, velocity);
    collideWithBox(box, position, velocity);
}

}  // namespace fluid
