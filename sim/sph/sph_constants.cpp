#include "sim/sph/sph_constants.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/sph/periodic_domain.h"
#include "sim/sph/viscous_step.h"

namespace fluid {

namespace {

// The box clamp keeps particles this fraction of Δx inside the walls, so every particle stays
// strictly inside the domain and its grid cell.
constexpr float boundaryMarginRatio = 0.01f;

void require(bool ok, const char* field, const char* rule, double value) {
    if (ok) return;
    std::ostringstream message;
    message << "SPH parameters: " << field << " " << rule << " (got " << value << ")";
    throw std::runtime_error(message.str());
}

// Σ W in 1/m³ (the shape's density kernel) over a cubic lattice of spacing Δx around one of its
// points, the point itself included: for poly6 about 1.0098/Δx³ at h = 2Δx, not 1/Δx³, since a
// sum is not the integral.
double latticeKernelSum(const SphKernels& k, double spacing) {
    const int reach = static_cast<int>(k.h / spacing) + 1;
    double sum = 0.0;
    for (int a = -reach; a <= reach; ++a) {
        for (int b = -reach; b <= reach; ++b) {
            for (int c = -reach; c <= reach; ++c) {
                const double r2 = (a * a + b * b + c * c) * spacing * spacing;
                sum += densityKernel(k, static_cast<float>(r2));
            }
        }
    }
    return sum;
}

// Σ_n Δx·∫W dA over the lattice's layers through and around a point, dimensionless (≈ 1.0046 at
// h = 2Δx); the wall layers are normalized by it as the particles are by latticeKernelSum.
double latticeLayerSum(const SphKernels& k, double spacing) {
    const int reach = static_cast<int>(k.h / spacing) + 1;
    double sum = 0.0;
    for (int n = -reach; n <= reach; ++n) {
        sum += densityPlaneIntegral(k, static_cast<float>(n * spacing)) * spacing;
    }
    return sum;
}

// Morris's Laplacian of u = x² (∇²u = 2) on the rest lattice with particle volume V (m³) at
// spacing Δx, halved: ½·Σ_j V·x_j²·2·(−r·W'(r))/(r² + 0.01h²), exactly 1 for the continuous
// kernel.
double latticeMorrisLaplacian(const SphKernels& k, double spacing, double volume) {
    const int reach = static_cast<int>(k.h / spacing) + 1;
    double laplacian = 0.0;
    for (int a = -reach; a <= reach; ++a) {
        for (int b = -reach; b <= reach; ++b) {
            for (int c = -reach; c <= reach; ++c) {
                const double r2 = (a * a + b * b + c * c) * spacing * spacing;
                const double r = std::sqrt(r2);
                if (r <= 0.0 || r >= k.h) continue;
                const double slope = pairGradientSlope(k, static_cast<float>(r));  // W', 1/m⁴
                const double x2 = a * a * spacing * spacing;
                laplacian += volume * x2 * -r * slope / (r2 + 0.01 * k.h2);
            }
        }
    }
    return laplacian;
}

}  // namespace

float extentAlong(const Vec3& size, const Vec3& direction) {
    return std::fabs(size.x * direction.x) + std::fabs(size.y * direction.y) +
           std::fabs(size.z * direction.z);
}

float tallestBlockHeight(const SphParams& params) {
    const float g = length(params.gravity);
    if (!(g > 0.0f)) return 0.0f;
    const Vec3 down = params.gravity / g;
    float tallest = 0.0f;  // m
    for (const FluidBlock& block : params.fluidBlocks) {
        const Vec3 size = block.box.size();
        tallest = std::max(tallest, extentAlong(size, down));
    }
    return tallest;
}

float automaticSpeedOfSound(const SphParams& params) {
    float fastest = 0.0f;  // m/s
    for (const FluidBlock& block : params.fluidBlocks)
        fastest = std::max(fastest, length(block.velocity));
    return 10.0f *
           std::max(std::sqrt(2.0f * length(params.gravity) * tallestBlockHeight(params)), fastest);
}

SphConstants deriveConstants(const SphParams& p) {
    require(p.particleSpacing > 0.0f && std::isfinite(p.particleSpacing), "particleSpacing",
            "must be a positive number of metres", p.particleSpacing);
    require(p.smoothingRatio >= 1.0f && p.smoothingRatio <= 5.0f, "smoothingRatio",
            "must be in [1, 5]", p.smoothingRatio);
    require(p.restDensity > 0.0f && std::isfinite(p.restDensity), "restDensity", "must be positive",
            p.restDensity);
    require(p.dynamicViscosity >= 0.0f && std::isfinite(p.dynamicViscosity), "dynamicViscosity",
            "must be >= 0", p.dynamicViscosity);
    require(p.artificialViscosity >= 0.0f && p.artificialViscosity <= 1.0f, "artificialViscosity",
            "must be in [0, 1]", p.artificialViscosity);
    require(p.speedOfSound >= 0.0f && std::isfinite(p.speedOfSound), "speedOfSound",
            "must be >= 0 (0 = automatic)", p.speedOfSound);
    require(p.taitExponent >= 1.0f && p.taitExponent <= 10.0f, "taitExponent", "must be in [1, 10]",
            p.taitExponent);
    require(p.cflFactor > 0.0f && p.cflFactor <= 1.0f, "cflFactor", "must be in (0, 1]",
            p.cflFactor);
    require(p.maxTimeStep > 0.0f && std::isfinite(p.maxTimeStep), "maxTimeStep", "must be positive",
            p.maxTimeStep);
    require(p.minTimeStep > 0.0f && p.minTimeStep <= p.maxTimeStep, "minTimeStep",
            "must be positive and at most maxTimeStep", p.minTimeStep);
    require(p.maxSubstepsPerFrame >= 1, "maxSubstepsPerFrame", "must be >= 1",
            p.maxSubstepsPerFrame);
    require(p.boundaryRestitution >= 0.0f && p.boundaryRestitution <= 1.0f, "boundaryRestitution",
            "must be in [0, 1]", p.boundaryRestitution);
    require(isFinite(p.gravity), "gravity", "must be finite", length(p.gravity));
    require(p.backgroundPressure >= 0.0f && std::isfinite(p.backgroundPressure),
            "backgroundPressure", "must be >= 0 Pa", p.backgroundPressure);
    for (const FluidBlock& block : p.fluidBlocks)
        require(block.jitter >= 0.0f && block.jitter < 0.5f, "fluid block jitter",
                "must be in [0, 0.5) spacings", block.jitter);
    // DFSPH has its own kernel (dfsph_math.h), pressure solve and integrator.
    if (p.method == PressureSolver::Dfsph &&
        (p.kernelShape != KernelShape::Muller || p.planar || p.negativePressure ||
         p.viscosityModel != ViscosityModel::Muller)) {
        throw std::runtime_error(
            "SPH parameters: the kernel shape, planar motion, negative pressure and Morris "
            "viscosity (solver/kernel, solver/planar, solver/negative_pressure, "
            "solver/viscosity_operator) need the WCSPH solver (method wcsph)");
    }

    SphConstants c;
    c.smoothingRadius = p.smoothingRatio * p.particleSpacing;
    const SphKernels kernels = SphKernels::make(c.smoothingRadius, p.kernelShape);
    // Calibrated so that the initial lattice is at rest (ρ = ρ0, p = 0) instead of 1 % compressed.
    c.particleMass =
        static_cast<float>(p.restDensity / latticeKernelSum(kernels, p.particleSpacing));
    // An empty scene has no pressure to resolve, so any c0 serves; 1 m/s keeps Δt finite.
    const float automatic = p.fluidBlocks.empty() ? 1.0f : automaticSpeedOfSound(p);
    c.speedOfSound = p.speedOfSound > 0.0f ? p.speedOfSound : automatic;
    if (!(c.speedOfSound > 0.0f)) {
        throw std::runtime_error(
            "SPH parameters: speedOfSound is automatic (0) but there is neither gravity nor "
            "moving fluid to derive it from; set speedOfSound");
    }
    c.gravity = p.gravity;
    c.forces.kernels = kernels;
    c.forces.particleMass = c.particleMass;
    c.forces.dynamicViscosity = p.dynamicViscosity;
    c.forces.artificialViscosity = p.artificialViscosity;
    c.forces.speedOfSound = c.speedOfSound;
    c.equationOfState = TaitEquation::make(p.restDensity, c.speedOfSound, p.taitExponent);
    c.equationOfState.backgroundPressure = p.backgroundPressure;
    c.equationOfState.negativePressure = p.negativePressure;
    c.forces.morrisViscosity = p.viscosityModel == ViscosityModel::Morris;
    if (c.forces.morrisViscosity)
        c.forces.viscosityCalibration =
            static_cast<float>(1.0 / latticeMorrisLaplacian(kernels, p.particleSpacing,
                                                            c.particleMass / p.restDensity));
    c.timeStep.cflFactor = p.cflFactor;
    c.timeStep.smoothingRadius = c.smoothingRadius;
    c.timeStep.speedOfSound = c.speedOfSound;
    const double volume = double(c.particleMass) / p.restDensity;  // m³, V = m/ρ0
    c.timeStep.viscousTimeStep = static_cast<float>(latticeViscousTimeStep(
        p.particleSpacing, c.smoothingRadius, double(p.dynamicViscosity) / p.restDensity,
        [&](double r) {  // sph_forces.h's operators, per unit ν
            const auto distance = static_cast<float>(r);
            if (!c.forces.morrisViscosity) return volume * viscosityLaplacian(kernels, distance);
            return c.forces.viscosityCalibration * volume * 2.0 * -r *
                   pairGradientSlope(kernels, distance) / (r * r + 0.01 * kernels.h2);
        }));
    c.timeStep.maxTimeStep = p.maxTimeStep;
    c.timeStep.hydrostaticSpeed = std::sqrt(length(p.gravity) * tallestBlockHeight(p));
    c.boundary.walls = p.domain;
    c.boundary.margin = boundaryMarginRatio * p.particleSpacing;
    c.boundary.restitution = p.boundaryRestitution;
    c.boundary.layerSpacing = p.particleSpacing;
    c.boundary.layerNormalization = static_cast<float>(latticeLayerSum(kernels, p.particleSpacing));
    c.boundary = openPeriodicWalls(c.boundary, PeriodicDomain::make(p.domain, p.periodic));
    return c;
}

}  // namespace fluid
