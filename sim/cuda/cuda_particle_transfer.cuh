#pragma once

// What both CUDA solvers (cuda_solver.cu, cuda_dfsph_solver.cu) share around their kernels:
// float4 packing of Vec3 arrays, host-device copies on the solver's stream, the device choice
// and the particle state's download.
#include <cuda_runtime_api.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/core/vec3.h"
#include "sim/cuda/cuda_check.h"
#include "sim/cuda/sph_device_memory.cuh"
#include "sim/sph/particle_state.h"

namespace fluid {

__host__ __device__ inline Vec3 xyz(const float4& v) {
    return {v.x, v.y, v.z};
}
__host__ __device__ inline float4 withW0(const Vec3& v) {
    return make_float4(v.x, v.y, v.z, 0.0f);
}

std::vector<float4> toFloat4(const std::vector<Vec3>& values);
std::vector<Vec3> toVec3(const std::vector<float4>& values);

// Copies on the solver's stream: it is non-blocking, so it would not wait for work that plain
// cudaMemcpy queues on the legacy default stream. The caller synchronises before `values` dies.
template <class T>
void uploadArray(DeviceBuffer<T>& to, const std::vector<T>& values, cudaStream_t stream) {
    to.reserve(values.size());
    if (values.empty()) return;
    FS_CUDA_CHECK(cudaMemcpyAsync(to.data(), values.data(), values.size() * sizeof(T),
                                  cudaMemcpyHostToDevice, stream));
}

template <class T>
void copyDeviceArray(DeviceBuffer<T>& to, const DeviceBuffer<T>& from, std::size_t n,
                     cudaStream_t stream) {
    if (n == 0) return;
    FS_CUDA_CHECK(
        cudaMemcpyAsync(to.data(), from.data(), n * sizeof(T), cudaMemcpyDeviceToDevice, stream));
}

// Makes `cudaDevice` current; CudaError when there is no device or no such one.
int selectCudaDevice(int cudaDevice);

// count as the 32-bit index the kernels use; std::runtime_error past 2^31 `what`.
std::uint32_t checkedDeviceCount(std::size_t count, const char* what);

// The device arrays of n particles, in the solver's order.
struct DeviceParticleArrays {
    const float4* position = nullptr;  // m
    const float4* velocity = nullptr;  // m/s
    const float* density = nullptr;    // kg/m³
    const float* pressure = nullptr;   // Pa
    const std::uint32_t* id = nullptr;
};

// Copies them into `host` on `stream` and waits for the copies.
void downloadParticleState(const DeviceParticleArrays& device, std::size_t n, cudaStream_t stream,
                           ParticleState& host);

// CudaSolver::copyPositionsTo for both solvers: n packed positions into caller-owned device
// memory on `stream`; std::runtime_error when capacity (in Vec3) is below n.
void copyPackedPositions(const Vec3* packed, std::uint32_t n, Vec3* deviceDestination,
                         std::size_t capacity, cudaStream_t stream);

}  // namespace fluid
