#include "sim/obstacles/triangle_collider.h"

#include <algorithm>
#include <atomic>
#include <exception>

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
                                           const Aabb& walls, ThreadPool& pool) {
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
    constexpr int coarsest = kColliderBinLevels - 1;
    m_bins[coarsest] = binTriangles(kept, box, Vec3{cellSize, cellSize, cellSize}, cellSize);
    // The finer binnings only save time: a scene whose faces would need too many entries (cells,
    // cell tests or slots) in one does without it and those finer (their reach stays 0, so no
    // particle reads them). They are built side by side, coarse to fine within each thread's
    // share, so that a level finer than one that failed is not started; on two threads
    // interleaved (h/2 and h/8 on one, h/4 and h/16 on the other), which shares the work about
    // evenly. The pool rethrows what a worker throws, but only after the loop, and a level's
    // failure may be one to go on from: each is kept for after.
    const auto cellOf = [cellSize](int level) {
        return cellSize / static_cast<float>(1 << (coarsest - level));
    };
    static_assert(coarsest == 4, "the build orders below name four finer levels");
    constexpr int kCoarseToFine[coarsest] = {3, 2, 1, 0};
    constexpr int kInterleaved[coarsest] = {3, 1, 2, 0};
    const int* order = pool.threadCount() == 2 ? kInterleaved : kCoarseToFine;
    std::exception_ptr failure[coarsest];
    std::atomic<int> finestWorthBuilding{0};  // levels below it are finer than one that failed
    pool.parallelFor(
        "hashed collider binnings", coarsest,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) {
                const int level = order[k];
                if (level < finestWorthBuilding.load()) continue;
                const float cell = cellOf(level);
                try {
                    m_bins[level] =
                        binTrianglesHashed(kept, box, cell, /*grow=*/cell, maxFinerBinEntries);
                } catch (...) {
                    failure[level] = std::current_exception();
                    int seen = finestWorthBuilding.load();
                    while (seen < level + 1 &&
                           !finestWorthBuilding.compare_exchange_weak(seen, level + 1)) {
                    }
                }
            }
        },
        LoopGrain::Batch);
    // Kept: the coarsest and the finer ones down to the first that failed. That failure goes on
    // unless it is the binning's own (GridSetupError: out of memory goes on); those finer are
    // dropped, built or not, as a serial build would never have started them.
    int finestKept = coarsest;
    while (finestKept > 0 && !failure[finestKept - 1]) --finestKept;
    if (finestKept > 0) {
        try {
            std::rethrow_exception(failure[finestKept - 1]);
        } catch (const GridSetupError&) {
        }
        for (int level = 0; level < finestKept; ++level) m_bins[level] = TriangleBins{};
    }
    for (int level = finestKept; level <= coarsest; ++level) {
        // inTriangle's slack lets a face act up to about 2e-5 of its longest edge beyond its
        // edges, and an edge is at most √3 times the largest side of the face's box: the reach a
        // finer binning promises leaves room for that.
        const float cell = cellOf(level);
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
