#include "sim/obstacles/triangle_collider.h"

#include "sim/obstacles/triangle_bins.h"

namespace fluid {

TriangleColliderData::TriangleColliderData(const std::vector<ObstacleMesh>& obstacles,
                                           float cellSize, float margin, float restitution,
                                           const Aabb& walls) {
    std::vector<Triangle> kept;
    for (const ObstacleMesh& mesh : obstacles) {
        for (const Triangle& t : mesh.triangles) {
            const Vec3 n = cross(t.b - t.a, t.c - t.a);
            const float area = length(n);
            if (!(area > 0.0f) || liesInWalls(t, walls)) continue;  // no plane to stop at
            kept.push_back(t);
            m_triangles.push_back({t.a, t.b - t.a, t.c - t.a, n / area});
        }
    }
    m_shape.margin = margin;
    m_shape.restitution = restitution;
    if (kept.empty()) return;
    // A particle within a step of a face lies within cellSize of it: bin each face into the cells
    // of its box grown by that, and the particle's own cell lists every face it can reach.
    const Vec3 grow{cellSize, cellSize, cellSize};
    Aabb box = boundsOf(kept);
    box.lo -= grow;
    box.hi += grow;
    // Particles stay within the walls: the grid covers only the faces' part within two cells of
    // them, as ObstacleSolid's grids do, so that the scene's check of this grid bounds those too.
    box = intersection(box, {walls.lo - grow * 2.0f, walls.hi + grow * 2.0f});
    if (isEmpty(box)) {  // all outside the tank
        m_triangles.clear();
        return;
    }
    TriangleBins bins = binTriangles(kept, box, grow, cellSize);
    m_shape.grid = bins.geometry;
    m_shape.box = box;
    m_cellStart = std::move(bins.cellStart);
    m_cellTriangle = std::move(bins.triangle);
}

TriangleCollider TriangleColliderData::view() const {
    return view(m_cellStart.data(), m_cellTriangle.data(), m_triangles.data());
}

TriangleCollider TriangleColliderData::view(const std::uint32_t* cellStart,
                                            const std::uint32_t* cellTriangle,
                                            const ColliderTriangle* triangle) const {
    TriangleCollider c = m_shape;
    if (m_triangles.empty()) return c;
    c.cellStart = cellStart;
    c.cellTriangle = cellTriangle;
    c.triangle = triangle;
    return c;
}

}  // namespace fluid
