#pragma once

#include <cuda_runtime_api.h>

#include <cstddef>
#include <cstdint>

#include "sim/cuda/sph_device_memory.cuh"
#include "sim/cuda/sph_stage_timer.cuh"
#include "sim/neighbors/grid_geometry.h"

namespace fluid {

// The end bit of a radix sort whose keys go up to largestKey (at least 1).
int radixSortBits(std::uint32_t largestKey);

// The device counterpart of UniformGrid: the same geometry and cell numbering, a stable radix
// sort of (cell key, index) for the order and a histogram + exclusive scan for the offsets, so
// forEachNeighborCandidate reads it exactly as it reads the CPU grid.
class DeviceCellGrid {
  public:
    explicit DeviceCellGrid(const GridGeometry& geometry);

    const GridGeometry& geometry() const { return m_geometry; }

    // Sorts n particles by cell. Afterwards order()[k] is the index before sorting of the k-th
    // particle in cell order (stable within a cell), and cellStart() holds cellCount() + 1
    // offsets: cell c owns sorted indices [cellStart[c], cellStart[c + 1]).
    void build(const float4* positions, std::uint32_t n, cudaStream_t stream, SphStageTimer* timer);

    const std::uint32_t* order() const { return m_order.data(); }
    const std::uint32_t* cellStart() const { return m_cellStart.data(); }

  private:
    void prepare(std::uint32_t n, cudaStream_t stream);

    GridGeometry m_geometry;
    int m_keyBits = 1;                // bits of the largest cell key, the radix sort's end_bit
    std::uint32_t m_preparedFor = 0;  // particle count the buffers and temp size fit
    std::size_t m_sortTempBytes = 0;
    std::size_t m_scanTempBytes = 0;
    DeviceBuffer<std::uint32_t> m_keys;
    DeviceBuffer<std::uint32_t> m_sortedKeys;
    DeviceBuffer<std::uint32_t> m_identity;  // 0, 1, …, n − 1: the values the sort permutes
    DeviceBuffer<std::uint32_t> m_order;
    DeviceBuffer<std::uint32_t> m_cellCounts;  // cellCount() + 1, the last one stays 0
    DeviceBuffer<std::uint32_t> m_cellStart;
    DeviceBuffer<unsigned char> m_temp;  // cub's temp storage, shared by sort and scan
};

}  // namespace fluid
