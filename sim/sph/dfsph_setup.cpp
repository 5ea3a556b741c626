#include "sim/sph/dfsph_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "sim/neighbors/neighbor_query.h"

namespace fluid {

namespace {

// Share of the lattice's neighbour count a particle needs to join the divergence solve
// (SPlisHSPlasH: 20 of about 30).
constexpr float divergenceNeighbourShare = 0.7f;

// Over the cubic lattice of spacing Δx around one of its points: the neighbours within h (26 at
// h = 2Δx) and Σ W (cubic spline) in 1/m³, the point itself included.
struct LatticeSums {
    float neighbours = 0.0f;
    double kernelSum = 0.0;  // 1/m³
};

LatticeSums latticeSums(const SphKernels& k, float spacing) {
    const int reach = static_cast<int>(k.h / spacing) + 1;
    LatticeSums sums;
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b)
            for (int c = -reach; c <= reach; ++c) {
                const float r = spacing * std::sqrt(static_cast<float>(a * a + b * b + c * c));
                if (r >= k.h) continue;
                sums.kernelSum += cubicSpline(k, r);
                if (r > 0.0f) sums.neighbours += 1.0f;
            }
    return sums;
}

void require(bool ok, const char* field, const char* rule, double value) {
    if (ok) return;
    std::ostringstream message;
    message << "SPH parameters: " << field << " " << rule << " (got " << value << ")";
    throw std::runtime_error(message.str());
}

}  // namespace

DfsphModel makeDfsphModel(const SphParams& p, const SphConstants& c) {
    require(p.densityErrorTolerance > 0.0f && p.densityErrorTolerance <= 0.1f,
            "densityErrorTolerance", "must be in (0, 0.1]", p.densityErrorTolerance);
    require(p.divergenceErrorTolerance > 0.0f && std::isfinite(p.divergenceErrorTolerance),
            "divergenceErrorTolerance", "must be a positive rate in 1/s",
            p.divergenceErrorTolerance);
    require(p.minPressureIterations >= 0, "minPressureIterations", "must be >= 0",
            p.minPressureIterations);
    require(p.maxPressureIterations >= 1 && p.maxPressureIterations >= p.minPressureIterations,
            "maxPressureIterations", "must be >= 1 and >= minPressureIterations",
            p.maxPressureIterations);
    if (p.periodic[0] || p.periodic[1] || p.periodic[2]) {
        throw std::runtime_error(
            "SPH parameters: periodic axes are not supported by the DFSPH solver yet (use method "
            "wcsph)");
    }
    DfsphModel m;
    m.kernels = c.forces.kernels;
    m.boundary = c.boundary;
    const LatticeSums lattice = latticeSums(m.kernels, p.particleSpacing);
    // Calibrated, as for WCSPH, so that the initial lattice is at rest density.
    m.particleMass = static_cast<float>(p.restDensity / lattice.kernelSum);
    m.restDensity = p.restDensity;
    m.dynamicViscosity = p.dynamicViscosity;
    const float scale = p.restDensity / c.smoothingRadius;  // kg/m⁴, typical |m·∇W|
    m.minFactorDenominator = 1e-6f * scale * scale;
    m.latticeNeighbours = lattice.neighbours;
    m.minNeighbours = divergenceNeighbourShare * m.latticeNeighbours;
    return m;
}

BoundaryParticles boxBoundaryParticles(const SphParams& p, float supportRadius, ThreadPool& pool) {
    return makeBoundaryParticles(sampleBoxWalls(p.domain, p.particleSpacing, supportRadius),
                                 supportRadius, outsideBox(p.domain), pool);
}

std::vector<float> boundarySelfDensity(const BoundaryParticles& boundary, const UniformGrid& grid,
                                       const DfsphModel& model, ThreadPool& pool) {
    std::vector<float> density(boundary.size());
    const GridGeometry& geometry = grid.geometry();
    const std::uint32_t* cellStart = grid.cellStart().data();
    pool.parallelFor(
        "dfsph boundary density", boundary.size(), [&](std::size_t begin, std::size_t end) {
            for (std::size_t b = begin; b < end; ++b) {
                const Vec3 xb = boundary.position[b];
                float sum = 0.0f;  // 1/m³, Σ W
                forEachNeighborCandidate(geometry, cellStart, xb, [&](std::uint32_t k) {
                    const float r2 = lengthSquared(xb - boundary.position[k]);
                    if (r2 < model.kernels.h2) sum += cubicSpline(model.kernels, std::sqrt(r2));
                });
                density[b] = model.restDensity * boundary.volume[b] * sum;
            }
        });
    return density;
}

std::vector<Vec3> boxWallNormals(const BoundaryParticles& boundary, const Aabb& domain) {
    std::vector<Vec3> normals(boundary.size());
    for (std::size_t b = 0; b < boundary.size(); ++b) {
        const Vec3 x = boundary.position[b];
        const Vec3 inward = minVec(maxVec(x, domain.lo), domain.hi) - x;
        const float distance = length(inward);
        normals[b] = distance > 0.0f ? inward * (1.0f / distance) : Vec3{};
    }
    return normals;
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

}  // namespace fluid
