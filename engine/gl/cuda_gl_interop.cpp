#include "engine/gl/cuda_gl_interop.h"

// glad first: its __gl_h_ guard keeps out the system GL/gl.h that cuda_gl_interop.h includes.
#include <glad/gl.h>
// A separate block, so include sorting cannot move it above glad.
#include <cuda_gl_interop.h>

#include <stdexcept>
#include <string>

#include "engine/gl/fluid_geometry_buffers.h"
#include "sim/cuda/cuda_check.h"

namespace fluid {

namespace {

// A mapped buffer's device pointer, checked to span at least the bytes GL says it holds.
template <typename T>
T* mappedPointer(cudaGraphicsResource* resource, std::size_t minimumBytes) {
    void* pointer = nullptr;
    std::size_t bytes = 0;
    FS_CUDA_CHECK(cudaGraphicsResourceGetMappedPointer(&pointer, &bytes, resource));
    if (bytes < minimumBytes) {
        throw CudaError("mapped GL buffer holds " + std::to_string(bytes) + " bytes, GL reported " +
                        std::to_string(minimumBytes));
    }
    return static_cast<T*>(pointer);
}

// Unregisters every buffer, even after a failure, and returns the first failure. Checked before
// GL reallocates a store (one CUDA still holds must not be replaced); only reported in the
// destructor.
template <std::size_t N>
cudaError_t unregisterAll(std::array<cudaGraphicsResource*, N>& resources) noexcept {
    cudaError_t firstFailure = cudaSuccess;
    for (cudaGraphicsResource*& resource : resources) {
        if (resource == nullptr) continue;
        const cudaError_t status = cudaGraphicsUnregisterResource(resource);
        if (firstFailure == cudaSuccess) firstFailure = status;
        resource = nullptr;
    }
    return firstFailure;
}

}  // namespace

CudaGlMeshBuffers::CudaGlMeshBuffers(FluidGeometryBuffers& buffers) : m_buffers(buffers) {
    m_buffers.reserve(1, 1, 1);
    try {
        registerAll();
    } catch (...) {
        FS_CUDA_CHECK_NOTHROW(unregisterAll(m_resources));
        throw;
    }
}

CudaGlMeshBuffers::~CudaGlMeshBuffers() {
    if (m_mapped) {
        FS_CUDA_CHECK_NOTHROW(cudaGraphicsUnmapResources(static_cast<int>(kBufferCount),
                                                         m_resources.data(), m_mapStream));
    }
    FS_CUDA_CHECK_NOTHROW(unregisterAll(m_resources));
}

bool CudaGlMeshBuffers::reserve(std::size_t vertexCapacity, std::size_t indexCapacity,
                                std::size_t particleCapacity) {
    if (m_mapped) throw std::logic_error("CudaGlMeshBuffers::reserve while mapped");
    const bool fits = vertexCapacity <= m_buffers.vertexCapacity() &&
                      indexCapacity <= m_buffers.indexCapacity() &&
                      particleCapacity <= m_buffers.particleCapacity();
    if (fits) return false;
    // A registered store must not be replaced under CUDA: release it before GL reallocates.
    FS_CUDA_CHECK(unregisterAll(m_resources));
    m_buffers.reserve(vertexCapacity, indexCapacity, particleCapacity);
    registerAll();
    return true;
}

MappedFluidGeometry CudaGlMeshBuffers::map(cudaStream_t stream) {
    if (m_mapped) throw std::logic_error("CudaGlMeshBuffers::map while already mapped");
    if (m_buffers.generation() != m_registeredGeneration) {
        FS_CUDA_CHECK(unregisterAll(m_resources));
        registerAll();
    }
    FS_CUDA_CHECK(
        cudaGraphicsMapResources(static_cast<int>(kBufferCount), m_resources.data(), stream));
    m_mapped = true;
    m_mapStream = stream;

    MappedFluidGeometry out;
    out.vertexCapacity = m_buffers.vertexCapacity();
    out.indexCapacity = m_buffers.indexCapacity();
    out.particleCapacity = m_buffers.particleCapacity();
    out.positions = mappedPointer<Vec3>(m_resources[0], out.vertexCapacity * sizeof(Vec3));
    out.normals = mappedPointer<Vec3>(m_resources[1], out.vertexCapacity * sizeof(Vec3));
    out.indices =
        mappedPointer<std::uint32_t>(m_resources[2], out.indexCapacity * sizeof(std::uint32_t));
    out.particles = mappedPointer<Vec3>(m_resources[3], out.particleCapacity * sizeof(Vec3));
    return out;
}

void CudaGlMeshBuffers::unmap() {
    if (!m_mapped) throw std::logic_error("CudaGlMeshBuffers::unmap while not mapped");
    m_mapped = false;
    FS_CUDA_CHECK(cudaGraphicsUnmapResources(static_cast<int>(kBufferCount), m_resources.data(),
                                             m_mapStream));
}

void CudaGlMeshBuffers::registerAll() {
    const std::array<GLuint, kBufferCount> names = {
        m_buffers.positionBuffer(), m_buffers.normalBuffer(), m_buffers.indexBuffer(),
        m_buffers.particleBuffer()};
    for (std::size_t i = 0; i < kBufferCount; ++i) {
        FS_CUDA_CHECK(cudaGraphicsGLRegisterBuffer(&m_resources[i], names[i],
                                                   cudaGraphicsRegisterFlagsWriteDiscard));
    }
    m_registeredGeneration = m_buffers.generation();
    ++m_registrations;
}

}  // namespace fluid
