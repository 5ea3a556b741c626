#include <gtest/gtest.h>

#include <vector>

#include "engine/validate/validation_support.h"
#include "tests/support/run_command.h"
#include "tests/validate/case_test_support.h"

namespace fluid {
namespace {

// ci resolution, DFSPH: 24 x 24 columns x 10 layers periodic in z (5 760 particles), t = 0..1 s,
// the cubic spline at h = 3Δx, the closed domain's solves (DfsphModel::closedDomain) and the
// transport velocity (periodic_flow_cases.cpp). Measured (CPU dev machine): mode decay rate
// 0.89 %, velocity noise 5.2 % of the mode at 1 s (default: 0.37 % and 0.86 %). Held to the
// issue's goal of 2 %; the noise to 10 % (without the corrected gradient it was 16 %, the decay
// rate 28 % off).
TEST(PeriodicCases, DfsphTaylorGreenDecayRateAtCiResolution) {
    test::TempDirectory dir("validate_taylor_green_dfsph");
    const CaseResult result = test::runCiCase("taylor_green", PressureSolver::Dfsph, dir.path());
    ASSERT_TRUE(result.available) << result.note;
    std::printf("taylor_green ci, DFSPH: decay rate error %.2f %%, velocity noise %.2f %%\n",
                test::metricValue(result, "decay_rate_error"),
                test::metricValue(result, "velocity_noise_rms_at_end"));
    EXPECT_LT(test::metricValue(result, "decay_rate_error"), 2.0);
    EXPECT_LT(test::metricValue(result, "velocity_noise_rms_at_end"), 10.0);
    test::expectPlotWritten(result);
}

// ci resolution: 24 x 24 columns x 4 layers (2 304 particles), t = 0..1 s, as taylor_green.json
// sets it up: Wendland kernel at h = 3Δx, planar motion, negative pressure, Morris viscosity with
// free-slip wall images, the transport velocity and the vortex's pressure at t = 0. Measured (CPU
// dev machine): mode decay rate 1.05 %, maximum speed 4.2 % (default: 0.29 % and 4.5 %). Held to
// the goal of 2 %. (With Müller's kernels at h = 2Δx, clamped and free in z, it was
// 10.4 % and 6.8 %.)
TEST(PeriodicCases, TaylorGreenDecayRateAtCiResolution) {
    test::TempDirectory dir("validate_taylor_green");
    const CaseResult result = test::runCiCase("taylor_green", PressureSolver::Wcsph, dir.path());
    ASSERT_TRUE(result.available);
    std::printf("taylor_green ci: decay rate error %.2f %%, max speed %.2f %%\n",
                test::metricValue(result, "decay_rate_error"),
                test::metricValue(result, "max_speed_decay_rate_error"));
    EXPECT_LT(test::metricValue(result, "decay_rate_error"), 2.0);
    EXPECT_LT(test::metricValue(result, "max_speed_decay_rate_error"), 7.0);
    test::expectPlotWritten(result);
}

// The transport velocity sums in cell order like the other forces, so the thread count cannot
// change a bit of the result.
TEST(PeriodicCases, TaylorGreenIsIdenticalOnTwoThreads) {
    const CaseResult one = test::runCiCase("taylor_green", PressureSolver::Wcsph, {});
    CaseOptions options;
    options.resolution = Resolution::Ci;
    options.threadCount = 2;
    options.plotDirectory.clear();
    CaseResult two;
    for (const auto& c : makeValidationCases())
        if (c->name() == "taylor_green") two = c->run(options);
    ASSERT_EQ(one.metrics.size(), two.metrics.size());
    for (std::size_t m = 0; m < one.metrics.size(); ++m)
        EXPECT_EQ(one.metrics[m].value, two.metrics[m].value) << one.metrics[m].name;
    EXPECT_EQ(one.steps, two.steps);
}

// ci resolution: 20 particles across the channel, 10 along it, 7 layers in z (periodic; 1400
// particles), no-slip boundary-particle plates, Morris viscosity. Measured L2 error 1.6 % (CPU dev
// machine; 4.4 % with Morris's capped wall velocity extrapolation, 908 % with the old free-slip
// walls). Held to the goal of 2 %.
TEST(PeriodicCases, PoiseuilleProfileAtCiResolution) {
    test::TempDirectory dir("validate_poiseuille");
    const CaseResult result = test::runCiCase("poiseuille", PressureSolver::Wcsph, dir.path());
    ASSERT_TRUE(result.available);
    std::printf("poiseuille ci: L2 error %.2f %%\n", test::metricValue(result, "profile_l2_error"));
    EXPECT_LT(test::metricValue(result, "profile_l2_error"), 2.0);
    EXPECT_TRUE(result.note.empty()) << result.note;
    test::expectPlotWritten(result);
}

// The same channel with DFSPH: no-slip boundary particles, Müller's viscosity calibrated on the
// lattice's sliding layers (the one DFSPH has), the mass on its densest shear since the fluid
// fills the channel (dfsph_setup.cpp). Measured L2 error 0.44 % at ci, 0.11 % at default (CPU dev
// machine; 2.75 % and 0.29 % before those calibrations and the viscous step), held to 1 %.
TEST(PeriodicCases, DfsphPoiseuilleProfileAtCiResolution) {
    test::TempDirectory dir("validate_poiseuille_dfsph");
    const CaseResult result = test::runCiCase("poiseuille", PressureSolver::Dfsph, dir.path());
    ASSERT_TRUE(result.available);
    std::printf("poiseuille ci, DFSPH: L2 error %.2f %%\n",
                test::metricValue(result, "profile_l2_error"));
    EXPECT_LT(test::metricValue(result, "profile_l2_error"), 1.0);
    EXPECT_TRUE(result.note.empty()) << result.note;
    test::expectPlotWritten(result);
}

// ci resolution. Taylor–Green at 16, 20 and 24 particles per side: decay-rate errors 18.3, 8.2
// and 1.05 % (CPU dev machine), so the case passes (finest below coarsest) with room; its
// default levels (24, 34, 48) measured 1.05, 0.63 and 0.29 %. The hydrostatic column beside it at
// Δx = 12.5, 10 and 8.3 mm (128 to 432 particles; Wendland kernel at h = 3Δx): profile errors
// 1.28, 0.59 and 0.43 % (with Müller's kernels at h = 2Δx 1.15, 1.14 and 0.86 %, no trend), so
// only their size is checked: each within 3 %.
TEST(ConvergenceCase, TaylorGreenErrorShrinksAndColumnStaysSmall) {
    test::TempDirectory dir("validate_convergence");
    const CaseResult result = test::runCiCase("convergence", PressureSolver::Wcsph, dir.path());
    std::vector<double> vortex;
    for (const Metric& m : result.metrics) {
        std::printf("%s %.3f\n", m.name.c_str(), m.value);
        if (m.name.rfind("profile_l2_error_dx_", 0) == 0) {
            EXPECT_LT(m.value, 3.0) << m.name;
        }
        if (m.name.rfind("taylor_green_decay_rate_error_n_", 0) == 0) vortex.push_back(m.value);
    }
    ASSERT_EQ(vortex.size(), 3u);
    EXPECT_LT(vortex[2], 0.8 * vortex[0]);
    EXPECT_LT(test::metricValue(result, "error_ratio_finest_to_coarsest"), 1.0);
    EXPECT_TRUE(result.passed());
    test::expectPlotWritten(result);
}

// ci resolution, DFSPH: Poiseuille at 12, 16 and 20 particles across (672 to 1 400 particles):
// profile errors 1.26, 0.70 and 0.44 % (CPU dev machine), so the gate (finest below coarsest)
// passes with a ratio of 0.35 (0.69 before the calibrations of dfsph_setup.cpp and the viscous
// step, from 4.00, 2.59 and 2.75 %).
TEST(ConvergenceCase, DfsphPoiseuilleErrorShrinks) {
    test::TempDirectory dir("validate_convergence_dfsph");
    const CaseResult result = test::runCiCase("convergence", PressureSolver::Dfsph, dir.path());
    std::vector<double> channel;
    for (const Metric& m : result.metrics) {
        std::printf("%s %.3f\n", m.name.c_str(), m.value);
        if (m.name.rfind("profile_l2_error_dx_", 0) == 0) {
            EXPECT_LT(m.value, 1.0) << m.name;
        }
        if (m.name.rfind("poiseuille_profile_l2_error_n_", 0) == 0) channel.push_back(m.value);
    }
    ASSERT_EQ(channel.size(), 3u);
    EXPECT_LT(channel[2], 0.85 * channel[0]);
    EXPECT_TRUE(result.passed());
    test::expectPlotWritten(result);
}

}  // namespace
}  // namespace fluid
