// The stress suite (tests/sph/stress_suite.h) on the CUDA backend, both pressure solvers, on
// device 0. Run by tests/gpu/run.sh, not by CTest.
#include "sim/cuda/cuda_dfsph_solver.h"
#include "sim/cuda/cuda_solver.h"
#include "tests/sph/stress_suite.h"

namespace fluid::stress {
namespace {

std::unique_ptr<Solver> makeCudaWcsph(const SphParams& p) {
    return makeCudaSolver(p, 0);
}

std::unique_ptr<Solver> makeCudaDfsph(const SphParams& p) {
    return makeCudaDfsphSolver(p, 0);
}

INSTANTIATE_TEST_SUITE_P(
    CudaBackend, StressTest,
    ::testing::Values(StressBackend{"cuda_wcsph", PressureSolver::Wcsph, makeCudaWcsph},
                      StressBackend{"cuda_dfsph", PressureSolver::Dfsph, makeCudaDfsph}),
    stressBackendName);

}  // namespace
}  // namespace fluid::stress
