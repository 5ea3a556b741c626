#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/obstacles/obstacle_mesh.h"

namespace fluid {

// How much of an obstacle's surface lies on parts thinner than the particle spacing: points on a
// grid of the spacing over its faces that the fluid can meet (inside the domain, not covered by
// another obstacle), and how many of them have less than a spacing of solid (any obstacle's, or
// the walls') behind them.
//
// SPH cannot resolve such parts. Their inside holds at most one layer of boundary particles, just
// behind the face, so water resting on one side reads too dense (a shelf 0.3 spacings thick under
// a 10 cm column at spacing 1 cm, DFSPH: the lowest layer 5.8 % dense, 11.6 % at most, the column
// 7.8 mm low; a shelf 1.2 spacings thick: 0.1 %, as on the floor; CPU, 2026-12-25), and the
// kernel reaches through them to the water behind, whose pressure it then feels. Sampling their
// faces instead was tried and not kept: it fixed the one side (a layer on the mid-surface: the
// column within 0.7 mm) and made water on both sides worse (6.4 % at most, against 1.6 %).
struct ThinSurface {
    std::size_t points = 0;  // grid points on the faces inside the domain
    std::size_t thin = 0;    // of them, on parts thinner than the spacing

    float share() const { return points == 0 ? 0.0f : float(thin) / float(points); }
};

// One per obstacle, in order. smoothingRadius (m) sizes the solids' query grids, as the boundary
// sampling does; periodic axes have no walls.
std::vector<ThinSurface> thinSurfaces(const std::vector<ObstacleMesh>& obstacles,
                                      const Aabb& domain, const std::array<bool, 3>& periodic,
                                      float spacing, float smoothingRadius);

}  // namespace fluid
