#pragma once

#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/boundary_particles.h"
#include "sim/sph/dfsph_math.h"
#include "sim/sph/sph_constants.h"
#include "sim/sph/sph_params.h"

namespace fluid {

// Host setup of DFSPH that every backend runs the same way (dfsph_solver.cpp, and the CUDA
// backend's cuda_dfsph_solver.cu), so that both start from the same model and walls.

// Checks the DFSPH settings (std::runtime_error naming the field) and derives the model: the
// particle mass calibrated on the cubic spline's lattice sum, so that the initial lattice is at
// rest density, the divergence solve's neighbour threshold, the Jacobi
// sweeps' relaxation, which keeps the lattice's shortest waves damped at any h/Δx, and their
// Chebyshev acceleration's spectral radius, from the slowest pressure mode of the fluid at rest.
DfsphModel makeDfsphModel(const SphParams& p, const SphConstants& c);

// The part of every boundary particle's density that the walls give it, fixed as they do not
// move: ρ0·V_b·Σ_b' W_bb' in kg/m³ (b' = b included), for boundary particles cell-sorted in
// `grid`. V_b = 1/Σ W over the walls and their mirror images (boundary_particles.h), so this is
// ρ0 less the images' share, the density a resting fluid lattice in front of the wall would add:
// with the fluid at rest ρ_b = ρ0 wherever the volumes vary (edges, corners, the wall's stretched
// lattice). With each neighbour's own V_b' instead (ρ0·Σ_b' V_b'·W_bb'), the hydrostatic column
// blew up within 0.06 s.
std::vector<float> boundarySelfDensity(const BoundaryParticles& boundary, const UniformGrid& grid,
                                       const DfsphModel& model, ThreadPool& pool);

}  // namespace fluid
