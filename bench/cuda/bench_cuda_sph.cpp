// bench_cuda_sph: particle-steps per second of the CUDA SPH solver on a dam-break block, the
// time of each stage of a substep, and the GPU/CPU ratio against the CPU backend.
// Usage: bench_cuda_sph [--particles=250000,1000000,4000000] [--frames=2] [--cpu-threads=T]
//                       [--ratio-particles=100000] [--stage-substeps=20] [--device=0]
// Each run: bench_sph's scene (a 0.4 m cube of water in the corner of a 1.6 × 0.8 × 0.4 m box,
// spacing chosen for the particle count); one warm-up frame, then `frames` frames of 1/60 s are
// timed. The stage times come from a separate pass with cudaEvents between the stages, which
// leaves the state as it was. Lines starting with "summary:" are collected by tests/gpu/run.sh.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "bench/common/bench_args.h"
#include "bench/common/dam_break_bench.h"
#include "sim/core/parallel_for.h"
#include "sim/cuda/cuda_solver.h"
#include "sim/neighbors/neighbor_query.h"
#include "sim/neighbors/uniform_grid.h"
#include "sim/sph/solver.h"

namespace {

struct Options {
    std::vector<long> particleCounts{250000, 1000000, 4000000};
    int frames = 2;
    int cpuThreads = fluid::hardwareThreadCount();
    long ratioParticles = 100000;
    int stageSubsteps = 20;
    int device = 0;
};

bool parse(int argc, char** argv, Options& o) {
    for (int a = 1; a < argc; ++a) {
        const char* arg = argv[a];
        if (std::strncmp(arg, "--particles=", 12) == 0) {
            o.particleCounts = fluid::bench::parsePositiveList(arg + 12);
        } else if (std::strncmp(arg, "--frames=", 9) == 0) {
            o.frames = std::atoi(arg + 9);
        } else if (std::strncmp(arg, "--cpu-threads=", 14) == 0) {
            o.cpuThreads = std::atoi(arg + 14);
        } else if (std::strncmp(arg, "--ratio-particles=", 18) == 0) {
            o.ratioParticles = std::strtol(arg + 18, nullptr, 10);
        } else if (std::strncmp(arg, "--stage-substeps=", 17) == 0) {
            o.stageSubsteps = std::atoi(arg + 17);
        } else if (std::strncmp(arg, "--device=", 9) == 0) {
            o.device = std::atoi(arg + 9);
        } else {
            return false;
        }
    }
    return !o.particleCounts.empty() && o.frames >= 1 && o.cpuThreads >= 1 &&
           o.stageSubsteps >= 1;
}

struct Run {
    std::size_t particles = 0;
    int substeps = 0;
    double seconds = 0.0;
    double neighbours = 0.0;
    int redos = 0;
    double rate() const { return static_cast<double>(particles) * substeps / seconds; }
};

Run timeFrames(fluid::Solver& solver, int frames) {
    solver.advance(1.0 / 60.0);
    Run run;
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) run.substeps += solver.advance(1.0 / 60.0).substeps;
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return run;
}

void printRun(const char* backend, int threads, const fluid::SphParams& params, const Run& run) {
    std::printf("%-6s %8d %10zu %10.5f %9d %9.3f %16.4g %11.1f %6d\n", backend, threads,
                run.particles, params.particleSpacing, run.substeps, run.seconds, run.rate(),
                run.neighbours, run.redos);
    std::fflush(stdout);
}

void printStages(const fluid::CudaStageTimes& t) {
    const double per = 1.0 / t.substeps;
    std::printf(
        "stages %10d  ms/substep: integrate %.4f keys %.4f sort %.4f cellstart %.4f reorder "
        "%.4f density %.4f forces %.4f reduction %.4f total %.4f\n",
        t.particles, t.integrateMs * per, t.cellKeysMs * per, t.sortMs * per, t.cellStartMs * per,
        t.reorderMs * per, t.densityMs * per, t.forcesMs * per, t.reductionMs * per,
        t.totalMs() * per);
    std::fflush(stdout);
}

int benchmark(const Options& o) {
    fluid::ThreadPool pool(o.cpuThreads);
    std::printf("%-6s %8s %10s %10s %9s %9s %16s %11s %6s\n", "backend", "threads", "particles",
                "spacing_m", "substeps", "seconds", "particle_steps/s", "neighbours", "redos");
    std::vector<fluid::CudaStageTimes> stages;
    for (const long target : o.particleCounts) {
        const fluid::SphParams params = fluid::bench::damBreak(target);
        auto solver = fluid::makeCudaSolver(params, o.device);
        Run run = timeFrames(*solver, o.frames);
        run.particles = solver->particleCount();
        run.redos = solver->frameRedoCount();
        stages.push_back(solver->measureStages(o.stageSubsteps));
        run.neighbours = fluid::bench::averageNeighbours(solver->particles(), params,
                                                         solver->smoothingRadius(), pool);
        printRun("cuda", 0, params, run);
        std::printf(
            "summary: cuda sph particle-steps/s at %zu particles: %.4g (%d substeps in "
            "%d frames, %.1f neighbours)\n",
            run.particles, run.rate(), run.substeps, o.frames, run.neighbours);
    }
    for (const fluid::CudaStageTimes& t : stages) printStages(t);

    // GPU/CPU ratio on the same scene and size.
    const fluid::SphParams params = fluid::bench::damBreak(o.ratioParticles);
    auto cpu = fluid::makeCpuSolver(params, o.cpuThreads);
    Run cpuRun = timeFrames(*cpu, o.frames);
    cpuRun.particles = cpu->particles().size();
    auto gpu = fluid::makeCudaSolver(params, o.device);
    Run gpuRun = timeFrames(*gpu, o.frames);
    gpuRun.particles = gpu->particleCount();
    gpuRun.redos = gpu->frameRedoCount();
    printRun("cpu", o.cpuThreads, params, cpuRun);
    printRun("cuda", 0, params, gpuRun);
    std::printf(
        "summary: sph gpu/cpu particle-steps/s ratio at %zu particles: %.1f (cpu %d "
        "threads %.4g, cuda %.4g)\n",
        cpuRun.particles, gpuRun.rate() / cpuRun.rate(), o.cpuThreads, cpuRun.rate(),
        gpuRun.rate());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options options;
    if (!parse(argc, argv, options)) {
        std::fprintf(stderr,
                     "usage: bench_cuda_sph [--particles=N,...] [--frames=F] [--cpu-threads=T] "
                     "[--ratio-particles=N] [--stage-substeps=S] [--device=D]\n");
        return 1;
    }
    try {
        return benchmark(options);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_cuda_sph: %s\n", error.what());
        return 1;
    }
}
