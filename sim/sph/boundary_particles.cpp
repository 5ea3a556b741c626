#include "sim/sph/boundary_particles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/neighbors/neighbor_query.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/dfsph_math.h"

namespace fluid {

namespace {

// Lattice coordinates of one axis: cells of the box's length split evenly at about `spacing`,
// their centres, continued by `layers` centres beyond each end.
struct AxisLattice {
    float origin = 0.0f;  // m, centre of cell 0
    float step = 0.0f;    // m
    int first = 0, last = 0;
};

AxisLattice axisLattice(float lo, float hi, float spacing, int layers) {
    const int cells = std::max(1, static_cast<int>(std::lround((hi - lo) / spacing)));
    AxisLattice a;
    a.step = (hi - lo) / static_cast<float>(cells);
    a.origin = lo + 0.5f * a.step;
    a.first = -layers;
    a.last = cells - 1 + layers;
    return a;
}

}  // namespace

BoundaryParticles makeBoundaryParticles(const std::vector<BoundarySample>& samples,
                                        float supportRadius, const SolidTest& isSolid,
                                        ThreadPool& pool) {
    BoundaryParticles boundary;
    if (samples.empty()) return boundary;
    const SphKernels k = SphKernels::make(supportRadius);
    Aabb bounds = boundsOf(samples);  // grown by h, so that a flat set still spans cells
    bounds.lo -= Vec3{supportRadius, supportRadius, supportRadius};
    bounds.hi += Vec3{supportRadius, supportRadius, supportRadius};
    UniformGrid grid(bounds, supportRadius);
    std::vector<Vec3> unsorted(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) unsorted[i] = samples[i].position;
    grid.build(unsorted, pool);
    const std::vector<std::uint32_t>& order = grid.order();
    boundary.position.resize(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) boundary.position[i] = unsorted[order[i]];
    boundary.volume.resize(samples.size());
    boundary.normal.resize(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) boundary.normal[i] = samples[order[i]].normal;
    const GridGeometry& geometry = grid.geometry();
    const std::uint32_t* cellStart = grid.cellStart().data();
    pool.parallelFor("boundary volumes", samples.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const BoundarySample& s = samples[order[i]];
            const Vec3 xb = s.position;
            const Vec3 surfacePoint = xb + s.normal * s.depth;
            float sum = 0.0f;  // 1/m³
            // |x_b − M(x_k)| = |M(x_b) − x_k| for the reflection M, so one lookup around M(x_b)
            // finds the images within h.
            const Vec3 mirroredB = xb + s.normal * (2.0f * s.depth);
            forEachNeighborCandidate(geometry, cellStart, xb, [&](std::uint32_t j) {
                const float r2 = lengthSquared(xb - boundary.position[j]);
                if (r2 < k.h2) sum += cubicSpline(k, std::sqrt(r2));
            });
            forEachNeighborCandidate(geometry, cellStart, mirroredB, [&](std::uint32_t j) {
                const Vec3 xk = boundary.position[j];
                const float r2 = lengthSquared(mirroredB - xk);
                if (r2 >= k.h2) return;
                const Vec3 image = xk + s.normal * (2.0f * dot(surfacePoint - xk, s.normal));
                if (!isSolid(image)) sum += cubicSpline(k, std::sqrt(r2));
            });
            boundary.volume[i] = 1.0f / sum;
        }
    });
    return boundary;
}

WallLattice wallLattice(const Aabb& box, float spacing) {
    WallLattice lattice;
    for (int axis = 0; axis < 3; ++axis) {
        const AxisLattice a = axisLattice(box.lo[axis], box.hi[axis], spacing, 0);
        lattice.origin[axis] = a.origin;
        lattice.step[axis] = a.step;
    }
    return lattice;
}

std::vector<BoundarySample> sampleBoxWalls(const Aabb& box, float spacing, float supportRadius) {
    // Layers whose centre, (n + ½)·spacing deep, a fluid particle at the wall can reach, and one
    // more behind them.
    int layers = 1;
    while ((static_cast<float>(layers) - 0.5f) * spacing < supportRadius) ++layers;
    AxisLattice axes[3];
    for (int axis = 0; axis < 3; ++axis) {
        axes[axis] = axisLattice(box.lo[axis], box.hi[axis], spacing, layers);
    }
    std::vector<BoundarySample> samples;
    for (int c = axes[2].first; c <= axes[2].last; ++c) {
        for (int b = axes[1].first; b <= axes[1].last; ++b) {
            for (int a = axes[0].first; a <= axes[0].last; ++a) {
                const int index[3] = {a, b, c};
                BoundarySample s;
                int deepestAxis = -1;
                for (int axis = 0; axis < 3; ++axis) {
                    const AxisLattice& l = axes[axis];
                    const float x = l.origin + static_cast<float>(index[axis]) * l.step;
                    s.position[axis] = x;
                    const float below = box.lo[axis] - x;
                    const float above = x - box.hi[axis];
                    const float depth = std::max(below, above);
                    if (depth > 0.0f && depth > s.depth) {
                        s.depth = depth;
                        deepestAxis = axis;
                        s.normal = {};
                        s.normal[axis] = below > 0.0f ? 1.0f : -1.0f;
                    }
                }
                if (deepestAxis >= 0) samples.push_back(s);
            }
        }
    }
    return samples;
}

SolidTest outsideBox(const Aabb& box) {
    return [box](const Vec3& x) {
        return x.x < box.lo.x || x.x > box.hi.x || x.y < box.lo.y || x.y > box.hi.y ||
               x.z < box.lo.z || x.z > box.hi.z;
    };
}

BoundaryParticles makeBoxWallParticles(const Aabb& box, const std::array<bool, 3>& periodic,
                                       float spacing, float supportRadius, ThreadPool& pool,
                                       bool sampleWalls, const InnerSolids& inner) {
    Aabb sampled = box;
    for (int axis = 0; axis < 3; ++axis) {
        if (!periodic[axis]) continue;
        const float length = box.hi[axis] - box.lo[axis];
        const float step = length / std::max(1.0f, std::round(length / spacing));
        const float grow = (std::ceil(supportRadius / step) + 1.0f) * step;
        sampled.lo[axis] -= grow;
        sampled.hi[axis] += grow;
    }
    const auto inWalls = [box, periodic](const Vec3& x) {
        for (int axis = 0; axis < 3; ++axis) {
            if (!periodic[axis] && (x[axis] < box.lo[axis] || x[axis] > box.hi[axis])) return true;
        }
        return false;
    };
    const SolidTest isSolid = [&](const Vec3& x) {
        return inWalls(x) || (inner.contains && inner.contains(x));
    };
    // Inner samples beside a wall need the wall's samples in their volume sums (a block on the
    // floor read 18 % too much volume at the floor without them), so the walls are sampled for
    // the volumes even where their particles are not kept.
    std::vector<BoundarySample> samples;
    if (sampleWalls || !inner.samples.empty()) {
        for (const BoundarySample& s : sampleBoxWalls(sampled, spacing, supportRadius)) {
            bool within = inWalls(s.position);
            for (int axis = 0; axis < 3; ++axis) {
                if (periodic[axis] &&
                    (s.position[axis] < sampled.lo[axis] || s.position[axis] > sampled.hi[axis]))
                    within = false;
            }
            if (within) samples.push_back(s);
        }
    }
    samples.insert(samples.end(), inner.samples.begin(), inner.samples.end());
    const BoundaryParticles all = makeBoundaryParticles(samples, supportRadius, isSolid, pool);
    BoundaryParticles kept;
    for (std::size_t b = 0; b < all.size(); ++b) {
        const Vec3 x = all.position[b];
        bool inside = true;
        for (int axis = 0; axis < 3; ++axis) {
            if (periodic[axis] && !(x[axis] >= box.lo[axis] && x[axis] < box.hi[axis]))
                inside = false;
        }
        if (!inside || (!sampleWalls && inWalls(x))) continue;
        kept.position.push_back(x);
        kept.volume.push_back(all.volume[b]);
        // A wall particle points at the nearest point of the box, an inner one keeps its sample's.
        const Vec3 towardsBox = minVec(maxVec(x, box.lo), box.hi) - x;
        const float distance = length(towardsBox);
        kept.normal.push_back(inWalls(x)
                                  ? (distance > 0.0f ? towardsBox * (1.0f / distance) : Vec3{})
                                  : all.normal[b]);
    }
    return kept;
}

Aabb boundaryGridBox(const Aabb& domain, const BoundaryParticles& boundary) {
    Aabb box = domain;
    for (const Vec3& x : boundary.position) {
        for (int axis = 0; axis < 3; ++axis) {
            box.lo[axis] = std::min(box.lo[axis], x[axis]);
            box.hi[axis] = std::max(box.hi[axis], x[axis]);
        }
    }
    return box;
}

Aabb boundsOf(const std::vector<BoundarySample>& samples) {
    Aabb bounds{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (const BoundarySample& s : samples) {
        for (int axis = 0; axis < 3; ++axis) {
            bounds.lo[axis] = std::min(bounds.lo[axis], s.position[axis]);
            bounds.hi[axis] = std::max(bounds.hi[axis], s.position[axis]);
        }
    }
    return bounds;
}

}  // namespace fluid
