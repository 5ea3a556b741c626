#include "sim/obstacles/thin_parts.h"

#include <algorithm>
#include <cmath>

#include "sim/obstacles/obstacle_solid.h"
#include "sim/sph/periodic_domain.h"

namespace fluid {

namespace {

bool insideBox(const Aabb& box, const Vec3& x) {
    for (int axis = 0; axis < 3; ++axis) {
        if (!(x[axis] > box.lo[axis] && x[axis] < box.hi[axis])) return false;
    }
    return true;
}

// Calls visit(p) for the points of triangle t on a square grid of `step` (m) laid in its plane
// along its first edge (cell centres), or for its centroid alone when none falls inside. Points
// within a thousandth of a step of an edge are left out: on a box's edge the path behind a point
// runs along the next face, where inside and outside cannot be told apart.
template <typename Visit>
void forEachFacePoint(const Triangle& t, float step, Visit&& visit) {
    const Vec3 e1 = t.b - t.a, e2 = t.c - t.a;
    const Vec3 w = cross(e1, e2);
    const float edge = length(e1), twiceArea = length(w);
    if (!(edge > 0.0f && twiceArea > 0.0f)) return;
    const Vec3 u = e1 * (1.0f / edge);
    const Vec3 v = cross(w * (1.0f / twiceArea), u);
    // The corners in (u, v): (0, 0), (edge, 0) and (cu, cv), cv > 0.
    const float cu = dot(e2, u), cv = dot(e2, v);
    const float uLo = std::min(0.0f, cu), uHi = std::max(edge, cu);
    const float margin = 1e-3f * step;
    bool any = false;
    for (int j = 0; (static_cast<float>(j) + 0.5f) * step < cv - margin; ++j) {
        const float y = (static_cast<float>(j) + 0.5f) * step;
        // The triangle at height y spans the edges from (0, 0) and from (edge, 0) to the third;
        // the margin is taken along u, which leaves out a point on an edge of any slope.
        const float left = cu * y / cv, right = edge + (cu - edge) * y / cv;
        for (auto i = static_cast<int>(std::floor(uLo / step)); static_cast<float>(i) * step < uHi;
             ++i) {
            const float x = (static_cast<float>(i) + 0.5f) * step;
            if (x < left + margin || x > right - margin) continue;
            visit(t.a + u * x + v * y);
            any = true;
        }
    }
    if (!any) visit((t.a + t.b + t.c) * (1.0f / 3.0f));
}

// Whether less than `depth` (m) of solid lies behind the surface point p, along −n: a point of
// eight steps down to `depth` lands outside every obstacle and inside the walls (a plinth on the
// floor has the floor behind it).
bool thinnerThan(const std::vector<ObstacleSolid>& solids, const Aabb& walls, const Vec3& p,
                 const Vec3& n, float depth) {
    constexpr int steps = 8;
    for (int k = 1; k <= steps; ++k) {
        const Vec3 x = p - n * (depth * static_cast<float>(k) / static_cast<float>(steps));
        if (insideBox(walls, x) && std::none_of(solids.begin(), solids.end(),
                                                [&](const auto& s) { return s.contains(x); }))
            return true;
    }
    return false;
}

}  // namespace

std::vector<ThinSurface> thinSurfaces(const std::vector<ObstacleMesh>& obstacles,
                                      const Aabb& domain, const std::array<bool, 3>& periodic,
                                      float spacing, float smoothingRadius) {
    const Aabb walls = wallBox(PeriodicDomain::make(domain, periodic));
    std::vector<ObstacleSolid> solids;
    solids.reserve(obstacles.size());
    for (const ObstacleMesh& mesh : obstacles) solids.emplace_back(mesh, smoothingRadius, walls);
    std::vector<ThinSurface> surfaces(obstacles.size());
    for (std::size_t s = 0; s < solids.size(); ++s) {
        ThinSurface& surface = surfaces[s];
        for (const Triangle& face : solids[s].surfaceFaces()) {
            const Vec3 w = cross(face.b - face.a, face.c - face.a);
            const Vec3 outward = w * (1.0f / length(w));
            forEachFacePoint(face, spacing, [&](const Vec3& p) {
                // A face covered by another obstacle (a plate's base on a block) meets no water.
                const Vec3 front = p + outward * (1e-3f * spacing);
                if (!insideBox(domain, p) ||
                    std::any_of(solids.begin(), solids.end(),
                                [&](const auto& solid) { return solid.contains(front); }))
                    return;
                ++surface.points;
                if (thinnerThan(solids, walls, p, outward, spacing)) ++surface.thin;
            });
        }
    }
    return surfaces;
}

}  // namespace fluid
