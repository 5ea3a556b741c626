#pragma once

#include <array>
#include <optional>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/obstacles/obstacle_mesh.h"
#include "sim/obstacles/triangle_bins.h"

namespace fluid {

// The point of a surface nearest to a query point.
struct SurfacePoint {
    Vec3 position;          // m
    float distance = 0.0f;  // m, from the query point
    Vec3 faceNormal;        // unit normal of the triangle it lies on, out of the solid
};

// The solid an obstacle mesh encloses, for sampling it with boundary particles: which points lie
// inside, and where its surface is nearest. Host only; build once per run.
//
// Inside means inside for at least two of the three axis-parallel lines through the point: a
// line is inside where it has crossed the surface an odd number of times beyond the point.
// Crossings follow the rasteriser's top-left rule, so a line through a shared edge or vertex of
// a closed mesh counts it once. A mesh that is open on one side (a column standing on its floor
// with no bottom face), or with two closed parts that touch, still reads right on the other two
// axes; faces parallel to a line are never crossed by it.
class ObstacleSolid {
  public:
    // cellSize (m): the size of the cells that sort the triangles for the nearest-point queries,
    // about the largest distance asked for; the inside test's line grids have cells about two
    // triangles wide, at most cellSize. Queries are for points within `walls` (m, ±∞ on
    // periodic axes), nearest points at most 2·cellSize away: the sorting grids cover only that
    // part of the mesh. Faces in the walls (liesInWalls) count for the inside but are not surface
    // to the nearest-point queries.
    ObstacleSolid(const ObstacleMesh& mesh, float cellSize, const Aabb& walls);

    const Aabb& bounds() const { return m_bounds; }  // of the triangles, m
    // Points beyond the queried region (the walls grown by 2·cellSize) read as outside.
    bool contains(const Vec3& point) const;
    // The surface point nearest to `point` if one lies within maxDistance (m).
    std::optional<SurfacePoint> nearestWithin(const Vec3& point, float maxDistance) const;
    // The faces the fluid can meet: those of non-zero area not lying in the walls.
    const std::vector<Triangle>& surfaceFaces() const { return m_fluidFaces; }

  private:
    bool oddCrossingsBeyond(const Vec3& point, int axis) const;

    std::vector<Triangle> m_triangles;  // of non-zero area
    Aabb m_bounds;
    Aabb m_queried;                          // m, the walls grown by 2·cellSize
    std::array<TriangleBins, 3> m_lineBins;  // per line axis: one cell along it
    std::vector<Triangle> m_fluidFaces;      // the triangles not in or beyond the walls
    TriangleBins m_nearBins;                 // of m_fluidFaces
};

// The mesh with its faces turned out of the solid, for meshes wound inside out or inconsistently
// (the collision stops particles on a face's front only): a face is flipped when a point just in
// front of its centre lies inside and one just behind does not (1e-4 of the mesh's size away).
// Faces with both sides outside (a sheet, a plate thinner than that) are kept as they are.
// cellSize and walls as for ObstacleSolid.
ObstacleMesh facingOutward(const ObstacleMesh& mesh, float cellSize, const Aabb& walls);

// The point of triangle t nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 nearestPointOnTriangle(const Triangle& t, const Vec3& p);

}  // namespace fluid
