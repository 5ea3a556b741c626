#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/vec3.h"

namespace fluid {

// One boundary particle to be, inside a solid: where it sits, the unit normal of the solid's
// surface in front of it (pointing into the fluid) and how deep below that surface it lies.
// Samplers (the box walls here, obstacle meshes in sim/obstacles) produce these; the volumes
// follow from the samples alone.
struct BoundarySample {
    Vec3 position;       // m
    Vec3 normal;         // unit, out of the solid
    float depth = 0.0f;  // m, distance to the surface along the normal
};

// Static boundary particles after Akinci et al. 2012, structure of arrays. A fluid particle i
// counts ψ_b = ρ0·V_b of each within h as density, Σ_b ψ_b·W_ib, and is pushed by the same
// gradient with its own pressure mirrored onto the boundary.
struct BoundaryParticles {
    std::vector<Vec3> position;  // m
    std::vector<float> volume;   // m³, V_b
    // Unit, out of the solid towards the nearest fluid (DFSPH's divergence solve constrains only
    // the velocity along it). makeBoundaryParticles copies the samples' normals; the box's
    // particles point at the nearest point of the box instead (diagonal behind edges and corners).
    std::vector<Vec3> normal;

    std::size_t size() const { return position.size(); }
};

// Which points lie inside the solid (m); the fluid may be anywhere else.
using SolidTest = std::function<bool(const Vec3& point)>;

// Gives every sample Akinci's volume V_b = 1/Σ_k W_bk (cubic spline of support h, m), the sum
// running over the boundary samples around b and over those of their mirror images through b's
// surface plane that land outside the solid. Akinci sums the solid side only, which suits a
// single layer but gives the top layer of a thicker wall up to 18 % too much volume (half its
// kernel is fluid); the mirror images stand in for that fluid, so a wall sampled on the fluid's
// lattice gets the fluid's own particle volume, edges and corners included, and a resting
// lattice particle next to it has ρ0.
BoundaryParticles makeBoundaryParticles(const std::vector<BoundarySample>& samples,
                                        float supportRadius, const SolidTest& isSolid,
                                        ThreadPool& pool);

// Samples the solid around the inside of a box: the points of a lattice of about `spacing` (m)
// per axis (stretched so that whole cells fill the box, the first point half a cell inside, as
// particle_fill.h fills fluid blocks) that lie outside the box, up to the depth at which they
// can still reach a fluid particle within h plus one layer that completes the volumes of those.
// Each point's normal is that of the face it lies deepest behind.
std::vector<BoundarySample> sampleBoxWalls(const Aabb& box, float spacing, float supportRadius);

// The solid of sampleBoxWalls: everything outside the box (its faces belong to the fluid).
SolidTest outsideBox(const Aabb& box);

// The lattice that sampleBoxWalls lays over `box`: point (i, j, k) sits at
// origin + (i·step.x, j·step.y, k·step.z), m. Samplers of solids inside the box use it too, so
// that their particles never coincide with the walls' and the fluid's lattice continues in all.
struct WallLattice {
    Vec3 origin;  // m, the point half a cell inside the box's min corner
    Vec3 step;    // m, per axis
};
WallLattice wallLattice(const Aabb& box, float spacing);

// Solids inside the box (obstacles) to sample with the walls: their samples, on wallLattice(box),
// and the test of their inside.
struct InnerSolids {
    std::vector<BoundarySample> samples;
    SolidTest contains;  // null when there are none
};

// Boundary particles of the box's walls, as makeBoundaryParticles(sampleBoxWalls(...)), where the
// walls of the periodic axes are open: the other walls run on across those axes (sampled over a
// few extra cells each side so that their volumes see whole neighbourhoods, then cut back to
// [min, max) on the periodic axes). A fully periodic box has no wall particles. `inner`'s samples
// join in, their volumes and the walls' seeing each other. With sampleWalls false no wall
// particles are returned (their closed forms stand in for them), though the walls are still
// sampled for the inner particles' volumes.
BoundaryParticles makeBoxWallParticles(const Aabb& box, const std::array<bool, 3>& periodic,
                                       float spacing, float supportRadius, ThreadPool& pool,
                                       bool sampleWalls = true, const InnerSolids& inner = {});

// The smallest box holding every sample, for the neighbour grid that looks them up.
Aabb boundsOf(const std::vector<BoundarySample>& samples);

// The box a boundary particles' grid covers: the domain, whose fluid particles look them up, and,
// on its walled axes, the particles; on periodic axes exactly the domain (the particles lie in
// [min, max) there), so that the grid wraps as the fluid's does.
Aabb boundaryGridBox(const Aabb& domain, const BoundaryParticles& boundary);

}  // namespace fluid
