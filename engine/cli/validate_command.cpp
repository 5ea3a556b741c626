#include "engine/cli/validate_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cli/cli_checks.h"
#include "engine/io/atomic_output.h"
#include "engine/io/progress.h"
#include "engine/pipeline/solver_factory.h"
#include "engine/validate/validation_case.h"
#include "engine/validate/validation_support.h"
#include "sim/core/parallel_for.h"

namespace fluid {
namespace {

std::vector<std::string> caseNames() {
    std::vector<std::string> names;
    for (const auto& c : makeValidationCases()) names.push_back(c->name());
    return names;
}

nlohmann::ordered_json toJson(const CaseResult& r) {
    nlohmann::ordered_json metrics = nlohmann::ordered_json::array();
    for (const Metric& m : r.metrics) {
        metrics.push_back({{"name", m.name},
                           {"unit", m.unit},
                           {"value", m.value},
                           {"threshold", m.informational ? nlohmann::ordered_json(nullptr)
                                                         : nlohmann::ordered_json(m.threshold)},
                           {"pass", m.pass || m.informational},
                           {"informational", m.informational}});
    }
    // The plot's data, so a user can compare or replot measured against reference.
    nlohmann::ordered_json series = nlohmann::ordered_json::array();
    for (const PlotSeries& s : r.plot.series)
        series.push_back({{"label", s.label}, {"x", s.x}, {"y", s.y}});
    return {{"name", r.name},
            {"available", r.available},
            {"pass", r.passed()},
            {"note", r.note},
            {"resolution", resolutionName(r.resolution)},
            {"solver", r.solver},
            {"particles", r.particles},
            {"steps", r.steps},
            {"simulated_seconds", r.simulatedSeconds},
            {"wall_seconds", r.wallSeconds},
            {"plot", r.plotPath.string()},
            {"metrics", metrics},
            {"plot_data",
             {{"x_label", r.plot.xLabel}, {"y_label", r.plot.yLabel}, {"series", series}}}};
}

void printCase(const CaseResult& r) {
    if (!r.available) {
        std::printf("%-13s %s\n", r.name.c_str(), r.note.c_str());
        return;
    }
    bool first = true;
    for (const Metric& m : r.metrics) {
        const char* verdict = m.informational ? "info" : (m.pass ? "PASS" : "FAIL");
        char threshold[32] = "-";
        if (!m.informational) std::snprintf(threshold, sizeof threshold, "%.3g", m.threshold);
        std::printf("%-13s %-34s %10.4g %10s %-2s %s\n", first ? r.name.c_str() : "",
                    m.name.c_str(), m.value, threshold, m.unit.c_str(), verdict);
        first = false;
    }
    std::printf("%-13s %zu particles, %lld steps, %.2f s simulated in %.1f s wall%s%s\n", "",
                r.particles, r.steps, r.simulatedSeconds, r.wallSeconds,
                r.plotPath.empty() ? "" : "; plot ", r.plotPath.string().c_str());
    if (!r.note.empty()) std::printf("%-13s note: %s\n", "", r.note.c_str());
}

}  // namespace

CLI::App* addValidateCommand(CLI::App& app, ValidateCommandOptions& options) {
    CLI::App* command = app.add_subcommand(
        "validate",
        "Run validation cases (scenes with a known answer: experiment or closed form), print "
        "the measured error against each goal and plot measured vs reference.");
    command->add_option("CASE", options.cases, "Cases to run (default: all)")
        ->check(CLI::IsMember(caseNames()));
    command->add_flag("--json", options.json, "Print the results as one JSON object");
    command
        ->add_option("--resolution", options.resolution,
                     "ci (seconds, the tests' sizes), default (each case up to ~2 min on 2 "
                     "cores), fine (the convergence end)")
        ->capture_default_str()
        ->check(CLI::IsMember({"ci", "default", "fine"}));
    command->add_option("--solver", options.solver, "Pressure solver")
        ->capture_default_str()
        ->check(CLI::IsMember({"wcsph", "dfsph"}));
    command
        ->add_option("--backend", options.backend,
                     "cpu (the reference) or cuda (the same cases on CUDA device 0)")
        ->capture_default_str()
        ->check(CLI::IsMember({"cpu", "cuda"}));
    command->add_option("--out", options.outDir, "Folder of the plots, <case>.png")
        ->capture_default_str()
        ->check(nonEmptyPath());
    command->add_option("--threads", options.threads, "Worker threads, 0 = all hardware threads")
        ->capture_default_str()
        ->check(integerIn(0, 1024));
    command->footer("Cases: " + validationCaseNames() +
                    ". Exit status: 0 = every available case passed; 2 = a case missed its goal; "
                    "1 = user error. Every case runs with both solvers on both backends; one "
                    "that could not would be reported as not available and count as neither.\n");
    return command;
}

int runValidateCommand(const ValidateCommandOptions& options) {
    CaseOptions caseOptions;
    caseOptions.resolution = parseResolution(options.resolution).value_or(Resolution::Default);
    caseOptions.method = options.solver == "dfsph" ? PressureSolver::Dfsph : PressureSolver::Wcsph;
    caseOptions.threadCount = options.threads > 0 ? options.threads : hardwareThreadCount();
    caseOptions.plotDirectory = options.outDir;
    caseOptions.backend = options.backend == "cuda" ? Backend::Cuda : Backend::Cpu;
    if (caseOptions.backend == Backend::Cuda) requireCudaDevice();
    createOutputDirectory(options.outDir);
    const bool showProgress = !quietFromEnvironment() && isatty(STDERR_FILENO) == 1;

    std::vector<std::unique_ptr<ValidationCase>> cases;
    for (auto& c : makeValidationCases()) {
        const bool wanted =
            options.cases.empty() ||
            std::find(options.cases.begin(), options.cases.end(), c->name()) != options.cases.end();
        if (wanted) cases.push_back(std::move(c));
    }
    // Each plot is written after its case's run: a folder or device under its name fails now.
    for (const auto& c : cases)
        requireReplaceableOutput(std::filesystem::path(options.outDir) / (c->name() + ".png"));
    if (!options.json) {
        std::printf("fluidsim validate: resolution %s, solver %s, backend %s, %d threads\n",
                    options.resolution.c_str(), options.solver.c_str(), options.backend.c_str(),
                    caseOptions.threadCount);
        std::printf("%-13s %-34s %10s %10s %-2s %s\n", "case", "metric", "measured", "goal <=", "",
                    "result");
        std::fflush(stdout);
    }
    std::vector<CaseResult> results;
    int failed = 0, unavailable = 0;
    for (const auto& c : cases) {
        if (showProgress) {
            caseOptions.progress = [&](double f) {
                std::fprintf(stderr, "\r%s: %3d%%", c->name().c_str(), static_cast<int>(100 * f));
            };
        }
        results.push_back(c->run(caseOptions));
        if (showProgress) std::fprintf(stderr, "\r%*s\r", 40, "");
        const CaseResult& r = results.back();
        if (!r.available)
            ++unavailable;
        else if (!r.passed())
            ++failed;
        if (!options.json) {
            printCase(r);
            std::fflush(stdout);
        }
    }
    const int passed = static_cast<int>(results.size()) - failed - unavailable;
    if (options.json) {
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (const CaseResult& r : results) list.push_back(toJson(r));
        const nlohmann::ordered_json root = {{"resolution", options.resolution},
                                             {"solver", options.solver},
                                             {"backend", options.backend},
                                             {"threads", caseOptions.threadCount},
                                             {"cases", list},
                                             {"passed", passed},
                                             {"failed", failed},
                                             {"not_available", unavailable},
                                             {"pass", failed == 0}};
        std::cout << root.dump(2) << "\n";
    } else {
        std::printf("%d passed, %d failed, %d not available\n", passed, failed, unavailable);
    }
    return failed == 0 ? 0 : kValidateExitFailed;
}

}  // namespace fluid
