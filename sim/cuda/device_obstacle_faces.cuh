#pragma once

#include <cuda_runtime_api.h>

#include <vector>

#include "sim/cuda/cuda_check.h"
#include "sim/cuda/cuda_particle_transfer.cuh"
#include "sim/cuda/sph_device_memory.cuh"
#include "sim/obstacles/triangle_collider.h"
#include "sim/sph/box_boundary.h"

namespace fluid {

// The obstacles' faces on the device, for collideWithTriangles in both CUDA solvers' integrate
// kernels: the CPU backend's arrays (TriangleColliderData), built on the host and uploaded once.
class DeviceObstacleFaces {
  public:
    DeviceObstacleFaces(const std::vector<ObstacleMesh>& obstacles, const BoxBoundary& box,
                        float cellSize, cudaStream_t stream)
        : m_host(buildOnHost(obstacles, box, cellSize)) {
        TriangleColliderData::BinArrays arrays[kColliderBinLevels];
        for (int level = 0; level < kColliderBinLevels; ++level) {
            uploadArray(m_cellStart[level], m_host.bins(level).cellStart, stream);
            uploadArray(m_cellTriangle[level], m_host.bins(level).triangle, stream);
            uploadArray(m_slotCell[level], m_host.bins(level).slotCell, stream);
            arrays[level] = {m_cellStart[level].data(), m_cellTriangle[level].data(),
                             m_slotCell[level].data()};
        }
        uploadArray(m_triangle, m_host.triangles(), stream);
        FS_CUDA_CHECK(cudaStreamSynchronize(stream));
        m_view = m_host.view(arrays, m_triangle.data());
    }

    // Device pointers; no obstacles give a collider that does nothing.
    const TriangleCollider& view() const { return m_view; }

  private:
    static TriangleColliderData buildOnHost(const std::vector<ObstacleMesh>& obstacles,
                                            const BoxBoundary& box, float cellSize) {
        ThreadPool pool(hardwareThreadCount());
        return TriangleColliderData(obstacles, cellSize, box.margin, box.restitution, box.walls,
                                    pool);
    }

    TriangleColliderData m_host;
    DeviceBuffer<std::uint32_t> m_cellStart[kColliderBinLevels];
    DeviceBuffer<std::uint32_t> m_cellTriangle[kColliderBinLevels];
    DeviceBuffer<std::uint64_t> m_slotCell[kColliderBinLevels];
    DeviceBuffer<ColliderTriangle> m_triangle;
    TriangleCollider m_view;
};

}  // namespace fluid
