#include "sim/sph/dfsph_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sim/neighbors/neighbor_query.h"
#include "sim/sph/viscous_step.h"

namespace fluid {

namespace {

// Share of the lattice's neighbour count a particle needs to join the divergence solve
// (SPlisHSPlasH: 20 of about 30).
constexpr float divergenceNeighbourShare = 0.7f;

constexpr double pi = 3.14159265358979;

// A point of the cubic lattice of spacing Δx and its neighbours within h (26 at h = 2Δx): what one
// Jacobi sweep's operator there is made of, the neighbours' offsets and kernel gradients. A
// stiffness mode of wave vector k is scaled by 1 − ω·λ(k) with λ(k) = |Σ_j ∇W_ij·sin(k·r_ij)|² /
// Σ_j |∇W_ij|² (the mass cancels; Σ_j ∇W_ij = 0 inside the lattice).
struct LatticeNeighbourhood {
    std::vector<Vec3> offsets;    // m
    std::vector<Vec3> gradients;  // 1/m⁴
    double squaredGradient = 0.0;
};

LatticeNeighbourhood latticeNeighbourhood(const SphKernels& k, float spacing) {
    const int reach = static_cast<int>(k.h / spacing) + 1;
    LatticeNeighbourhood lattice;
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b)
            for (int c = -reach; c <= reach; ++c) {
                const float r = spacing * std::sqrt(static_cast<float>(a * a + b * b + c * c));
                if (r >= k.h || r <= 0.0f) continue;
                const Vec3 offset{spacing * static_cast<float>(a), spacing * static_cast<float>(b),
                                  spacing * static_cast<float>(c)};
                lattice.offsets.push_back(offset);
                lattice.gradients.push_back(cubicSplineGradient(k, offset, r));
                lattice.squaredGradient += lengthSquared(lattice.gradients.back());
            }
    return lattice;
}

// The kernel sum Σ_j W(r_j) (cubic spline, 1/m³, the point itself included) of the lattice in
// simple shear: layer b across y shifted by b·shear·Δx along x (0: the resting lattice).
double shearedLatticeKernelSum(const SphKernels& k, float spacing, double shear) {
    const int reach = static_cast<int>(k.h / spacing) + 2;
    const double dx = spacing;  // m
    double sum = 0.0;
    for (int b = -reach; b <= reach; ++b)
        for (int a = -2 * reach; a <= 2 * reach; ++a)
            for (int c = -reach; c <= reach; ++c) {
                const double x = dx * (a + b * shear), y = dx * b, z = dx * c;
                sum += cubicSpline(k, static_cast<float>(std::sqrt(x * x + y * y + z * z)));
            }
    return sum;
}

// The largest of those sums over the shear. The resting lattice is the least dense arrangement:
// at h = 2Δx half a spacing of shear reads 1.03·10⁻³ denser.
double densestShearKernelSum(const SphKernels& k, float spacing) {
    constexpr int shears = 32;  // samples in [0, ½]; the sum is even in the shear and 1-periodic
    double densest = 0.0;
    for (int step = 0; step <= shears; ++step)
        densest = std::max(densest, shearedLatticeKernelSum(k, spacing, 0.5 * step / shears));
    return densest;
}

// Müller's viscosity operator (dfsph_math.h), uncalibrated, applied to a simple shear flow's
// quadratic part u = y²/2 on the lattice whose layers across y slide along x past each other, as
// a shear flow's layers do: Σ_j V·(y_j²/2)·∇²W_viscosity(r_j) with V = m/ρ0 (m³), averaged over
// the layers' offsets along x, which ∇²u = 1 asks to be 1. On the resting lattice the sum is
// 0.988 at h = 2Δx, averaged over the offsets 0.958: calibrated at rest, plane Poiseuille flow
// ran 2.8–3.0 % fast at 20 and 28 particles across, and 0.6 / 0.5 / 0.4 % off at 14 / 20 / 28
// when calibrated on the sliding layers (CPU, 2026-12-22).
double shearedLatticeViscosityLaplacian(const SphKernels& k, float spacing, double volume) {
    constexpr int offsets = 64;  // samples of a layer's offset, midpoints of [0, Δx)
    const int reach = static_cast<int>(k.h / spacing) + 2;
    const double dx = spacing;  // m
    double laplacian = 0.0;
    for (int b = -reach; b <= reach; ++b) {
        if (b == 0) continue;  // the particle's own layer moves with it, and y = 0 there
        const double y = dx * b;
        for (int o = 0; o < offsets; ++o) {
            const double shift = (o + 0.5) / offsets;  // of Δx
            for (int a = -reach; a <= reach; ++a)
                for (int c = -reach; c <= reach; ++c) {
                    const double x = dx * (a + shift), z = dx * c;
                    const auto r = static_cast<float>(std::sqrt(x * x + y * y + z * z));
                    if (r < k.h) laplacian += 0.5 * y * y * viscosityLaplacian(k, r);
                }
        }
    }
    return laplacian * volume / offsets;
}

// λ(k) for the wave vector (kx, ky, kz) in 1/m.
double latticeJacobiEigenvalue(const LatticeNeighbourhood& lattice, double kx, double ky,
                               double kz) {
    if (lattice.squaredGradient <= 0.0) return 0.0;
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (std::size_t j = 0; j < lattice.offsets.size(); ++j) {
        const Vec3& r = lattice.offsets[j];
        const double s = std::sin(kx * r.x + ky * r.y + kz * r.z);
        sx += s * lattice.gradients[j].x;
        sy += s * lattice.gradients[j].y;
        sz += s * lattice.gradients[j].z;
    }
    return (sx * sx + sy * sy + sz * sz) / lattice.squaredGradient;
}

// ω·λ_max on the regular lattice. At h = 2Δx λ_max = 2.8 and ω = 0.5 (plain Jacobi, ω = 1,
// diverges on the short waves); jittering the lattice by ±0.3Δx raised λ_max by a third (power
// iteration), so 1.4 keeps every |1 − ω·λ| < 1 there. λ_max grows with the neighbours: 4.4 at
// h = 2.5Δx, 7.5 at 3Δx, 17.6 at 4Δx, where ω = 0.5 had the hydrostatic column blow up in its
// first step. The smooth modes gain more (λ at k = π/(40Δx): 0.015, 0.034, 0.086 at 2, 2.5,
// 3Δx), which the Chebyshev acceleration's ρ (below) takes from the same λ.
constexpr float jacobiShortWaveLimit = 1.41f;
constexpr float maxJacobiRelaxation = 0.5f;
// A boundary particle and the fluid layer in front of it push each other along the wall normal;
// with the fluid's ω for both the sweeps diverged on that mode (the hydrostatic column blew up
// in its first steps at h = 2Δx with ω = 0.5 for both, was stable at 0.35). Half of it was not
// enough for disordered packings at wider supports: from a jittered lattice (fluid/N/jitter) the
// divergence solve diverged in the first step of 7 of 20 thin columns (h = 2–4Δx, jitter
// 0.15–0.45, 5 × 10 × 1.5 cm at Δx = 2.5 mm; 3 of the 4 at h = 3Δx), none at 0.35. The
// fluid's sweeps barely notice: 13.3 sweeps a step on bench_sph's block either way, 21.7
// against 20.9 on the test column.
constexpr float boundaryRelaxationShare = 0.35f;

// The Chebyshev acceleration's ρ (dfsph_math.h) is 1 − ω·λ of the pressure's slowest mode, a
// quarter wave over the depth H of the fluid at rest, k = π/(2H): the pressure is pinned at the
// free surface and free at the floor, whose boundary particles are unknowns too. On the
// hydrostatic column that is 0.988 at ci (16 layers) and 0.998 at default (40); measured there
// (CPU dev machine), sweeps a density solve and the bottom pressure's ringing: ci 0.97 → 44
// sweeps, 0.99 → 28, 0.995 → 26, 0.998 → 40; default 0.97 → 101 sweeps, ringing 1.4 % of
// ρ0·g·H, 0.995 → 41, 1.3 %, 0.998 → 47, 0.09 %; the computed 0.9981 rang by 0.06 %, in 26 s
// against 0.97's 42 s. H is the depth the fluid settles to, its volume over the domain's floor,
// at most the tallest block: a block that spreads over the floor leaves the modes of its first
// height behind. With the first height bench_sph's collapsing block (19 layers, settling to 5)
// got 0.992 and took 22 sweeps a step against 0.97's 13.3. Shallow fluid keeps that 0.97, tuned
// before, as the floor (an overestimate of ρ slows the solve, it does not break it); without
// gravity there is no column.
constexpr float minChebyshevSpectralRadius = 0.97f;
constexpr float maxChebyshevSpectralRadius = 0.9995f;

// m³: the blocks' volume inside the domain. Overlapping blocks count twice (the fill does not).
double fluidBlockVolume(const SphParams& p) {
    double volume = 0.0;
    for (const FluidBlock& block : p.fluidBlocks) {
        const Vec3 lo = maxVec(block.box.lo, p.domain.lo), hi = minVec(block.box.hi, p.domain.hi);
        const Vec3 size = maxVec(hi - lo, Vec3{});
        volume += static_cast<double>(size.x) * size.y * size.z;
    }
    return volume;
}

// Whether the fluid fills its domain: the room it leaves is under `room`, a share of the domain.
bool fillsDomain(const SphParams& p, double room) {
    const Vec3 domain = p.domain.size();
    const double domainVolume = static_cast<double>(domain.x) * domain.y * domain.z;  // m³
    return domainVolume > 0.0 && fluidBlockVolume(p) >= (1.0 - room) * domainVolume;
}

// m: the blocks' volume inside the domain over the domain's section across gravity, at most the
// tallest block's height (0 without gravity).
float settledFluidDepth(const SphParams& p) {
    const float tallest = tallestBlockHeight(p);
    if (!(tallest > 0.0f)) return 0.0f;
    const Vec3 down = p.gravity / length(p.gravity);
    const Vec3 domain = p.domain.size();
    const float domainHeight = extentAlong(domain, down);                   // m, along gravity
    const float floorArea = domain.x * domain.y * domain.z / domainHeight;  // m²
    return std::min(tallest, static_cast<float>(fluidBlockVolume(p) / floorArea));
}

float chebyshevSpectralRadius(const LatticeNeighbourhood& lattice, float relaxation, float depth) {
    if (!(depth > 0.0f)) return minChebyshevSpectralRadius;
    const double slowest = latticeJacobiEigenvalue(lattice, 0.0, pi / (2.0 * depth), 0.0);
    const double radius = 1.0 - relaxation * slowest;
    return static_cast<float>(
        std::clamp(radius, double(minChebyshevSpectralRadius), double(maxChebyshevSpectralRadius)));
}

void require(bool ok, const char* field, const char* rule, double value) {
    if (ok) return;
    std::ostringstream message;
    message << "SPH parameters: " << field << " " << rule << " (got " << value << ")";
    throw std::runtime_error(message.str());
}

}  // namespace

DfsphModel makeDfsphModel(const SphParams& p, const SphConstants& c) {
    require(p.densityErrorTolerance > 0.0f && p.densityErrorTolerance <= 0.1f,
            "densityErrorTolerance", "must be in (0, 0.1]", p.densityErrorTolerance);
    require(p.divergenceErrorTolerance > 0.0f && std::isfinite(p.divergenceErrorTolerance),
            "divergenceErrorTolerance", "must be a positive rate in 1/s",
            p.divergenceErrorTolerance);
    require(p.minPressureIterations >= 0, "minPressureIterations", "must be >= 0",
            p.minPressureIterations);
    require(p.maxPressureIterations >= 1 && p.maxPressureIterations >= p.minPressureIterations,
            "maxPressureIterations", "must be >= 1 and >= minPressureIterations",
            p.maxPressureIterations);
    DfsphModel m;
    m.kernels = c.forces.kernels;
    m.boundary = c.boundary;
    m.domain = PeriodicDomain::make(p.domain, p.periodic);
    const LatticeNeighbourhood lattice = latticeNeighbourhood(m.kernels, p.particleSpacing);
    // Calibrated, as for WCSPH, so that the initial lattice is at rest density; a fluid that fills
    // its domain on the densest shear of the lattice instead. It has no free surface to give way
    // at: calibrated at rest, it read denser than the density tolerance once it sheared, and the
    // density solve stalled at its sweep limit and built up kilopascals of pressure (plane
    // Poiseuille flow at 20 across: 36 kPa and 100-sweep solves at t = 0.1 s, the profile thrown
    // 112 % off). Calibrated on the densest shear, its resting
    // lattice reads 0.1 % light, and that channel solved in 2 sweeps a step without pressure:
    // 1.26 / 0.70 / 0.44 / 0.21 / 0.11 % at 12 / 16 / 20 / 28 / 40 across (CPU, 2026-12-22).
    const double restingSum = shearedLatticeKernelSum(m.kernels, p.particleSpacing, 0.0);
    const double densestSum = densestShearKernelSum(m.kernels, p.particleSpacing);
    const bool filled = fillsDomain(p, densestSum / restingSum - 1.0);
    m.particleMass = static_cast<float>(p.restDensity / (filled ? densestSum : restingSum));
    const double volume = double(m.particleMass) / p.restDensity;  // m³, V = m/ρ0
    m.restDensity = p.restDensity;
    m.dynamicViscosity = p.dynamicViscosity;
    m.viscosityCalibration = static_cast<float>(
        1.0 / shearedLatticeViscosityLaplacian(m.kernels, p.particleSpacing, volume));
    m.viscousTimeStep = static_cast<float>(latticeViscousTimeStep(
        p.particleSpacing, m.kernels.h, double(p.dynamicViscosity) / p.restDensity, [&](double r) {
            return m.viscosityCalibration * volume *
                   viscosityLaplacian(m.kernels, static_cast<float>(r));
        }));
    m.noSlipWalls = p.boundaryModel == BoundaryModel::Particles;
    m.closedDomain = filled && p.periodic[0] && p.periodic[1] && p.periodic[2];
    m.transportVelocityPressure = p.transportVelocityPressure;
    if (p.transportVelocityPressure > 0.0f)
        m.transportTimeStep =
            c.smoothingRadius *
            std::sqrt(dfsphTransportStability * p.restDensity / p.transportVelocityPressure);
    const float scale = p.restDensity / c.smoothingRadius;  // kg/m⁴, typical |m·∇W|
    m.minFactorDenominator = 1e-6f * scale * scale;
    m.latticeNeighbours = static_cast<float>(lattice.offsets.size());
    m.minNeighbours = divergenceNeighbourShare * m.latticeNeighbours;
    const auto eigenvalueMax = static_cast<float>(
        largestLatticeEigenvalue(p.particleSpacing, [&](double kx, double ky, double kz) {
            return latticeJacobiEigenvalue(lattice, kx, ky, kz);
        }));
    m.jacobiRelaxation = eigenvalueMax > 0.0f
                             ? std::min(maxJacobiRelaxation, jacobiShortWaveLimit / eigenvalueMax)
                             : maxJacobiRelaxation;
    m.boundaryJacobiRelaxation = boundaryRelaxationShare * m.jacobiRelaxation;
    m.chebyshevSpectralRadius =
        chebyshevSpectralRadius(lattice, m.jacobiRelaxation, settledFluidDepth(p));
    return m;
}

std::vector<float> boundarySelfDensity(const BoundaryParticles& boundary, const UniformGrid& grid,
                                       const DfsphModel& model, ThreadPool& pool) {
    std::vector<float> density(boundary.size());
    const GridGeometry& geometry = grid.geometry();
    const std::uint32_t* cellStart = grid.cellStart().data();
    pool.parallelFor(
        "dfsph boundary density", boundary.size(), [&](std::size_t begin, std::size_t end) {
            for (std::size_t b = begin; b < end; ++b) {
                const Vec3 xb = boundary.position[b];
                float sum = 0.0f;  // 1/m³, Σ W
                forEachNeighborCandidate(geometry, cellStart, xb, [&](std::uint32_t k) {
                    const float r2 =
                        lengthSquared(model.domain.difference(xb, boundary.position[k]));
                    if (r2 < model.kernels.h2) sum += cubicSpline(model.kernels, std::sqrt(r2));
                });
                density[b] = model.restDensity * boundary.volume[b] * sum;
            }
        });
    return density;
}

}  // namespace fluid
