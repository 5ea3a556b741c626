#include "engine/pipeline/solver_factory.h"

#include "engine/scene/scene_error.h"
#include "sim/cuda/cuda_devices.h"
#if FLUIDSIM_HAVE_CUDA
#include "sim/cuda/cuda_dfsph_solver.h"
#include "sim/cuda/cuda_solver.h"
#endif

namespace fluid {

void requireCudaDevice() {
    std::string whyNone;
    if (listCudaDevices(whyNone).empty()) throw SceneError("--backend cuda: " + whyNone);
}

Backend chooseBackend(const std::string& requested) {
    if (requested == "cpu") return Backend::Cpu;
    if (requested == "cuda") {
        requireCudaDevice();
        return Backend::Cuda;
    }
    std::string whyNone;
    return listCudaDevices(whyNone).empty() ? Backend::Cpu : Backend::Cuda;
}

std::unique_ptr<Solver> makeSolver(const SphParams& params, const FramePlan& plan) {
#if FLUIDSIM_HAVE_CUDA
    if (plan.backend == Backend::Cuda) {
        if (params.method == PressureSolver::Dfsph)
            return makeCudaDfsphSolver(params, plan.cudaDevice);
        return makeCudaSolver(params, plan.cudaDevice);
    }
#endif
    if (plan.backend == Backend::Cuda)
        throw SceneError("--backend cuda: this build has no CUDA backend");
    return makeCpuSolver(params, plan.threadCount);
}

}  // namespace fluid
