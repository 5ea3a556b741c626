#include "sim/obstacles/triangle_bins.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/neighbors/uniform_grid.h"

namespace fluid {

namespace {

// Cells along one axis: whole cells of about `size` over the box's length, in double so that an
// absurd length is counted, not wrapped (non-finite reads as too many).
double axisCells(float length, float size) {
    if (!(size > 0.0f)) return 1.0;
    const double cells = std::ceil(static_cast<double>(length) / size);
    return std::isfinite(cells) ? std::max(1.0, cells) : INFINITY;
}

int cellIndexOf(float offset, float inverse, int count) {
    const float f = std::floor(offset * inverse);
    if (!(f >= 0.0f)) return 0;  // before the grid, or NaN
    return static_cast<int>(std::min(f, static_cast<float>(count - 1)));
}

// A grid of whole cells of about cellSize over the box, or GridSetupError("<what> of N cells is
// too large") past maxCells cells or past maxPerAxis cells on an axis.
GridGeometry gridOver(const Aabb& box, const Vec3& cellSize, double maxCells, double maxPerAxis) {
    GridGeometry g;
    g.origin = box.lo;
    double perAxis[3];
    for (int axis = 0; axis < 3; ++axis)
        perAxis[axis] = axisCells(box.hi[axis] - box.lo[axis], cellSize[axis]);
    const double total = perAxis[0] * perAxis[1] * perAxis[2];
    if (!(total <= maxCells) || !(std::max({perAxis[0], perAxis[1], perAxis[2]}) <= maxPerAxis)) {
        char count[32];  // %g: the count may exceed any integer
        std::snprintf(count, sizeof count, "%.4g", total);
        throw GridSetupError(std::string("obstacle triangle grid of ") + count +
                             " cells is too large");
    }
    int counts[3];
    for (int axis = 0; axis < 3; ++axis) {
        counts[axis] = static_cast<int>(perAxis[axis]);
        g.cellSize[axis] =
            std::max((box.hi[axis] - box.lo[axis]) / static_cast<float>(counts[axis]), 1e-6f);
        g.inverseCellSize[axis] = 1.0f / g.cellSize[axis];
    }
    g.nx = counts[0];
    g.ny = counts[1];
    g.nz = counts[2];
    return g;
}

// The cells of g that the triangle's box, grown by `grow`, overlaps: first..last per axis, or
// false where it misses the grid's box.
bool cellRangeOf(const Triangle& t, const GridGeometry& g, const Aabb& box, float grow,
                 GridCoord& first, GridCoord& last) {
    const Vec3 lo = minVec(minVec(t.a, t.b), t.c) - Vec3{grow, grow, grow} - g.origin;
    const Vec3 hi = maxVec(maxVec(t.a, t.b), t.c) + Vec3{grow, grow, grow} - g.origin;
    if (isEmpty(intersection({lo, hi}, {Vec3{}, box.hi - g.origin}))) return false;
    first = {cellIndexOf(lo.x, g.inverseCellSize.x, g.nx),
             cellIndexOf(lo.y, g.inverseCellSize.y, g.ny),
             cellIndexOf(lo.z, g.inverseCellSize.z, g.nz)};
    last = {cellIndexOf(hi.x, g.inverseCellSize.x, g.nx),
            cellIndexOf(hi.y, g.inverseCellSize.y, g.ny),
            cellIndexOf(hi.z, g.inverseCellSize.z, g.nz)};
    return true;
}

struct Vec3d {
    double x, y, z;
};
Vec3d operator-(const Vec3d& a, const Vec3d& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(const Vec3d& a, const Vec3d& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3d toDouble(const Vec3& v) {
    return {v.x, v.y, v.z};
}

// Tests boxes of one half-size against one triangle for overlap: no separating axis among the
// box's normals, the triangle's normal and the nine products of their edges (Akenine-Möller
// 2001). The axes, the triangle's extent along each and the box's radius along each depend on
// the triangle alone, so they are found once and a box costs a dot product per axis. In double;
// the caller grows the box a hair, so that rounding never separates what touches.
class TriangleBoxTest {
  public:
    TriangleBoxTest(const Triangle& t, const Vec3d& halfSize) {
        const Vec3d v[3] = {toDouble(t.a), toDouble(t.b), toDouble(t.c)};
        const Vec3d edges[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
        const Vec3d boxAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        // The normal first: near a face most boxes lie wholly on one side of its plane.
        m_axes[0] = cross(edges[0], edges[1]);
        int count = 1;
        for (const Vec3d& edge : edges)
            for (const Vec3d& axis : boxAxes) m_axes[count++] = cross(axis, edge);
        for (const Vec3d& axis : boxAxes) m_axes[count++] = axis;
        for (int k = 0; k < kAxes; ++k) {
            const Vec3d& axis = m_axes[k];
            const double p0 = dot(v[0], axis), p1 = dot(v[1], axis), p2 = dot(v[2], axis);
            const double radius = halfSize.x * std::fabs(axis.x) + halfSize.y * std::fabs(axis.y) +
                                  halfSize.z * std::fabs(axis.z);
            m_lo[k] = std::min({p0, p1, p2}) - radius;
            m_hi[k] = std::max({p0, p1, p2}) + radius;
        }
    }

    // Whether the box around `centre` meets the triangle.
    bool meets(const Vec3d& centre) const {
        for (int k = 0; k < kAxes; ++k) {
            const double c = dot(centre, m_axes[k]);
            if (c < m_lo[k] || c > m_hi[k]) return false;
        }
        return true;
    }

  private:
    static constexpr int kAxes = 13;
    Vec3d m_axes[kAxes];
    double m_lo[kAxes], m_hi[kAxes];  // where the box's centre may lie along each axis
};

}  // namespace

Aabb boundsOf(const std::vector<Triangle>& triangles) {
    Aabb box{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (const Triangle& t : triangles) {
        for (const Vec3& p : {t.a, t.b, t.c}) {
            box.lo = minVec(box.lo, p);
            box.hi = maxVec(box.hi, p);
        }
    }
    return box;
}

Aabb intersection(const Aabb& box, const Aabb& limit) {
    return {maxVec(box.lo, limit.lo), minVec(box.hi, limit.hi)};
}

bool isEmpty(const Aabb& box) {
    return !(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z);
}

TriangleBins binTriangles(const std::vector<Triangle>& triangles, const Aabb& box,
                          const Vec3& cellSize, float grow, std::uint64_t maxEntries) {
    TriangleBins bins;
    GridGeometry& g = bins.geometry;
    g = gridOver(box, cellSize, static_cast<double>(maxEntries), INFINITY);
    const auto cells = static_cast<std::uint64_t>(g.nx) * static_cast<std::uint64_t>(g.ny) *
                       static_cast<std::uint64_t>(g.nz);
    // Two passes over the same cell ranges: count, then fill.
    std::vector<GridCoord> first(triangles.size()), last(triangles.size());
    bins.cellStart.assign(cells + 1, 0);
    std::uint64_t entries = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        if (!cellRangeOf(triangles[t], g, box, grow, first[t], last[t])) {
            first[t] = {0, 0, 0};
            last[t] = {-1, -1, -1};  // in no cell
            continue;
        }
        entries += std::uint64_t(last[t].x - first[t].x + 1) *
                   std::uint64_t(last[t].y - first[t].y + 1) *
                   std::uint64_t(last[t].z - first[t].z + 1);
        if (entries > maxEntries)
            throw GridSetupError("obstacle triangle grid needs over " + std::to_string(maxEntries) +
                                 " entries");
        for (int z = first[t].z; z <= last[t].z; ++z)
            for (int y = first[t].y; y <= last[t].y; ++y)
                for (int x = first[t].x; x <= last[t].x; ++x)
                    ++bins.cellStart[g.cellIndex({x, y, z}) + 1];
    }
    for (std::uint64_t k = 0; k < cells; ++k) bins.cellStart[k + 1] += bins.cellStart[k];
    bins.triangle.resize(entries);
    std::vector<std::uint32_t> next(bins.cellStart.begin(), bins.cellStart.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        for (int z = first[t].z; z <= last[t].z; ++z)
            for (int y = first[t].y; y <= last[t].y; ++y)
                for (int x = first[t].x; x <= last[t].x; ++x)
                    bins.triangle[next[g.cellIndex({x, y, z})]++] = static_cast<std::uint32_t>(t);
    }
    return bins;
}

TriangleBins binTrianglesHashed(const std::vector<Triangle>& triangles, const Aabb& box,
                                float cellSize, float grow, std::uint64_t maxEntries) {
    TriangleBins bins;
    GridGeometry& g = bins.geometry;
    // Cells are counted in 64 bits and only the occupied ones stored, so the cell count is not
    // bounded; the cells per axis are. A particle's cell comes from GridGeometry::cellOf in float,
    // the overlap test below in double: at k cells from the origin they disagree by up to about
    // k·2⁻²³ of a cell, 0.008 at 2¹⁶, within the 0.1 % the test's box is grown by and the 1 % a
    // bounded pass keeps short of the reach.
    g = gridOver(box, {cellSize, cellSize, cellSize}, INFINITY, 1 << 16);
    const std::uint64_t maxTests = 16 * maxEntries;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs;  // (cellKey, triangle)
    std::uint64_t tests = 0;
    const Vec3d halfSize{0.5 * g.cellSize.x + grow * 1.001, 0.5 * g.cellSize.y + grow * 1.001,
                         0.5 * g.cellSize.z + grow * 1.001};
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        GridCoord first, last;
        if (!cellRangeOf(triangles[t], g, box, grow, first, last)) continue;
        tests += std::uint64_t(last.x - first.x + 1) * std::uint64_t(last.y - first.y + 1) *
                 std::uint64_t(last.z - first.z + 1);
        if (tests > maxTests)
            throw GridSetupError("obstacle triangle grid needs over " + std::to_string(maxTests) +
                                 " cell tests");
        const TriangleBoxTest overlap(triangles[t], halfSize);
        for (int z = first.z; z <= last.z; ++z)
            for (int y = first.y; y <= last.y; ++y)
                for (int x = first.x; x <= last.x; ++x) {
                    if (!overlap.meets({g.origin.x + (x + 0.5) * g.cellSize.x,
                                        g.origin.y + (y + 0.5) * g.cellSize.y,
                                        g.origin.z + (z + 0.5) * g.cellSize.z}))
                        continue;
                    if (pairs.size() == maxEntries)
                        throw GridSetupError("obstacle triangle grid needs over " +
                                             std::to_string(maxEntries) + " entries");
                    pairs.emplace_back(cellKey({x, y, z}, g), static_cast<std::uint32_t>(t));
                }
    }
    // By cell, each cell's triangles in index order.
    std::sort(pairs.begin(), pairs.end());
    std::uint64_t cells = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k)
        if (k == 0 || pairs[k].first != pairs[k - 1].first) ++cells;
    // A table at most half full, so that a search meets an empty slot within a few steps.
    std::uint64_t slots = 2;
    while (slots < 2 * cells) slots *= 2;
    if (slots > maxEntries)
        throw GridSetupError("obstacle triangle grid needs over " + std::to_string(maxEntries) +
                             " slots");
    bins.slotMask = static_cast<std::uint32_t>(slots - 1);
    bins.slotCell.assign(slots, kEmptySlot);
    bins.cellStart.assign(slots + 1, 0);
    std::vector<std::uint32_t> slotOfEntry(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::uint64_t key = pairs[k].first;
        if (k > 0 && key == pairs[k - 1].first) {
            slotOfEntry[k] = slotOfEntry[k - 1];
        } else {
            std::uint32_t slot = firstSlot(key, bins.slotMask);
            while (bins.slotCell[slot] != kEmptySlot) slot = (slot + 1) & bins.slotMask;
            bins.slotCell[slot] = key;
            slotOfEntry[k] = slot;
        }
        ++bins.cellStart[slotOfEntry[k] + 1];
    }
    for (std::uint64_t k = 0; k < slots; ++k) bins.cellStart[k + 1] += bins.cellStart[k];
    bins.triangle.resize(pairs.size());
    std::vector<std::uint32_t> next(bins.cellStart.begin(), bins.cellStart.end() - 1);
    for (std::size_t k = 0; k < pairs.size(); ++k)
        bins.triangle[next[slotOfEntry[k]]++] = pairs[k].second;
    return bins;
}

}  // namespace fluid
