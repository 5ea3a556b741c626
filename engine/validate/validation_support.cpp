#include "engine/validate/validation_support.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "engine/io/output_error.h"
#include "engine/pipeline/solver_factory.h"
#include "engine/scene/scene_loader.h"
#include "sim/core/stop_request.h"
#include "sim/sph/sph_constants.h"

namespace fluid {

std::filesystem::path validationSceneDirectory() {
    if (const char* fromEnv = std::getenv("FLUIDSIM_VALIDATION_SCENE_DIR"); fromEnv != nullptr)
        return fromEnv;
    std::vector<std::filesystem::path> candidates;
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) candidates.push_back(exe.parent_path() / "scenes" / "validation");
    candidates.emplace_back(FLUIDSIM_SOURCE_VALIDATION_SCENE_DIR);
    std::string tried;
    for (const std::filesystem::path& directory : candidates) {
        if (std::filesystem::is_regular_file(directory / "dam_break.json", error)) return directory;
        tried += (tried.empty() ? "" : ", ") + directory.string();
    }
    throw InputError("no scenes/validation folder found: tried " + tried +
                     "; set FLUIDSIM_VALIDATION_SCENE_DIR");
}

const char* solverName(PressureSolver method) {
    return method == PressureSolver::Dfsph ? "dfsph" : "wcsph";
}

std::string jsonNumber(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

std::string jsonVec3(double x, double y, double z) {
    return "[" + jsonNumber(x) + "," + jsonNumber(y) + "," + jsonNumber(z) + "]";
}

SceneDesc loadValidationScene(const std::string& file, const CaseOptions& options,
                              std::vector<std::string> overrides) {
    overrides.push_back(std::string("/solver/method=\"") + solverName(options.method) + "\"");
    if (options.cflFactor) overrides.push_back("/solver/cfl=" + jsonNumber(*options.cflFactor));
    return loadScene((validationSceneDirectory() / file).string(), overrides);
}

CaseRun::CaseRun(const SphParams& params, const CaseOptions& options, double endTime)
    : m_options(options), m_endTime(endTime) {
    const auto start = std::chrono::steady_clock::now();
    FramePlan plan;
    plan.backend = options.backend;
    plan.threadCount = options.threadCount;
    m_solver = makeSolver(params, plan);
    m_wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void CaseRun::advanceTo(double t) {
    // Chunks of 10 ms keep each advance() well under maxSubstepsPerFrame at any resolution here.
    constexpr double chunk = 0.01;  // s
    const auto start = std::chrono::steady_clock::now();
    while (m_solver->time() < t - 1e-12) {
        // Ctrl-C stops the solver at its next substep (sim/core/stop_request.h): a fine case runs
        // for minutes, and its plot (validate) or the sweep's CSV (bench) is written only once
        // the run is complete.
        const double duration = std::min(chunk, t - m_solver->time());
        try {
            m_steps += m_solver->advance(duration).substeps;
        } catch (const Interrupted& stop) {
            throw Interrupted(std::string(stop.what()) + " of a run; nothing was written for it");
        }
        if (m_options.progress && m_endTime > 0.0)
            m_options.progress(std::min(1.0, m_solver->time() / m_endTime));
    }
    m_wallSeconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void CaseRun::record(CaseResult& result) {
    result.steps += m_steps;
    result.wallSeconds += m_wallSeconds;
    result.particles = std::max(result.particles, m_solver->particles().size());
    result.simulatedSeconds = std::max(result.simulatedSeconds, m_solver->time());
}

double percentile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    const auto rank =
        static_cast<std::size_t>(std::clamp(std::ceil(q * static_cast<double>(values.size())) - 1.0,
                                            0.0, static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank),
                     values.end());
    return values[rank];
}

double rootMeanSquare(const std::vector<double>& values) {
    if (values.empty()) return 0.0;
    double sum = 0.0;
    for (const double v : values) sum += v * v;
    return std::sqrt(sum / static_cast<double>(values.size()));
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
    const std::size_t n = std::min(x.size(), y.size());
    if (n < 2) return {n == 1 ? y[0] : 0.0, 0.0};
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    const double slope = sxx > 0.0 ? sxy / sxx : 0.0;
    return {my - slope * mx, slope};
}

void writeCasePlot(CaseResult& result, const CaseOptions& options) {
    if (options.plotDirectory.empty()) return;
    result.plotPath = options.plotDirectory / (result.name + ".png");
    writePlotPng(result.plotPath, result.plot);
}

Metric makeMetric(std::string name, std::string unit, double value, double threshold,
                  bool informational) {
    Metric m{std::move(name), std::move(unit), value, threshold, value <= threshold, informational};
    if (!std::isfinite(value)) m.pass = false;
    return m;
}

bool CaseResult::passed() const {
    if (!available) return false;
    return std::all_of(metrics.begin(), metrics.end(),
                       [](const Metric& m) { return m.pass || m.informational; });
}

const char* resolutionName(Resolution resolution) {
    switch (resolution) {
        case Resolution::Ci:
            return "ci";
        case Resolution::Default:
            return "default";
        case Resolution::Fine:
            return "fine";
    }
    return "default";
}

std::optional<Resolution> parseResolution(const std::string& name) {
    if (name == "ci") return Resolution::Ci;
    if (name == "default") return Resolution::Default;
    if (name == "fine") return Resolution::Fine;
    return std::nullopt;
}

CaseResult newCaseResult(const ValidationCase& validationCase, const CaseOptions& options) {
    CaseResult result;
    result.name = validationCase.name();
    result.resolution = options.resolution;
    result.solver = solverName(options.method);
    return result;
}

void layOutAtHydrostaticDensity(SphParams& p, const Vec3& blockSize) {
    if (p.method != PressureSolver::Wcsph) return;
    const SphConstants constants = deriveConstants(p);
    // Thin layers would make the automatic speed of sound (from the block height) far lower.
    p.speedOfSound = constants.speedOfSound;
    const TaitEquation& eos = constants.equationOfState;
    const double dx = p.particleSpacing;
    const double g = length(p.gravity);
    const auto layers = static_cast<int>(std::floor(blockSize.y / dx + 1e-3));
    const double layerMassPerArea = constants.particleMass / (dx * dx);  // kg/m²
    // Layer spacings from the top: the pressure at a layer's centre carries half of its own mass.
    std::vector<double> spacing(static_cast<std::size_t>(layers));
    for (int fromTop = 0; fromTop < layers; ++fromTop) {
        const double pressure = g * layerMassPerArea * (fromTop + 0.5);  // Pa
        const double base = 1.0 + (pressure - eos.backgroundPressure) / eos.stiffness;
        const double density = eos.restDensity * std::pow(std::max(base, 1.0), 1.0 / eos.exponent);
        spacing[static_cast<std::size_t>(layers - 1 - fromTop)] = dx * eos.restDensity / density;
    }
    p.fluidBlocks.clear();
    double y = 0.5 * spacing[0];
    for (int layer = 0; layer < layers; ++layer) {
        const auto k = static_cast<std::size_t>(layer);
        if (layer > 0) y += 0.5 * (spacing[k - 1] + spacing[k]);
        // A block one Δx tall holds the single lattice row at its centre.
        const Vec3 lo{0.0f, static_cast<float>(y - 0.5 * dx), 0.0f};
        const Vec3 hi{blockSize.x, static_cast<float>(y + 0.5 * dx), blockSize.z};
        p.fluidBlocks.push_back({{lo, hi}, Vec3{}});
    }
}

}  // namespace fluid
