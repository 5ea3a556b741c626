#pragma once

#include <array>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/obstacles/obstacle_mesh.h"
#include "sim/sph/sph_kernels.h"

namespace fluid {

// A box of fluid filled with particles on a cubic lattice at the particle spacing.
struct FluidBlock {
    Aabb box;       // m
    Vec3 velocity;  // m/s, initial
    // Fraction of the spacing, [0, 0.5): each particle starts displaced from its lattice point
    // by up to this along each axis (particle_fill.h). 0 keeps the lattice.
    float jitter = 0.0f;
};

// How pressure is found: an equation of state (weakly compressible SPH, Becker & Teschner 2007)
// or DFSPH's two implicit solves (Bender & Koschier 2015), see dfsph_solver.h.
enum class PressureSolver { Wcsph, Dfsph };

// How WCSPH models the box walls (DFSPH always uses particles, see boundaryModel): rest-density
// fluid layers behind them as closed forms (box_boundary.h; density and a normal pressure force
// only, free slip), or Akinci et al. 2012 boundary particles (boundary_particles.h) that add
// density, the matching pressure force in every direction and, with zero velocity, no-slip wall
// shear.
enum class BoundaryModel { AnalyticWalls, Particles };

// WCSPH viscosity operator: Müller et al. 2003 (∇²W_viscosity), or Morris et al. 1997
// (r·∇W/(r² + 0.01h²), calibrated on the rest lattice), which measures ν accurately.
enum class ViscosityModel { Muller, Morris };

// Everything the SPH solver needs, in SI units. Filled from the scene file by engine/scene.
struct SphParams {
    Aabb domain{{0, 0, 0}, {1, 1, 1}};  // m, particles never leave it
    // Per axis (x, y, z): the faces at domain min and max are joined instead of walls, so fluid
    // leaving one comes in through the other (periodic_domain.h). Such an axis must be at least
    // 3 smoothing radii long. Both solvers support it on both backends.
    std::array<bool, 3> periodic{false, false, false};
    std::vector<FluidBlock> fluidBlocks;
    // Solids the fluid flows around (scene meshes marked as obstacles), in world space. Both
    // solvers and both backends sample them with boundary particles (obstacle_samples.h) and stop
    // particles at their faces (triangle_collider.h).
    std::vector<ObstacleMesh> obstacles;
    Vec3 gravity{0.0f, -9.81f, 0.0f};  // m/s²

    // m, Δx of the initial lattice; the particle mass makes the lattice's density-kernel sum
    // exactly ρ0
    float particleSpacing = 0.02f;
    float smoothingRatio = 2.0f;  // h / Δx (support radius of the kernels)
    // WCSPH only (both backends): density kernel and pair-force gradient (sph_kernels.h).
    KernelShape kernelShape = KernelShape::Muller;
    float restDensity = 1000.0f;     // kg/m³
    float dynamicViscosity = 0.05f;  // Pa·s, Müller's viscosity force (artificial, > water)
    // Monaghan's α; damps the short-wave modes that poly6 density with spiky-gradient pressure
    // would amplify (sph_forces.h). Below about 0.02 a resting column gains energy.
    float artificialViscosity = 0.05f;
    float speedOfSound = 0.0f;  // m/s, Tait c0; 0 = automatic 10·sqrt(2·g·H)
    float taitExponent = 7.0f;  // γ
    float cflFactor = 0.4f;     // Δt ≤ cfl·h/(c0 + v_max)
    // s. In practice only DFSPH reaches it (WCSPH's acoustic step is far below unless
    // speedOfSound is set very low): 5 ms, SPlisHSPlasH's default too, leaves DFSPH's step to its
    // CFL and hydrostatic bounds on coarse scenes (2 ms took 2.2× the steps, bench_sph).
    float maxTimeStep = 5e-3f;
    float minTimeStep = 1e-7f;  // s, below this the run stops with an error
    int maxSubstepsPerFrame = 2000;
    float boundaryRestitution = 0.0f;  // normal velocity kept after hitting the box (0..1)
    // WCSPH: the wall model. DFSPH's walls are boundary particles either way; Particles makes
    // them no-slip (they shear the fluid through its viscosity), AnalyticWalls free-slip.
    BoundaryModel boundaryModel = BoundaryModel::AnalyticWalls;
    ViscosityModel viscosityModel = ViscosityModel::Muller;  // WCSPH only (both backends)
    // Scales each particle's spiky pressure gradient by s_i = 3 / tr(Σ_j V_j (x_j − x_i) ⊗ ∇W_ij)
    // over its current fluid and wall neighbours (a scalar renormalisation after Bonet & Lok
    // 1999; pairs use (s_i + s_j)/2): the trace is 0.947·3 on the cubic lattice at h = 2Δx and
    // 0.924·3 once a column has settled into a disordered packing, and each steepens a
    // hydrostatic profile by as much. Capped at 1.2 where neighbours are missing (free surface).
    bool correctKernelGradient = false;
    // Pa, added to the Tait pressure before its clamp at 0: flows without a free surface need
    // the pressure positive everywhere (against tensile instability and the clamp).
    float backgroundPressure = 0.0f;
    // Pa, WCSPH only; 0 = off. Adami, Hu & Adams 2013 transport velocity (without their
    // stress term A): particles move with v + Δt·a_b, a_b = −p_t·m·Σ_j (1/ρ_i² + 1/ρ_j²)·∇W_ij,
    // the push of a uniform pressure p_t that only a disordered arrangement feels; it keeps the
    // lattice regular where the flow would stretch it (periodic flows, no free surface). Acts
    // along periodic axes only (see cpu_solver.cpp).
    float transportVelocityPressure = 0.0f;
    // WCSPH only (both backends): Tait pressure below 0 is kept instead of clamped. For flows
    // without a free surface, whose low-pressure regions the clamp would cut off.
    bool negativePressure = false;
    // WCSPH only (both backends): the flow is 2D in x–y: velocity and motion along z are held at
    // 0, so a slab of identical layers stays one (a 2D flow with a 3D kernel).
    bool planar = false;

    PressureSolver method = PressureSolver::Wcsph;
    // DFSPH only. A solve stops when its mean error over all particles is at most the tolerance
    // (after at least minPressureIterations, at most maxPressureIterations Jacobi sweeps).
    // Density: predicted |ρ*/ρ0 − 1| (dimensionless; where the pressure is 0 only compression
    // counts). Divergence: |Dρ/Dt|/ρ0 in 1/s, the same way one-sided.
    float densityErrorTolerance = 2e-4f;
    float divergenceErrorTolerance = 0.5f;  // 1/s
    int minPressureIterations = 2;
    int maxPressureIterations = 100;
};

}  // namespace fluid
