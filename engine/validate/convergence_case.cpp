#include "engine/validate/convergence_case.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

#include "engine/validate/hydrostatic_case.h"
#include "engine/validate/periodic_flow_cases.h"
#include "engine/validate/validation_support.h"

namespace fluid {
namespace {

// Particles per side of the Taylor–Green square, coarse to fine; the finest is that
// resolution's own Taylor–Green case.
std::array<int, 3> taylorGreenLevels(Resolution resolution) {
    switch (resolution) {
        case Resolution::Ci:
            return {16, 20, 24};
        case Resolution::Default:
            return {24, 34, 48};
        case Resolution::Fine:
            return {48, 68, 96};
    }
    return {24, 34, 48};
}

// Particles across the Poiseuille channel, coarse to fine; the finest is that resolution's own
// Poiseuille case.
std::array<int, 3> poiseuilleLevels(Resolution resolution) {
    switch (resolution) {
        case Resolution::Ci:
            return {12, 16, 20};
        case Resolution::Default:
            return {20, 28, 40};
        case Resolution::Fine:
            return {40, 56, 80};
    }
    return {20, 28, 40};
}

// Particles across the 5 cm hydrostatic column, coarse to fine. Coarser than the hydrostatic
// case's own, as the three runs together should cost about one of it.
std::array<int, 3> hydrostaticLevels(Resolution resolution) {
    switch (resolution) {
        case Resolution::Ci:
            return {4, 5, 6};
        case Resolution::Default:
            return {8, 11, 14};
        case Resolution::Fine:
            return {10, 14, 20};
    }
    return {8, 11, 14};
}

std::string millimetres(double metres) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", metres * 1000.0);
    return text;
}

// Runs one study's three levels, reporting progress within [begin, begin + share) of the case's
// bar; work grows about as (particles across)³ (2D or thin-slab particle counts times steps).
void runLevels(const std::array<int, 3>& levels, const CaseOptions& options, double begin,
               double share, const std::function<void(const CaseOptions&, int)>& runLevel) {
    double totalWork = 0.0, doneWork = 0.0;
    for (const int n : levels) totalWork += std::pow(double(n) / levels[0], 3.0);
    for (const int n : levels) {
        CaseOptions level = options;
        const double work = std::pow(double(n) / levels[0], 3.0);
        if (options.progress)
            level.progress = [&, work](double f) {
                options.progress(begin + share * (doneWork + f * work) / totalWork);
            };
        runLevel(level, n);
        doneWork += work;
    }
}

// Three resolutions of a flow whose error is the discretisation's alone (no free surface): its
// error must shrink. WCSPH: the Taylor–Green vortex's decay rate. DFSPH, which cannot hold that
// vortex (periodic_flow_cases.cpp), the Poiseuille profile instead. The hydrostatic column's
// profile is reported beside it: at 0.15–0.6 % it sits at the floor its ringing and settled
// packing leave, so it shows no trend (WCSPH at default 0.35 / 0.63 / 0.39 %; DFSPH, from its
// jittered lattice and with no-slip walls, 0.30 / 0.14 / 0.30 %: at fixed h/Δx the cubic
// spline's density bias on the settled packing, one 2 Pa offset at every depth
// (hydrostatic_case.cpp), is a floor that a finer spacing does not lower). DFSPH at default
// (CPU, 2026-12-22): Poiseuille 0.44 / 0.21 / 0.11 % at 20 / 28 / 40 across, ratio 0.25 (2.75 /
// 2.84 / 0.29 % before the calibrations of dfsph_setup.cpp and the viscous step, and 0.78 / 2.03
// / 1.08 % at fine on an H100).
class ConvergenceCase final : public ValidationCase {
  public:
    std::string name() const override { return "convergence"; }
    std::string description() const override {
        return "Error at three resolutions must shrink: Taylor-Green decay rate (WCSPH), "
               "Poiseuille profile (DFSPH, which cannot hold the vortex); the hydrostatic "
               "column's pressure-profile error at three spacings beside it";
    }
    std::string sceneFile() const override { return "taylor_green.json"; }

    CaseResult run(const CaseOptions& options) const override {
        CaseResult result = newCaseResult(*this, options);
        const auto addCost = [&result](const auto& run) {
            result.steps += run.steps;
            result.wallSeconds += run.wallSeconds;
            result.particles = std::max(result.particles, run.particles);
            result.simulatedSeconds = run.simulatedSeconds;
        };
        const bool vortex = options.method == PressureSolver::Wcsph;
        std::vector<double> flowN, flowError;
        if (vortex) {
            runLevels(taylorGreenLevels(options.resolution), options, 0.0, 0.5,
                      [&](const CaseOptions& level, int n) {
                          const TaylorGreenRun run = runTaylorGreen(level, n);
                          addCost(run);
                          flowN.push_back(n);
                          flowError.push_back(100.0 * run.decayRateError);
                          result.metrics.push_back(
                              makeMetric("taylor_green_decay_rate_error_n_" + std::to_string(n),
                                         "%", 100.0 * run.decayRateError, 0.0, true));
                      });
        } else {
            runLevels(poiseuilleLevels(options.resolution), options, 0.0, 0.5,
                      [&](const CaseOptions& level, int n) {
                          const PoiseuilleRun run = runPoiseuille(level, n);
                          addCost(run);
                          flowN.push_back(n);
                          flowError.push_back(100.0 * run.profileError);
                          result.metrics.push_back(
                              makeMetric("poiseuille_profile_l2_error_n_" + std::to_string(n), "%",
                                         100.0 * run.profileError, 0.0, true));
                      });
        }
        std::vector<double> columnN, profile, bottom;
        runLevels(
            hydrostaticLevels(options.resolution), options, 0.5, 0.5,
            [&](const CaseOptions& level, int n) {
                const double dx = kHydrostaticColumnWidth / n;
                const HydrostaticRun run = runHydrostatic(level, dx);
                addCost(run);
                columnN.push_back(n);
                profile.push_back(100.0 * run.profileError);
                bottom.push_back(100.0 * run.bottomPressureError);
                result.metrics.push_back(makeMetric("profile_l2_error_dx_" + millimetres(dx) + "mm",
                                                    "%", 100.0 * run.profileError, 0.0, true));
            });
        // Passes when the finest level's error is below the coarsest's.
        result.metrics.push_back(
            makeMetric("error_ratio_finest_to_coarsest", "", flowError[2] / flowError[0], 1.0));
        result.metrics.push_back(
            makeMetric("hydrostatic_profile_error_ratio", "", profile[2] / profile[0], 0.0, true));
        PlotSpec& plot = result.plot;
        plot.title = std::string("Convergence, ") + solverName(options.method);
        plot.xLabel = vortex ? "particles across (vortex side, column width)"
                             : "particles across (channel, column width)";
        plot.yLabel = "error (%)";
        plot.logX = true;
        plot.logY = true;
        plot.legend = LegendCorner::TopRight;
        plot.series.push_back({vortex ? "Taylor-Green decay rate" : "Poiseuille profile L2", flowN,
                               flowError, plotColor(3), true, false, MarkerShape::Circle});
        plot.series.push_back({"hydrostatic pressure profile L2", columnN, profile, plotColor(0),
                               true, false, MarkerShape::Circle});
        plot.series.push_back({"hydrostatic bottom pressure", columnN, bottom, plotColor(2), true,
                               false, MarkerShape::Square});
        writeCasePlot(result, options);
        return result;
    }
};

}  // namespace

std::unique_ptr<ValidationCase> makeConvergenceCase() {
    return std::make_unique<ConvergenceCase>();
}

}  // namespace fluid
