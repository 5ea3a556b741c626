#include "sim/obstacles/triangle_collider.h"

#include <algorithm>

#include "sim/neighbors/uniform_grid.h"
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
    m_shape.box = box;
    float largestFace = 0.0f;  // m, the largest side of a face's box
    for (const Triangle& t : kept) {
        const Vec3 size = maxVec(maxVec(t.a, t.b), t.c) - minVec(minVec(t.a, t.b), t.c);
        largestFace = std::max({largestFace, size.x, size.y, size.z});
    }
    for (int level = kColliderBinLevels - 1; level >= 0; --level) {
        const float cell = cellSize / static_cast<float>(1 << (kColliderBinLevels - 1 - level));
        // The finer binnings only save time: a scene whose cells would be too many for them does
        // without them (their reach stays 0, so no particle reads them).
        try {
            m_bins[level] = binTriangles(
                kept, box, Vec3{cell, cell, cell}, /*grow=*/cell,
                level == kColliderBinLevels - 1 ? maxTriangleBinEntries : maxFinerBinEntries);
        } catch (const GridSetupError&) {
            if (level == kColliderBinLevels - 1) throw;
            break;
        }
        // inTriangle's slack lets a face act up to 1e-5 of its size beyond its edges, and so
        // beyond its box: the reach a finer binning promises leaves room for that.
        m_shape.bins[level] = {m_bins[level].geometry, nullptr, nullptr,
                               std::max(cell - 2e-5f * largestFace, 0.0f)};
    }
}

TriangleCollider TriangleColliderData::view() const {
    BinArrays arrays[kColliderBinLevels];
    for (int level = 0; level < kColliderBinLevels; ++level)
        arrays[level] = {m_bins[level].cellStart.data(), m_bins[level].triangle.data()};
    return view(arrays, m_triangles.data());
}

TriangleCollider TriangleColliderData::view(const BinArrays (&bins)[kColliderBinLevels],
                                            const ColliderTriangle* triangle) const {
    TriangleCollider c = m_shape;
    if (m_triangles.empty()) return c;
    for (int level = 0; level < kColliderBinLevels; ++level) {
        c.bins[level].cellStart = bins[level].cellStart;
        c.bins[level].cellTriangle = bins[level].cellTriangle;
    }
    c.triangle = triangle;
    return c;
}

}  // namespace fluid
