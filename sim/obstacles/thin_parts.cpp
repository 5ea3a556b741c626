#include "sim/obstacles/thin_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "sim/core/stop_request.h"
#include "sim/obstacles/obstacle_solid.h"
#include "sim/obstacles/triangle_bins.h"
#include "sim/sph/periodic_domain.h"

namespace fluid {

namespace {

// Offsets as shares of the grid step: what keeps grid points off a face's edges, and how far in
// front of a face the point lies that asks whether another obstacle covers it.
constexpr float kEdgeMargin = 1e-3f;
constexpr float kFrontOffset = 1e-3f;
// Points per obstacle at most: the share is compared with a 1 % threshold, which 10⁵ points
// measure to well under 0.1 %.
constexpr double kMaxPoints = 1e5;
// Where a path behind a face point leaves the solid, a nearest face turned within about 45° of
// the reverse of the point's own is the far side of a thin part, and one within 45° of its own is
// an open sheet's (no far side at all); between them it is the side face of a wedge's edge.
constexpr float kFarSideCosine = 0.7f;

bool insideBox(const Aabb& box, const Vec3& x) {
    for (int axis = 0; axis < 3; ++axis) {
        if (!(x[axis] > box.lo[axis] && x[axis] < box.hi[axis])) return false;
    }
    return true;
}

Aabb grown(Aabb box, float by) {
    box.lo -= Vec3{by, by, by};
    box.hi += Vec3{by, by, by};
    return box;
}

float triangleArea(const Triangle& t) {
    return 0.5f * length(cross(t.b - t.a, t.c - t.a));
}

Aabb triangleBounds(const Triangle& t) {
    return {minVec(t.a, minVec(t.b, t.c)), maxVec(t.a, maxVec(t.b, t.c))};
}

Vec3 unitNormal(const Triangle& t) {
    const Vec3 w = cross(t.b - t.a, t.c - t.a);
    return w * (1.0f / length(w));
}

// Calls visit(p, area) for the points of triangle t (unit normal n) on a square grid of `step`
// (m) laid in its plane along its first edge (cell centres) that `clip` can hold, each standing
// for step² of the face; false when none falls inside. Points within kEdgeMargin of a step of an
// edge are left out: on a box's edge the path behind a point runs along the next face, where
// inside and outside cannot be told apart.
template <typename Visit>
bool forEachGridPoint(const Triangle& t, const Vec3& n, float step, const Aabb& clip,
                      Visit&& visit) {
    const Vec3 e1 = t.b - t.a, e2 = t.c - t.a;
    const float edge = length(e1);
    const Vec3 u = e1 * (1.0f / edge);
    const Vec3 v = cross(n, u);
    // The corners in (u, v): (0, 0), (edge, 0) and (cu, cv), cv > 0; and the clip box's extent.
    const float cu = dot(e2, u), cv = dot(e2, v);
    float uLo = INFINITY, uHi = -INFINITY, vLo = INFINITY, vHi = -INFINITY;
    for (int c = 0; c < 8; ++c) {
        const Vec3 corner{(c & 1) ? clip.hi.x : clip.lo.x, (c & 2) ? clip.hi.y : clip.lo.y,
                          (c & 4) ? clip.hi.z : clip.lo.z};
        const Vec3 d = corner - t.a;
        uLo = std::min(uLo, dot(d, u));
        uHi = std::max(uHi, dot(d, u));
        vLo = std::min(vLo, dot(d, v));
        vHi = std::max(vHi, dot(d, v));
    }
    const float margin = kEdgeMargin * step;
    // Grid index of the first cell centre at or above lo, and of the last at or below hi.
    const auto first = [step](float lo) { return static_cast<int>(std::ceil(lo / step - 0.5f)); };
    const auto last = [step](float hi) { return static_cast<int>(std::floor(hi / step - 0.5f)); };
    bool any = false;
    for (int j = first(std::max(vLo, margin)), jEnd = last(std::min(vHi, cv - margin)); j <= jEnd;
         ++j) {
        const float y = (static_cast<float>(j) + 0.5f) * step;
        // The triangle at height y spans the edges from (0, 0) and from (edge, 0) to the third;
        // the margin is taken along u, which leaves out a point on an edge of any slope.
        const float left = cu * y / cv + margin, right = edge + (cu - edge) * y / cv - margin;
        for (int i = first(std::max(left, uLo)), iEnd = last(std::min(right, uHi)); i <= iEnd;
             ++i) {
            visit(t.a + u * ((static_cast<float>(i) + 0.5f) * step) + v * y, step * step);
            any = true;
        }
    }
    return any;
}

// Whether less than `depth` (m) of solid lies behind the face point p (unit normal n): one of
// eight points evenly spaced down to `depth` (at the middles of the eighths, so that none lands
// on the far face of a part exactly `depth` thick) lies outside every obstacle and inside the
// walls, where the nearest face is turned away from p's (the far side) or along it (an open
// sheet, which has no far side).
bool thinBehind(const std::vector<const ObstacleSolid*>& solids, const Aabb& walls, const Vec3& p,
                const Vec3& n, float depth) {
    constexpr int steps = 8;
    for (int k = 0; k < steps; ++k) {
        const Vec3 x = p - n * (depth * (static_cast<float>(k) + 0.5f) / steps);
        if (!insideBox(walls, x) ||
            std::any_of(solids.begin(), solids.end(),
                        [&](const ObstacleSolid* s) { return s->contains(x); }))
            continue;
        std::optional<SurfacePoint> nearest;
        for (const ObstacleSolid* s : solids) {
            const std::optional<SurfacePoint> q = s->nearestWithin(x, depth);
            if (q && (!nearest || q->distance < nearest->distance)) nearest = q;
        }
        if (!nearest) return true;
        return std::fabs(dot(nearest->faceNormal, n)) > kFarSideCosine;
    }
    return false;
}

}  // namespace

std::vector<ThinSurface> thinSurfaces(const std::vector<ObstacleMesh>& obstacles,
                                      const Aabb& domain, const std::array<bool, 3>& periodic,
                                      float spacing, float smoothingRadius, ThreadPool& pool) {
    const Aabb walls = wallBox(PeriodicDomain::make(domain, periodic));
    std::vector<ObstacleSolid> solids;
    solids.reserve(obstacles.size());
    for (const ObstacleMesh& mesh : obstacles) solids.emplace_back(mesh, smoothingRadius, walls);
    std::vector<ThinSurface> surfaces(obstacles.size());
    // A point of a face that is measured, and the area it stands for.
    struct MeasurePoint {
        Vec3 position;
        double area;
        std::uint32_t face;
    };
    std::vector<MeasurePoint> points;
    for (std::size_t s = 0; s < solids.size(); ++s) {
        const std::vector<Triangle>& faces = solids[s].surfaceFaces();
        const auto reachesDomain = [&](const Triangle& face) {
            return !isEmpty(intersection(triangleBounds(face), domain));
        };
        double faceArea = 0.0;  // m², of the faces that reach into the domain
        for (const Triangle& face : faces) {
            if (reachesDomain(face)) faceArea += triangleArea(face);
        }
        const auto step = std::max(spacing, static_cast<float>(std::sqrt(faceArea / kMaxPoints)));
        // A face that holds no grid point is measured at its centroid, for its own area and that
        // of the ones skipped since: every stride-th such face, where more than kMaxPoints faces
        // are under step².
        std::size_t smallFaces = 0;
        for (const Triangle& face : faces) {
            if (reachesDomain(face) && triangleArea(face) < step * step) ++smallFaces;
        }
        const auto stride = static_cast<std::size_t>(
            std::ceil(std::max(1.0, static_cast<double>(smallFaces) / kMaxPoints)));
        std::size_t pointless = 0;  // faces without a grid point so far
        double skippedArea = 0.0;   // m², of those not measured yet
        points.clear();
        for (std::size_t f = 0; f < faces.size(); ++f) {
            const Triangle& face = faces[f];
            const Aabb clip = intersection(triangleBounds(face), domain);
            if (isEmpty(clip)) continue;
            const auto index = static_cast<std::uint32_t>(f);
            const auto add = [&](const Vec3& p, double area) {
                points.push_back({p, area, index});
            };
            if (forEachGridPoint(face, unitNormal(face), step, clip, add)) continue;
            skippedArea += triangleArea(face);
            if (++pointless % stride != 0) continue;
            add((face.a + face.b + face.c) * (1.0f / 3.0f), skippedArea);
            skippedArea = 0.0;
        }
        // Each point on its own, in parallel; the sums below run in point order, so the shares
        // do not depend on the thread count.
        enum : std::uint8_t { kUnmet = 0, kMet = 1, kMetAndThin = 2 };
        std::vector<std::uint8_t> verdict(points.size());
        pool.parallelFor(
            "thin obstacle parts", points.size(), [&](std::size_t begin, std::size_t end) {
                std::vector<const ObstacleSolid*> nearFace;
                for (std::size_t k = begin; k < end; ++k) {
                    throwIfStopRequestedWhile("looking for thin parts of the obstacles");
                    const Triangle& face = faces[points[k].face];
                    const Vec3& p = points[k].position;
                    // The obstacles a path behind this face or a point in front of it can meet.
                    const Aabb reach = grown(triangleBounds(face), 2.0f * spacing);
                    nearFace.clear();
                    for (const ObstacleSolid& other : solids) {
                        if (!isEmpty(intersection(other.bounds(), reach)))
                            nearFace.push_back(&other);
                    }
                    const Vec3 outward = unitNormal(face);
                    // A face covered by another obstacle (a plate's base on a block) meets no
                    // water.
                    const Vec3 front = p + outward * (kFrontOffset * step);
                    if (!insideBox(domain, p) ||
                        std::any_of(nearFace.begin(), nearFace.end(),
                                    [&](const ObstacleSolid* o) { return o->contains(front); }))
                        verdict[k] = kUnmet;
                    else
                        verdict[k] =
                            thinBehind(nearFace, walls, p, outward, spacing) ? kMetAndThin : kMet;
                }
            });
        for (std::size_t k = 0; k < points.size(); ++k) {
            if (verdict[k] == kUnmet) continue;
            surfaces[s].area += points[k].area;
            if (verdict[k] == kMetAndThin) surfaces[s].thinArea += points[k].area;
        }
    }
    return surfaces;
}

}  // namespace fluid
