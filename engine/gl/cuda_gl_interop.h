#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "sim/core/vec3.h"

// Compiled only in CUDA builds (FLUIDSIM_HAVE_CUDA). The runtime's handle types without its
// headers, so callers need no CUDA include paths.
struct CUstream_st;
using cudaStream_t = CUstream_st*;
struct cudaGraphicsResource;

namespace fluid {

class FluidGeometryBuffers;

// Device pointers into the mapped fluid geometry buffers, valid until unmap(). Capacities
// count elements. Matches the DeviceMeshBuffers a CUDA surface extractor writes to.
struct MappedFluidGeometry {
    Vec3* positions = nullptr;         // m, vertexCapacity of them, 12 bytes each
    Vec3* normals = nullptr;           // vertexCapacity of them
    std::uint32_t* indices = nullptr;  // indexCapacity of them, 3 per triangle
    Vec3* particles = nullptr;         // m, particleCapacity of them
    std::size_t vertexCapacity = 0;
    std::size_t indexCapacity = 0;
    std::size_t particleCapacity = 0;
};

// The renderer's fluid geometry buffers registered with CUDA (write-discard: CUDA overwrites
// whatever it writes, GL only reads). One frame:
//     interop.reserve(v, i, p);                // when the frame needs more (re-registers)
//     MappedFluidGeometry m = interop.map(s);  // one cudaGraphicsMapResources for all four
//     ... kernels on s write into m ...
//     interop.unmap();                         // same stream; GL then draws what they wrote
// Map and unmap order the work: GL commands issued before map() finish before later work on
// the stream, and stream work before unmap() finishes before later GL commands. Every call
// needs the renderer's GL context current on the calling thread and the CUDA device that
// drives it current. Throws CudaError on a failed CUDA call.
class CudaGlMeshBuffers {
  public:
    // Gives every buffer a store first (registration needs one), then registers them.
    explicit CudaGlMeshBuffers(FluidGeometryBuffers& buffers);
    ~CudaGlMeshBuffers();  // unmaps if mapped, unregisters
    CudaGlMeshBuffers(const CudaGlMeshBuffers&) = delete;
    CudaGlMeshBuffers& operator=(const CudaGlMeshBuffers&) = delete;

    // Grows the buffers (geometrically) when they hold fewer elements than asked: unregisters,
    // grows, registers again. Returns true when it did. Throws std::logic_error while mapped.
    bool reserve(std::size_t vertexCapacity, std::size_t indexCapacity,
                 std::size_t particleCapacity);
    // Maps all four buffers in one call on `stream`; re-registers first when the buffers grew
    // behind this object's back. Throws std::logic_error when already mapped.
    MappedFluidGeometry map(cudaStream_t stream);
    // Unmaps on the stream map() used. Throws std::logic_error when not mapped.
    void unmap();

    // Times the buffers were registered (1 + re-registrations after growth).
    int registrations() const { return m_registrations; }

  private:
    static constexpr std::size_t kBufferCount = 4;  // positions, normals, indices, particles

    void registerAll();

    FluidGeometryBuffers& m_buffers;
    std::array<cudaGraphicsResource*, kBufferCount> m_resources{};
    std::size_t m_registeredGeneration = 0;
    int m_registrations = 0;
    cudaStream_t m_mapStream = nullptr;
    bool m_mapped = false;
};

}  // namespace fluid
