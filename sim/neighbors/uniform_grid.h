#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "sim/core/parallel_for.h"
#include "sim/core/vec3.h"
#include "sim/neighbors/grid_geometry.h"

namespace fluid {

// A domain and search radius the grid cannot be laid over (empty or non-finite domain, a periodic
// axis under 3 cells, too many cells): the scene's sizes are to blame, so the scene check reports
// it as the scene's error.
class GridSetupError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// CPU neighbour grid over a finite box: particles are sorted by cell with a counting sort each
// time build() runs, so a neighbour loop over cell-ordered arrays reads memory in order.
class UniformGrid {
  public:
    // Cells are a hair larger than searchRadius (m) so that float rounding can never put two
    // particles closer than the radius two cells apart. Throws GridSetupError when the dense
    // cell array would be unreasonably large. On a periodic axis the cells are stretched to tile
    // the domain's length exactly (floor(length / cell) of them); such an axis needs at least 3
    // cells, else GridSetupError names the axis. Allocates nothing until build().
    UniformGrid(const Aabb& domain, float searchRadius,
                const std::array<bool, 3>& periodic = {false, false, false});

    const GridGeometry& geometry() const { return m_geometry; }

    // Sorts by cell (stable: particles of one cell keep their input order). Afterwards
    // order()[k] is the input index of the k-th particle in cell order and cellStart() holds
    // cellCount() + 1 offsets into that order: cell c owns [cellStart[c], cellStart[c + 1]).
    void build(const std::vector<Vec3>& positions, ThreadPool& pool);

    const std::vector<std::uint32_t>& order() const { return m_order; }
    const std::vector<std::uint32_t>& cellStart() const { return m_cellStart; }

    // Largest dense cell array accepted (cells), 256 MiB of offsets.
    static constexpr std::uint64_t maxCellCount = std::uint64_t{1} << 26;

  private:
    GridGeometry m_geometry;
    std::vector<std::uint32_t> m_cellOfParticle;
    std::vector<std::uint32_t> m_cellStart;
    std::vector<std::uint32_t> m_cursor;
    std::vector<std::uint32_t> m_order;
};

// Gathers `data` into cell order (data'[k] = data[order[k]]), using `scratch` as the second
// buffer so no allocation happens once sizes are stable.
template <class T>
void reorderByCell(std::vector<T>& data, const std::vector<std::uint32_t>& order,
                   std::vector<T>& scratch, ThreadPool& pool) {
    scratch.resize(data.size());
    pool.parallelFor("reorder particles by cell", data.size(),
                     [&](std::size_t begin, std::size_t end) {
                         for (std::size_t k = begin; k < end; ++k) scratch[k] = data[order[k]];
                     });
    data.swap(scratch);
}

}  // namespace fluid
