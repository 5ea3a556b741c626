#include "sim/surface/metaball_field.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/surface/metaball.h"

namespace fluid {

namespace {

// Inclusive range of grid indices per axis.
struct IndexBox {
    int lo[3];
    int hi[3];
};

int floorToInt(float v) {
    return static_cast<int>(std::floor(v));
}
int ceilToInt(float v) {
    return static_cast<int>(std::ceil(v));
}

// Particles sorted by the brick that contains them, so a brick finds its neighbours' particles
// as contiguous runs.
struct ParticleBins {
    std::vector<std::uint64_t> keys;  // unique home-brick keys, sorted
    std::vector<std::size_t> starts;  // run of bin i in `positions`: [starts[i], starts[i + 1])
    std::vector<Vec3> positions;      // sorted by (home brick, original index)
};

ParticleBins binParticles(const Vec3* positions, std::size_t count, float cellSize,
                          ThreadPool& pool) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(count);
    pool.parallelFor("surface.field.binKeys", count, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3& p = positions[i];
            const BrickCoord home{brickOf(floorToInt(p.x / cellSize)),
                                  brickOf(floorToInt(p.y / cellSize)),
                                  brickOf(floorToInt(p.z / cellSize))};
            order[i] = {brickKey(home), static_cast<std::uint32_t>(i)};
        }
    });
    std::sort(order.begin(), order.end());
    ParticleBins bins;
    bins.positions.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        bins.positions[i] = positions[order[i].second];
        if (i == 0 || order[i].first != order[i - 1].first) {
            bins.keys.push_back(order[i].first);
            bins.starts.push_back(i);
        }
    }
    bins.starts.push_back(count);
    return bins;
}

// Adds one particle's falloff to the samples of the brick whose first grid index is `base`.
// Rows outside the support sphere are skipped; each remaining row is evaluated over the whole
// brick width, where the falloff's own cut-off zeroes samples beyond R: a fixed trip count of
// kBrickSize vectorises, which is faster than trimming the row.
void scatterParticle(const Vec3& p, const IndexBox& support, const int base[3], float h,
                     float radius, float* samples) {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(base[a], support.lo[a]);
        hi[a] = std::min(base[a] + kBrickSize - 1, support.hi[a]);
        if (lo[a] > hi[a]) return;
    }
    const float r2 = radius * radius;
    const float invR2 = 1.0f / r2;
    float rx2[kBrickSize];
    for (int x = 0; x < kBrickSize; ++x) {
        const float rx = static_cast<float>(base[0] + x) * h - p.x;
        rx2[x] = rx * rx;
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
        const float rz = static_cast<float>(z) * h - p.z;
        for (int y = lo[1]; y <= hi[1]; ++y) {
            const float ry = static_cast<float>(y) * h - p.y;
            const float ryz2 = ry * ry + rz * rz;
            if (ryz2 >= r2) continue;
            float* row = samples + brickSampleIndex(0, y - base[1], z - base[2]);
// Kept rolled so GCC vectorises it rather than unrolling it into scalar code.
#pragma GCC unroll 1
            for (int x = 0; x < kBrickSize; ++x)
                row[x] += metaball::falloff((rx2[x] + ryz2) * invR2);
        }
    }
}

// Sums the raw falloff of every particle in the bins around one brick, in bin order and then
// particle order, so the result does not depend on which thread sums the brick.
void sumBrick(BrickedField& field, std::size_t brick, const ParticleBins& bins,
              const std::vector<IndexBox>& supports, int binReachBricks, float h, float radius) {
    const BrickCoord c = brickFromKey(field.keys[brick]);
    const int base[3] = {c.x * kBrickSize, c.y * kBrickSize, c.z * kBrickSize};
    float* samples = field.brickSamples(brick);
    for (int dz = -binReachBricks; dz <= binReachBricks; ++dz)
        for (int dy = -binReachBricks; dy <= binReachBricks; ++dy)
            for (int dx = -binReachBricks; dx <= binReachBricks; ++dx) {
                const std::uint64_t key = brickKey({c.x + dx, c.y + dy, c.z + dz});
                const auto it = std::lower_bound(bins.keys.begin(), bins.keys.end(), key);
                if (it == bins.keys.end() || *it != key) continue;
                const std::size_t bin = static_cast<std::size_t>(it - bins.keys.begin());
                for (std::size_t i = bins.starts[bin]; i < bins.starts[bin + 1]; ++i)
                    scatterParticle(bins.positions[i], supports[i], base, h, radius, samples);
            }
}

// Raw sum → fluid fraction; samples outside the clip box become 0.
void normaliseBrick(BrickedField& field, std::size_t brick, float weight, const Aabb* clipBox) {
    const BrickCoord c = brickFromKey(field.keys[brick]);
    const int base[3] = {c.x * kBrickSize, c.y * kBrickSize, c.z * kBrickSize};
    bool inside[3][kBrickSize];
    for (int a = 0; a < 3; ++a)
        for (int l = 0; l < kBrickSize; ++l) {
            const float pos = static_cast<float>(base[a] + l) * field.spacing;
            inside[a][l] = clipBox == nullptr || (pos >= clipBox->lo[a] && pos <= clipBox->hi[a]);
        }
    float* samples = field.brickSamples(brick);
    for (int z = 0; z < kBrickSize; ++z)
        for (int y = 0; y < kBrickSize; ++y)
            for (int x = 0; x < kBrickSize; ++x) {
                float& v = samples[brickSampleIndex(x, y, z)];
                v = inside[0][x] && inside[1][y] && inside[2][z] ? v * weight : 0.0f;
            }
}

void checkInputs(const Vec3* positions, std::size_t count, float particleSpacing,
                 const SurfaceParams& params) {
    if (!(particleSpacing > 0.0f) || !std::isfinite(particleSpacing))
        throw std::runtime_error("surface: particle spacing must be a positive number");
    if (!(params.cellSize > 0.0f) || !(params.kernelRadius > 0.0f))
        throw std::runtime_error("surface: cellSize and kernelRadius must be positive");
    if (!(params.isoLevel > 0.0f)) throw std::runtime_error("surface: isoLevel must be positive");
    if (count > UINT32_MAX) throw std::runtime_error("surface: too many particles");
    // Keeps brick coordinates inside the key range, with room for the kernel reach.
    const float limit = 0.5f * static_cast<float>(kBrickCoordLimit) * kBrickSize * params.cellSize *
                        particleSpacing;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3& p = positions[i];
        if (!isFinite(p) || std::fabs(p.x) > limit || std::fabs(p.y) > limit ||
            std::fabs(p.z) > limit)
            throw std::runtime_error("surface: particle " + std::to_string(i) +
                                     " has a non-finite or out-of-range position");
    }
}

}  // namespace

BrickedField sampleMetaballField(const Vec3* positions, std::size_t count, float particleSpacing,
                                 const SurfaceParams& params, const Aabb* clipBox,
                                 ThreadPool& pool) {
    checkInputs(positions, count, particleSpacing, params);
    const float h = params.cellSize * particleSpacing;           // m, sample spacing
    const float radius = params.kernelRadius * particleSpacing;  // m, metaball support R

    BrickedField field;
    field.origin = Vec3{};
    field.spacing = h;
    field.outsideValue = 0.0f;
    if (count == 0) return field;

    // Cells that can have a non-zero corner: corners within the clip box, one cell below it.
    IndexBox clipCells{{INT32_MIN, INT32_MIN, INT32_MIN}, {INT32_MAX, INT32_MAX, INT32_MAX}};
    if (clipBox != nullptr) {
        for (int a = 0; a < 3; ++a) {
            clipCells.lo[a] = ceilToInt(clipBox->lo[a] / h) - 1;
            clipCells.hi[a] = floorToInt(clipBox->hi[a] / h);
        }
    }
    // Cells with a corner within R of p: corners i with (p − R)/h < i < (p + R)/h, and the cell
    // below the lowest.
    const auto reachedCells = [&](const Vec3& p) {
        IndexBox box{};
        for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::max(ceilToInt((p[a] - radius) / h) - 1, clipCells.lo[a]);
            box.hi[a] = std::min(floorToInt((p[a] + radius) / h), clipCells.hi[a]);
        }
        return box;
    };

    const ParticleBins bins = binParticles(positions, count, h, pool);
    const std::size_t binCount = bins.keys.size();

    // Bricks reached by each bin's particles, as one brick box per bin.
    std::vector<IndexBox> binReach(binCount);
    pool.parallelFor(
        "surface.field.reach", binCount,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t b = begin; b < end; ++b) {
                IndexBox reach{{INT32_MAX, INT32_MAX, INT32_MAX},
                               {INT32_MIN, INT32_MIN, INT32_MIN}};
                for (std::size_t i = bins.starts[b]; i < bins.starts[b + 1]; ++i) {
                    const IndexBox cells = reachedCells(bins.positions[i]);
                    for (int a = 0; a < 3; ++a) {
                        if (cells.lo[a] > cells.hi[a]) continue;
                        reach.lo[a] = std::min(reach.lo[a], brickOf(cells.lo[a]));
                        reach.hi[a] = std::max(reach.hi[a], brickOf(cells.hi[a]));
                    }
                }
                binReach[b] = reach;
            }
        },
        LoopGrain::Batch);
    for (const IndexBox& reach : binReach)
        for (int x = reach.lo[0]; x <= reach.hi[0]; ++x)
            for (int y = reach.lo[1]; y <= reach.hi[1]; ++y)
                for (int z = reach.lo[2]; z <= reach.hi[2]; ++z)
                    field.keys.push_back(brickKey({x, y, z}));
    std::sort(field.keys.begin(), field.keys.end());
    field.keys.erase(std::unique(field.keys.begin(), field.keys.end()), field.keys.end());
    field.samples.assign(field.keys.size() * kBrickSampleCount, 0.0f);

    // Bins whose particles can reach a brick lie within this many bricks of it.
    const int binReachBricks = ceilToInt((radius / h + 1.0f) / kBrickSize);
    const float weight = metaball::fractionWeight(particleSpacing, radius);

    // Grid samples within R of each particle, per axis: (p − R)/h < i < (p + R)/h.
    std::vector<IndexBox> supports(count);
    pool.parallelFor("surface.field.supports", count, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
            for (int a = 0; a < 3; ++a) {
                supports[i].lo[a] = ceilToInt((bins.positions[i][a] - radius) / h);
                supports[i].hi[a] = floorToInt((bins.positions[i][a] + radius) / h);
            }
    });

    pool.parallelFor(
        "surface.field.scatter", field.keys.size(),
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t brick = begin; brick < end; ++brick)
                sumBrick(field, brick, bins, supports, binReachBricks, h, radius);
        },
        LoopGrain::Batch);
    pool.parallelFor(
        "surface.field.normalise", field.keys.size(),
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t brick = begin; brick < end; ++brick)
                normaliseBrick(field, brick, weight, clipBox);
        },
        LoopGrain::Batch);
    return field;
}

}  // namespace fluid
