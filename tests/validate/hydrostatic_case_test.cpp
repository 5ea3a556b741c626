#include <gtest/gtest.h>

#include "tests/support/run_command.h"
#include "tests/validate/case_test_support.h"

namespace fluid {
namespace {

// ci resolution: Δx = 6.25 mm, 8 x 16 x 8 = 1024 particles laid out at their hydrostatic
// density, settled 0.5 s, every particle's pressure and density averaged over the next 0.25 s
// (50 snapshots), boundary-particle walls with Adami/Band pressure extrapolation, artificial
// viscosity against them, and the per-particle gradient renormalisation
// (scenes/validation/hydrostatic.json), Adami's no-slip wall velocity. Measured (CPU dev
// machine): bottom pressure 0.24 % high, profile L2 0.35 %, max density deviation 0.64 %, bottom
// pressure ringing 4.9 % RMS about its mean. Without artificial viscosity at the walls nothing
// damped the bottom layer bouncing on the wall and the ringing stayed at 40 % RMS; with the
// rest-lattice gradient scale instead of the per-particle one the settled (disordered) column's
// profile was 2.1 % too steep. Bounds: the goals, the profile's with room left, and the
// ringing well below the undamped 40 %.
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
    EXPECT_LT(bottom, 0.5);
    EXPECT_LT(profile, 1.5);
    EXPECT_LT(density, 1.0);
    EXPECT_LT(ringing, 12.0);
    test::expectPlotWritten(result);
}

// The same column with DFSPH at ci resolution (Δx = 6.25 mm, 1024 particles), the walls'
// boundary particles carrying pressure (sim/sph/dfsph_math.h). Measured (CPU dev machine, 2
// cores): bottom pressure 3.4 % off, profile L2 3.1 %, max density deviation 0.053 %, ringing
// 11 % RMS; with Akinci's wall term alone the wall layer carried twice the physical pressure:
// bottom 37 %, profile 35 %. Bounds: the density goal of the issue, the pressure with room left.
TEST(HydrostaticCase, DfsphPressureProfileAtCiResolution) {
    test::TempDirectory dir("validate_hydrostatic_dfsph");
    const CaseResult result = test::runCiCase("hydrostatic", PressureSolver::Dfsph, dir.path());
    ASSERT_TRUE(result.available);
    EXPECT_EQ(result.particles, 1024u);
    const double bottom = test::metricValue(result, "bottom_pressure_error");
    const double profile = test::metricValue(result, "pressure_profile_l2_error");
    const double density = test::metricValue(result, "max_density_deviation");
    const double ringing = test::metricValue(result, "bottom_pressure_oscillation_rms");
    std::printf(
        "hydrostatic ci dfsph: bottom %.2f %%, profile %.2f %%, density %.3f %%, ringing %.1f "
        "%%\n",
        bottom, profile, density, ringing);
    EXPECT_LT(bottom, 6.0);
    EXPECT_LT(profile, 6.0);
    EXPECT_LT(density, 0.1);
    EXPECT_LT(ringing, 20.0);
}

}  // namespace
}  // namespace fluid
