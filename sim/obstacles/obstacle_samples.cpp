#include "sim/obstacles/obstacle_samples.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "sim/obstacles/obstacle_solid.h"

namespace fluid {

namespace {

// Lattice indices along one axis whose points lie in [lo, hi] and inside the box (m).
struct IndexRange {
    int first = 0, last = -1;
};

IndexRange latticeRange(const WallLattice& lattice, int axis, float lo, float hi, const Aabb& box) {
    lo = std::max(lo, box.lo[axis]);
    hi = std::min(hi, box.hi[axis]);
    const float origin = lattice.origin[axis], step = lattice.step[axis];
    return {static_cast<int>(std::ceil((lo - origin) / step)),
            static_cast<int>(std::floor((hi - origin) / step))};
}

}  // namespace

InnerSolids sampleObstacles(const std::vector<ObstacleMesh>& obstacles, const Aabb& domain,
                            const std::array<bool, 3>& periodic, float spacing, float supportRadius,
                            ThreadPool& pool) {
    InnerSolids inner;
    if (obstacles.empty()) return inner;
    Aabb walls = domain;  // m, open on the periodic axes
    for (int axis = 0; axis < 3; ++axis) {
        if (!periodic[axis]) continue;
        walls.lo[axis] = -INFINITY;
        walls.hi[axis] = INFINITY;
    }
    auto solids = std::make_shared<std::vector<ObstacleSolid>>();
    Aabb bounds{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (const ObstacleMesh& mesh : obstacles) {
        solids->emplace_back(mesh, supportRadius, walls);
        if (!(solids->back().bounds().lo.x <= solids->back().bounds().hi.x)) continue;  // empty
        bounds.lo = minVec(bounds.lo, solids->back().bounds().lo);
        bounds.hi = maxVec(bounds.hi, solids->back().bounds().hi);
    }
    inner.contains = [solids](const Vec3& x) {
        return std::any_of(solids->begin(), solids->end(),
                           [&](const ObstacleSolid& s) { return s.contains(x); });
    };
    if (!(bounds.lo.x <= bounds.hi.x)) return inner;
    const WallLattice lattice = wallLattice(domain, spacing);
    IndexRange range[3];
    for (int axis = 0; axis < 3; ++axis) {
        range[axis] = latticeRange(lattice, axis, bounds.lo[axis], bounds.hi[axis], domain);
        if (range[axis].last < range[axis].first) return inner;
    }
    const float reach = supportRadius + spacing;  // m, samples lie less deep than this
    const auto slices = static_cast<std::size_t>(range[2].last - range[2].first + 1);
    std::vector<std::vector<BoundarySample>> perSlice(slices);
    pool.parallelFor(
        "obstacle samples", slices,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t slice = begin; slice < end; ++slice) {
                const int k = range[2].first + static_cast<int>(slice);
                for (int j = range[1].first; j <= range[1].last; ++j) {
                    for (int i = range[0].first; i <= range[0].last; ++i) {
                        const Vec3 x{lattice.origin.x + static_cast<float>(i) * lattice.step.x,
                                     lattice.origin.y + static_cast<float>(j) * lattice.step.y,
                                     lattice.origin.z + static_cast<float>(k) * lattice.step.z};
                        bool inside = false;
                        float depth = 0.0f;
                        SurfacePoint surface;
                        for (const ObstacleSolid& solid : *solids) {
                            if (!solid.contains(x)) continue;
                            inside = true;
                            const std::optional<SurfacePoint> near = solid.nearestWithin(x, reach);
                            const float d = near ? near->distance : reach;
                            if (d < depth) continue;
                            depth = d;
                            if (near) surface = *near;
                        }
                        if (!inside || !(depth < reach)) continue;
                        BoundarySample s;
                        s.position = x;
                        s.depth = depth;
                        s.normal = depth > 0.0f ? (surface.position - x) * (1.0f / depth)
                                                : surface.faceNormal;
                        perSlice[slice].push_back(s);
                    }
                }
            }
        },
        LoopGrain::Batch);
    for (const std::vector<BoundarySample>& slice : perSlice)
        inner.samples.insert(inner.samples.end(), slice.begin(), slice.end());
    return inner;
}

BoundaryParticles sceneBoundaryParticles(const SphParams& params, bool sampleWalls,
                                         float supportRadius, ThreadPool& pool) {
    const InnerSolids obstacles = sampleObstacles(params.obstacles, params.domain, params.periodic,
                                                  params.particleSpacing, supportRadius, pool);
    return makeBoxWallParticles(params.domain, params.periodic, params.particleSpacing,
                                supportRadius, pool, sampleWalls, obstacles);
}

}  // namespace fluid
