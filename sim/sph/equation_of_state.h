#pragma once

#include <cmath>

#include "sim/core/host_device.h"

namespace fluid {

// Tait's weakly compressible equation of state.
struct TaitEquation {
    float restDensity = 1000.0f;      // kg/m³, ρ0
    float stiffness = 0.0f;           // Pa, B = ρ0·c0²/γ
    float exponent = 7.0f;            // γ
    float backgroundPressure = 0.0f;  // Pa, SphParams::backgroundPressure
    bool negativePressure = false;    // SphParams::negativePressure: no clamp at 0

    FS_HD static TaitEquation make(float restDensity, float speedOfSound, float exponent) {
        return {restDensity, restDensity * speedOfSound * speedOfSound / exponent, exponent, 0.0f,
                false};
    }
};

// p = B·((ρ/ρ0)^γ − 1) + p_background in Pa, clamped at 0 unless negativePressure: under-dense
// particles at a free surface would otherwise attract each other and clump.
FS_HD inline float taitPressure(const TaitEquation& eos, float density) {
    const float p = eos.stiffness * (std::pow(density / eos.restDensity, eos.exponent) - 1.0f) +
                    eos.backgroundPressure;
    return p > 0.0f || eos.negativePressure ? p : 0.0f;
}

}  // namespace fluid
