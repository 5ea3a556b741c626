#include "sim/neighbors/uniform_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fluid {

namespace {
// Relative growth of the cell over the search radius; see the constructor's comment.
constexpr float cellSizeSlack = 1e-4f;
}  // namespace

UniformGrid::UniformGrid(const Aabb& domain, float searchRadius,
                         const std::array<bool, 3>& periodic) {
    const Vec3 size = domain.size();
    if (!(searchRadius > 0.0f) || !std::isfinite(searchRadius) || !(size.x > 0.0f) ||
        !(size.y > 0.0f) || !(size.z > 0.0f) || !isFinite(size)) {
        std::ostringstream message;
        message << "neighbour grid: needs a non-empty finite domain and a positive search radius"
                << " (got domain size " << size.x << " x " << size.y << " x " << size.z
                << " m, radius " << searchRadius << " m)";
        throw GridSetupError(message.str());
    }
    const float cellSize = searchRadius * (1.0f + cellSizeSlack);
    double counts[3];
    for (int axis = 0; axis < 3; ++axis) {
        const double cells = static_cast<double>(size[axis]) / cellSize;
        if (!periodic[axis]) {
            counts[axis] = std::max(1.0, std::ceil(cells));
            m_geometry.cellSize[axis] = cellSize;
            continue;
        }
        // Whole cells only, each at least cellSize, so that the wrap joins two full cells.
        counts[axis] = std::floor(cells);
        if (counts[axis] < 3.0) {
            static const char* const names[3] = {"x", "y", "z"};
            std::ostringstream message;
            message << "neighbour grid: periodic axis " << names[axis] << " is " << size[axis]
                    << " m long, which is under 3 smoothing radii (3 x " << searchRadius
                    << " m); lengthen the domain or use a smaller particle spacing";
            throw GridSetupError(message.str());
        }
        m_geometry.cellSize[axis] = static_cast<float>(size[axis] / counts[axis]);
        m_geometry.periodic[axis] = true;
    }
    const double cellCount = counts[0] * counts[1] * counts[2];
    if (cellCount > static_cast<double>(maxCellCount)) {
        std::ostringstream message;
        message << "neighbour grid: a domain of " << size.x << " x " << size.y << " x " << size.z
                << " m with smoothing radius " << searchRadius << " m needs " << cellCount
                << " cells (limit " << maxCellCount
                << "); shrink the domain or use a larger particle spacing";
        throw GridSetupError(message.str());
    }
    m_geometry.origin = domain.lo;
    for (int axis = 0; axis < 3; ++axis) {
        m_geometry.inverseCellSize[axis] = 1.0f / m_geometry.cellSize[axis];
    }
    m_geometry.nx = static_cast<int>(counts[0]);
    m_geometry.ny = static_cast<int>(counts[1]);
    m_geometry.nz = static_cast<int>(counts[2]);
}

void UniformGrid::build(const std::vector<Vec3>& positions, ThreadPool& pool) {
    const std::size_t n = positions.size();
    m_cellOfParticle.resize(n);
    pool.parallelFor("grid cell keys", n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            m_cellOfParticle[i] = m_geometry.cellIndex(m_geometry.cellOf(positions[i]));
        }
    });

    // Counting sort; serial, because it is a small part of a step and keeps the order stable.
    const std::size_t cells = m_geometry.cellCount();
    m_cellStart.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++m_cellStart[m_cellOfParticle[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) m_cellStart[c + 1] += m_cellStart[c];
    m_cursor.assign(m_cellStart.begin(), m_cellStart.end() - 1);
    m_order.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        m_order[m_cursor[m_cellOfParticle[i]]++] = static_cast<std::uint32_t>(i);
    }
}

}  // namespace fluid
