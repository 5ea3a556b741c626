#pragma once

// What the substeps of a frame report to the host in one read at the end of the frame: the
// largest speed, acceleration and viscous rate of the current state, its stable time step, and
// whether any substep broke (non-finite values, runaway speed, a time step over its CFL bound).
#include <cuda_runtime_api.h>

#include <cstddef>
#include <cstdint>

#include "sim/cuda/sph_device_memory.cuh"
#include "sim/sph/time_step_rule.h"

namespace fluid {

enum StepFailure : std::uint32_t {
    failureRunawayMotion = 1u,    // non-finite or runaway position/velocity after integrating
    failureNonFiniteForces = 2u,  // non-finite density, pressure or acceleration
    failureTimeStepTooLong = 4u,  // the frame's Δt exceeded a later state's stable step
};

// Mean and max of ρ/ρ0 − 1 over compressed particles, as StepStats defines them.
struct DensityErrorSummary {
    double sum = 0.0;
    float largest = 0.0f;
    std::uint32_t count = 0;
};

// StepStats::meanDensityError of a summary.
inline float meanDensityError(const DensityErrorSummary& errors) {
    return errors.count == 0 ? 0.0f
                             : static_cast<float>(errors.sum / static_cast<double>(errors.count));
}

struct StepControl {
    // (max |v|² in m²/s², max |a|² in m²/s⁴, max viscous rate in 1/s: ViscousRate) of the current
    // state
    float3 maxMotion;
    float timeStepBound;     // s, stableTimeStep of the current state
    float smallestBound;     // s, over the states of this attempt
    std::uint32_t failures;  // StepFailure bits
    std::uint32_t failedParticles;
    std::int32_t firstFailedSubstep;
    // Box around the failed particles as order-preserving float bits (see orderedFloatBits).
    std::uint32_t failedLo[3];
    std::uint32_t failedHi[3];
    DensityErrorSummary densityErrors;  // of the state at the end of the attempt
};

// A float's bits mapped so that unsigned comparison orders them like the floats, which lets
// atomicMin/atomicMax build a bounding box.
__host__ __device__ inline std::uint32_t orderedFloatBits(std::uint32_t bits) {
    return (bits & 0x80000000u) != 0 ? ~bits : (bits | 0x80000000u);
}
__host__ __device__ inline std::uint32_t floatBitsFromOrdered(std::uint32_t ordered) {
    return (ordered & 0x80000000u) != 0 ? (ordered & 0x7fffffffu) : ~ordered;
}

// Kernels of an attempt do nothing once a substep failed: the attempt is redone anyway, and
// broken positions all land in cell 0, where neighbour loops would become quadratic.
__device__ inline bool attemptFailed(const StepControl* control) {
    return *static_cast<const volatile std::uint32_t*>(&control->failures) != 0;
}

__device__ inline void recordFailure(StepControl* control, std::uint32_t failure, int substep,
                                     float x, float y, float z) {
    atomicOr(&control->failures, failure);
    atomicAdd(&control->failedParticles, 1u);
    atomicMin(&control->firstFailedSubstep, substep);
    const float where[3] = {x, y, z};
    for (int axis = 0; axis < 3; ++axis) {
        const std::uint32_t bits = orderedFloatBits(__float_as_uint(where[axis]));
        atomicMin(&control->failedLo[axis], bits);
        atomicMax(&control->failedHi[axis], bits);
    }
}

// Starts an attempt at a frame from a state whose motion and stable step are known.
void launchBeginAttempt(StepControl* control, float3 maxMotion, float timeStepBound,
                        cudaStream_t stream);

// Reduces the per-particle (|v|², |a|², viscous rate) into control->maxMotion with cub, then
// computes the stable step of the state on the device. When checkTimeStep > 0 (s), the attempt
// fails if it exceeds that step: it is the step the next substep is about to take from this state.
class MotionReduction {
  public:
    void run(const float3* motion, std::uint32_t n, StepControl* control, const TimeStepRule& rule,
             float checkTimeStep, int substep, cudaStream_t stream);

  private:
    std::uint32_t m_preparedFor = 0xffffffffu;
    std::size_t m_tempBytes = 0;
    DeviceBuffer<unsigned char> m_temp;
};

// Reduces the densities (kg/m³) into *summary (device memory).
class DensityErrorReduction {
  public:
    void run(const float* density, std::uint32_t n, float restDensity, DensityErrorSummary* summary,
             cudaStream_t stream);

  private:
    std::uint32_t m_preparedFor = 0xffffffffu;
    std::size_t m_tempBytes = 0;
    DeviceBuffer<unsigned char> m_temp;
};

}  // namespace fluid
