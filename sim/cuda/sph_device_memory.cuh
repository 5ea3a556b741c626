#pragma once

// Owners of device memory, pinned host memory, streams and events: every CUDA resource of the
// solver is released by a destructor, so an exception in the middle of a setup leaks nothing.
#include <cuda_runtime_api.h>

#include <algorithm>
#include <cstddef>
#include <utility>

#include "sim/cuda/cuda_check.h"

namespace fluid {

// An uninitialised device array. Growing keeps no contents and over-allocates by half, so a
// count that creeps up (emitters, cub's temp storage) reallocates rarely.
template <class T>
class DeviceBuffer {
  public:
    DeviceBuffer() = default;
    explicit DeviceBuffer(std::size_t count) { reserve(count); }
    ~DeviceBuffer() {
        if (m_data != nullptr) FS_CUDA_CHECK_NOTHROW(cudaFree(m_data));
    }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    DeviceBuffer(DeviceBuffer&& other) noexcept { swap(other); }
    DeviceBuffer& operator=(DeviceBuffer&& other) noexcept {
        swap(other);
        return *this;
    }

    void reserve(std::size_t count) {
        if (count <= m_capacity) return;
        const std::size_t grown = std::max(count, m_capacity + m_capacity / 2);
        // Checked here, unlike in the destructor: cudaFree reports what an earlier kernel broke,
        // which the cudaMalloc below would otherwise be blamed for.
        if (m_data != nullptr) FS_CUDA_CHECK(cudaFree(m_data));
        m_data = nullptr;
        m_capacity = 0;
        FS_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&m_data), grown * sizeof(T)));
        m_capacity = grown;
    }

    void swap(DeviceBuffer& other) noexcept {
        std::swap(m_data, other.m_data);
        std::swap(m_capacity, other.m_capacity);
    }

    T* data() { return m_data; }
    const T* data() const { return m_data; }
    std::size_t capacity() const { return m_capacity; }
    std::size_t bytes() const { return m_capacity * sizeof(T); }

  private:
    T* m_data = nullptr;
    std::size_t m_capacity = 0;
};

// One value in page-locked host memory, the target of the per-frame asynchronous read-back.
template <class T>
class PinnedHostValue {
  public:
    PinnedHostValue() {
        FS_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&m_value), sizeof(T)));
        *m_value = T{};
    }
    ~PinnedHostValue() { FS_CUDA_CHECK_NOTHROW(cudaFreeHost(m_value)); }
    PinnedHostValue(const PinnedHostValue&) = delete;
    PinnedHostValue& operator=(const PinnedHostValue&) = delete;

    T* get() { return m_value; }
    const T& operator*() const { return *m_value; }

  private:
    T* m_value = nullptr;
};

class CudaStream {
  public:
    CudaStream() { FS_CUDA_CHECK(cudaStreamCreateWithFlags(&m_stream, cudaStreamNonBlocking)); }
    ~CudaStream() { FS_CUDA_CHECK_NOTHROW(cudaStreamDestroy(m_stream)); }
    CudaStream(const CudaStream&) = delete;
    CudaStream& operator=(const CudaStream&) = delete;

    cudaStream_t get() const { return m_stream; }

  private:
    cudaStream_t m_stream = nullptr;
};

class CudaEvent {
  public:
    CudaEvent() { FS_CUDA_CHECK(cudaEventCreate(&m_event)); }
    ~CudaEvent() {
        if (m_event != nullptr) FS_CUDA_CHECK_NOTHROW(cudaEventDestroy(m_event));
    }
    CudaEvent(const CudaEvent&) = delete;
    CudaEvent& operator=(const CudaEvent&) = delete;
    CudaEvent(CudaEvent&& other) noexcept : m_event(std::exchange(other.m_event, nullptr)) {}
    CudaEvent& operator=(CudaEvent&&) = delete;

    cudaEvent_t get() const { return m_event; }

  private:
    cudaEvent_t m_event = nullptr;
};

}  // namespace fluid
