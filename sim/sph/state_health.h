#pragma once

#include <algorithm>
#include <mutex>

#include "sim/sph/failure_report.h"

namespace fluid {

// What a pass over the particles found: the largest speed, acceleration and viscous rate, and
// the particles whose state is broken (non-finite or runaway), for the step rule and the failure
// report.
struct StateHealth {
    float maxSpeedSquared = 0.0f;         // m²/s²
    float maxAccelerationSquared = 0.0f;  // m²/s⁴
    float maxViscousRate = 0.0f;          // 1/s, ViscousRate (time_step_rule.h)
    FailureRegion broken;
    const char* problem = nullptr;

    bool ok() const { return broken.particleCount == 0; }
    void merge(const StateHealth& other) {
        maxSpeedSquared = std::max(maxSpeedSquared, other.maxSpeedSquared);
        maxAccelerationSquared = std::max(maxAccelerationSquared, other.maxAccelerationSquared);
        maxViscousRate = std::max(maxViscousRate, other.maxViscousRate);
        broken.merge(other.broken);
        if (problem == nullptr) problem = other.problem;
    }
};

// Per-chunk results combined under a lock; max and the union box do not depend on the order.
class HealthReduction {
  public:
    void merge(const StateHealth& chunk) {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_total.merge(chunk);
    }
    const StateHealth& total() const { return m_total; }

  private:
    std::mutex m_mutex;
    StateHealth m_total;
};

}  // namespace fluid
