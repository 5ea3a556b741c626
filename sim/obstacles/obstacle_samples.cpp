#include "sim/obstacles/obstacle_samples.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "sim/core/stop_request.h"
#include "sim/obstacles/obstacle_solid.h"
#include "sim/obstacles/triangle_bins.h"
#include "sim/sph/periodic_domain.h"

namespace fluid {

namespace {

// Lattice indices along one axis whose points lie in [lo, hi] and inside the box (m).
struct IndexRange {
    int first = 0, last = -1;
};

IndexRange latticeRange(const WallLattice& lattice, int axis, float lo, float hi, const Aabb& box) {
    lo = std::max(lo, box.lo[axis]);
    hi = std::min(hi, box.hi[axis]);
    // Apart, nothing is inside; together they lie within the box, whose indices fit an int.
    if (!(lo <= hi)) return {};
    const float origin = lattice.origin[axis], step = lattice.step[axis];
    return {static_cast<int>(std::ceil((lo - origin) / step)),
            static_cast<int>(std::floor((hi - origin) / step))};
}

// The samples of one solid, `s` of `solids`: its lattice points that no earlier solid contains
// (those are that one's), as deep as the solid they lie deepest in.
std::vector<BoundarySample> sampleSolid(const std::vector<ObstacleSolid>& solids, std::size_t s,
                                        const WallLattice& lattice, const Aabb& domain,
                                        float reach, ThreadPool& pool) {
    const ObstacleSolid& solid = solids[s];
    if (isEmpty(solid.bounds())) return {};  // no triangles with area
    IndexRange range[3];
    for (int axis = 0; axis < 3; ++axis) {
        range[axis] =
            latticeRange(lattice, axis, solid.bounds().lo[axis], solid.bounds().hi[axis], domain);
        if (range[axis].last < range[axis].first) return {};
    }
    const auto slices = static_cast<std::size_t>(range[2].last - range[2].first + 1);
    std::vector<std::vector<BoundarySample>> perSlice(slices);
    const auto sampleAt = [&](const Vec3& x, std::vector<BoundarySample>& out) {
        if (!solid.contains(x)) return;
        float depth = 0.0f;
        SurfacePoint surface;
        for (std::size_t other = 0; other < solids.size(); ++other) {
            if (other != s && !solids[other].contains(x)) continue;
            if (other < s) return;  // sampled with that one
            const std::optional<SurfacePoint> near = solids[other].nearestWithin(x, reach);
            const float d = near ? near->distance : reach;
            if (d < depth) continue;
            depth = d;
            if (near) surface = *near;
        }
        if (!(depth < reach)) return;
        BoundarySample sample;
        sample.position = x;
        sample.depth = depth;
        sample.normal =
            depth > 0.0f ? (surface.position - x) * (1.0f / depth) : surface.faceNormal;
        out.push_back(sample);
    };
    pool.parallelFor(
        "obstacle samples", slices,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t slice = begin; slice < end; ++slice) {
                const int k = range[2].first + static_cast<int>(slice);
                for (int j = range[1].first; j <= range[1].last; ++j) {
                    throwIfStopRequestedWhile("sampling the obstacles with boundary particles");
                    for (int i = range[0].first; i <= range[0].last; ++i) {
                        sampleAt({lattice.origin.x + static_cast<float>(i) * lattice.step.x,
                                  lattice.origin.y + static_cast<float>(j) * lattice.step.y,
                                  lattice.origin.z + static_cast<float>(k) * lattice.step.z},
                                 perSlice[slice]);
                    }
                }
            }
        },
        LoopGrain::Batch);
    std::vector<BoundarySample> samples;
    for (const std::vector<BoundarySample>& slice : perSlice)
        samples.insert(samples.end(), slice.begin(), slice.end());
    return samples;
}

}  // namespace

InnerSolids sampleObstacles(const std::vector<ObstacleMesh>& obstacles, const Aabb& domain,
                            const std::array<bool, 3>& periodic, float spacing, float supportRadius,
                            ThreadPool& pool) {
    InnerSolids inner;
    if (obstacles.empty()) return inner;
    const Aabb walls = wallBox(PeriodicDomain::make(domain, periodic));
    auto solids = std::make_shared<std::vector<ObstacleSolid>>();
    for (const ObstacleMesh& mesh : obstacles) solids->emplace_back(mesh, supportRadius, walls);
    inner.contains = [solids](const Vec3& x) {
        return std::any_of(solids->begin(), solids->end(),
                           [&](const ObstacleSolid& s) { return s.contains(x); });
    };
    const WallLattice lattice = wallLattice(domain, spacing);
    const float reach = supportRadius + spacing;  // m, samples lie less deep than this
    for (std::size_t s = 0; s < solids->size(); ++s) {
        const std::vector<BoundarySample> samples =
            sampleSolid(*solids, s, lattice, domain, reach, pool);
        inner.samples.insert(inner.samples.end(), samples.begin(), samples.end());
    }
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
