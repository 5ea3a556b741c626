#pragma once

#include <cstdint>
#include <vector>

#include "sim/core/host_device.h"
#include "sim/core/parallel_for.h"
#include "sim/core/vec3.h"
#include "sim/neighbors/grid_geometry.h"
#include "sim/obstacles/obstacle_mesh.h"
#include "sim/obstacles/triangle_bins.h"

namespace fluid {

// A triangle as the collision reads it: one corner, the edges from it and the unit normal out of
// the solid (m).
struct ColliderTriangle {
    Vec3 a;
    Vec3 edgeB, edgeC;  // b − a, c − a
    Vec3 normal;
};

// One binning of the obstacles' faces: each face listed in every cell of `grid` within `reach`
// of it, so a point's own cell lists every face within `reach` of the point. Dense, or hashed
// (TriangleBins).
struct TriangleBinView {
    GridGeometry grid;
    const std::uint32_t* cellStart = nullptr;     // one more offset than cells or slots
    const std::uint32_t* cellTriangle = nullptr;  // triangle indices, per cell
    const std::uint64_t* slotCell = nullptr;      // hashed: each slot's cell
    std::uint32_t slotMask = 0;                   // 0: dense
    float reach = 0.0f;                           // m; 0 where this binning is left out
};

// Binnings of the faces a TriangleCollider holds: cells of h/16, h/8, h/4, h/2 and h, each
// reaching as far as its cells are wide. The coarsest, dense, serves any step; the finer ones,
// hashed, serve the particles that moved little, most of them, and list far fewer faces, which is
// what a warp waits for: about (cell + 2 reach)² of surface, so a quarter per level down to the
// faces' own size. Each finer one is kept within maxFinerBinEntries entries and slots (64 MiB at
// most), or left out with those finer still. Up to four are built at once, one a thread, each
// needing about 80 MiB more than it keeps while it is built.
inline constexpr std::uint64_t maxFinerBinEntries = std::uint64_t{1} << 22;
inline constexpr int kColliderBinLevels = 5;
// A particle reads the finest binning whose reach exceeds this many times its move plus the
// margin: room for the move and the pushes out of the faces it meets. A push keeps the move's
// length plus the margin nearly unchanged (it trades distance from the start for distance from
// the cell's point), so little room beyond 1 is needed; with the three dense binnings of 7b76605,
// at 1.2, 66 of 8 307 stopped moves in the FinerBinnings test outgrew it and started again, at
// 1.5 none. A larger factor sends the particles to coarser cells that list many more faces: at 4
// the obstacle scene with a 10^5-triangle sphere tested 21 times as many faces as at 1.5 then.
inline constexpr float kColliderRoomFactor = 1.5f;

// The obstacles' triangles sorted into cells around them, as raw arrays so that the CPU backend
// and CUDA kernels read them alike (TriangleColliderData owns the host copies, the CUDA solvers
// upload them). A null `triangle` means no obstacles.
struct TriangleCollider {
    Aabb box;  // m, what the grids cover
    // Finest first; the last, the coarsest, is always there.
    TriangleBinView bins[kColliderBinLevels];
    const ColliderTriangle* triangle = nullptr;
    float margin = 0.0f;       // m, a particle is kept this far in front of a face
    float restitution = 0.0f;  // fraction of the normal velocity kept after a hit (0..1)
};

// Whether q, a point of the triangle's plane, lies in the triangle (its edges included, with a
// hair of slack so that a point on an edge shared by two faces is never in neither).
FS_HD inline bool inTriangle(const ColliderTriangle& t, const Vec3& q) {
    const Vec3 p = q - t.a;
    const float bb = dot(t.edgeB, t.edgeB), bc = dot(t.edgeB, t.edgeC), cc = dot(t.edgeC, t.edgeC);
    const float pb = dot(p, t.edgeB), pc = dot(p, t.edgeC);
    const float denominator = bb * cc - bc * bc;
    const float slack = 1e-5f * denominator;
    const float u = cc * pb - bc * pc;  // weight of b, times the denominator
    const float v = bb * pc - bc * pb;  // weight of c
    return u >= -slack && v >= -slack && u + v <= denominator + slack;
}

// The passes of collideWithTriangles over one binning. Bounded, it gives up (false, the particle
// part-way) where a face that could act might be missing from the cell it reads. A face acts on
// the particle at x only where x ends within the margin of its plane, or moved through it, or
// started within the margin behind it (so is at most |x − before| + margin behind it): the face
// lies within |x − before| + margin of x, and within |x − x0| more of x0, the point whose cell
// the pass reads.
FS_HD inline bool collideInBinning(const TriangleCollider& c, const TriangleBinView& bins,
                                   bool bounded, const Vec3& before, Vec3& position,
                                   Vec3& velocity) {
    for (int pass = 0; pass < 3; ++pass) {
        const Vec3 cellPoint = position;
        // 1 % short of the reach, for the rounding of the binning's float bounds.
        const auto withinReach = [&] {
            return length(position - cellPoint) + length(position - before) + c.margin <
                   0.99f * bins.reach;
        };
        if (bounded && !withinReach()) return false;
        bool moved = false;
        std::uint32_t first = 0, last = 0;
        binnedRange(bins.grid, bins.cellStart, bins.slotCell, bins.slotMask, position, first, last);
        for (std::uint32_t k = first; k < last; ++k) {
            const ColliderTriangle& t = c.triangle[bins.cellTriangle[k]];
            const float start = dot(before - t.a, t.normal);  // m, in front > 0
            const float end = dot(position - t.a, t.normal);
            if (!(end < c.margin) || start < -c.margin) continue;
            // Through the plane: where it crossed. Ending within the margin, or having started
            // within it behind the plane: the nearest point of the plane.
            const Vec3 reached = end < 0.0f && start > 0.0f
                                     ? before + (position - before) * (start / (start - end))
                                     : position - t.normal * end;
            if (!inTriangle(t, reached)) continue;
            position += t.normal * (c.margin - end);
            const float into = dot(velocity, t.normal);
            if (into < 0.0f) velocity -= t.normal * (into * (1.0f + c.restitution));
            moved = true;
            if (bounded && !withinReach()) return false;
        }
        if (!moved) break;
    }
    return true;
}

// Stops a particle that moved from `before` to `position` at the obstacles' faces: for each face
// near it, the particle's distance to the face's plane, then whether it reached the plane inside
// the triangle. A particle that started in front of a face (or within its margin) and ends less
// than `margin` in front of it, behind it included, is put back `margin` in front, and its
// velocity into the face is removed (or reflected by the restitution); tangential velocity is
// kept, as at the box's walls. Where it went through the plane, the point tested is where it
// crossed, so a fast particle cannot slip past a face's edge. Up to three passes settle the
// particle in a concave corner, where the push out of one face can put it behind another. A
// particle that started behind a face (inside the solid) is left to the boundary particles'
// pressure, which push it out; one-sided faces of open meshes stop particles from the front only.
// The faces are read from the finest binning the move leaves room in; where the pushes outgrow it,
// the particle starts again from the coarsest, so the result is the coarsest binning's.
FS_HD inline void collideWithTriangles(const TriangleCollider& c, const Vec3& before,
                                       Vec3& position, Vec3& velocity) {
    if (c.triangle == nullptr) return;
    for (int axis = 0; axis < 3; ++axis) {
        if (!(position[axis] >= c.box.lo[axis] && position[axis] <= c.box.hi[axis])) return;
    }
    constexpr int coarsest = kColliderBinLevels - 1;
    const float roomNeeded = kColliderRoomFactor * (length(position - before) + c.margin);
    int level = 0;
    while (level < coarsest && !(roomNeeded < c.bins[level].reach)) ++level;
    if (level < coarsest) {
        const Vec3 startPosition = position, startVelocity = velocity;
        if (collideInBinning(c, c.bins[level], true, before, position, velocity)) return;
        position = startPosition;
        velocity = startVelocity;
    }
    collideInBinning(c, c.bins[coarsest], false, before, position, velocity);
}

// Throws the GridSetupError that TriangleColliderData(obstacles, cellSize, …, walls) would, from
// its coarsest binning, without building the finer ones.
void checkTriangleColliderGrid(const std::vector<ObstacleMesh>& obstacles, float cellSize,
                               const Aabb& walls);

// Host copies of a TriangleCollider's arrays, built once per run from the obstacles.
class TriangleColliderData {
  public:
    TriangleColliderData() = default;
    // cellSize (m): at least the farthest a particle moves in one step; the solvers pass h, as
    // their CFL limit keeps a step's motion well below it. Faces in `walls` (m, ±∞ on periodic
    // axes; liesInWalls) are left out: a particle resting on the floor lies a margin behind a
    // base face there, and rounding would let that face catch it and push it under the floor.
    // Throws GridSetupError where the coarsest binning would hold too many cells or entries;
    // finer ones that would are left out. The finer binnings are built on the pool's threads, one
    // level each; the result does not depend on the thread count.
    TriangleColliderData(const std::vector<ObstacleMesh>& obstacles, float cellSize, float margin,
                         float restitution, const Aabb& walls, ThreadPool& pool);

    bool empty() const { return m_triangles.empty(); }
    const std::vector<ColliderTriangle>& triangles() const { return m_triangles; }
    // TriangleCollider::bins' arrays; no cells where a level is left out.
    const TriangleBins& bins(int level) const { return m_bins[level]; }

    // The collider over these arrays, or over others of the same contents (device copies).
    struct BinArrays {
        const std::uint32_t* cellStart = nullptr;
        const std::uint32_t* cellTriangle = nullptr;
        const std::uint64_t* slotCell = nullptr;
    };
    TriangleCollider view() const;
    TriangleCollider view(const BinArrays (&bins)[kColliderBinLevels],
                          const ColliderTriangle* triangle) const;

  private:
    TriangleCollider m_shape;  // box, grids, reaches, margin and restitution; no arrays
    std::vector<ColliderTriangle> m_triangles;
    TriangleBins m_bins[kColliderBinLevels];
};

}  // namespace fluid
