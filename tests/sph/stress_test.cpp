// The stress suite (stress_suite.h) on the CPU backend, both pressure solvers.
#include "tests/sph/stress_suite.h"

namespace fluid::stress {
namespace {

std::unique_ptr<Solver> makeCpu(const SphParams& p) {
    return makeCpuSolver(p, 2);
}

INSTANTIATE_TEST_SUITE_P(CpuBackend, StressTest,
                         ::testing::Values(StressBackend{"wcsph", PressureSolver::Wcsph, makeCpu},
                                           StressBackend{"dfsph", PressureSolver::Dfsph, makeCpu}),
                         stressBackendName);

}  // namespace
}  // namespace fluid::stress
