#pragma once

#include <cstdint>
#include <vector>

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"
#include "sim/neighbors/grid_geometry.h"
#include "sim/obstacles/obstacle_mesh.h"

namespace fluid {

// Triangles sorted into the cells of a uniform grid. Dense (binTriangles): each triangle is
// listed in every cell that its bounding box, grown by `grow` (m), overlaps, and cell k owns the
// entries from cellStart[k] up to, not including, cellStart[k + 1]. Hashed
// (binTrianglesHashed): only the cells the triangle itself comes within `grow` of hold it, and
// only cells that hold a triangle are stored, each in a slot of an open-addressing table
// (slotCell, slotMask + 1 slots) that owns the entries from cellStart[slot] to
// cellStart[slot + 1]. Either way a cell lists its triangles once each, in index order. A
// triangle whose grown box misses the grid's is left out.
struct TriangleBins {
    GridGeometry geometry;
    std::vector<std::uint32_t> cellStart;  // one more offset than cells (dense) or slots
    std::vector<std::uint32_t> triangle;   // indices into the binned triangle list
    std::vector<std::uint64_t> slotCell;   // hashed: each slot's cell (cellKey) or kEmptySlot
    std::uint32_t slotMask = 0;            // 0: dense
};

inline constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};

// A cell's number in 64 bits, x fastest, as GridGeometry::cellIndex numbers fewer cells.
FS_HD inline std::uint64_t cellKey(const GridCoord& c, const GridGeometry& g) {
    return static_cast<std::uint64_t>(c.x) +
           static_cast<std::uint64_t>(g.nx) *
               (static_cast<std::uint64_t>(c.y) +
                static_cast<std::uint64_t>(g.ny) * static_cast<std::uint64_t>(c.z));
}

// Where a hashed binning's search for a cell starts: Fibonacci hashing of its key.
FS_HD inline std::uint32_t firstSlot(std::uint64_t key, std::uint32_t slotMask) {
    return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & slotMask;
}

// The triangles a binning lists for the cell holding `point` (clamped into the grid):
// [begin, end) into its triangle indices; none for a hashed binning's empty cell.
FS_HD inline void binnedRange(const GridGeometry& g, const std::uint32_t* cellStart,
                              const std::uint64_t* slotCell, std::uint32_t slotMask,
                              const Vec3& point, std::uint32_t& begin, std::uint32_t& end) {
    const GridCoord cell = g.cellOf(point);
    std::uint32_t slot = 0;
    if (slotMask == 0) {
        slot = g.cellIndex(cell);
    } else {
        const std::uint64_t key = cellKey(cell, g);
        for (slot = firstSlot(key, slotMask); slotCell[slot] != key; slot = (slot + 1) & slotMask) {
            if (slotCell[slot] == kEmptySlot) {
                begin = end = 0;
                return;
            }
        }
    }
    begin = cellStart[slot];
    end = cellStart[slot + 1];
}

// As UniformGrid::maxCellCount: 256 MiB of offsets or entries.
inline constexpr std::uint64_t maxTriangleBinEntries = std::uint64_t{1} << 26;

// Bins `triangles` over `box` (m) in cells of about `cellSize` per axis (m; an axis whose
// cellSize is not positive gets one cell). Throws GridSetupError when the grid would hold more
// than maxEntries entries or cells (a box of non-finite size counts as too many).
TriangleBins binTriangles(const std::vector<Triangle>& triangles, const Aabb& box,
                          const Vec3& cellSize, float grow,
                          std::uint64_t maxEntries = maxTriangleBinEntries);

// Bins `triangles` over `box` (m) in hashed cells of about `cellSize` (m): the cells hold only
// the triangles within `grow` of them along every axis, so a flat or tilted face lies in a slab
// of cells instead of its whole box, and only those cells are stored, so fine cells over a large
// box cost what the surface needs. Throws GridSetupError past maxEntries entries or slots, or
// where finding them would test more than 16 times as many cells.
TriangleBins binTrianglesHashed(const std::vector<Triangle>& triangles, const Aabb& box,
                                float cellSize, float grow, std::uint64_t maxEntries);

// Smallest box holding every corner of `triangles` (m); empty input gives an inverted box.
Aabb boundsOf(const std::vector<Triangle>& triangles);

// The part of `box` within `limit` (m); inverted (lo > hi on some axis) where they do not meet.
Aabb intersection(const Aabb& box, const Aabb& limit);

// Whether the box is inverted on some axis (no point lies in it).
bool isEmpty(const Aabb& box);

}  // namespace fluid
