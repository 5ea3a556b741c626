#pragma once

#include <algorithm>

#include "sim/sph/solver.h"

namespace fluid {

// How one DFSPH solve (density or divergence) ended, and how both backends count a substep's two
// solves into the frame's and the substep's statistics.
struct SolveResult {
    int iterations = 0;
    float error = 0.0f;  // mean error reached, units of the solve's tolerance
    bool converged = true;
};

inline void countSolves(StepStats& stats, const SolveResult& density,
                        const SolveResult& divergence) {
    stats.densityIterations += density.iterations;
    stats.maxDensityIterationsPerStep =
        std::max(stats.maxDensityIterationsPerStep, density.iterations);
    stats.divergenceIterations += divergence.iterations;
    stats.maxDivergenceIterationsPerStep =
        std::max(stats.maxDivergenceIterationsPerStep, divergence.iterations);
    stats.densitySolveError = std::max(stats.densitySolveError, density.error);
    stats.divergenceSolveError = std::max(stats.divergenceSolveError, divergence.error);
    stats.unconvergedSolves += int(!density.converged) + int(!divergence.converged);
}

inline void recordSolves(SubstepStats& substep, const SolveResult& density,
                         const SolveResult& divergence) {
    substep.densityIterations = density.iterations;
    substep.divergenceIterations = divergence.iterations;
    substep.densitySolveError = density.error;
    substep.divergenceSolveError = divergence.error;
}

}  // namespace fluid
