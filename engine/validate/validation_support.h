#pragma once

// What the validation cases share: finding and loading their scenes, running a solver with
// step counting and progress, small statistics.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/scene/scene_desc.h"
#include "engine/validate/validation_case.h"
#include "sim/sph/solver.h"

namespace fluid {

// Where scenes/validation is: $FLUIDSIM_VALIDATION_SCENE_DIR, else <exe dir>/scenes/validation
// (a bundle), else the source tree's. Throws InputError naming the folders tried.
std::filesystem::path validationSceneDirectory();

// Loads scenes/validation/<file> through the normal scene loader, with `overrides` ("--set"
// assignments) and the solver choice and CFL factor of `options` applied before validation.
SceneDesc loadValidationScene(const std::string& file, const CaseOptions& options,
                              std::vector<std::string> overrides = {});

const char* solverName(PressureSolver method);

// Numbers for --set overrides, with all 9 significant digits a float keeps.
std::string jsonNumber(double value);
std::string jsonVec3(double x, double y, double z);

// A solver that counts its substeps and wall time, and reports progress towards an end time.
class CaseRun {
  public:
    CaseRun(const SphParams& params, const CaseOptions& options, double endTime);
    // Advances to simulated time t (s) in chunks short enough for maxSubstepsPerFrame.
    void advanceTo(double t);
    Solver& solver() { return *m_solver; }
    const ParticleState& particles() { return m_solver->particles(); }
    long long steps() const { return m_steps; }
    double wallSeconds() const { return m_wallSeconds; }
    // Copies steps, wall time, particle count and simulated time into `result`.
    void record(CaseResult& result);

  private:
    std::unique_ptr<Solver> m_solver;
    const CaseOptions& m_options;
    double m_endTime;
    long long m_steps = 0;
    double m_wallSeconds = 0.0;
};

// Replaces the fluid with one block from the origin to blockSize (gravity along −y), laid out
// layer by layer, each compressed to the density the equation of state needs for the weight above
// it, so that WCSPH starts at rest near equilibrium (as DualSPHysics initialises hydrostatic
// density). Started at ρ0 everywhere, a column falls onto its bottom and rings with the whole
// hydrostatic pressure as amplitude, which a water-like viscosity hardly damps (hydrostatic case at
// default resolution: ±50 % of ρ0·g·H left at 0.6 s). DFSPH keeps ρ0 at any depth: left alone.
void layOutAtHydrostaticDensity(SphParams& params, const Vec3& blockSize);

// A result named after the case, with the resolution and solver of this run.
CaseResult newCaseResult(const ValidationCase& validationCase, const CaseOptions& options);

// Copies one run's size and cost (particles, steps, simulated and wall seconds) into result.
template <class Run>
void recordRunCost(CaseResult& result, const Run& run) {
    result.particles = run.particles;
    result.steps = run.steps;
    result.wallSeconds = run.wallSeconds;
    result.simulatedSeconds = run.simulatedSeconds;
}

// The value below which a fraction q (0..1) of `values` lies (nearest rank; sorts a copy).
double percentile(std::vector<double> values, double q);

// √(mean of squares); 0 for an empty list.
double rootMeanSquare(const std::vector<double>& values);

// Least-squares line y = intercept + slope·x.
struct LineFit {
    double intercept = 0.0;
    double slope = 0.0;
};
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y);

// Writes result.plot to options.plotDirectory/<name>.png (when a directory is set) and fills
// result.plotPath.
void writeCasePlot(CaseResult& result, const CaseOptions& options);

}  // namespace fluid
