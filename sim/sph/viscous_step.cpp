#include "sim/sph/viscous_step.h"

#include <cmath>
#include <vector>

namespace fluid {
namespace {

// Δt·λ_max of the explicit viscosity on the lattice. Forward Euler removes the fastest-damped wave
// (the layers alternating along an axis for Müller's Laplacian) in one step at 1 and is stable
// below 2. The former 0.125·h²/ν sat at 2 for Müller's Laplacian at h = 2Δx (DFSPH, and WCSPH's
// default operator) and at 2.9 for Morris's with the spiky gradient (WCSPH). There the wave was
// left undamped or grew: DFSPH's plane Poiseuille flow at 14 particles across came out with its
// layers' speeds alternating, 11 % off; the tiny scene as WCSPH at 1 000 Pa·s ran at 5.2 m/s
// (Müller) or stopped on its substep limit at 29 m/s (Morris) (CPU, 2026-12-22). 1 leaves room for
// a disordered packing's larger λ (the DFSPH sweeps' operator gained a third, dfsph_setup.cpp).
constexpr double viscousDampingPerStep = 1.0;

}  // namespace

double latticeViscousTimeStep(float spacing, float supportRadius, double kinematicViscosity,
                              const std::function<double(double)>& pairWeight) {
    if (!(kinematicViscosity > 0.0) || !(spacing > 0.0f)) return 0.0;
    const int reach = static_cast<int>(supportRadius / spacing) + 1;
    struct Neighbour {
        double x, y, z, weight;
    };
    std::vector<Neighbour> neighbours;
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b)
            for (int c = -reach; c <= reach; ++c) {
                const double x = double(spacing) * a, y = double(spacing) * b,
                             z = double(spacing) * c;
                const double r = std::sqrt(x * x + y * y + z * z);
                if (r > 0.0 && r < supportRadius) neighbours.push_back({x, y, z, pairWeight(r)});
            }
    const double fastest = largestLatticeEigenvalue(spacing, [&](double kx, double ky, double kz) {
        double rate = 0.0;
        for (const Neighbour& n : neighbours)
            rate += n.weight * (1.0 - std::cos(kx * n.x + ky * n.y + kz * n.z));
        return rate;
    });
    return fastest > 0.0 ? viscousDampingPerStep / (kinematicViscosity * fastest) : 0.0;
}

}  // namespace fluid
