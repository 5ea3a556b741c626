#include "sim/obstacles/triangle_collider.h"

#include <algorithm>

#include "sim/neighbors/uniform_grid.h"
#include "sim/obstacles/triangle_bins.h"

namespace fluid {

namespace {

// The faces with a plane to stop at that do not lie in the walls.
std::vector<Triangle> collidingFaces(const std::vector<ObstacleMesh>& obstacles,
                                     const Aabb& walls) {
    std::vector<Triangle> kept;
    for (const ObstacleMesh& mesh : obstacles) {
        for (const Triangle& t : mesh.triangles) {
            if (!(length(cross(t.b - t.a, t.c - t.a)) > 0.0f) || liesInWalls(t, walls)) continue;
            kept.push_back(t);
        }
    }
    return kept;
}

// What the binnings cover; empty where every face lies outside the tank.
Aabb binnedBox(const std::vector<Triangle>& kept, float cellSize, const Aabb& walls) {
    // A particle within a step of a face lies within cellSize of it: bin each face into the cells
    // of its box grown by that, and the particle's own cell lists every face it can reach.
    const Vec3 grow{cellSize, cellSize, cellSize};
    Aabb box = boundsOf(kept);
    box.lo -= grow;
    box.hi += grow;
    // Particles stay within the walls: the grid covers only the faces' part within two cells of
    // them, as ObstacleSolid's grids do, so that the scene's check of this grid bounds those too.
    return intersection(box, {walls.lo - grow * 2.0f, walls.hi + grow * 2.0f});
}

}  // namespace

void checkTriangleColliderGrid(const std::vector<ObstacleMesh>& obstacles, float cellSize,
                               const Aabb& walls) {
    const std::vector<Triangle> kept = collidingFaces(obstacles, walls);
    if (kept.empty()) return;
    const Aabb box = binnedBox(kept, cellSize, walls);
    if (!isEmpty(box)) binTriangles(kept, box, Vec3{cellSize, cellSize, cellSize}, cellSize);
}

TriangleColliderData::TriangleColliderData(const std::vector<ObstacleMesh>& obstacles,
                                           float cellSize, float margin, float restitution,
                                           const Aabb& walls) {
    m_shape.margin = margin;
    m_shape.restitution = restitution;
    const std::vector<Triangle> kept = collidingFaces(obstacles, walls);
    if (kept.empty()) return;
    const Aabb box = binnedBox(kept, cellSize, walls);
    if (isEmpty(box)) return;  // all outside the tank
    for (const Triangle& t : kept) {
        const Vec3 n = cross(t.b - t.a, t.c - t.a);
        m_triangles.push_back({t.a, t.b - t.a, t.c - t.a, n / length(n)});
    }
    m_shape.box = box;
    float largestFace = 0.0f;  // m, the largest side of a face's box
    for (const Triangle& t : kept) {
        const Vec3 size = maxVec(maxVec(t.a, t.b), t.c) - minVec(minVec(t.a, t.b), t.c);
        largestFace = std::max({largestFace, size.x, size.y, size.z});
    }
    for (int level = kColliderBinLevels - 1; level >= 0; --level) {
        const float cell = cellSize / static_cast<float>(1 << (kColliderBinLevels - 1 - level));
        // The finer binnings only save time: a scene whose faces would need too many entries in
        // one does without it and those finer (their reach stays 0, so no particle reads them).
        try {
            m_bins[level] =
                level == kColliderBinLevels - 1
                    ? binTriangles(kept, box, Vec3{cell, cell, cell}, /*grow=*/cell)
                    : binTrianglesHashed(kept, box, cell, /*grow=*/cell, maxFinerBinEntries);
        } catch (const GridSetupError&) {
            if (level == kColliderBinLevels - 1) throw;
            break;
        }
        // inTriangle's slack lets a face act up to about 2e-5 of its longest edge beyond its
        // edges, and an edge is at most √3 times the largest side of the face's box: the reach a
        // finer binning promises leaves room for that.
        m_shape.bins[level] = {m_bins[level].geometry,
                               nullptr,
                               nullptr,
                               nullptr,
                               m_bins[level].slotMask,
                               std::max(cell - 3.5e-5f * largestFace, 0.0f)};
    }
}

TriangleCollider TriangleColliderData::view() const {
    BinArrays arrays[kColliderBinLevels];
    for (int level = 0; level < kColliderBinLevels; ++level)
        arrays[level] = {m_bins[level].cellStart.data(), m_bins[level].triangle.data(),
                         m_bins[level].slotCell.data()};
    return view(arrays, m_triangles.data());
}

TriangleCollider TriangleColliderData::view(const BinArrays (&bins)[kColliderBinLevels],
                                            const ColliderTriangle* triangle) const {
    TriangleCollider c = m_shape;
    if (m_triangles.empty()) return c;
    for (int level = 0; level < kColliderBinLevels; ++level) {
        c.bins[level].cellStart = bins[level].cellStart;
        c.bins[level].cellTriangle = bins[level].cellTriangle;
        c.bins[level].slotCell = bins[level].slotCell;
    }
    c.triangle = triangle;
    return c;
}

}  // namespace fluid
