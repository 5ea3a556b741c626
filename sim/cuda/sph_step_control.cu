#include <cfloat>
#include <climits>
#include <cub/device/device_reduce.cuh>

#include "sim/cuda/sph_step_control.cuh"

namespace fluid {

namespace {

struct MaxMotion {
    __device__ float3 operator()(const float3& a, const float3& b) const {
        return make_float3(fmaxf(a.x, b.x), fmaxf(a.y, b.y), fmaxf(a.z, b.z));
    }
};

// The CPU's fillDensityStats per particle: only compressed particles count.
struct CompressionError {
    float restDensity;  // kg/m³
    __device__ DensityErrorSummary operator()(float density) const {
        const float error = density / restDensity - 1.0f;
        if (error <= 0.0f) return {};
        return {static_cast<double>(error), error, 1u};
    }
};

struct CombineDensityErrors {
    __device__ DensityErrorSummary operator()(const DensityErrorSummary& a,
                                              const DensityErrorSummary& b) const {
        return {a.sum + b.sum, fmaxf(a.largest, b.largest), a.count + b.count};
    }
};

__global__ void beginAttemptKernel(StepControl* control, float3 maxMotion, float timeStepBound) {
    control->maxMotion = maxMotion;
    control->timeStepBound = timeStepBound;
    control->smallestBound = timeStepBound;
    control->failures = 0;
    control->failedParticles = 0;
    control->firstFailedSubstep = INT_MAX;
    for (int axis = 0; axis < 3; ++axis) {
        control->failedLo[axis] = orderedFloatBits(__float_as_uint(FLT_MAX));
        control->failedHi[axis] = orderedFloatBits(__float_as_uint(-FLT_MAX));
    }
    control->densityErrors = {};
}

__global__ void timeStepCheckKernel(StepControl* control, TimeStepRule rule, float checkTimeStep,
                                    int substep) {
    if (attemptFailed(control)) return;
    const float3 motion = control->maxMotion;
    const float bound = stableTimeStep(rule, sqrtf(motion.x), sqrtf(motion.y), motion.z);
    control->timeStepBound = bound;
    control->smallestBound = fminf(control->smallestBound, bound);
    if (checkTimeStep > 0.0f && checkTimeStep > bound) {
        control->failures |= failureTimeStepTooLong;
        control->firstFailedSubstep = min(control->firstFailedSubstep, substep);
    }
}

}  // namespace

void launchBeginAttempt(StepControl* control, float3 maxMotion, float timeStepBound,
                        cudaStream_t stream) {
    beginAttemptKernel<<<1, 1, 0, stream>>>(control, maxMotion, timeStepBound);
    FS_CUDA_CHECK_LAUNCH("beginAttemptKernel");
}

void MotionReduction::run(const float3* motion, std::uint32_t n, StepControl* control,
                          const TimeStepRule& rule, float checkTimeStep, int substep,
                          cudaStream_t stream) {
    const float3 none = make_float3(0.0f, 0.0f, 0.0f);
    if (n != m_preparedFor) {
        FS_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, m_tempBytes, motion, &control->maxMotion,
                                                n, MaxMotion{}, none, stream));
        m_temp.reserve(m_tempBytes);
        m_preparedFor = n;
    }
    std::size_t bytes = m_tempBytes;
    FS_CUDA_CHECK(cub::DeviceReduce::Reduce(m_temp.data(), bytes, motion, &control->maxMotion, n,
                                            MaxMotion{}, none, stream));
    timeStepCheckKernel<<<1, 1, 0, stream>>>(control, rule, checkTimeStep, substep);
    FS_CUDA_CHECK_LAUNCH("timeStepCheckKernel");
}

void DensityErrorReduction::run(const float* density, std::uint32_t n, float restDensity,
                                DensityErrorSummary* summary, cudaStream_t stream) {
    const CompressionError transform{restDensity};
    if (n != m_preparedFor) {
        FS_CUDA_CHECK(cub::DeviceReduce::TransformReduce(nullptr, m_tempBytes, density, summary, n,
                                                         CombineDensityErrors{}, transform,
                                                         DensityErrorSummary{}, stream));
        m_temp.reserve(m_tempBytes);
        m_preparedFor = n;
    }
    std::size_t bytes = m_tempBytes;
    FS_CUDA_CHECK(cub::DeviceReduce::TransformReduce(m_temp.data(), bytes, density, summary, n,
                                                     CombineDensityErrors{}, transform,
                                                     DensityErrorSummary{}, stream));
}

}  // namespace fluid
