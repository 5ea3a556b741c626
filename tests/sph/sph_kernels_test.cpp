#include "sim/sph/sph_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/sph/box_boundary.h"
#include "sim/sph/equation_of_state.h"
#include "sim/sph/time_step_rule.h"

namespace fluid {
namespace {

constexpr double pi = 3.14159265358979323846;
const SphKernels kernels = SphKernels::make(0.04f);

// ∫ W dV over the support as a radial midpoint sum, 4π r² W(r) dr.
template <class W>
double radialIntegral(W w, double h) {
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const double r = (i + 0.5) * h / n;
        sum += 4.0 * pi * r * r * w(static_cast<float>(r)) * (h / n);
    }
    return sum;
}

TEST(SphKernels, Poly6AndSpikyIntegrateToOne) {
    const double h = kernels.h;
    EXPECT_NEAR(radialIntegral([](float r) { return poly6(kernels, r * r); }, h), 1.0, 1e-3);
    EXPECT_NEAR(radialIntegral([](float r) { return spiky(kernels, r); }, h), 1.0, 1e-3);
}

TEST(SphKernels, Poly6IntegratesToOneOnACartesianGrid) {
    // A 3D midpoint sum, independent of the radial formula above.
    const int n = 80;
    const double h = kernels.h, step = 2.0 * h / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            for (int k = 0; k < n; ++k) {
                const double x = -h + (i + 0.5) * step, y = -h + (j + 0.5) * step,
                             z = -h + (k + 0.5) * step;
                sum += poly6(kernels, static_cast<float>(x * x + y * y + z * z));
            }
        }
    }
    EXPECT_NEAR(sum * step * step * step, 1.0, 1e-3);
}

TEST(SphKernels, VanishOutsideTheSupport) {
    const float h = kernels.h;
    for (const float r : {h, 1.0001f * h, 2.0f * h}) {
        EXPECT_EQ(poly6(kernels, r * r), 0.0f);
        EXPECT_EQ(spiky(kernels, r), 0.0f);
        EXPECT_EQ(viscosityLaplacian(kernels, r), 0.0f);
        EXPECT_EQ(spikyGradient(kernels, {r, 0, 0}, r), Vec3{});
        EXPECT_EQ(poly6PlaneIntegral(kernels, r), 0.0f);
        EXPECT_EQ(poly6PlaneIntegral(kernels, -r), 0.0f);
    }
}

TEST(SphKernels, SpikyGradientIsAntisymmetric) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.6f * kernels.h, 0.6f * kernels.h);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 r{u(rng), u(rng), u(rng)};
        EXPECT_EQ(spikyGradient(kernels, -r, length(r)), -spikyGradient(kernels, r, length(r)));
        // Gradients point from the neighbour back to the centre (W falls off with r).
        EXPECT_LT(dot(spikyGradient(kernels, r, length(r)), r), 0.0f);
    }
}

TEST(SphKernels, SpikyGradientStaysFiniteAndNonZeroNearTheCentre) {
    const float h = kernels.h;
    const double limit = 45.0 / (pi * std::pow(h, 4.0));  // |∇W_spiky| as r → 0
    for (const float r : {1e-3f * h, 1e-5f * h}) {
        const float magnitude = length(spikyGradient(kernels, {0, 0, r}, r));
        EXPECT_NEAR(magnitude, limit, 3e-3 * limit);
    }
}

TEST(SphKernels, ViscosityLaplacianIsTheLinearRamp) {
    const double h = kernels.h;
    for (int i = 0; i <= 100; ++i) {
        const double r = h * i / 100.0;
        const double expected = 45.0 / (pi * std::pow(h, 6.0)) * (h - r);
        const float value = viscosityLaplacian(kernels, static_cast<float>(r));
        EXPECT_GE(value, 0.0f);
        EXPECT_NEAR(value, expected, 1e-5 * 45.0 / (pi * std::pow(h, 5.0)));
    }
}

// The wall layers use the closed-form integral of poly6 over a plane; compare with a sum.
TEST(SphKernels, PlaneIntegralMatchesNumericalIntegral) {
    const double h = kernels.h;
    for (const double e : {0.0, 0.1 * h, 0.35 * h, 0.7 * h}) {
        // ∫ W dA = 2π∫_0^sqrt(h²−e²) W(sqrt(e² + ρ²))·ρ dρ
        const int n = 20000;
        const double reach = std::sqrt(h * h - e * e);
        double integral = 0.0;
        for (int i = 0; i < n; ++i) {
            const double rho = (i + 0.5) * reach / n;
            integral +=
                2.0 * pi * poly6(kernels, static_cast<float>(e * e + rho * rho)) * rho * reach / n;
        }
        const float value = poly6PlaneIntegral(kernels, static_cast<float>(e));
        EXPECT_NEAR(value, integral, 1e-4 * integral);
        EXPECT_EQ(poly6PlaneIntegral(kernels, static_cast<float>(-e)), value);
        const double eps = 1e-3 * h;
        const double slope = (poly6PlaneIntegral(kernels, static_cast<float>(e + eps)) -
                              poly6PlaneIntegral(kernels, static_cast<float>(e - eps))) /
                             (2.0 * eps);
        EXPECT_NEAR(poly6PlaneIntegralDerivative(kernels, static_cast<float>(e)), slope,
                    2e-3 / (h * h));
    }
}

const SphKernels wendlandKernels = SphKernels::make(0.06f, KernelShape::Wendland);

TEST(SphKernels, WendlandIntegratesToOneAndVanishesOutsideItsSupport) {
    const SphKernels& k = wendlandKernels;
    EXPECT_NEAR(radialIntegral([&](float r) { return wendland(k, r); }, k.h), 1.0, 1e-4);
    EXPECT_FLOAT_EQ(wendland(k, 0.0f), 21.0f / (2.0f * static_cast<float>(pi) * k.h2 * k.h));
    for (const float r : {k.h, 1.0001f * k.h, 2.0f * k.h}) {
        EXPECT_EQ(wendland(k, r), 0.0f);
        EXPECT_EQ(densityKernel(k, r * r), 0.0f);
        EXPECT_EQ(pairGradient(k, {0, r, 0}, r), Vec3{});
        EXPECT_EQ(wendlandPlaneIntegral(k, r), 0.0f);
    }
}

// The slope against a central difference of the value, and the gradient built from it: along r,
// antisymmetric, pointing back to the centre, zero at the centre (the kernel is flat there).
TEST(SphKernels, WendlandGradientIsTheDerivativeOfItsValue) {
    const SphKernels& k = wendlandKernels;
    const double scale = 21.0 / (2.0 * pi * std::pow(k.h, 4.0));  // 1/m⁴, W's size over h
    for (int i = 1; i < 100; ++i) {
        const float r = k.h * static_cast<float>(i) / 100.0f, eps = 1e-3f * k.h;
        const double difference = (double(wendland(k, r + eps)) - wendland(k, r - eps)) / (2 * eps);
        EXPECT_NEAR(wendlandSlope(k, r), difference, 2e-3 * scale) << "r/h = " << i / 100.0;
        EXPECT_LE(wendlandSlope(k, r), 0.0f);
    }
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-0.55f * k.h, 0.55f * k.h);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 r{u(rng), u(rng), u(rng)};
        const Vec3 gradient = pairGradient(k, r, length(r));
        EXPECT_EQ(pairGradient(k, -r, length(r)), -gradient);
        EXPECT_LT(dot(gradient, r), 0.0f);
        EXPECT_NEAR(length(gradient), -wendlandSlope(k, length(r)), 1e-5 * scale);
    }
    EXPECT_EQ(pairGradient(k, {}, 0.0f), Vec3{});
}

// The shape picks the density kernel, the pair gradient and the wall layers' plane integral.
TEST(SphKernels, TheShapeSelectsTheKernels) {
    const SphKernels muller = SphKernels::make(wendlandKernels.h);
    const float r = 0.4f * muller.h;
    const Vec3 offset{r, 0, 0};
    EXPECT_EQ(densityKernel(muller, r * r), poly6(muller, r * r));
    EXPECT_EQ(pairGradient(muller, offset, r), spikyGradient(muller, offset, r));
    EXPECT_EQ(densityPlaneIntegral(muller, r), poly6PlaneIntegral(muller, r));
    EXPECT_EQ(densityKernel(wendlandKernels, r * r), wendland(wendlandKernels, r));
    EXPECT_EQ(pairGradient(wendlandKernels, offset, r).x, wendlandSlope(wendlandKernels, r));
    EXPECT_EQ(densityPlaneIntegral(wendlandKernels, r), wendlandPlaneIntegral(wendlandKernels, r));
}

// The Wendland wall layers' closed form against a sum over the plane, and its derivative
// against a central difference; the layers through a point add up to 1 (∫ over all e).
TEST(SphKernels, WendlandPlaneIntegralMatchesNumericalIntegral) {
    const SphKernels& k = wendlandKernels;
    const double h = k.h;
    for (const double e : {0.0, 0.1 * h, 0.35 * h, 0.7 * h, 0.95 * h}) {
        const int n = 20000;
        const double reach = std::sqrt(h * h - e * e);
        double integral = 0.0;
        for (int i = 0; i < n; ++i) {
            const double rho = (i + 0.5) * reach / n;
            integral += 2.0 * pi * wendland(k, static_cast<float>(std::sqrt(e * e + rho * rho))) *
                        rho * reach / n;
        }
        for (const double side : {1.0, -1.0}) {
            const auto at = [&](double x) { return static_cast<float>(side * x); };
            EXPECT_NEAR(densityPlaneIntegral(k, at(e)), integral, 1e-4 / h);
            const double eps = 1e-3 * h;
            const double slope = (double(densityPlaneIntegral(k, at(e) + float(eps))) -
                                  densityPlaneIntegral(k, at(e) - float(eps))) /
                                 (2.0 * eps);
            EXPECT_NEAR(densityPlaneIntegralDerivative(k, at(e)), slope, 2e-3 / (h * h));
        }
    }
    double total = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i)
        total +=
            densityPlaneIntegral(k, static_cast<float>(-h + (i + 0.5) * 2.0 * h / n)) * 2.0 * h / n;
    EXPECT_NEAR(total, 1.0, 1e-4);
}

TEST(EquationOfState, TaitPressureIsZeroBelowRestDensity) {
    const TaitEquation eos = TaitEquation::make(1000.0f, 20.0f, 7.0f);
    EXPECT_FLOAT_EQ(eos.stiffness, 1000.0f * 400.0f / 7.0f);
    EXPECT_EQ(taitPressure(eos, 1000.0f), 0.0f);
    EXPECT_EQ(taitPressure(eos, 900.0f), 0.0f);
    EXPECT_NEAR(taitPressure(eos, 1010.0f), eos.stiffness * (std::pow(1.01, 7.0) - 1.0), 0.05);
}

TEST(EquationOfState, NegativePressureKeepsTheTensionBelowRestDensity) {
    TaitEquation eos = TaitEquation::make(1000.0f, 20.0f, 7.0f);
    eos.negativePressure = true;
    EXPECT_EQ(taitPressure(eos, 1000.0f), 0.0f);
    EXPECT_NEAR(taitPressure(eos, 990.0f), eos.stiffness * (std::pow(0.99, 7.0) - 1.0), 0.05);
    EXPECT_LT(taitPressure(eos, 990.0f), 0.0f);
    EXPECT_NEAR(taitPressure(eos, 1010.0f), eos.stiffness * (std::pow(1.01, 7.0) - 1.0), 0.05);
}

TEST(TimeStepRule, TakesTheTightestLimit) {
    TimeStepRule rule;
    rule.cflFactor = 0.4f;
    rule.smoothingRadius = 0.02f;
    rule.speedOfSound = 20.0f;
    rule.viscousTimeStep = 10.0f;
    rule.maxTimeStep = 1.0f;
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 0.0f, 0.0f, 0.0f), 0.4f * 0.02f / 20.0f);  // CFL
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 5.0f, 0.0f, 0.0f), 0.4f * 0.02f / 25.0f);
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 0.0f, 1e6f, 0.0f),
                    0.25f * std::sqrt(0.02f / 1e6f));                      // force
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 0.0f, 0.0f, 2e4f), 1.0f / 2e4f);  // viscous rate
    rule.viscousTimeStep = 1e-5f;
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 0.0f, 0.0f, 0.0f), 1e-5f);  // the lattice's viscous step
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 0.0f, 0.0f, 2e4f), 1e-5f);
    rule.maxTimeStep = 1e-6f;
    EXPECT_FLOAT_EQ(stableTimeStep(rule, 0.0f, 0.0f, 0.0f), 1e-6f);
}

TEST(BoxBoundary, ClampsAndRemovesNormalVelocity) {
    BoxBoundary box{{{0, 0, 0}, {1, 1, 1}}, 0.01f, 0.0f};
    Vec3 x{-0.2f, 0.5f, 1.3f}, v{-1.0f, 2.0f, 3.0f};
    collideWithBox(box, x, v);
    EXPECT_EQ(x, (Vec3{0.01f, 0.5f, 0.99f}));
    EXPECT_EQ(v, (Vec3{0.0f, 2.0f, 0.0f}));
    box.restitution = 0.5f;
    x = {0.5f, -0.1f, 0.5f};
    v = {0.0f, -2.0f, 0.0f};
    collideWithBox(box, x, v);
    EXPECT_EQ(v, (Vec3{0.0f, 1.0f, 0.0f}));
    // Moving away from the wall already: the velocity is kept.
    x = {0.5f, -0.1f, 0.5f};
    v = {0.0f, 2.0f, 0.0f};
    collideWithBox(box, x, v);
    EXPECT_EQ(v, (Vec3{0.0f, 2.0f, 0.0f}));
}

TEST(BoxBoundary, WallDensityAndForce) {
    // Layers at the test kernel's Δx = h/2, normalized as deriveConstants does.
    BoxBoundary box{{{0, 0, 0}, {1, 1, 1}}, 0.0f, 0.0f, 0.5f * kernels.h, 1.0f};
    box.layerNormalization = 0.0f;
    for (const float n : {-1.0f, 0.0f, 1.0f}) {
        box.layerNormalization +=
            box.layerSpacing * poly6PlaneIntegral(kernels, n * box.layerSpacing);
    }
    const Vec3 middle{0.5f, 0.5f, 0.5f};
    EXPECT_EQ(boxWallDensity(box, kernels, 1000.0f, middle), 0.0f);
    // Touching a wall, about half the kernel is behind it (layers at Δx/2 and 3Δx/2).
    EXPECT_NEAR(boxWallDensity(box, kernels, 1000.0f, {0.5f, 0.0f, 0.5f}), 500.0f, 5.0f);
    // A corner sees about 1 − (1/2)³ of its kernel beyond the walls, not 3 × 1/2.
    EXPECT_NEAR(boxWallDensity(box, kernels, 1000.0f, {0, 0, 0}), 875.0f, 5.0f);
    const Vec3 nearFloor{0.5f, 0.3f * kernels.h, 0.5f};
    const Vec3 push = boxWallPressureAcceleration(box, kernels, 1000.0f, nearFloor, 1e4f, 1000.0f);
    EXPECT_GT(push.y, 0.0f);
    EXPECT_EQ(push.x, 0.0f);
    EXPECT_EQ(push.z, 0.0f);
    EXPECT_EQ(boxWallPressureAcceleration(box, kernels, 1000.0f, nearFloor, 0.0f, 1000.0f), Vec3{});
    // The force is −(p/ρ²)·∇ρ_wall: compare with a difference of the wall density.
    const float eps = 1e-3f * kernels.h;
    const float slope = (boxWallDensity(box, kernels, 1000.0f, nearFloor + Vec3{0, eps, 0}) -
                         boxWallDensity(box, kernels, 1000.0f, nearFloor - Vec3{0, eps, 0})) /
                        (2.0f * eps);
    EXPECT_NEAR(push.y, -1e4f / (1000.0f * 1000.0f) * slope, 2e-3f * push.y);
}

}  // namespace
}  // namespace fluid
