// The solvers' per-substep observer (Solver::setSubstepObserver), behind `render --stats`.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/core/stop_request.h"
#include "sim/sph/solver.h"
#include "tests/sph/solver_test_support.h"

namespace fluid {
namespace {

class SubstepObserverTest : public ::testing::TestWithParam<PressureSolver> {};

TEST_P(SubstepObserverTest, OneReportPerSubstepWhoseStepsSumToTheFrame) {
    SphParams p = test::smallDamBreak();
    p.method = GetParam();
    auto solver = makeCpuSolver(p, 2);
    std::vector<SubstepStats> reports;
    solver->setSubstepObserver([&](const SubstepStats& s) { reports.push_back(s); });
    const double frame = 1.0 / 60.0;  // s
    for (int f = 1; f <= 2; ++f) {
        const std::size_t before = reports.size();
        const StepStats stats = solver->advance(frame);
        ASSERT_EQ(reports.size() - before, static_cast<std::size_t>(stats.substeps));
        double sum = 0.0;
        int densityIterations = 0;
        for (std::size_t k = before; k < reports.size(); ++k) {
            const SubstepStats& s = reports[k];
            sum += s.timeStep;
            densityIterations += s.densityIterations;
            EXPECT_GT(s.timeStep, 0.0);
            EXPECT_TRUE(std::isfinite(s.maxSpeed) && std::isfinite(s.maxDensityError) &&
                        std::isfinite(s.meanDensityError) && std::isfinite(s.densitySolveError) &&
                        std::isfinite(s.divergenceSolveError));
            EXPECT_LE(s.meanDensityError, s.maxDensityError);
            if (k > 0) {
                EXPECT_NEAR(s.time, reports[k - 1].time + s.timeStep, 1e-12);
            }
        }
        EXPECT_NEAR(sum, frame, 1e-12);
        EXPECT_EQ(reports.back().time, solver->time());
        EXPECT_EQ(reports.back().maxSpeed, stats.maxSpeed);
        EXPECT_EQ(reports.back().maxDensityError, stats.maxDensityError);
        EXPECT_EQ(densityIterations, stats.densityIterations);  // 0 for WCSPH
    }
    EXPECT_GT(reports.back().maxSpeed, 0.1f);  // the dam is breaking
    solver->setSubstepObserver({});
    const std::size_t stopped = reports.size();
    solver->advance(frame);
    EXPECT_EQ(reports.size(), stopped);
}

// A stop requested mid-frame (Ctrl-C: sim/core/stop_request.h) ends advance() at the next
// substep: the frame's remaining substeps are not taken.
TEST_P(SubstepObserverTest, StopRequestedDuringAFrameEndsItAtTheNextSubstep) {
    SphParams p = test::smallDamBreak();
    p.method = GetParam();
    auto solver = makeCpuSolver(p, 2);
    int substeps = 0;
    solver->setSubstepObserver([&](const SubstepStats&) {
        if (++substeps == 3) requestStop();
    });
    EXPECT_THROW(solver->advance(1.0), Interrupted);
    clearStopRequest();
    EXPECT_EQ(substeps, 3);
    EXPECT_GT(solver->time(), 0.0);
    EXPECT_LT(solver->time(), 0.1);  // s: three substeps of a 1 s frame
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, SubstepObserverTest,
                         ::testing::Values(PressureSolver::Wcsph, PressureSolver::Dfsph),
                         [](const ::testing::TestParamInfo<PressureSolver>& solver) {
                             return std::string(solver.param == PressureSolver::Dfsph ? "dfsph"
                                                                                      : "wcsph");
                         });

}  // namespace
}  // namespace fluid
