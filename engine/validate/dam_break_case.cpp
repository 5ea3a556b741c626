#include "engine/validate/dam_break_case.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/validate/validation_support.h"

namespace fluid {
namespace {

constexpr double kGravity = 9.81;        // m/s², the scene's |g|
constexpr double kTankLengthRatio = 16;  // tank length / a: the front reaches 14 a at T = 9.2
constexpr double kTankHeightRatio = 3;   // tank height / a
constexpr int kSlabLayers = 4;           // particle layers in z (walls on both sides)
// The front is the 99th-percentile x of particles within this many Δx of the floor (the
// percentile ignores the odd droplet ahead of the surge), plus Δx/2, the particle's own extent.
constexpr double kFloorBandLayers = 3.0;
constexpr double kFrontPercentile = 0.99;
constexpr double kEarlyTimeLimit = 3.0;  // T of the goal
constexpr double kMaxReleaseLagT = 0.5;  // the largest release lag tried, in T
constexpr double kReleaseLagStepT = 0.005;

double frontPosition(const ParticleState& s, double spacing) {
    std::vector<double> xs;
    for (const Vec3& p : s.position)
        if (p.y < kFloorBandLayers * spacing) xs.push_back(p.x);
    return percentile(xs, kFrontPercentile) + 0.5 * spacing;
}

// Z/a of the sorted curve at T by linear interpolation; Z/a = 1 (the column at rest) before it.
double frontAt(const std::vector<FrontSample>& curve, double T) {
    const auto after = std::lower_bound(curve.begin(), curve.end(), T,
                                        [](const FrontSample& s, double t) { return s.T < t; });
    if (after == curve.begin()) return T <= 0.0 ? 1.0 : after->zOverA;
    if (after == curve.end()) return curve.back().zOverA;
    const FrontSample& before = *(after - 1);
    const double w = (T - before.T) / (after->T - before.T);
    return before.zOverA + w * (after->zOverA - before.zOverA);
}

// Fits DamBreakRun::releaseLagT over the reference points with T ≤ kEarlyTimeLimit.
void fitReleaseLag(DamBreakRun& run) {
    std::vector<FrontSample> curve = run.simulated;
    curve.insert(curve.end(), run.atReference.begin(), run.atReference.end());
    std::sort(curve.begin(), curve.end(),
              [](const FrontSample& a, const FrontSample& b) { return a.T < b.T; });
    run.rmsErrorEarlyLagged = run.rmsErrorEarly;
    run.releaseLagT = 0.0;
    for (int k = 1; k * kReleaseLagStepT <= kMaxReleaseLagT; ++k) {
        const double lag = k * kReleaseLagStepT;
        std::vector<double> errors;
        for (const FrontSample& r : martinMoyceFront()) {
            if (r.T > kEarlyTimeLimit) continue;
            errors.push_back((frontAt(curve, r.T - lag) - r.zOverA) / r.zOverA);
        }
        const double rms = rootMeanSquare(errors);
        if (rms < run.rmsErrorEarlyLagged) {
            run.rmsErrorEarlyLagged = rms;
            run.releaseLagT = lag;
        }
    }
}

std::string lagText(double lagT) {
    char text[16];
    std::snprintf(text, sizeof text, "%.3f", lagT);
    return text;
}

// Early limits: the 5 % (default) and 3 % (fine); ci is coarse (a/Δx = 10) and is held to
// what it measurably reaches.
double earlyThreshold(Resolution resolution) {
    switch (resolution) {
        case Resolution::Ci:
            return 0.10;
        case Resolution::Default:
            return 0.05;
        case Resolution::Fine:
            return 0.03;
    }
    return 0.05;
}

class DamBreakCase final : public ValidationCase {
  public:
    std::string name() const override { return "dam_break"; }
    std::string description() const override {
        return "Column a x 2a (a = 2.25 in) collapses in a thin slab; surge front Z/a vs "
               "Martin & Moyce (1952). The column is released at once, the experiment's was not: "
               "the front leads it early, and release_lag_T (informational) is the delay in T "
               "that fits best";
    }
    std::string sceneFile() const override { return "dam_break.json"; }

    CaseResult run(const CaseOptions& options) const override {
        const DamBreakRun run = runDamBreak(options, damBreakCellsPerWidth(options.resolution));
        CaseResult result = newCaseResult(*this, options);
        recordRunCost(result, run);
        result.metrics.push_back(makeMetric("rms_rel_error_T_le_3", "%", 100.0 * run.rmsErrorEarly,
                                            100.0 * earlyThreshold(options.resolution)));
        result.metrics.push_back(
            makeMetric("rms_rel_error_all", "%", 100.0 * run.rmsErrorAll, 0.0, true));
        result.metrics.push_back(makeMetric("rms_rel_error_T_le_3_release_lag_fitted", "%",
                                            100.0 * run.rmsErrorEarlyLagged, 0.0, true));
        result.metrics.push_back(makeMetric("release_lag_T", "", run.releaseLagT, 0.0, true));

        PlotSpec& plot = result.plot;
        plot.title = std::string("Dam break surge front, ") + solverName(options.method) + ", " +
                     std::to_string(run.particles) + " particles";
        plot.xLabel = "T = t sqrt(2g/a)";
        plot.yLabel = "Z/a";
        PlotSeries simulated{"simulation", {}, {}, plotColor(0), true, false, std::nullopt};
        for (const FrontSample& s : run.simulated) {
            simulated.x.push_back(s.T);
            simulated.y.push_back(s.zOverA);
        }
        PlotSeries reference{"Martin and Moyce 1952", {}, {}, plotColor(1), false, false,
                             MarkerShape::Circle};
        for (const FrontSample& s : martinMoyceFront()) {
            reference.x.push_back(s.T);
            reference.y.push_back(s.zOverA);
        }
        PlotSeries lagged{"simulation, release lag dT = " + lagText(run.releaseLagT),
                          {},
                          {},
                          plotColor(2),
                          true,
                          false,
                          std::nullopt};
        for (const FrontSample& s : run.simulated) {
            lagged.x.push_back(s.T + run.releaseLagT);
            lagged.y.push_back(s.zOverA);
        }
        plot.series = {simulated, lagged, reference};
        writeCasePlot(result, options);
        return result;
    }
};

}  // namespace

const std::vector<FrontSample>& martinMoyceFront() {
    static const std::vector<FrontSample> kPoints = {
        {0.832, 1.217}, {1.219, 1.474},  {1.997, 2.292},  {2.547, 2.995},  {3.345, 4.134},
        {4.034, 4.944}, {4.418, 5.881},  {5.091, 6.980},  {5.685, 7.945},  {6.306, 8.966},
        {6.822, 9.986}, {7.439, 10.963}, {8.031, 11.977}, {8.633, 13.005}, {9.237, 13.970}};
    return kPoints;
}

int damBreakCellsPerWidth(Resolution resolution) {
    switch (resolution) {
        case Resolution::Ci:
            return 10;
        case Resolution::Default:
            return 20;
        case Resolution::Fine:
            return 40;
    }
    return 20;
}

DamBreakRun runDamBreak(const CaseOptions& options, int cellsPerWidth, double lastT) {
    const double a = kDamColumnWidth;
    const double dx = a / cellsPerWidth;    // m
    const double depth = kSlabLayers * dx;  // m
    const SceneDesc scene = loadValidationScene(
        "dam_break.json", options,
        {"/solver/spacing=" + jsonNumber(dx),
         "/domain/max=" + jsonVec3(kTankLengthRatio * a, kTankHeightRatio * a, depth),
         "/fluid/0/max=" + jsonVec3(a, 2.0 * a, depth)});

    const double timeScale = std::sqrt(2.0 * kGravity / a);  // 1/s, T = t·timeScale
    SphParams params = scene.sph;
    // Released from rest at its hydrostatic density: started uncompressed, the column first falls
    // onto the floor and the pressure overshoot at its foot shoots the front out early.
    layOutAtHydrostaticDensity(params, Vec3{static_cast<float>(a), static_cast<float>(2.0 * a),
                                            static_cast<float>(depth)});
    DamBreakRun run;
    CaseRun solver(params, options, lastT / timeScale);
    const double spacing = params.particleSpacing;

    std::vector<double> earlyErrors, allErrors;
    std::size_t nextReference = 0;
    const std::vector<FrontSample>& reference = martinMoyceFront();
    // Dense samples every 0.1 in T, with the reference times slotted in between.
    for (double denseT = 0.0;;) {
        const bool referenceNext =
            nextReference < reference.size() && reference[nextReference].T <= denseT;
        const double T = referenceNext ? reference[nextReference].T : denseT;
        if (T > lastT) break;
        solver.advanceTo(T / timeScale);
        const FrontSample sample{T, frontPosition(solver.particles(), spacing) / a};
        if (referenceNext) {
            run.atReference.push_back(sample);
            const double error =
                (sample.zOverA - reference[nextReference].zOverA) / reference[nextReference].zOverA;
            allErrors.push_back(error);
            if (T <= kEarlyTimeLimit) earlyErrors.push_back(error);
            ++nextReference;
        } else {
            run.simulated.push_back(sample);
            denseT += 0.1;
        }
    }
    run.rmsErrorEarly = rootMeanSquare(earlyErrors);
    run.rmsErrorAll = rootMeanSquare(allErrors);
    fitReleaseLag(run);
    run.particles = solver.particles().size();
    run.steps = solver.steps();
    run.wallSeconds = solver.wallSeconds();
    run.simulatedSeconds = solver.solver().time();
    return run;
}

std::unique_ptr<ValidationCase> makeDamBreakCase() {
    return std::make_unique<DamBreakCase>();
}

}  // namespace fluid
