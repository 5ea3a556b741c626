#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_scan.cuh>

#include "sim/cuda/sph_cell_grid.cuh"
#include "sim/cuda/sph_launch.cuh"

namespace fluid {

namespace {

__global__ void identityKernel(std::uint32_t* values, std::uint32_t n) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) values[i] = i;
}

// The key is the CPU grid's cell number (x fastest), so a row of three cells along x is one
// contiguous range after the sort. The count per cell feeds the scan.
__global__ void cellKeysKernel(const float4* position, std::uint32_t n, GridGeometry grid,
                               std::uint32_t* keys, std::uint32_t* cellCounts) {
    const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n) return;
    const float4 p = position[i];
    const std::uint32_t key = grid.cellIndex(grid.cellOf({p.x, p.y, p.z}));
    keys[i] = key;
    atomicAdd(&cellCounts[key], 1u);
}

}  // namespace

int radixSortBits(std::uint32_t largestKey) {
    int bits = 1;
    while (bits < 32 && (largestKey >> bits) != 0) ++bits;
    return bits;
}

DeviceCellGrid::DeviceCellGrid(const GridGeometry& geometry)
    : m_geometry(geometry),
      m_keyBits(radixSortBits(geometry.cellCount() - 1)),
      m_cellCounts(std::size_t{geometry.cellCount()} + 1),
      m_cellStart(std::size_t{geometry.cellCount()} + 1) {}

void DeviceCellGrid::prepare(std::uint32_t n, cudaStream_t stream) {
    if (n == m_preparedFor) return;
    m_keys.reserve(n);
    m_sortedKeys.reserve(n);
    m_order.reserve(n);
    if (m_identity.capacity() < n) {
        m_identity.reserve(n);
        const std::uint32_t filled = static_cast<std::uint32_t>(m_identity.capacity());
        identityKernel<<<blocksFor(filled), threadsPerBlock, 0, stream>>>(m_identity.data(),
                                                                          filled);
        FS_CUDA_CHECK_LAUNCH("identityKernel");
    }
    // Sizes only: cub computes them without touching the (null) buffers.
    FS_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, m_sortTempBytes, m_keys.data(),
                                                  m_sortedKeys.data(), m_identity.data(),
                                                  m_order.data(), n, 0, m_keyBits, stream));
    const std::uint32_t offsets = m_geometry.cellCount() + 1;
    FS_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, m_scanTempBytes, m_cellCounts.data(),
                                                m_cellStart.data(), offsets, stream));
    m_temp.reserve(std::max(m_sortTempBytes, m_scanTempBytes));
    m_preparedFor = n;
}

void DeviceCellGrid::build(const float4* positions, std::uint32_t n, cudaStream_t stream,
                           SphStageTimer* timer) {
    prepare(n, stream);
    const std::uint32_t offsets = m_geometry.cellCount() + 1;
    FS_CUDA_CHECK(cudaMemsetAsync(m_cellCounts.data(), 0, offsets * sizeof(std::uint32_t), stream));
    if (n > 0) {
        cellKeysKernel<<<blocksFor(n), threadsPerBlock, 0, stream>>>(
            positions, n, m_geometry, m_keys.data(), m_cellCounts.data());
        FS_CUDA_CHECK_LAUNCH("cellKeysKernel");
    }
    if (timer != nullptr) timer->endStage(SphStage::cellKeys);

    std::size_t sortBytes = m_sortTempBytes;
    FS_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(m_temp.data(), sortBytes, m_keys.data(),
                                                  m_sortedKeys.data(), m_identity.data(),
                                                  m_order.data(), n, 0, m_keyBits, stream));
    if (timer != nullptr) timer->endStage(SphStage::sort);

    std::size_t scanBytes = m_scanTempBytes;
    FS_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(m_temp.data(), scanBytes, m_cellCounts.data(),
                                                m_cellStart.data(), offsets, stream));
    if (timer != nullptr) timer->endStage(SphStage::cellStart);
}

}  // namespace fluid
