#include "sim/surface/marching_cubes.h"

#include <array>
#include <cmath>
#include <cstdint>

#include "sim/surface/marching_cubes_tables.h"
#include "sim/surface/marching_cubes_vertex.h"
#include "sim/surface/surface_check.h"

namespace fluid {

namespace {

// A brick's samples with a rim of one sample below and two above on each axis: cells need the
// +1 corner, and central-difference gradients at those corners need one more.
constexpr int kPad = kBrickSize + 3;
constexpr int kPadCount = kPad * kPad * kPad;
constexpr int kEdgeSlots = kBrickSampleCount * 3;

int padIndex(int x, int y, int z) {
    return (z * kPad + y) * kPad + x;
}

// Stored-brick indices of the 27 bricks around one brick (itself included), -1 where missing.
using Neighbours = std::array<std::ptrdiff_t, 27>;
int neighbourSlot(int dx, int dy, int dz) {
    return ((dz + 1) * 3 + (dy + 1)) * 3 + (dx + 1);
}

// What pass 1 learns about one brick: its vertices (one per crossed edge it owns), the vertex
// of each owned edge, and each owned cell's marching-cubes case.
struct BrickMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<std::int32_t> edgeVertex;  // kEdgeSlots when the brick has vertices, else empty
    std::vector<std::uint8_t> cases;       // kBrickSampleCount
    std::size_t triangleCount = 0;
};

constexpr std::array<std::uint8_t, 256> makeTriangleCounts() {
    std::array<std::uint8_t, 256> counts{};
    for (int c = 0; c < 256; ++c) {
        int n = 0;
        while (n < 3 * mc::kMaxTrianglesPerCube && mc::kTriTable[c][n] >= 0) n += 3;
        counts[c] = static_cast<std::uint8_t>(n / 3);
    }
    return counts;
}
constexpr std::array<std::uint8_t, 256> kTriangleCounts = makeTriangleCounts();

Neighbours findNeighbours(const BrickedField& field, std::size_t brick) {
    const BrickCoord c = brickFromKey(field.keys[brick]);
    Neighbours n{};
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                n[neighbourSlot(dx, dy, dz)] = field.findBrick({c.x + dx, c.y + dy, c.z + dz});
    return n;
}

// Copies a brick and its rim from the stored bricks into `pad`.
void gatherPadded(const BrickedField& field, const Neighbours& neighbours,
                  std::vector<float>& pad) {
    std::array<int, kPad> offset{}, local{};
    for (int p = 0; p < kPad; ++p) {
        const int g = p - 1;
        offset[p] = g < 0 ? -1 : (g >= kBrickSize ? 1 : 0);
        local[p] = g - kBrickSize * offset[p];
    }
    for (int z = 0; z < kPad; ++z)
        for (int y = 0; y < kPad; ++y)
            for (int x = 0; x < kPad; ++x) {
                const std::ptrdiff_t n = neighbours[neighbourSlot(offset[x], offset[y], offset[z])];
                pad[padIndex(x, y, z)] =
                    n < 0 ? field.outsideValue
                          : field.brickSamples(n)[brickSampleIndex(local[x], local[y], local[z])];
            }
}

Vec3 gradient(const std::vector<float>& pad, const int p[3], float invTwoSpacing) {
    const int x = p[0], y = p[1], z = p[2];
    return mc::centralDifference(pad[padIndex(x - 1, y, z)], pad[padIndex(x + 1, y, z)],
                                 pad[padIndex(x, y - 1, z)], pad[padIndex(x, y + 1, z)],
                                 pad[padIndex(x, y, z - 1)], pad[padIndex(x, y, z + 1)],
                                 invTwoSpacing);
}

// Pass 1 for one brick: cases of its cells and vertices of the crossed edges it owns.
void meshBrick(const BrickedField& field, std::size_t brick, const Neighbours& neighbours,
               float isoLevel, std::vector<float>& pad, BrickMesh& mesh) {
    gatherPadded(field, neighbours, pad);
    const BrickCoord b = brickFromKey(field.keys[brick]);
    const int base[3] = {b.x * kBrickSize, b.y * kBrickSize, b.z * kBrickSize};
    const float invTwoSpacing = 0.5f / field.spacing;

    mesh.cases.assign(kBrickSampleCount, 0);
    for (int z = 0; z < kBrickSize; ++z)
        for (int y = 0; y < kBrickSize; ++y)
            for (int x = 0; x < kBrickSize; ++x) {
                unsigned cubeCase = 0;
                for (int c = 0; c < 8; ++c) {
                    const auto* o = mc::kCornerOffset[c];
                    if (pad[padIndex(x + 1 + o[0], y + 1 + o[1], z + 1 + o[2])] < isoLevel)
                        cubeCase |= 1u << c;
                }
                mesh.cases[brickSampleIndex(x, y, z)] = static_cast<std::uint8_t>(cubeCase);
                mesh.triangleCount += kTriangleCounts[cubeCase];
            }
    if (mesh.triangleCount == 0) return;

    mesh.edgeVertex.assign(kEdgeSlots, -1);
    for (int z = 0; z < kBrickSize; ++z)
        for (int y = 0; y < kBrickSize; ++y)
            for (int x = 0; x < kBrickSize; ++x) {
                const int p[3] = {x + 1, y + 1, z + 1};
                const float a = pad[padIndex(p[0], p[1], p[2])];
                for (int axis = 0; axis < 3; ++axis) {
                    int q[3] = {p[0], p[1], p[2]};
                    ++q[axis];
                    const float bValue = pad[padIndex(q[0], q[1], q[2])];
                    const bool aInside = a >= isoLevel;
                    if (aInside == (bValue >= isoLevel)) continue;
                    const float t = mc::edgeCrossing(a, bValue, isoLevel);
                    float grid[3] = {static_cast<float>(base[0] + x),
                                     static_cast<float>(base[1] + y),
                                     static_cast<float>(base[2] + z)};
                    grid[axis] += t;
                    const Vec3 normal =
                        mc::edgeNormal(gradient(pad, p, invTwoSpacing),
                                       gradient(pad, q, invTwoSpacing), t, axis, aInside);
                    mesh.edgeVertex[brickSampleIndex(x, y, z) * 3 + axis] =
                        static_cast<std::int32_t>(mesh.positions.size());
                    mesh.positions.push_back(field.origin +
                                             Vec3{grid[0], grid[1], grid[2]} * field.spacing);
                    mesh.normals.push_back(normal);
                }
            }
}

// Pass 2 for one brick: triangles as global vertex indices, written from `out`.
void triangulateBrick(std::size_t brick, const Neighbours& neighbours,
                      const std::vector<BrickMesh>& meshes,
                      const std::vector<std::uint32_t>& vertexOffsets, std::uint32_t* out) {
    const BrickMesh& mesh = meshes[brick];
    for (int z = 0; z < kBrickSize; ++z)
        for (int y = 0; y < kBrickSize; ++y)
            for (int x = 0; x < kBrickSize; ++x) {
                const std::uint8_t cubeCase = mesh.cases[brickSampleIndex(x, y, z)];
                const std::int8_t* edges = mc::kTriTable[cubeCase];
                for (int i = 0; i < 3 * kTriangleCounts[cubeCase]; ++i) {
                    const int e = edges[i];
                    const int m[3] = {x + mc::kEdgeOrigin[e][0], y + mc::kEdgeOrigin[e][1],
                                      z + mc::kEdgeOrigin[e][2]};
                    const int o[3] = {m[0] / kBrickSize, m[1] / kBrickSize, m[2] / kBrickSize};
                    const std::ptrdiff_t owner = neighbours[neighbourSlot(o[0], o[1], o[2])];
                    FLUID_SURFACE_CHECK(owner >= 0 && !meshes[owner].edgeVertex.empty());
                    const int slot =
                        brickSampleIndex(m[0] - o[0] * kBrickSize, m[1] - o[1] * kBrickSize,
                                         m[2] - o[2] * kBrickSize) *
                            3 +
                        mc::kEdgeAxis[e];
                    const std::int32_t v = meshes[owner].edgeVertex[slot];
                    FLUID_SURFACE_CHECK(v >= 0);
                    *out++ = vertexOffsets[owner] + static_cast<std::uint32_t>(v);
                }
            }
}

}  // namespace

void polygonize(const BrickedField& field, float isoLevel, ThreadPool& pool, TriangleMesh& out) {
    FLUID_SURFACE_CHECK(field.outsideValue < isoLevel);
    FLUID_SURFACE_CHECK(field.spacing > 0.0f);
    FLUID_SURFACE_CHECK(field.samples.size() == field.keys.size() * kBrickSampleCount);
    out.clear();
    const std::size_t brickCount = field.brickCount();
    std::vector<Neighbours> neighbours(brickCount);
    std::vector<BrickMesh> meshes(brickCount);

    pool.parallelFor(
        "surface.mc.vertices", brickCount,
        [&](std::size_t begin, std::size_t end) {
            std::vector<float> pad(kPadCount);
            for (std::size_t b = begin; b < end; ++b) {
                neighbours[b] = findNeighbours(field, b);
                meshBrick(field, b, neighbours[b], isoLevel, pad, meshes[b]);
            }
        },
        LoopGrain::Batch);

    // Serial prefix sums in brick order fix where each brick's output goes.
    std::vector<std::uint32_t> vertexOffsets(brickCount + 1, 0);
    std::vector<std::size_t> indexOffsets(brickCount + 1, 0);
    for (std::size_t b = 0; b < brickCount; ++b) {
        const std::size_t vertices = vertexOffsets[b] + meshes[b].positions.size();
        FLUID_SURFACE_CHECK(vertices <= UINT32_MAX);
        vertexOffsets[b + 1] = static_cast<std::uint32_t>(vertices);
        indexOffsets[b + 1] = indexOffsets[b] + 3 * meshes[b].triangleCount;
    }
    out.positions.resize(vertexOffsets[brickCount]);
    out.normals.resize(vertexOffsets[brickCount]);
    out.indices.resize(indexOffsets[brickCount]);

    pool.parallelFor(
        "surface.mc.triangles", brickCount,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t b = begin; b < end; ++b) {
                const BrickMesh& mesh = meshes[b];
                std::copy(mesh.positions.begin(), mesh.positions.end(),
                          out.positions.begin() + vertexOffsets[b]);
                std::copy(mesh.normals.begin(), mesh.normals.end(),
                          out.normals.begin() + vertexOffsets[b]);
                if (mesh.triangleCount > 0)
                    triangulateBrick(b, neighbours[b], meshes, vertexOffsets,
                                     out.indices.data() + indexOffsets[b]);
            }
        },
        LoopGrain::Batch);
}

DenseField sampleField(const std::function<float(const Vec3&)>& field, const Aabb& box,
                       float spacing, float outsideValue) {
    FLUID_SURFACE_CHECK(spacing > 0.0f);
    DenseField dense;
    const Vec3 size = box.size();
    dense.nx = static_cast<int>(std::floor(size.x / spacing)) + 1;
    dense.ny = static_cast<int>(std::floor(size.y / spacing)) + 1;
    dense.nz = static_cast<int>(std::floor(size.z / spacing)) + 1;
    dense.origin = box.lo;
    dense.spacing = spacing;
    dense.outsideValue = outsideValue;
    dense.values.resize(static_cast<std::size_t>(dense.nx) * dense.ny * dense.nz);
    for (int k = 0; k < dense.nz; ++k)
        for (int j = 0; j < dense.ny; ++j)
            for (int i = 0; i < dense.nx; ++i)
                dense.at(i, j, k) =
                    field(box.lo + Vec3{static_cast<float>(i), static_cast<float>(j),
                                        static_cast<float>(k)} *
                                       spacing);
    return dense;
}

BrickedField toBrickedField(const DenseField& dense) {
    BrickedField field;
    field.origin = dense.origin;
    field.spacing = dense.spacing;
    field.outsideValue = dense.outsideValue;
    // Bricks from grid index -1 to n cover the array and a rim of outside samples around it.
    const int lo = brickOf(-1);
    const int hi[3] = {brickOf(dense.nx), brickOf(dense.ny), brickOf(dense.nz)};
    for (int bx = lo; bx <= hi[0]; ++bx)
        for (int by = lo; by <= hi[1]; ++by)
            for (int bz = lo; bz <= hi[2]; ++bz) field.keys.push_back(brickKey({bx, by, bz}));
    field.samples.assign(field.keys.size() * kBrickSampleCount, dense.outsideValue);
    for (std::size_t b = 0; b < field.keys.size(); ++b) {
        const BrickCoord c = brickFromKey(field.keys[b]);
        float* samples = field.brickSamples(b);
        for (int z = 0; z < kBrickSize; ++z)
            for (int y = 0; y < kBrickSize; ++y)
                for (int x = 0; x < kBrickSize; ++x) {
                    const int i = c.x * kBrickSize + x, j = c.y * kBrickSize + y,
                              k = c.z * kBrickSize + z;
                    if (i >= 0 && j >= 0 && k >= 0 && i < dense.nx && j < dense.ny && k < dense.nz)
                        samples[brickSampleIndex(x, y, z)] = dense.at(i, j, k);
                }
    }
    return field;
}

void polygonize(const DenseField& field, float isoLevel, ThreadPool& pool, TriangleMesh& out) {
    polygonize(toBrickedField(field), isoLevel, pool, out);
}

}  // namespace fluid
