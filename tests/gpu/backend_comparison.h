#pragma once

// What the GPU tests compare between the CUDA and the CPU backends: states matched by particle
// id (both backends keep particles in their own cell order) and their deviations.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/sph/particle_state.h"
#include "sim/sph/periodic_domain.h"
#include "sim/sph/sph_params.h"

namespace fluid::test {

// 5000 particles: a 0.2 × 0.25 × 0.1 m block at Δx = 0.01 m in a 0.5 × 0.35 × 0.1 m box.
inline SphParams comparisonDamBreak() {
    SphParams p;
    p.domain = {{0, 0, 0}, {0.5f, 0.35f, 0.1f}};
    p.particleSpacing = 0.01f;
    p.fluidBlocks.push_back({{{0, 0, 0}, {0.2f, 0.25f, 0.1f}}, {}});
    return p;
}

// Positions and velocities indexed by particle id.
struct ById {
    std::vector<Vec3> position, velocity;
};

inline ById byId(const ParticleState& s) {
    ById out{std::vector<Vec3>(s.size()), std::vector<Vec3>(s.size())};
    for (std::size_t k = 0; k < s.size(); ++k) {
        out.position.at(s.id[k]) = s.position[k];
        out.velocity.at(s.id[k]) = s.velocity[k];
    }
    return out;
}

struct Deviation {
    double max = 0.0;  // same unit as the compared vectors
    double rms = 0.0;
};

inline Deviation deviation(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    Deviation d;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double e = length(a[i] - b[i]);
        d.max = std::max(d.max, e);
        d.rms += e * e;
    }
    d.rms = a.empty() ? 0.0 : std::sqrt(d.rms / static_cast<double>(a.size()));
    return d;
}

// The same with differences taken as periodic images (PeriodicDomain::difference), so that a
// particle one backend has wrapped across a seam and the other not yet counts as where it is.
inline Deviation deviation(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                           const PeriodicDomain& domain) {
    Deviation d;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double e = length(domain.difference(a[i], b[i]));
        d.max = std::max(d.max, e);
        d.rms += e * e;
    }
    d.rms = a.empty() ? 0.0 : std::sqrt(d.rms / static_cast<double>(a.size()));
    return d;
}

}  // namespace fluid::test
