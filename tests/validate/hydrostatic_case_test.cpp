#include <gtest/gtest.h>

#include "tests/support/run_command.h"
#include "tests/validate/case_test_support.h"

namespace fluid {
namespace {

// ci resolution: Δx = 6.25 mm, 8 x 16 x 8 = 1024 particles laid out at their hydrostatic
// density, settled 0.5 s, every particle's pressure and density averaged over the next 0.25 s
// (50 snapshots), boundary-particle walls with Adami/Band pressure extrapolation and the
// rest-lattice gradient correction (scenes/validation/hydrostatic.json). Measured (CPU dev
// machine): bottom pressure 0.12 % high, profile L2 0.45 %, max density deviation 0.61 %, while
// the bottom pressure still rings with 40 % RMS about its mean (reported, not bounded: the wall
// particles leave the column's acoustic mode undamped). Before the time means, single snapshots
// 10 ms apart aliased that ringing: 2.45 %, 3.6 %, 1.27 %. Bounds: the goals, and
// half-way to them for the profile.
TEST(HydrostaticCase, WcsphPressureProfileAtCiResolution) {
    test::TempDirectory dir("validate_hydrostatic");
    const CaseResult result = test::runCiCase("hydrostatic", PressureSolver::Wcsph, dir.path());
    ASSERT_TRUE(result.available);
    EXPECT_EQ(result.particles, 1024u);
    const double bottom = test::metricValue(result, "bottom_pressure_error");
    const double profile = test::metricValue(result, "pressure_profile_l2_error");
    const double density = test::metricValue(result, "max_density_deviation");
    std::printf("hydrostatic ci: bottom %.2f %%, profile %.2f %%, density %.3f %%\n", bottom,
                profile, density);
    EXPECT_LT(bottom, 0.5);
    EXPECT_LT(profile, 1.0);
    EXPECT_LT(density, 1.0);
    test::expectPlotWritten(result);
}

}  // namespace
}  // namespace fluid
