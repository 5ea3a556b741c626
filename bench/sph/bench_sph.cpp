// bench_sph: speed of the CPU SPH solver on a dam-break block.
// Usage: bench_sph [--solver=wcsph,dfsph] [--particles=10000,100000] [--threads=1,2] [--frames=1]
// Each run: a 0.4 m cube of water in the corner of a 1.6 × 0.8 × 0.4 m box, spacing chosen for
// the particle count; one warm-up frame, then `frames` frames of 1/60 s are timed. Besides
// particle-steps/s it prints substeps and wall seconds per simulated second, the figures that
// shared/reference/PEERS.md gives for SPlisHSPlasH (an implicit solver's larger steps count).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/common/bench_args.h"
#include "bench/common/dam_break_bench.h"
#include "sim/core/parallel_for.h"
#include "sim/neighbors/neighbor_query.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/solver.h"

namespace {

// "wcsph" / "dfsph" items, or an empty list when any item is neither.
std::vector<fluid::PressureSolver> parseSolverList(const char* text) {
    std::vector<fluid::PressureSolver> solvers;
    for (const std::string& item : fluid::bench::splitList(text)) {
        if (item == "wcsph") {
            solvers.push_back(fluid::PressureSolver::Wcsph);
        } else if (item == "dfsph") {
            solvers.push_back(fluid::PressureSolver::Dfsph);
        } else {
            return {};
        }
    }
    return solvers;
}

int usageError(const char* argument) {
    std::fprintf(stderr,
                 "bench_sph: bad argument '%s'\n"
                 "usage: bench_sph [--solver=wcsph,dfsph] [--particles=N,...] [--threads=T,...] "
                 "[--frames=F]\n",
                 argument);
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<fluid::PressureSolver> solvers{fluid::PressureSolver::Wcsph};
    std::vector<long> particleCounts{10000, 100000};
    std::vector<long> threadCounts{1, 2};
    long frames = 1;
    for (int a = 1; a < argc; ++a) {
        const char* arg = argv[a];
        bool ok = false;
        if (std::strncmp(arg, "--solver=", 9) == 0) {
            solvers = parseSolverList(arg + 9);
            ok = !solvers.empty();
        } else if (std::strncmp(arg, "--particles=", 12) == 0) {
            particleCounts = fluid::bench::parsePositiveList(arg + 12);
            ok = !particleCounts.empty();
        } else if (std::strncmp(arg, "--threads=", 10) == 0) {
            threadCounts = fluid::bench::parsePositiveList(arg + 10);
            ok = !threadCounts.empty();
        } else if (std::strncmp(arg, "--frames=", 9) == 0) {
            frames = fluid::bench::parsePositive(arg + 9);
            ok = frames > 0;
        }
        if (!ok) return usageError(arg);
    }
    const double frameSeconds = 1.0 / 60.0;
    const double simulatedSeconds = static_cast<double>(frames) * frameSeconds;
    std::printf("%6s %10s %8s %10s %9s %8s %16s %12s %13s %11s %16s\n", "solver",
                "particles", "threads", "spacing_m", "substeps", "seconds", "particle_steps/s",
                "steps/sim_s", "wall_s/sim_s", "neighbours", "sweeps/step(d+v)");
    for (const fluid::PressureSolver method : solvers) {
        for (const long target : particleCounts) {
            fluid::SphParams params = fluid::bench::damBreak(target);
            params.method = method;
            for (const long threads : threadCounts) {
                auto solver = fluid::makeCpuSolver(params, static_cast<int>(threads));
                solver->advance(frameSeconds);
                int substeps = 0;
                long sweeps = 0;  // DFSPH's Jacobi sweeps, density and divergence solves
                const auto start = std::chrono::steady_clock::now();
                for (int f = 0; f < frames; ++f) {
                    const fluid::StepStats stats = solver->advance(frameSeconds);
                    substeps += stats.substeps;
                    sweeps += stats.densityIterations + stats.divergenceIterations;
                }
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                        .count();
                const std::size_t n = solver->particles().size();
                fluid::ThreadPool pool(static_cast<int>(threads));
                const double neighbours = fluid::bench::averageNeighbours(
                    solver->particles(), params, solver->smoothingRadius(), pool);
                std::printf(
                    "%6s %10zu %8ld %10.5f %9d %8.3f %16.4g %12.0f %13.3g %11.1f %16.1f\n",
                    method == fluid::PressureSolver::Dfsph ? "dfsph" : "wcsph", n, threads,
                    params.particleSpacing, substeps, seconds,
                    static_cast<double>(n) * substeps / seconds, substeps / simulatedSeconds,
                    seconds / simulatedSeconds, neighbours,
                    static_cast<double>(sweeps) / std::max(substeps, 1));
                std::fflush(stdout);
            }
        }
    }
    return 0;
}
