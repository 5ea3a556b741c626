#include <gtest/gtest.h>

#include "tests/support/run_command.h"
#include "tests/validate/case_test_support.h"

namespace fluid {
namespace {

// ci resolution: Δx = 6.25 mm, 8 x 16 x 8 = 1024 particles laid out at their hydrostatic
// density, settled 0.5 s, every particle's pressure and density averaged over the next 0.25 s
// (50 snapshots), boundary-particle walls with Adami/Band pressure extrapolation, artificial
// viscosity against them, and the rest-lattice gradient correction
// (scenes/validation/hydrostatic.json). Measured (CPU dev machine): bottom pressure 1.67 % high,
// profile L2 2.1 %, max density deviation 1.0 %, bottom pressure ringing 9.4 % RMS about its
// mean. Without artificial viscosity at the walls nothing damped the bottom layer bouncing on
// the wall and the ringing stayed at 40 % RMS; the bound on it guards that. The others: what ci
// measures, with room (the goals are for the default resolution).
TEST(HydrostaticCase, WcsphPressureProfileAtCiResolution) {
    test::TempDirectory dir("validate_hydrostatic");
    const CaseResult result = test::runCiCase("hydrostatic", PressureSolver::Wcsph, dir.path());
    ASSERT_TRUE(result.available);
    EXPECT_EQ(result.particles, 1024u);
    const double bottom = test::metricValue(result, "bottom_pressure_error");
    const double profile = test::metricValue(result, "pressure_profile_l2_error");
    const double density = test::metricValue(result, "max_density_deviation");
    const double ringing = test::metricValue(result, "bottom_pressure_oscillation_rms");
    std::printf(
        "hydrostatic ci: bottom %.2f %%, profile %.2f %%, density %.3f %%, ringing %.1f %%\n",
        bottom, profile, density, ringing);
    EXPECT_LT(bottom, 2.5);
    EXPECT_LT(profile, 3.0);
    EXPECT_LT(density, 1.5);
    EXPECT_LT(ringing, 15.0);
    test::expectPlotWritten(result);
}

}  // namespace
}  // namespace fluid
