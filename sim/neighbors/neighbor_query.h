#pragma once

#include <cstdint>

#include "sim/core/host_device.h"
#include "sim/core/vec3.h"
#include "sim/neighbors/grid_geometry.h"

namespace fluid {

// The cells around cell c along one axis: `count` cells from `first` on, wrapping past the last
// cell to cell 0 on a periodic axis, cut off at the grid's ends otherwise.
struct NeighborSpan {
    int first = 0;
    int count = 0;
};

FS_HD inline NeighborSpan neighborSpan(int c, int cells, bool periodic) {
    if (periodic) return {c > 0 ? c - 1 : cells - 1, 3};
    const int first = c > 0 ? c - 1 : 0;
    const int last = c + 1 < cells ? c + 1 : cells - 1;
    return {first, last - first + 1};
}

FS_HD inline int spanCell(const NeighborSpan& span, int k, int cells) {
    const int cell = span.first + k;
    return cell < cells ? cell : cell - cells;
}

// Calls visit(j) for every `stride`-th cell-sorted particle index j of each row of the 3×3×3
// cells around `position`, from the row's `lane`-th on: `stride` threads, lanes 0 to stride − 1,
// visit every candidate of forEachNeighborCandidate once between them (CUDA kernels that give one
// particle several threads).
template <class Visit>
FS_HD inline void forEachNeighborCandidateOfLane(const GridGeometry& grid,
                                                 const std::uint32_t* cellStart,
                                                 const Vec3& position, std::uint32_t lane,
                                                 std::uint32_t stride, Visit&& visit) {
    const GridCoord c = grid.cellOf(position);
    const NeighborSpan xs = neighborSpan(c.x, grid.nx, grid.periodic[0]);
    const NeighborSpan ys = neighborSpan(c.y, grid.ny, grid.periodic[1]);
    const NeighborSpan zs = neighborSpan(c.z, grid.nz, grid.periodic[2]);
    // The row's cells up to the grid's end, then those that wrapped to its start.
    const int xEnd = xs.first + xs.count;
    const int firstRunLast = (xEnd < grid.nx ? xEnd : grid.nx) - 1;
    const int wrappedCount = xEnd - grid.nx;
    for (int kz = 0; kz < zs.count; ++kz) {
        const int z = spanCell(zs, kz, grid.nz);
        for (int ky = 0; ky < ys.count; ++ky) {
            const int y = spanCell(ys, ky, grid.ny);
            std::uint32_t begin = cellStart[grid.cellIndex({xs.first, y, z})];
            std::uint32_t end = cellStart[grid.cellIndex({firstRunLast, y, z}) + 1];
            for (std::uint32_t j = begin + lane; j < end; j += stride) visit(j);
            if (wrappedCount > 0) {
                begin = cellStart[grid.cellIndex({0, y, z})];
                end = cellStart[grid.cellIndex({wrappedCount - 1, y, z}) + 1];
                for (std::uint32_t j = begin + lane; j < end; j += stride) visit(j);
            }
        }
    }
}

// Calls visit(j) for every cell-sorted particle index j in the 3×3×3 cells around `position`,
// always in the same order (z, then y, then the particles of the row's cells along x, which are
// one contiguous range, or two where a periodic row wraps). These are candidates: the caller
// keeps those closer than the search radius, measuring the distance with the minimum image
// (PeriodicDomain::difference) on periodic axes. cellStart holds cellCount() + 1 offsets; cell c
// owns sorted indices [cellStart[c], cellStart[c + 1]).
template <class Visit>
FS_HD inline void forEachNeighborCandidate(const GridGeometry& grid, const std::uint32_t* cellStart,
                                           const Vec3& position, Visit&& visit) {
    forEachNeighborCandidateOfLane(grid, cellStart, position, 0, 1, visit);
}

}  // namespace fluid
