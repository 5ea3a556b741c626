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
    g.origin = box.lo;
    double perAxis[3];
    for (int axis = 0; axis < 3; ++axis)
        perAxis[axis] = axisCells(box.hi[axis] - box.lo[axis], cellSize[axis]);
    const double total = perAxis[0] * perAxis[1] * perAxis[2];
    if (!(total <= static_cast<double>(maxEntries))) {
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
    const auto cells = static_cast<std::uint64_t>(total);
    g.nx = counts[0];
    g.ny = counts[1];
    g.nz = counts[2];
    // Two passes over the same cell ranges: count, then fill.
    std::vector<GridCoord> first(triangles.size()), last(triangles.size());
    bins.cellStart.assign(cells + 1, 0);
    std::uint64_t entries = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const Triangle& tri = triangles[t];
        const Vec3 lo = minVec(minVec(tri.a, tri.b), tri.c) - Vec3{grow, grow, grow} - g.origin;
        const Vec3 hi = maxVec(maxVec(tri.a, tri.b), tri.c) + Vec3{grow, grow, grow} - g.origin;
        if (isEmpty(intersection({lo, hi}, {Vec3{}, box.hi - g.origin}))) {
            first[t] = {0, 0, 0};
            last[t] = {-1, -1, -1};  // in no cell
            continue;
        }
        first[t] = {cellIndexOf(lo.x, g.inverseCellSize.x, g.nx),
                    cellIndexOf(lo.y, g.inverseCellSize.y, g.ny),
                    cellIndexOf(lo.z, g.inverseCellSize.z, g.nz)};
        last[t] = {cellIndexOf(hi.x, g.inverseCellSize.x, g.nx),
                   cellIndexOf(hi.y, g.inverseCellSize.y, g.ny),
                   cellIndexOf(hi.z, g.inverseCellSize.z, g.nz)};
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

}  // namespace fluid
