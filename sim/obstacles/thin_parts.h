#pragma once

#include <array>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/vec3.h"
#include "sim/obstacles/obstacle_mesh.h"

namespace fluid {

// How much of an obstacle's surface lies on parts thinner than the particle spacing: the area of
// its faces that the fluid can meet (inside the domain, not covered by another obstacle), measured
// on a grid of points over them, and the part of it with less than a spacing of solid (any
// obstacle's, or the walls') behind it that ends in a face turned away from it: a plate, a fin,
// a shell or a blade, not the edge of a wedge wider than 45° (its path behind leaves through the
// side face). One mesh of overlapping closed parts reads as thin where they overlap (the inside
// test sees their overlap as outside), which its boundary sampling misses too.
//
// SPH cannot resolve such parts. Their inside holds at most one layer of boundary particles, just
// behind the face, so water resting on one side reads too dense (a shelf 0.3 spacings thick under
// a 10 cm column at spacing 1 cm, DFSPH: the lowest layer 5.8 % dense, 11.6 % at most, the column
// 7.8 mm low; a shelf 1.2 spacings thick: within 0.2 %, as on the floor; CPU, 2026-12-25), and the
// kernel reaches through them to the water behind, whose pressure it then feels. Sampling their
// faces instead was tried and not kept: it fixed the one side (a layer on the mid-surface: the
// column within 0.7 mm) and made water on both sides worse (6.4 % at most, against 1.6 %).
struct ThinSurface {
    double area = 0.0;      // m², as the grid measures it
    double thinArea = 0.0;  // m², of it on parts thinner than the spacing

    float share() const { return area > 0.0 ? static_cast<float>(thinArea / area) : 0.0f; }
};

// One per obstacle, in order. smoothingRadius (m) sizes the solids' query grids, as the boundary
// sampling does; periodic axes have no walls. The grid has the spacing, or is coarser where that
// would take more than 10⁵ points for one obstacle; faces too small to hold a grid point are
// measured at their centroids, at most 10⁵ of them (every k-th, for the area since the last).
// The points are measured on the pool's threads; the result does not depend on their number.
std::vector<ThinSurface> thinSurfaces(const std::vector<ObstacleMesh>& obstacles,
                                      const Aabb& domain, const std::array<bool, 3>& periodic,
                                      float spacing, float smoothingRadius, ThreadPool& pool);

}  // namespace fluid
