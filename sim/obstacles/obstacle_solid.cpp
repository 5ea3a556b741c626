#include "sim/obstacles/obstacle_solid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/core/stop_request.h"
#include "sim/neighbors/uniform_grid.h"

namespace fluid {

namespace {

// Twice the signed area of the triangle (origin, p, q) in the plane: p × q.
double cross2(double px, double py, double qx, double qy) {
    return px * qy - py * qx;
}

// An edge p → q of a counter-clockwise triangle owns the points on it when it is a left edge
// (going down) or a top edge (horizontal, going left), as rasterisers decide pixel centres.
bool ownsPointsOnEdge(double px, double py, double qx, double qy) {
    const double dx = qx - px, dy = qy - py;
    return dy < 0.0 || (dy == 0.0 && dx < 0.0);
}

bool hasArea(const Triangle& t) {
    return lengthSquared(cross(t.b - t.a, t.c - t.a)) > 0.0f;
}

}  // namespace

Vec3 nearestPointOnTriangle(const Triangle& t, const Vec3& p) {
    const Vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
    const float d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return t.a;
    const Vec3 bp = p - t.b;
    const float d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return t.b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return t.a + ab * (d1 / (d1 - d3));
    const Vec3 cp = p - t.c;
    const float d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return t.c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return t.a + ac * (d2 / (d2 - d6));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f)
        return t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const float denominator = 1.0f / (va + vb + vc);
    return t.a + ab * (vb * denominator) + ac * (vc * denominator);
}

ObstacleSolid::ObstacleSolid(const ObstacleMesh& mesh, float cellSize, const Aabb& walls) {
    for (const Triangle& t : mesh.triangles) {
        if (!hasArea(t)) continue;
        m_triangles.push_back(t);
        if (!liesInWalls(t, walls)) m_fluidFaces.push_back(t);
    }
    m_bounds = boundsOf(m_triangles);
    if (m_triangles.empty()) return;
    const Vec3 reach{2.0f * cellSize, 2.0f * cellSize, 2.0f * cellSize};
    const Aabb& queried = m_queried = {walls.lo - reach, walls.hi + reach};
    double area = 0.0;  // m²
    for (const Triangle& t : m_triangles) area += 0.5 * length(cross(t.b - t.a, t.c - t.a));
    // Line cells about two triangles wide, so that a line meets a few dozen triangles however
    // fine the mesh: in cells of h a line through a sphere of 10⁵ triangles met thousands, and
    // loading it took 108 s (facingOutward asks twice per face). At most kMaxLineCells cells;
    // where the finer grid would need too many entries, cells of h.
    constexpr double kMaxLineCells = double(std::uint64_t{1} << 22);
    const auto triangleSize =
        static_cast<float>(std::sqrt(2.0 * area / static_cast<double>(m_triangles.size())));
    for (int axis = 0; axis < 3; ++axis) {
        Aabb across = intersection(m_bounds, queried);
        across.lo[axis] = m_bounds.lo[axis];
        across.hi[axis] = m_bounds.hi[axis];
        if (isEmpty(across)) continue;
        const Vec3 extent = across.size();
        const double crossSection = double(extent[(axis + 1) % 3]) * double(extent[(axis + 2) % 3]);
        const float fine = std::min(
            cellSize, std::max(2.0f * triangleSize,
                               static_cast<float>(std::sqrt(crossSection / kMaxLineCells))));
        const auto cellsOf = [axis](float size) {
            Vec3 cells{size, size, size};
            cells[axis] = 0.0f;  // one cell along the line: crossings beyond the walls count too
            return cells;
        };
        try {
            m_lineBins[axis] = binTriangles(m_triangles, across, cellsOf(fine), 0.0f);
        } catch (const GridSetupError&) {
            m_lineBins[axis] = binTriangles(m_triangles, across, cellsOf(cellSize), 0.0f);
        }
    }
    const Aabb near = intersection(m_bounds, queried);
    if (!isEmpty(near))
        m_nearBins = binTriangles(m_fluidFaces, near, {cellSize, cellSize, cellSize}, 0.0f);
}

bool ObstacleSolid::contains(const Vec3& point) const {
    if (m_triangles.empty()) return false;
    // Beyond the queried region the line grids have no cells for the point (none at all for a
    // mesh wholly outside it, which facingOutward still asks about).
    for (int axis = 0; axis < 3; ++axis) {
        if (!(point[axis] >= m_bounds.lo[axis] && point[axis] <= m_bounds.hi[axis])) return false;
        if (!(point[axis] >= m_queried.lo[axis] && point[axis] <= m_queried.hi[axis])) return false;
    }
    // Inside on two of the three axes: the third decides only where the first two disagree.
    const bool alongX = oddCrossingsBeyond(point, 0);
    if (oddCrossingsBeyond(point, 1) == alongX) return alongX;
    return oddCrossingsBeyond(point, 2);
}

bool ObstacleSolid::oddCrossingsBeyond(const Vec3& point, int axis) const {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const TriangleBins& bins = m_lineBins[axis];
    const std::uint32_t cell = bins.geometry.cellIndex(bins.geometry.cellOf(point));
    bool odd = false;
    for (std::uint32_t k = bins.cellStart[cell]; k < bins.cellStart[cell + 1]; ++k) {
        const Triangle& t = m_triangles[bins.triangle[k]];
        // Corners relative to the line, in the plane across it; doubles keep the differences of
        // floats exact, so the edge tests of two triangles sharing an edge agree.
        double ax = double(t.a[u]) - point[u], ay = double(t.a[w]) - point[w];
        double bx = double(t.b[u]) - point[u], by = double(t.b[w]) - point[w];
        double cx = double(t.c[u]) - point[u], cy = double(t.c[w]) - point[w];
        float aAlong = t.a[axis], bAlong = t.b[axis], cAlong = t.c[axis];
        double area = cross2(ax, ay, bx, by) + cross2(bx, by, cx, cy) + cross2(cx, cy, ax, ay);
        if (area == 0.0) continue;  // parallel to the line
        if (area < 0.0) {           // seen from the back: make it counter-clockwise
            std::swap(bx, cx);
            std::swap(by, cy);
            std::swap(bAlong, cAlong);
            area = -area;
        }
        // Edge functions at the line: positive inside, each the weight of the opposite corner.
        const double eAB = cross2(ax, ay, bx, by);
        const double eBC = cross2(bx, by, cx, cy);
        const double eCA = cross2(cx, cy, ax, ay);
        const auto covers = [](double e, bool owns) { return e > 0.0 || (e == 0.0 && owns); };
        if (!covers(eAB, ownsPointsOnEdge(ax, ay, bx, by)) ||
            !covers(eBC, ownsPointsOnEdge(bx, by, cx, cy)) ||
            !covers(eCA, ownsPointsOnEdge(cx, cy, ax, ay)))
            continue;
        const double along = (eBC * aAlong + eCA * bAlong + eAB * cAlong) / area;
        if (along > point[axis]) odd = !odd;
    }
    return odd;
}

ObstacleMesh facingOutward(const ObstacleMesh& mesh, float cellSize, const Aabb& walls) {
    const ObstacleSolid solid(mesh, cellSize, walls);
    if (isEmpty(solid.bounds())) return mesh;
    const float offset = 1e-4f * length(solid.bounds().size());  // m
    ObstacleMesh turned = mesh;
    for (Triangle& t : turned.triangles) {
        throwIfStopRequestedWhile("turning the obstacle meshes' faces outward");
        const Vec3 n = cross(t.b - t.a, t.c - t.a);
        const float area = length(n);
        if (!(area > 0.0f)) continue;
        const Vec3 centre = (t.a + t.b + t.c) * (1.0f / 3.0f);
        const Vec3 step = n * (offset / area);
        if (solid.contains(centre + step) && !solid.contains(centre - step)) std::swap(t.b, t.c);
    }
    return turned;
}

std::optional<SurfacePoint> ObstacleSolid::nearestWithin(const Vec3& point,
                                                         float maxDistance) const {
    if (m_nearBins.cellStart.empty()) return std::nullopt;  // no faces within the queried region
    const GridGeometry& g = m_nearBins.geometry;
    const Vec3 reach{maxDistance, maxDistance, maxDistance};
    for (int axis = 0; axis < 3; ++axis) {
        if (point[axis] + maxDistance < m_bounds.lo[axis] ||
            point[axis] - maxDistance > m_bounds.hi[axis])
            return std::nullopt;
    }
    const GridCoord first = g.cellOf(point - reach);
    const GridCoord last = g.cellOf(point + reach);
    std::optional<SurfacePoint> best;
    float bestSquared = maxDistance * maxDistance;
    for (int z = first.z; z <= last.z; ++z) {
        for (int y = first.y; y <= last.y; ++y) {
            for (int x = first.x; x <= last.x; ++x) {
                const std::uint32_t cell = g.cellIndex({x, y, z});
                for (std::uint32_t k = m_nearBins.cellStart[cell];
                     k < m_nearBins.cellStart[cell + 1]; ++k) {
                    const Triangle& t = m_fluidFaces[m_nearBins.triangle[k]];
                    const Vec3 q = nearestPointOnTriangle(t, point);
                    const float squared = lengthSquared(q - point);
                    if (squared > bestSquared) continue;
                    bestSquared = squared;
                    const Vec3 n = cross(t.b - t.a, t.c - t.a);
                    best = SurfacePoint{q, std::sqrt(squared), n / length(n)};
                }
            }
        }
    }
    return best;
}

}  // namespace fluid
