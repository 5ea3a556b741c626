#include "engine/cli/bench_command.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "engine/cli/cli_checks.h"
#include "engine/io/atomic_output.h"
#include "engine/io/output_error.h"
#include "engine/io/progress.h"
#include "engine/pipeline/solver_factory.h"
#include "engine/validate/dam_break_case.h"
#include "engine/validate/hydrostatic_case.h"
#include "engine/validate/periodic_flow_cases.h"
#include "engine/validate/validation_support.h"
#include "sim/core/parallel_for.h"
#include "sim/cuda/cuda_devices.h"
#include "sim/sph/solver.h"

namespace fluid {
namespace {

// The dam break's error is its RMS over T ≤ 3, so its runs stop just after it.
constexpr double kDamBreakLastT = 3.1;

// What one run of a sweep measured.
struct CaseRunCost {
    std::size_t particles = 0;
    double wallSeconds = 0.0;
    long long steps = 0;
    double error = 0.0;  // fraction
};

// One case the sweep measures. The dam break's error is against an experiment whose release lag
// dominates it (README.md, Validation and accuracy; details in docs/validation.md); the
// hydrostatic column's, the Poiseuille channel's and the Taylor–Green vortex's against closed
// forms, so they show what the discretisation and the pressure solve cost, at rest, in a viscous
// shear flow and in a decaying vortex without walls.
struct SweepCase {
    std::string name;  // its files: <outputStem>.csv and .png
    std::string outputStem;
    std::string title;        // of the plot
    std::string errorColumn;  // CSV column of the error
    std::string errorLabel;   // the plot's y axis
    double goodEnough;        // fraction: the level the cheapest setting is reported for
    std::vector<int> resolutions, quickResolutions;  // particles across the column
    CaseRunCost (*run)(const CaseOptions&, int particlesAcross);
};

CaseRunCost runDamBreakPoint(const CaseOptions& options, int cellsPerWidth) {
    const DamBreakRun run = runDamBreak(options, cellsPerWidth, kDamBreakLastT);
    return {run.particles, run.wallSeconds, run.steps, run.rmsErrorEarly};
}

CaseRunCost runHydrostaticPoint(const CaseOptions& options, int particlesAcross) {
    const HydrostaticRun run = runHydrostatic(options, kHydrostaticColumnWidth / particlesAcross);
    return {run.particles, run.wallSeconds, run.steps, run.maxDensityDeviation};
}

CaseRunCost runPoiseuillePoint(const CaseOptions& options, int particlesAcross) {
    const PoiseuilleRun run = runPoiseuille(options, particlesAcross);
    return {run.particles, run.wallSeconds, run.steps, run.profileError};
}

CaseRunCost runTaylorGreenPoint(const CaseOptions& options, int particlesPerSide) {
    const TaylorGreenRun run = runTaylorGreen(options, particlesPerSide);
    return {run.particles, run.wallSeconds, run.steps, run.decayRateError};
}

const std::vector<SweepCase>& sweepCases() {
    static const std::vector<SweepCase> cases = {
        {"dam_break",
         "accuracy",
         "Dam break: wall time vs RMS error of Z/a (T <= 3)",
         "rms_rel_error_T_le_3",
         "RMS relative error (%)",
         0.05,
         {10, 14, 20},
         {6, 8},
         runDamBreakPoint},
        {"hydrostatic",
         "accuracy_hydrostatic",
         "Hydrostatic column: wall time vs max density deviation",
         "max_density_deviation",
         "max |rho/rho0 - 1| (%)",
         0.01,
         {6, 8, 12},
         {4, 5},
         runHydrostaticPoint},
        {"poiseuille",
         "accuracy_poiseuille",
         "Poiseuille channel: wall time vs L2 error of the profile",
         "profile_l2_error",
         "L2 profile error (%)",
         0.02,
         {16, 20, 28, 40},
         {12, 16},
         runPoiseuillePoint},
        {"taylor_green",
         "accuracy_taylor_green",
         "Taylor-Green vortex: wall time vs decay-rate error",
         "decay_rate_error",
         "decay-rate error (%)",
         0.02,
         {24, 34, 48},
         {12, 16},
         runTaylorGreenPoint},
    };
    return cases;
}

struct BenchPoint {
    std::string solver;
    std::string backend;
    int cellsPerWidth = 0;  // particles across the column
    std::size_t particles = 0;
    double cfl = 0.0;
    double wallSeconds = 0.0;
    long long steps = 0;
    double error = 0.0;         // fraction
    std::string status = "ok";  // or why the run stopped
};

void writeCsv(const std::filesystem::path& path, const SweepCase& sweep,
              const std::vector<BenchPoint>& points) {
    PendingFile file(path);
    {
        std::ofstream out(file.temporaryPath());
        out << "solver,backend,cells_per_width,particles,cfl,wall_seconds,steps,"
            << sweep.errorColumn << ",status\n";
        for (const BenchPoint& p : points) {
            char line[256];
            std::snprintf(line, sizeof line, "%s,%s,%d,%zu,%.2f,%.3f,%lld,%.5f,%s\n",
                          p.solver.c_str(), p.backend.c_str(), p.cellsPerWidth, p.particles, p.cfl,
                          p.wallSeconds, p.steps, p.error, p.status.c_str());
            out << line;
        }
        if (!out) throw OutputError(path.string() + ": cannot write");
    }
    file.commit();
}

// Indices of the runs no other run beats in both wall time and error, fastest first.
std::vector<std::size_t> paretoFront(const std::vector<BenchPoint>& points) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (points[i].status == "ok") order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return points[a].wallSeconds < points[b].wallSeconds;
    });
    std::vector<std::size_t> front;
    double best = INFINITY;
    for (const std::size_t i : order) {
        if (points[i].error < best) {
            front.push_back(i);
            best = points[i].error;
        }
    }
    return front;
}

PlotSpec accuracyPlot(const SweepCase& sweep, const std::vector<BenchPoint>& points) {
    PlotSpec plot;
    plot.title = sweep.title;
    plot.xLabel = "wall time (s)";
    plot.yLabel = sweep.errorLabel;
    plot.logX = true;
    plot.logY = true;
    plot.legend = LegendCorner::TopRight;
    std::vector<std::string> groups;
    for (const BenchPoint& p : points) {
        const std::string group = p.solver + " " + p.backend;
        if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
    }
    const MarkerShape shapes[] = {MarkerShape::Circle, MarkerShape::Square, MarkerShape::Cross,
                                  MarkerShape::Diamond};
    PlotSeries front{"Pareto front", {}, {}, plotColor(3), true, false, MarkerShape::Diamond};
    for (const std::size_t i : paretoFront(points)) {
        front.x.push_back(points[i].wallSeconds);
        front.y.push_back(100.0 * points[i].error);
    }
    for (std::size_t g = 0; g < groups.size(); ++g) {
        PlotSeries series{groups[g], {},    {},           plotColor(static_cast<int>(g)),
                          false,     false, shapes[g % 4]};
        for (const BenchPoint& p : points) {
            if (p.status != "ok" || p.solver + " " + p.backend != groups[g]) continue;
            series.x.push_back(p.wallSeconds);
            series.y.push_back(100.0 * p.error);
        }
        plot.series.push_back(series);
    }
    plot.series.push_back(front);  // last, so drawn over the runs it marks
    return plot;
}

// Runs one case over solver × resolution × CFL factor × backend, writes its CSV and plot, and
// prints the cheapest setting within the case's error level.
void sweepCase(const SweepCase& sweep, const BenchCommandOptions& options,
               const std::vector<Backend>& backends) {
    const std::vector<int>& resolutions =
        options.quick ? sweep.quickResolutions : sweep.resolutions;
    const std::vector<double> cfls =
        options.quick ? std::vector<double>{0.4} : std::vector<double>{0.2, 0.4, 0.8};
    const int threads = options.threads > 0 ? options.threads : hardwareThreadCount();
    const bool showProgress = !quietFromEnvironment() && isatty(STDERR_FILENO) == 1;
    std::printf("%s (%s):\n", sweep.name.c_str(), sweep.errorColumn.c_str());

    std::vector<BenchPoint> points;
    for (const Backend backend : backends) {
        for (const PressureSolver method : {PressureSolver::Wcsph, PressureSolver::Dfsph}) {
            for (const int cells : resolutions) {
                for (const double cfl : cfls) {
                    BenchPoint point;
                    point.solver = solverName(method);
                    point.backend = backend == Backend::Cuda ? "cuda" : "cpu";
                    point.cellsPerWidth = cells;
                    point.cfl = cfl;
                    CaseOptions caseOptions;
                    caseOptions.method = method;
                    caseOptions.backend = backend;
                    caseOptions.threadCount = threads;
                    caseOptions.cflFactor = static_cast<float>(cfl);
                    caseOptions.plotDirectory.clear();
                    if (showProgress)
                        std::fprintf(stderr, "\r%s %s %d across, cfl %.1f ...",
                                     point.solver.c_str(), point.backend.c_str(), cells, cfl);
                    try {
                        const CaseRunCost run = sweep.run(caseOptions, cells);
                        point.particles = run.particles;
                        point.wallSeconds = run.wallSeconds;
                        point.steps = run.steps;
                        point.error = run.error;
                    } catch (const SimulationError& e) {
                        point.status = "failed";
                        std::fprintf(stderr, "\n%s %s %d across, cfl %.1f: %s\n",
                                     point.solver.c_str(), point.backend.c_str(), cells, cfl,
                                     e.what());
                    }
                    if (showProgress) std::fprintf(stderr, "\r%*s\r", 60, "");
                    std::printf(
                        "  %-6s %-5s %3d across %6zu particles  cfl %.1f  %8.2f s  %7lld steps"
                        "  error %6.2f %%  %s\n",
                        point.solver.c_str(), point.backend.c_str(), cells, point.particles, cfl,
                        point.wallSeconds, point.steps, 100.0 * point.error, point.status.c_str());
                    std::fflush(stdout);
                    points.push_back(point);
                }
            }
        }
    }
    const std::filesystem::path dir(options.outDir);
    const std::filesystem::path csv = dir / (sweep.outputStem + ".csv");
    const std::filesystem::path png = dir / (sweep.outputStem + ".png");
    writeCsv(csv, sweep, points);
    writePlotPng(png, accuracyPlot(sweep, points));
    std::printf("  wrote %s and %s\n", csv.string().c_str(), png.string().c_str());
    const BenchPoint* cheapest = nullptr;
    for (const BenchPoint& p : points)
        if (p.status == "ok" && p.error <= sweep.goodEnough &&
            (!cheapest || p.wallSeconds < cheapest->wallSeconds))
            cheapest = &p;
    if (cheapest)
        std::printf(
            "  cheapest setting within %g %%: %s on %s, %d across (%zu particles), cfl %.1f: "
            "%.2f s, error %.2f %%\n",
            100.0 * sweep.goodEnough, cheapest->solver.c_str(), cheapest->backend.c_str(),
            cheapest->cellsPerWidth, cheapest->particles, cheapest->cfl, cheapest->wallSeconds,
            100.0 * cheapest->error);
    else
        std::printf("  no setting of this sweep reached %g %% error\n", 100.0 * sweep.goodEnough);
}

}  // namespace

CLI::App* addBenchCommand(CLI::App& app, BenchCommandOptions& options) {
    CLI::App* bench = app.add_subcommand("bench", "Benchmarks that measure the simulator");
    bench->require_subcommand(1);
    CLI::App* accuracy = bench->add_subcommand(
        "accuracy",
        "Solver x resolution x CFL factor x backend on four cases: the dam break (Martin and "
        "Moyce 1952; RMS error of the surge front for T <= 3; accuracy.csv, accuracy.png), "
        "the hydrostatic column (max density deviation; accuracy_hydrostatic.csv, .png), the "
        "Poiseuille channel (L2 error of the profile; accuracy_poiseuille.csv, .png) and the "
        "Taylor-Green vortex (decay-rate error; accuracy_taylor_green.csv, .png). Plots are "
        "wall time against error, log-log, Pareto front marked");
    accuracy->add_option("--case", options.caseName, "Which case to sweep")
        ->capture_default_str()
        ->check(CLI::IsMember({"all", "dam_break", "hydrostatic", "poiseuille", "taylor_green"}));
    accuracy
        ->add_option("--backend", options.backend,
                     "all (the CPU, and CUDA when a device is present), cpu or cuda")
        ->capture_default_str()
        ->check(CLI::IsMember({"all", "cpu", "cuda"}));
    accuracy->add_option("--out", options.outDir, "Output folder")
        ->capture_default_str()
        ->check(nonEmptyPath());
    accuracy->add_flag("--quick", options.quick,
                       "Reduced sweep (coarse resolutions, CFL 0.4 only) for tests");
    accuracy->add_option("--threads", options.threads, "Worker threads, 0 = all hardware threads")
        ->capture_default_str()
        ->check(integerIn(0, 1024));
    return bench;
}

bool benchAccuracyParsed(const CLI::App* bench) {
    return bench->parsed() && bench->get_subcommand("accuracy")->parsed();
}

int runBenchAccuracyCommand(const BenchCommandOptions& options) {
    createOutputDirectory(options.outDir);
    std::vector<const SweepCase*> sweeps;
    for (const SweepCase& sweep : sweepCases())
        if (options.caseName == "all" || options.caseName == sweep.name) sweeps.push_back(&sweep);
    // Written only after minutes of runs: a folder or device under their names fails now.
    for (const SweepCase* sweep : sweeps)
        for (const char* extension : {".csv", ".png"})
            requireReplaceableOutput(std::filesystem::path(options.outDir) /
                                     (sweep->outputStem + extension));
    std::vector<Backend> backends;
    if (options.backend != "cuda") backends.push_back(Backend::Cpu);
    if (options.backend == "cuda") {
        requireCudaDevice();
        backends.push_back(Backend::Cuda);
    } else if (options.backend == "all") {
        std::string whyNoCuda;
        if (!listCudaDevices(whyNoCuda).empty())
            backends.push_back(Backend::Cuda);
        else
            std::printf("note: cuda backend skipped (%s)\n", whyNoCuda.c_str());
    }
    for (const SweepCase* sweep : sweeps) sweepCase(*sweep, options, backends);
    return 0;
}

}  // namespace fluid
