#pragma once

#include <cmath>

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"
#include "sim/sph/sph_kernels.h"
#include "sim/sph/time_step_rule.h"

namespace fluid {

// What one particle contributes to its neighbours' sums.
struct FluidSample {
    Vec3 position;          // m
    Vec3 velocity;          // m/s
    float density = 0.0f;   // kg/m³
    float pressure = 0.0f;  // Pa
};

struct ForceModel {
    SphKernels kernels;
    float particleMass = 0.0f;         // kg
    float dynamicViscosity = 0.0f;     // Pa·s, μ
    float artificialViscosity = 0.0f;  // Monaghan's α (dimensionless)
    float speedOfSound = 0.0f;         // m/s, c0 of the artificial viscosity
    bool morrisViscosity = false;      // Morris et al. 1997 instead of Müller's Laplacian
    // Morris's operator times this measures ν exactly on the rest lattice (it gives 0.92 ν there
    // at h = 2Δx uncorrected); see sph_constants.cpp.
    float viscosityCalibration = 1.0f;
};

// Morris et al. 1997 viscous acceleration factor in 1/s of a pair: multiplied by v_i − v_j it
// gives m_j·(μ_i + μ_j)/(ρ_i·ρ_j)·(r·∇W)/(r² + 0.01h²)·v_ij (r·∇W < 0, so it damps). A
// finite-difference first derivative along r: unlike ∇²W_viscosity it gets ν right to second
// order on any particle arrangement.
FS_HD inline float morrisViscosityFactor(const ForceModel& model, float neighbourMass,
                                         float densityProduct, const Vec3& gradient, const Vec3& r,
                                         float r2) {
    return neighbourMass * 2.0f * model.dynamicViscosity * model.viscosityCalibration /
           densityProduct * dot(r, gradient) / (r2 + 0.01f * model.kernels.h2);
}

// Density in kg/m³ that a neighbour at squared distance r2 (m²) adds (the kernel shape's density
// kernel: poly6 or Wendland); the particle itself counts too, with r2 = 0.
FS_HD inline float densityContribution(const ForceModel& model, float r2) {
    return model.particleMass * densityKernel(model.kernels, r2);
}

// Acceleration in m/s² that neighbour j gives particle i; r = x_i − x_j with r2 = |r|² < h².
//
// Pressure: −m·(p_i/ρ_i² + p_j/ρ_j²)·∇W, the symmetric (momentum-conserving) form of Müller's
// spiky-gradient force (∇W is pairGradient: spiky's, or Wendland's with that kernel shape). With
// density from poly6 and pressure from spiky the force is not the gradient of the elastic
// energy: on the cubic lattice ∇W_poly6 and ∇W_spiky sums point in
// opposite directions for short waves (k ≈ π/Δx·(1, 1, ½) at h = 2Δx, and for every h/Δx from
// 1.8 to 3), so those modes grow at a few hundred 1/s. Measured on the resting 0.1 × 0.3 m column
// (γ = 7, c0 = 24 m/s): without damping the energy rose 400 % within 0.2 s at any Δt (CFL 0.4
// down to 0.1), for this form and for Müller's (p_i + p_j)/(2ρ_j). Monaghan's artificial
// viscosity Π_ij = −α·c0·μ_ij/ρ̄_ij, μ_ij = h·v_ij·r/(r² + 0.01h²) for approaching pairs, damps
// them: α = 0.01 still gained 80 %, α = 0.02 was stable, the default α = 0.05 leaves margin.
// With it the column's energy never rose above its start in 2 s and it lost 5.6 % of its height
// (the ∇W_poly6 force used before: 12.8 %, as poly6's vanishing gradient let pairs cluster);
// what is left is the cubic lattice rearranging into a denser disordered packing, which uniform
// pressure drives for any central pair force.
// Viscosity: Müller's μ·m·(v_j − v_i)/(ρ_i·ρ_j)·∇²W_viscosity, symmetric and dissipative, or
// Morris's (morrisViscosityFactor).
// gradientScale: SphParams::correctKernelGradient's factor for the pair, the mean of both
// particles' (symmetric, so momentum is kept), 1 when off. viscousRate gains the pair's viscous
// coupling (see ViscousRate).
FS_HD inline Vec3 pairAcceleration(const ForceModel& model, const FluidSample& i,
                                   const FluidSample& j, const Vec3& r, float r2,
                                   float gradientScale, ViscousRate& viscousRate) {
    const float distance = std::sqrt(r2);  // m
    float pressureTerm =
        i.pressure / (i.density * i.density) + j.pressure / (j.density * j.density);
    const Vec3 relativeVelocity = i.velocity - j.velocity;  // m/s
    const float approach = dot(relativeVelocity, r);        // m²/s, < 0 when approaching
    if (approach < 0.0f) {
        const float h = model.kernels.h;
        const float mu = h * approach / (r2 + 0.01f * model.kernels.h2);  // m/s
        pressureTerm -=
            model.artificialViscosity * model.speedOfSound * mu * 2.0f / (i.density + j.density);
    }
    const Vec3 gradient = pairGradient(model.kernels, r, distance);
    const Vec3 pressure = gradient * (-model.particleMass * pressureTerm * gradientScale);
    if (model.morrisViscosity) {
        const float factor = morrisViscosityFactor(model, model.particleMass, i.density * j.density,
                                                   gradient, r, r2);
        viscousRate.add(-factor);
        return pressure + relativeVelocity * factor;
    }
    const float viscosityScale = model.dynamicViscosity * model.particleMass /
                                 (i.density * j.density) *
                                 viscosityLaplacian(model.kernels, distance);
    viscousRate.add(viscosityScale);
    return pressure + (j.velocity - i.velocity) * viscosityScale;
}

// Morris viscous acceleration in m/s² that the mirror image of neighbour j (or of i itself) behind
// a free-slip wall on `axis` at `plane` (m) gives particle i: the image has j's velocity with the
// normal component reversed, so the velocity field is continued evenly and the tangential shear
// vanishes at the wall. Without it the layers next to an analytic wall (box_boundary.h) miss the
// neighbours beyond it, and Morris's Laplacian there is 15 % short at h = 2Δx (7.7 % over the
// 4-layer Taylor–Green slab). 0 when the image is out of reach. viscousRate gains the image's
// coupling.
FS_HD inline Vec3 freeSlipMirrorViscosity(const ForceModel& model, const FluidSample& i,
                                          const FluidSample& j, int axis, float plane,
                                          ViscousRate& viscousRate) {
    Vec3 image = j.position;
    image[axis] = 2.0f * plane - image[axis];
    const Vec3 r = i.position - image;
    const float r2 = lengthSquared(r);
    if (r2 >= model.kernels.h2 || !(r2 > 0.0f)) return {};
    Vec3 imageVelocity = j.velocity;
    imageVelocity[axis] = -imageVelocity[axis];
    const Vec3 gradient = pairGradient(model.kernels, r, std::sqrt(r2));
    const float factor =
        morrisViscosityFactor(model, model.particleMass, i.density * j.density, gradient, r, r2);
    viscousRate.add(-factor);
    return (i.velocity - imageVelocity) * factor;
}

// The free-slip walls within reach h of a particle, as axis and plane (m): the walls whose
// mirror images freeSlipMirrorViscosity sums over. An image of j is never nearer than j, so no
// other wall can matter. Walls at ±∞ (periodic axes) are never within reach.
struct FreeSlipMirrors {
    int axis[6] = {};
    float plane[6] = {};  // m
    int count = 0;

    FS_HD static FreeSlipMirrors near(const Aabb& walls, const Vec3& position, float h) {
        FreeSlipMirrors mirrors;
        for (int a = 0; a < 3; ++a) {
            if (position[a] - walls.lo[a] < h) mirrors.add(a, walls.lo[a]);
            if (walls.hi[a] - position[a] < h) mirrors.add(a, walls.hi[a]);
        }
        return mirrors;
    }

    FS_HD void add(int wallAxis, float wallPlane) {
        axis[count] = wallAxis;
        plane[count++] = wallPlane;
    }
};

// Neighbour j's (or a boundary particle's) share of the trace of Σ_j V_j·(x_j − x_i) ⊗ ∇W_ij for
// particle i, with volume V (m³) and r = x_i − x_j: the trace is 3 for a full, regular
// neighbourhood of the continuous kernel (SphParams::correctKernelGradient).
FS_HD inline float gradientMomentTrace(const SphKernels& k, float volume, const Vec3& r, float r2) {
    return -volume * dot(r, pairGradient(k, r, std::sqrt(r2)));
}

// SphParams::correctKernelGradient's s_i = 3 / tr(Σ_j V_j·(x_j − x_i) ⊗ ∇W_ij) from the trace,
// capped at 1.2: a full neighbourhood needs ≈ 1.08 at most, a particle at the free surface (a
// third of its neighbours missing) would get 1.5 and be pushed out of the fluid.
FS_HD inline float gradientScaleFromTrace(float trace) {
    constexpr float maxGradientScale = 1.2f;
    return trace > 3.0f / maxGradientScale ? 3.0f / trace : maxGradientScale;
}

// Transport-velocity acceleration in m/s² (SphParams::transportVelocityPressure) that neighbour j
// gives particle i: the pressure force of a uniform pressure p_t (Pa), −m·p_t·(1/ρ_i² + 1/ρ_j²)·∇W.
// It sums to zero on a regular arrangement and moves particles towards one elsewhere.
FS_HD inline Vec3 transportPairAcceleration(const ForceModel& model, float transportPressure,
                                            const FluidSample& i, const FluidSample& j,
                                            const Vec3& r, float r2) {
    const float scale = 1.0f / (i.density * i.density) + 1.0f / (j.density * j.density);
    return pairGradient(model.kernels, r, std::sqrt(r2)) *
           (-model.particleMass * transportPressure * scale);
}

// Acceleration in m/s² that a static boundary particle of mass m_b = ρ0·V_b (kg) and pressure
// p_b (Pa, extrapolated from the fluid: wallPressure) at r = x_i − x_b gives fluid particle i.
// Pressure: the fluid pair force −m_b·(p_i/ρ_i² + p_b/ρ_i²)·∇W. A pressure mirrored from i
// (p_b = p_i) would be the same on all sides, so a side wall would add no vertical support and a
// column in a narrow tank needs a 1.5× steeper gradient; mirrored twice it pushes so hard that
// the column blows apart. Viscosity: no slip through the wall particle's velocity v_b (m/s,
// WallPressureSum::noSlipVelocity), as between fluid pairs. Monaghan's artificial viscosity as
// between fluid pairs, against the wall at rest with ρ_b = ρ_i (Akinci et al. 2012 do the same):
// without it nothing damped the fluid's layer next to a wall bouncing on it, and a settling column
// kept ringing with 17 % RMS of ρ0·g·H in its bottom pressure (2.5 % with it; default hydrostatic
// case). viscousRate gains the coupling.
FS_HD inline Vec3 boundaryPairAcceleration(const ForceModel& model, const FluidSample& i,
                                           float boundaryMass, float boundaryPressure,
                                           const Vec3& boundaryVelocity, const Vec3& r, float r2,
                                           float gradientScale, ViscousRate& viscousRate) {
    const float distance = std::sqrt(r2);  // m
    const Vec3 gradient = pairGradient(model.kernels, r, distance);
    const float densityProduct = i.density * i.density;
    float pressureTerm = (i.pressure + boundaryPressure) / densityProduct;
    const float approach = dot(i.velocity, r);  // m²/s, < 0 when approaching
    if (approach < 0.0f) {
        const float h = model.kernels.h;
        const float mu = h * approach / (r2 + 0.01f * model.kernels.h2);  // m/s
        pressureTerm -= model.artificialViscosity * model.speedOfSound * mu / i.density;
    }
    const Vec3 pressure = gradient * (-boundaryMass * pressureTerm * gradientScale);
    const Vec3 relativeVelocity = i.velocity - boundaryVelocity;  // m/s
    if (model.morrisViscosity) {
        const float factor =
            morrisViscosityFactor(model, boundaryMass, densityProduct, gradient, r, r2);
        viscousRate.add(-factor);
        return pressure + relativeVelocity * factor;
    }
    const float viscosityScale = model.dynamicViscosity * boundaryMass / densityProduct *
                                 viscosityLaplacian(model.kernels, distance);
    viscousRate.add(viscosityScale);
    return pressure - relativeVelocity * viscosityScale;
}

// Pressure and velocity sums of one boundary particle over its fluid neighbours (Adami et al.
// 2012, as in Band et al. 2018): p_b = (Σ_f p_f·W_bf + g·Σ_f ρ_f·(x_b − x_f)·W_bf) / Σ_f W_bf for
// a wall at rest under the body force g (m/s²), i.e. the fluid's pressure continued
// hydrostatically into the wall; clamped at 0 like the fluid's.
struct WallPressureSum {
    float weightedPressure = 0.0f;  // Pa/m³
    float weightedHead = 0.0f;      // Pa/m³, g·ρ_f·(x_b − x_f)·W
    Vec3 weightedVelocity;          // m/s/m³
    float weight = 0.0f;            // 1/m³

    FS_HD void add(const SphKernels& k, const Vec3& gravity, const FluidSample& f,
                   const Vec3& toBoundary, float r2) {
        const float w = densityKernel(k, r2);
        weightedPressure += f.pressure * w;
        weightedHead += dot(gravity, toBoundary) * f.density * w;
        weightedVelocity += f.velocity * w;
        weight += w;
    }

    FS_HD float pressure() const {
        if (!(weight > 0.0f)) return 0.0f;
        const float p = (weightedPressure + weightedHead) / weight;
        return p > 0.0f ? p : 0.0f;
    }

    // The no-slip velocity v_b = 2·v_wall − ṽ_b (m/s) of a wall at rest, ṽ_b = Σ_f v_f·W_bf /
    // Σ_f W_bf the fluid's velocity at x_b: the fluid's profile continued antisymmetrically, so
    // that it vanishes on the face. Morris et al.'s v_b = −(d_b/d_i)·v_i, capped at a slip
    // factor v_i − v_b ≤ 1.5·v_i against 1/d_i blowing up, did the same except for that cap: at
    // h = 2Δx the first fluid layer (Δx/2 from the face) reaches only the first wall layer
    // (Δx/2 behind it), which needs the factor 2, so the plates sheared 25 % short and the
    // Poiseuille profile slipped by 3.6 % of u_max (L2 error 4.4 % at ci).
    FS_HD Vec3 noSlipVelocity() const {
        if (!(weight > 0.0f)) return {};
        return weightedVelocity * (-1.0f / weight);
    }
};

// Total acceleration in m/s² from the summed pair accelerations, the boundary's and gravity.
FS_HD inline Vec3 particleAcceleration(const Vec3& pairSum, const Vec3& boundaryAcceleration,
                                       const Vec3& gravity) {
    return pairSum + boundaryAcceleration + gravity;
}

}  // namespace fluid
