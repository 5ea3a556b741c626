#pragma once

#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/vec3.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/sph_constants.h"
#include "sim/sph/sph_params.h"

namespace fluid {

struct BoundaryParticles;

// WCSPH's static boundary particles: the box's walls (SphParams::BoundaryModel::Particles) and the
// obstacles (always), sorted by cell in their own grid. Built on the host once per run; the CPU
// backend reads them here, the CUDA backend uploads the arrays and the grid's offsets as they are.
class WallParticles {
  public:
    // Without obstacles, no particles unless params.boundaryModel is Particles (the grid then
    // covers the domain).
    WallParticles(const SphParams& params, const SphConstants& constants, ThreadPool& pool);

    bool empty() const { return m_position.empty(); }
    std::size_t size() const { return m_position.size(); }
    const std::vector<Vec3>& position() const { return m_position; }  // m, in cell order
    // kg, ρ0·V_b scaled to the fluid particles' density-kernel calibration, in cell order
    const std::vector<float>& mass() const { return m_mass; }
    const UniformGrid& grid() const { return m_grid; }

  private:
    WallParticles(const SphParams& params, const SphConstants& constants, ThreadPool& pool,
                  const BoundaryParticles& walls);

    std::vector<Vec3> m_position;
    std::vector<float> m_mass;
    UniformGrid m_grid;
};

}  // namespace fluid
