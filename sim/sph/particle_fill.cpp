#include "sim/sph/particle_fill.h"

#include <cmath>
#include <cstdint>

#include "sim/obstacles/obstacle_solid.h"
#include "sim/sph/periodic_domain.h"

namespace fluid {

namespace {

bool inside(const Aabb& box, const Vec3& p) {
    return p.x >= box.lo.x && p.x <= box.hi.x && p.y >= box.lo.y && p.y <= box.hi.y &&
           p.z >= box.lo.z && p.z <= box.hi.z;
}

// splitmix64's finaliser: a well-mixed 64-bit hash of the key.
std::uint64_t mixBits(std::uint64_t key) {
    key += 0x9e3779b97f4a7c15ull;
    key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ull;
    key = (key ^ (key >> 27)) * 0x94d049bb133111ebull;
    return key ^ (key >> 31);
}

// Uniform in [−1, 1) from 24 bits of the hash.
float symmetricUnit(std::uint64_t hash) {
    return static_cast<float>(hash >> 40) * (2.0f / 16777216.0f) - 1.0f;
}

// The displacement of lattice point `index` of block `block`, up to `reach` m along each axis.
Vec3 jitterOffset(std::size_t block, std::uint64_t index, float reach) {
    const std::uint64_t key = mixBits(index * 0x100000001b3ull + block);
    return Vec3{reach * symmetricUnit(mixBits(key ^ 1u)), reach * symmetricUnit(mixBits(key ^ 2u)),
                reach * symmetricUnit(mixBits(key ^ 3u))};
}

// Lattice points per axis; the small slack keeps 0.3 / 0.01 at 30 despite float rounding.
int latticeCount(float size, float spacing) {
    const double n = std::floor(static_cast<double>(size) / spacing + 1e-3);
    return n > 0.0 ? static_cast<int>(n) : 0;
}

// Whether a lattice point is taken by an obstacle: inside it, or closer than half a spacing to a
// face that meets the fluid, where the obstacle's boundary particles would squeeze it. A point
// half a spacing in front of a face, where the lattice runs on to the face as it does to a wall, is
// kept: the clearance is 1 % short of Δx/2 so that rounding cannot carve it.
class ObstacleSpace {
  public:
    explicit ObstacleSpace(const SphParams& params) : m_clearance(0.49f * params.particleSpacing) {
        // Sorted in cells of h, as for the boundary particles: scene_loader.cpp's grid check then
        // bounds these grids too.
        const Aabb walls = wallBox(PeriodicDomain::make(params.domain, params.periodic));
        for (const ObstacleMesh& mesh : params.obstacles)
            m_solids.emplace_back(mesh, params.smoothingRatio * params.particleSpacing, walls);
    }

    bool takes(const Vec3& p) const {
        for (const ObstacleSolid& solid : m_solids) {
            if (solid.contains(p) || solid.nearestWithin(p, m_clearance)) return true;
        }
        return false;
    }

  private:
    float m_clearance;  // m
    std::vector<ObstacleSolid> m_solids;
};

template <class Visit>
void forEachLatticePoint(const SphParams& params, Visit&& visit) {
    const double dx = params.particleSpacing;
    if (!(dx > 0.0)) return;
    const ObstacleSpace obstacles(params);
    for (std::size_t b = 0; b < params.fluidBlocks.size(); ++b) {
        const Aabb& box = params.fluidBlocks[b].box;
        const float reach = params.fluidBlocks[b].jitter * params.particleSpacing;  // m
        const Vec3 size = box.size();
        const int nx = latticeCount(size.x, params.particleSpacing);
        const int ny = latticeCount(size.y, params.particleSpacing);
        const int nz = latticeCount(size.z, params.particleSpacing);
        for (int k = 0; k < nz; ++k) {
            for (int j = 0; j < ny; ++j) {
                for (int i = 0; i < nx; ++i) {
                    const Vec3 p{static_cast<float>(box.lo.x + (i + 0.5) * dx),
                                 static_cast<float>(box.lo.y + (j + 0.5) * dx),
                                 static_cast<float>(box.lo.z + (k + 0.5) * dx)};
                    if (!inside(params.domain, p)) continue;
                    bool taken = false;
                    for (std::size_t earlier = 0; earlier < b && !taken; ++earlier) {
                        taken = inside(params.fluidBlocks[earlier].box, p);
                    }
                    if (taken || obstacles.takes(p)) continue;
                    const auto index = static_cast<std::uint64_t>(
                        (static_cast<std::int64_t>(k) * ny + j) * nx + i);
                    visit(reach > 0.0f ? p + jitterOffset(b, index, reach) : p,
                          params.fluidBlocks[b]);
                }
            }
        }
    }
}

}  // namespace

std::vector<Vec3> fillBlocks(const SphParams& params) {
    std::vector<Vec3> positions;
    forEachLatticePoint(params, [&](const Vec3& p, const FluidBlock&) { positions.push_back(p); });
    return positions;
}

std::size_t countFilledParticles(const SphParams& params) {
    std::size_t count = 0;
    forEachLatticePoint(params, [&](const Vec3&, const FluidBlock&) { ++count; });
    return count;
}

ParticleState initialParticles(const SphParams& params) {
    ParticleState state;
    forEachLatticePoint(params, [&](const Vec3& p, const FluidBlock& block) {
        state.position.push_back(p);
        state.velocity.push_back(block.velocity);
    });
    const std::size_t n = state.size();
    state.density.assign(n, params.restDensity);
    state.pressure.assign(n, 0.0f);
    state.id.resize(n);
    for (std::size_t i = 0; i < n; ++i) state.id[i] = static_cast<std::uint32_t>(i);
    return state;
}

}  // namespace fluid
