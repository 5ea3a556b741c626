#pragma once

#include <cmath>

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"

namespace fluid {

// Which kernel WCSPH measures density with and takes its pair forces' gradient of.
// Muller: Müller et al. 2003, poly6 for density and spiky's gradient for the forces (robust at a
// free surface, but the pair is inconsistent: short waves grow unless artificial viscosity damps
// them, see sph_forces.h). Wendland: Wendland's C2 kernel for both, consistent and free of the
// pairing instability (Dehnen & Aly 2012), for flows without a free surface such as the
// Taylor–Green vortex.
enum class KernelShape { Muller, Wendland };

// The smoothing kernels with support radius h: those of the shape, plus the Laplacian of Müller's
// viscosity kernel (non-negative, so viscosity only damps) whatever the shape.
struct SphKernels {
    KernelShape shape = KernelShape::Muller;
    float h = 0.0f;                       // m, support radius
    float h2 = 0.0f;                      // m²
    float poly6Coef = 0.0f;               // 315/(64π h⁹)
    float spikyCoef = 0.0f;               // 15/(π h⁶)
    float viscosityLaplacianCoef = 0.0f;  // 45/(π h⁶)
    float wendlandCoef = 0.0f;            // 21/(2π h³)

    FS_HD static SphKernels make(float supportRadius, KernelShape shape = KernelShape::Muller) {
        constexpr float pi = 3.14159265358979f;
        SphKernels k;
        k.shape = shape;
        k.h = supportRadius;
        k.h2 = supportRadius * supportRadius;
        const float h3 = k.h2 * supportRadius;
        const float h6 = h3 * h3;
        k.poly6Coef = 315.0f / (64.0f * pi * h6 * h3);
        k.spikyCoef = 15.0f / (pi * h6);
        k.viscosityLaplacianCoef = 45.0f / (pi * h6);
        k.wendlandCoef = 21.0f / (2.0f * pi * h3);
        return k;
    }
};

// W_poly6 in 1/m³ for a squared distance r2 (m²).
FS_HD inline float poly6(const SphKernels& k, float r2) {
    if (r2 >= k.h2) return 0.0f;
    const float d = k.h2 - r2;
    return k.poly6Coef * d * d * d;
}

// W_spiky in 1/m³ for a distance r (m).
FS_HD inline float spiky(const SphKernels& k, float r) {
    if (r >= k.h) return 0.0f;
    const float d = k.h - r;
    return k.spikyCoef * d * d * d;
}

// dW_spiky/dr in 1/m⁴ for a distance r (m): −3·15/(π h⁶)·(h − r)².
FS_HD inline float spikySlope(const SphKernels& k, float r) {
    if (r >= k.h) return 0.0f;
    const float d = k.h - r;
    return -3.0f * k.spikyCoef * d * d;
}

// ∇W_spiky in 1/m⁴ for r = x_i − x_j with length rLength (m). Coincident particles have no
// direction and get zero.
FS_HD inline Vec3 spikyGradient(const SphKernels& k, const Vec3& r, float rLength) {
    if (rLength >= k.h || rLength <= 1e-9f * k.h) return {};
    return r * (spikySlope(k, rLength) / rLength);
}

// ∇²W_viscosity in 1/m⁵ for a distance r (m): 45/(π h⁶)·(h − r).
FS_HD inline float viscosityLaplacian(const SphKernels& k, float r) {
    if (r >= k.h) return 0.0f;
    return k.viscosityLaplacianCoef * (k.h - r);
}

// ∫ W_poly6 dA over a plane at distance e (m) from the centre, in 1/m: (π/4)·K6·(h² − e²)⁴.
// A lattice layer of particles at spacing Δx adds about m/Δx²· this much density, which is how
// box_boundary.h models a wall as layers of fluid.
FS_HD inline float poly6PlaneIntegral(const SphKernels& k, float e) {
    if (e >= k.h || e <= -k.h) return 0.0f;
    const float q = k.h2 - e * e;
    constexpr float quarterPi = 0.785398163397448f;
    return quarterPi * k.poly6Coef * q * q * q * q;
}

// d/de of poly6PlaneIntegral in 1/m²: −2π·K6·e·(h² − e²)³.
FS_HD inline float poly6PlaneIntegralDerivative(const SphKernels& k, float e) {
    if (e >= k.h || e <= -k.h) return 0.0f;
    const float q = k.h2 - e * e;
    constexpr float twoPi = 6.28318530717959f;
    return -twoPi * k.poly6Coef * e * q * q * q;
}

// Wendland C2 in 1/m³ for a distance r (m): 21/(2π h³)·(1 − q)⁴(1 + 4q), q = r/h.
FS_HD inline float wendland(const SphKernels& k, float r) {
    const float q = r / k.h;
    if (q >= 1.0f) return 0.0f;
    const float d = 1.0f - q;
    return k.wendlandCoef * d * d * d * d * (1.0f + 4.0f * q);
}

// dW/dr of Wendland C2 in 1/m⁴: −20·21/(2π h⁴)·q(1 − q)³.
FS_HD inline float wendlandSlope(const SphKernels& k, float r) {
    const float q = r / k.h;
    if (q >= 1.0f) return 0.0f;
    const float d = 1.0f - q;
    return -20.0f * k.wendlandCoef * q * d * d * d / k.h;
}

// ∫ W_Wendland dA over a plane at distance e (m) from the centre, in 1/m:
// 2π·∫_|e|^h W(r)·r dr = 3/(2h)·(1 − q)⁵(8q² + 5q + 1), q = |e|/h.
FS_HD inline float wendlandPlaneIntegral(const SphKernels& k, float e) {
    const float q = std::fabs(e) / k.h;
    if (q >= 1.0f) return 0.0f;
    const float d = 1.0f - q;
    return 1.5f / k.h * d * d * d * d * d * (8.0f * q * q + 5.0f * q + 1.0f);
}

// The shape's density kernel in 1/m³ for a squared distance r2 (m²).
FS_HD inline float densityKernel(const SphKernels& k, float r2) {
    if (r2 >= k.h2) return 0.0f;
    return k.shape == KernelShape::Wendland ? wendland(k, std::sqrt(r2)) : poly6(k, r2);
}

// The shape's dW/dr in 1/m⁴ for the pair forces at a distance r (m): spiky's or Wendland's.
FS_HD inline float pairGradientSlope(const SphKernels& k, float r) {
    return k.shape == KernelShape::Wendland ? wendlandSlope(k, r) : spikySlope(k, r);
}

// The shape's ∇W in 1/m⁴ for the pair forces, r = x_i − x_j with length rLength (m); zero for
// coincident particles, which have no direction.
FS_HD inline Vec3 pairGradient(const SphKernels& k, const Vec3& r, float rLength) {
    if (rLength >= k.h || rLength <= 1e-9f * k.h) return {};
    return r * (pairGradientSlope(k, rLength) / rLength);
}

// The shape's density kernel integrated over a plane at distance e (m), in 1/m, and its
// derivative d/de in 1/m² (box_boundary.h's wall layers).
FS_HD inline float densityPlaneIntegral(const SphKernels& k, float e) {
    return k.shape == KernelShape::Wendland ? wendlandPlaneIntegral(k, e)
                                            : poly6PlaneIntegral(k, e);
}

FS_HD inline float densityPlaneIntegralDerivative(const SphKernels& k, float e) {
    if (k.shape != KernelShape::Wendland) return poly6PlaneIntegralDerivative(k, e);
    // d/de of 2π·∫_|e|^h W(r)·r dr.
    constexpr float twoPi = 6.28318530717959f;
    return -twoPi * e * wendland(k, std::fabs(e));
}

}  // namespace fluid
