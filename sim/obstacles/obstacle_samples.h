#pragma once

#include <array>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/vec3.h"
#include "sim/obstacles/obstacle_mesh.h"
#include "sim/sph/boundary_particles.h"
#include "sim/sph/sph_params.h"

namespace fluid {

// The obstacles as solids inside the domain box, sampled for boundary particles: the points of
// wallLattice(domain) inside the box that lie inside an obstacle (obstacle_solid.h) and less than
// supportRadius + spacing below its surface, the depth to which the box's walls are sampled too:
// the layers a fluid particle on the surface reaches and one behind them. Each sample's normal
// points at the nearest surface point. Where obstacles overlap, a point is sampled once, as deep
// as the obstacle it lies deepest in. Obstacle parts outside the box are left to the walls, and
// faces lying in a wall (not on a periodic axis) are not surface (obstacle_solid.h).
InnerSolids sampleObstacles(const std::vector<ObstacleMesh>& obstacles, const Aabb& domain,
                            const std::array<bool, 3>& periodic, float spacing, float supportRadius,
                            ThreadPool& pool);

// The boundary particles of a scene: the box's walls (sampled unless sampleWalls is false, when
// WCSPH's closed forms stand in for them) and the obstacles, makeBoxWallParticles' volumes over
// both.
BoundaryParticles sceneBoundaryParticles(const SphParams& params, bool sampleWalls,
                                         float supportRadius, ThreadPool& pool);

}  // namespace fluid
