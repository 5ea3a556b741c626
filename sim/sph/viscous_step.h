#pragma once

#include <functional>

namespace fluid {

// The largest of eigenvalue(k_x, k_y, k_z), a rate of an operator on the cubic lattice of spacing
// Δx (m) for the wave vector k in 1/m, found on the short waves. The lattice's symmetry (permuting
// and negating the axes) leaves these rates alone, so the wave vectors
// 0 ≤ k_x ≤ k_y ≤ k_z ≤ π/Δx cover the Brillouin zone.
template <class Eigenvalue>
double largestLatticeEigenvalue(float spacing, Eigenvalue&& eigenvalue) {
    constexpr double pi = 3.14159265358979;
    constexpr int steps = 16;  // of the wave vector per axis, 0..π/Δx
    const double scale = pi / (steps * spacing);
    double largest = 0.0;
    for (int x = 0; x <= steps; ++x)
        for (int y = x; y <= steps; ++y)
            for (int z = y; z <= steps; ++z) {
                const double rate = eigenvalue(scale * x, scale * y, scale * z);
                largest = rate > largest ? rate : largest;
            }
    return largest;
}

// The explicit viscosity's step limit in s for a pair operator a_i = ν·Σ_j w(|r_ij|)·(v_j − v_i)
// on the lattice of spacing Δx (m) within the support radius h (m): pairWeight(r) is w in 1/m⁵·m³
// = 1/m² per neighbour (calibration and the neighbour's volume included), ν in m²/s. The wave k
// decays at λ(k) = ν·Σ_j w(r_j)·(1 − cos k·r_j); the step is viscousDampingPerStep/λ_max
// (viscous_step.cpp), or 0 (no limit) without viscosity.
double latticeViscousTimeStep(float spacing, float supportRadius, double kinematicViscosity,
                              const std::function<double(double)>& pairWeight);

}  // namespace fluid
