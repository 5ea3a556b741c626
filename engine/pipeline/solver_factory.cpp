#include "engine/pipeline/solver_factory.h"

#include "engine/scene/scene_error.h"
#include "sim/cuda/cuda_devices.h"
#if FLUIDSIM_HAVE_CUDA
#include "sim/cuda/cuda_solver.h"
#endif

namespace fluid {

std::string cudaUnsupportedReason(const SphParams& params) {
    if (params.method != PressureSolver::Wcsph) return "DFSPH runs on the CPU backend only";
    return {};
}

void requireCudaDevice() {
    std::string whyNone;
    if (listCudaDevices(whyNone).empty()) throw SceneError("--backend cuda: " + whyNone);
}

Backend chooseBackend(const std::string& requested, const SphParams& params) {
    if (requested == "cpu") return Backend::Cpu;
    const std::string unsupported = cudaUnsupportedReason(params);
    if (requested == "cuda" && !unsupported.empty()) {
        throw SceneError("--backend cuda: " + unsupported);
    }
    if (requested == "cuda") {
        requireCudaDevice();
        return Backend::Cuda;
    }
    std::string whyNone;
    const bool haveDevice = !listCudaDevices(whyNone).empty();
    return haveDevice && unsupported.empty() ? Backend::Cuda : Backend::Cpu;
}

std::unique_ptr<Solver> makeSolver(const SphParams& params, const FramePlan& plan) {
#if FLUIDSIM_HAVE_CUDA
    if (plan.backend == Backend::Cuda) {
        const std::string unsupported = cudaUnsupportedReason(params);
        if (!unsupported.empty()) throw SceneError("--backend cuda: " + unsupported);
        return makeCudaSolver(params, plan.cudaDevice);
    }
#endif
    if (plan.backend == Backend::Cuda)
        throw SceneError("--backend cuda: this build has no CUDA backend");
    return makeCpuSolver(params, plan.threadCount);
}

}  // namespace fluid
