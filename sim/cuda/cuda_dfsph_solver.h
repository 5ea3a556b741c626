#pragma once

#include <memory>

#include "sim/cuda/cuda_solver.h"
#include "sim/sph/sph_params.h"

namespace fluid {

// CUDA backend of DFSPH: dfsph_solver.cpp's algorithm (the same boundary particles, adaptive
// step, solves and failure rules) with every per-particle loop a kernel on one stream, driven
// from the host, which reads back a few bytes per Jacobi sweep to decide when a solve has
// converged. measureStages is not implemented for it (std::logic_error); frameRedoCount counts
// substeps retried at half the step. Throws std::runtime_error for invalid parameters (naming
// the field, as the CPU backend does) or a method other than DFSPH, CudaError when there is no
// CUDA device or `cudaDevice` does not exist, SimulationError when the initial state is broken.
std::unique_ptr<CudaSolver> makeCudaDfsphSolver(const SphParams& params, int cudaDevice);

}  // namespace fluid
