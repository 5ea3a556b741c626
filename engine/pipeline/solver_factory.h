#pragma once

#include <memory>
#include <string>

#include "engine/plan/frame_plan.h"
#include "sim/sph/solver.h"

namespace fluid {

// The planned backend's solver. The CUDA one exists only in CUDA builds; asking for it elsewhere
// is a user error (SceneError), caught before any work by chooseBackend().
std::unique_ptr<Solver> makeSolver(const SphParams& params, const FramePlan& plan);

// Throws SceneError("--backend cuda: why") unless this build has CUDA and the runtime sees a
// device.
void requireCudaDevice();

// "auto" picks CUDA when this build has it and a device is present, else the CPU; "cuda" that
// cannot be honoured is a SceneError.
Backend chooseBackend(const std::string& requested);

}  // namespace fluid
