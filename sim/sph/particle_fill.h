#pragma once

#include <cstddef>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/sph/particle_state.h"
#include "sim/sph/sph_params.h"

namespace fluid {

// Lattice positions (m) of every fluid block: a cubic lattice at particleSpacing whose first
// particle sits at block.lo + Δx/2 on each axis, floor(size/Δx) particles per axis. Points
// outside the domain, or inside an earlier block, are left out so overlapping blocks do not
// double the density; so are points inside an obstacle or closer than Δx/2 to its faces (a pool
// block around a rock fills the water around it). Blocks in order, x fastest, then y, then z;
// --plan counts them.
// A block's jitter then moves each point by up to jitter·Δx along each axis, uniformly and
// reproducibly (a hash of the block and lattice index, the same on every backend and run); the
// point stays inside its own lattice cell, so no two of a block's particles meet.
std::vector<Vec3> fillBlocks(const SphParams& params);

// fillBlocks(params).size(), without storing the positions.
std::size_t countFilledParticles(const SphParams& params);

// The particles a solver starts from: fillBlocks' positions, each block's velocity, density at
// rest, zero pressure and ids 0..n−1 in fill order.
ParticleState initialParticles(const SphParams& params);

}  // namespace fluid
