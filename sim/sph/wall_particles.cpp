#include "sim/sph/wall_particles.h"

#include <cmath>

#include "sim/obstacles/obstacle_samples.h"
#include "sim/sph/boundary_particles.h"
#include "sim/sph/dfsph_math.h"

namespace fluid {

namespace {

// Σ W_cubic over the rest lattice of spacing Δx, the point included (1/m³): the boundary
// volumes V_b = 1/Σ_k W_bk are on this scale, the fluid mass on the density kernel's.
double latticeCubicSum(const SphKernels& k, double spacing) {
    const int reach = static_cast<int>(k.h / spacing) + 1;
    double sum = 0.0;
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b)
            for (int c = -reach; c <= reach; ++c)
                sum +=
                    cubicSpline(k, static_cast<float>(spacing * std::sqrt(a * a + b * b + c * c)));
    return sum;
}

// The box's walls unless their closed forms model them, and the obstacles either way.
BoundaryParticles boundaryParticles(const SphParams& p, const SphConstants& c, ThreadPool& pool) {
    return sceneBoundaryParticles(p, p.boundaryModel == BoundaryModel::Particles, c.smoothingRadius,
                                  pool);
}

}  // namespace

WallParticles::WallParticles(const SphParams& params, const SphConstants& constants,
                             ThreadPool& pool)
    : WallParticles(params, constants, pool, boundaryParticles(params, constants, pool)) {}

WallParticles::WallParticles(const SphParams& params, const SphConstants& constants,
                             ThreadPool& pool, const BoundaryParticles& walls)
    : m_grid(boundaryGridBox(params.domain, walls), constants.smoothingRadius, params.periodic) {
    m_grid.build(walls.position, pool);
    const double massPerVolume =
        constants.particleMass *
        latticeCubicSum(constants.forces.kernels, params.particleSpacing);  // kg/m³
    for (const std::uint32_t b : m_grid.order()) {
        m_position.push_back(walls.position[b]);
        m_mass.push_back(static_cast<float>(massPerVolume * walls.volume[b]));
    }
}

}  // namespace fluid
