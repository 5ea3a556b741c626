#include <string>

#include "sim/cuda/cuda_particle_transfer.cuh"

namespace fluid {

std::vector<float4> toFloat4(const std::vector<Vec3>& values) {
    std::vector<float4> packed(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) packed[i] = withW0(values[i]);
    return packed;
}

std::vector<Vec3> toVec3(const std::vector<float4>& values) {
    std::vector<Vec3> unpacked(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) unpacked[i] = xyz(values[i]);
    return unpacked;
}

int selectCudaDevice(int cudaDevice) {
    int count = 0;
    const cudaError_t status = cudaGetDeviceCount(&count);
    if (status != cudaSuccess || count == 0) {
        throw CudaError(
            std::string("CUDA backend: no CUDA device available (") +
            (status != cudaSuccess ? cudaGetErrorString(status) : "the runtime reports none") +
            ")");
    }
    if (cudaDevice < 0 || cudaDevice >= count) {
        throw CudaError("CUDA backend: CUDA device " + std::to_string(cudaDevice) +
                        " does not exist (this host has " + std::to_string(count) + ")");
    }
    FS_CUDA_CHECK(cudaSetDevice(cudaDevice));
    return cudaDevice;
}

std::uint32_t checkedDeviceCount(std::size_t count, const char* what) {
    if (count > std::size_t{1} << 31) {
        throw std::runtime_error("CUDA backend: " + std::to_string(count) + " " + what +
                                 " is more than the 2^31 it supports");
    }
    return static_cast<std::uint32_t>(count);
}

void downloadParticleState(const DeviceParticleArrays& device, std::size_t n, cudaStream_t stream,
                           ParticleState& host) {
    std::vector<float4> position(n), velocity(n);
    host.density.resize(n);
    host.pressure.resize(n);
    host.id.resize(n);
    if (n > 0) {
        FS_CUDA_CHECK(cudaMemcpyAsync(position.data(), device.position, n * sizeof(float4),
                                      cudaMemcpyDeviceToHost, stream));
        FS_CUDA_CHECK(cudaMemcpyAsync(velocity.data(), device.velocity, n * sizeof(float4),
                                      cudaMemcpyDeviceToHost, stream));
        FS_CUDA_CHECK(cudaMemcpyAsync(host.density.data(), device.density, n * sizeof(float),
                                      cudaMemcpyDeviceToHost, stream));
        FS_CUDA_CHECK(cudaMemcpyAsync(host.pressure.data(), device.pressure, n * sizeof(float),
                                      cudaMemcpyDeviceToHost, stream));
        FS_CUDA_CHECK(cudaMemcpyAsync(host.id.data(), device.id, n * sizeof(std::uint32_t),
                                      cudaMemcpyDeviceToHost, stream));
    }
    FS_CUDA_CHECK(cudaStreamSynchronize(stream));
    host.position = toVec3(position);
    host.velocity = toVec3(velocity);
}

void copyPackedPositions(const Vec3* packed, std::uint32_t n, Vec3* deviceDestination,
                         std::size_t capacity, cudaStream_t stream) {
    if (capacity < n) {
        throw std::runtime_error("CUDA backend: a position buffer of " + std::to_string(capacity) +
                                 " entries cannot hold " + std::to_string(n) + " particles");
    }
    if (n == 0) return;
    FS_CUDA_CHECK(cudaMemcpyAsync(deviceDestination, packed, std::size_t{n} * sizeof(Vec3),
                                  cudaMemcpyDeviceToDevice, stream));
}

}  // namespace fluid
