#include "sim/sph/density_stats.h"

#include <algorithm>
#include <cstddef>

namespace fluid {

void fillDensityStats(StepStats& stats, const std::vector<float>& density, float restDensity) {
    double sum = 0.0;
    std::size_t count = 0;
    float largest = 0.0f;
    for (const float rho : density) {
        const float error = rho / restDensity - 1.0f;
        if (error <= 0.0f) continue;
        largest = std::max(largest, error);
        sum += error;
        ++count;
    }
    stats.maxDensityError = largest;
    stats.meanDensityError =
        count == 0 ? 0.0f : static_cast<float>(sum / static_cast<double>(count));
}

SubstepStats substepStats(double time, double dt, float maxSpeed, const std::vector<float>& density,
                          float restDensity) {
    StepStats now;
    fillDensityStats(now, density, restDensity);
    SubstepStats substep;
    substep.time = time;
    substep.timeStep = dt;
    substep.maxSpeed = maxSpeed;
    substep.maxDensityError = now.maxDensityError;
    substep.meanDensityError = now.meanDensityError;
    return substep;
}

}  // namespace fluid
