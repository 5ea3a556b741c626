#pragma once

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"
#include "sim/sph/sph_kernels.h"

namespace fluid {

// The solid box around the fluid. Its walls act twice: rest-density fluid behind each wall adds
// density, and the matching pressure force, to particles within h of it (so the first layer is
// not squeezed against it), and a position clamp catches whatever still gets through.
// Behind the wall the initial lattice goes on as layers Δx apart, each layer smeared over its
// plane: a resting lattice particle next to a wall then has ρ0 to 0.3 % (a continuous half space
// gave the first layer 2.6 % too much, which pushed it off the wall). Accuracy-grade boundaries
// (Akinci et al. 2012 particles) would replace the first part.
struct BoxBoundary {
    Aabb walls;                       // m
    float margin = 0.0f;              // m, particles are kept this far inside the walls
    float restitution = 0.0f;         // fraction of the normal velocity kept after a hit (0..1)
    float layerSpacing = 0.0f;        // m, Δx of the fluid layers behind the walls
    float layerNormalization = 1.0f;  // Σ_n Δx·∫W dA over layers nΔx apart through the centre
};

// Clamps a particle into the box and removes (or reflects by the restitution) the velocity
// component into the wall it crossed; tangential velocity is kept, so no energy is gained.
FS_HD inline void collideWithBox(const BoxBoundary& box, Vec3& position, Vec3& velocity) {
    for (int axis = 0; axis < 3; ++axis) {
        const float lo = box.walls.lo[axis] + box.margin;
        const float hi = box.walls.hi[axis] - box.margin;
        if (position[axis] < lo) {
            position[axis] = lo;
            if (velocity[axis] < 0.0f) velocity[axis] *= -box.restitution;
        } else if (position[axis] > hi) {
            position[axis] = hi;
            if (velocity[axis] > 0.0f) velocity[axis] *= -box.restitution;
        }
    }
}

// SphParams::planar: the z components of a particle's new velocity and of its motion this step
// (m/s, the transport velocity's included) held at 0.
FS_HD inline void holdPlanar(Vec3& velocity, Vec3& advection) {
    velocity.z = 0.0f;
    advection.z = 0.0f;
}

// Fraction of a particle's kernel covered by the fluid layers behind one wall at distance d (m),
// and its derivative along d (1/m): the layers sit at d + (k + ½)·Δx. Normalized so that the
// layers through the particle, on both sides, would add up to 1. A particle past the wall (d < 0,
// only until the clamp catches it) is treated as touching it, so it is still pushed back.
struct LayerFraction {
    float value = 0.0f;
    float derivative = 0.0f;  // 1/m
};

FS_HD inline LayerFraction wallLayerFraction(const BoxBoundary& box, const SphKernels& k, float d) {
    LayerFraction sum;
    if (!(box.layerSpacing > 0.0f)) return sum;  // no fluid behind the walls
    const float s = d < 0.0f ? 0.0f : d;
    for (int layer = 0;; ++layer) {
        const float e = s + (static_cast<float>(layer) + 0.5f) * box.layerSpacing;  // m
        if (e >= k.h) break;
        sum.value += densityPlaneIntegral(k, e);
        sum.derivative += densityPlaneIntegralDerivative(k, e);
    }
    const float scale = box.layerSpacing / box.layerNormalization;
    sum.value *= scale;
    sum.derivative *= scale;
    return sum;
}

// Fraction of a particle's kernel that lies beyond the walls, with its gradient (1/m).
// Per axis, g = 1 − (lo side) − (hi side) is the part between that axis' two walls; the part
// inside the box is taken as the product of the three g (exact for a separable kernel), so edges
// and corners are not counted twice.
struct WallFraction {
    float value = 0.0f;
    Vec3 gradient;  // 1/m
};

FS_HD inline WallFraction boxWallFraction(const BoxBoundary& box, const SphKernels& k,
                                          const Vec3& position) {
    float inside[3];
    float insideDerivative[3];
    for (int axis = 0; axis < 3; ++axis) {
        const float toLo = position[axis] - box.walls.lo[axis];
        const float toHi = box.walls.hi[axis] - position[axis];
        const LayerFraction lo = wallLayerFraction(box, k, toLo);
        const LayerFraction hi = wallLayerFraction(box, k, toHi);
        inside[axis] = 1.0f - lo.value - hi.value;
        insideDerivative[axis] = hi.derivative - lo.derivative;
    }
    WallFraction wall;
    wall.value = 1.0f - inside[0] * inside[1] * inside[2];
    wall.gradient = {-insideDerivative[0] * inside[1] * inside[2],
                     -inside[0] * insideDerivative[1] * inside[2],
                     -inside[0] * inside[1] * insideDerivative[2]};
    return wall;
}

// Density in kg/m³ that the walls add to a particle at `position`: rest-density fluid filling
// the part of its kernel beyond the walls.
FS_HD inline float boxWallDensity(const BoxBoundary& box, const SphKernels& k, float restDensity,
                                  const Vec3& position) {
    return restDensity * boxWallFraction(box, k, position).value;
}

// Acceleration in m/s² that the walls give a particle of pressure (Pa) and density (kg/m³):
// −(p_i/ρ_i²)·∇ρ_wall, the variational counterpart of boxWallDensity. Being derived from the
// same wall density, it cannot pump energy into the fluid. It points away from the walls.
FS_HD inline Vec3 boxWallPressureAcceleration(const BoxBoundary& box, const SphKernels& k,
                                              float restDensity, const Vec3& position,
                                              float pressure, float density) {
    if (pressure <= 0.0f) return {};
    const Vec3 gradient = boxWallFraction(box, k, position).gradient;
    return gradient * (-pressure / (density * density) * restDensity);
}

}  // namespace fluid
