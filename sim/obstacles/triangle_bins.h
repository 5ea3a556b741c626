#pragma once

#include <cstdint>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/neighbors/grid_geometry.h"
#include "sim/obstacles/obstacle_mesh.h"

namespace fluid {

// Triangles sorted into the cells of a dense grid: each triangle is listed in every cell that its
// bounding box, grown by `grow` (m), overlaps; one whose grown box misses the grid's is left out.
// Cell k owns the entries from cellStart[k] up to, not including, cellStart[k + 1].
struct TriangleBins {
    GridGeometry geometry;
    std::vector<std::uint32_t> cellStart;  // geometry.cellCount() + 1 offsets
    std::vector<std::uint32_t> triangle;   // indices into the binned triangle list
};

// As UniformGrid::maxCellCount: 256 MiB of offsets or entries.
inline constexpr std::uint64_t maxTriangleBinEntries = std::uint64_t{1} << 26;

// Bins `triangles` over `box` (m) in cells of about `cellSize` per axis (m; an axis whose
// cellSize is not positive gets one cell). Throws GridSetupError when the grid would hold more
// than maxEntries entries or cells (a box of non-finite size counts as too many).
TriangleBins binTriangles(const std::vector<Triangle>& triangles, const Aabb& box,
                          const Vec3& cellSize, float grow,
                          std::uint64_t maxEntries = maxTriangleBinEntries);

// Smallest box holding every corner of `triangles` (m); empty input gives an inverted box.
Aabb boundsOf(const std::vector<Triangle>& triangles);

// The part of `box` within `limit` (m); inverted (lo > hi on some axis) where they do not meet.
Aabb intersection(const Aabb& box, const Aabb& limit);

// Whether the box is inverted on some axis (no point lies in it).
bool isEmpty(const Aabb& box);

}  // namespace fluid
