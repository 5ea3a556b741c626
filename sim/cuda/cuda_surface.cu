#include <cuda_runtime.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sim/cuda/cuda_check.h"
#include "sim/cuda/cuda_surface.h"
#include "sim/cuda/surface_device_array.cuh"
#include "sim/cuda/surface_kernels.cuh"
#include "sim/surface/brick_field.h"
#include "sim/surface/metaball.h"
#include "sim/surface/surface_check.h"

namespace fluid {

using namespace surface_cuda;

std::size_t SurfaceCounts::samplesEvaluated() const {
    return occupiedBricks * kBrickSampleCount;
}

namespace {

// First guess of the occupied bricks: a compact block has about one per 64 particles, spray up
// to 8 per particle; a call that needs more grows the capacity and redoes the brick passes.
constexpr std::size_t kMinBrickCapacity = 4096;
constexpr std::size_t kParticlesPerBrickGuess = 32;
constexpr int kMaxBrickGrowths = 16;

int ceilLog2(std::size_t n) {
    int bits = 0;
    while ((std::size_t{1} << bits) < n) ++bits;
    return bits;
}

// The CPU backend's checks and derived quantities (metaball_field.cpp), so both accept the same
// input and compute the field from the same numbers.
FieldSettings makeSettings(float particleSpacing, const SurfaceParams& params,
                           const Aabb* clipBox) {
    if (!(particleSpacing > 0.0f) || !std::isfinite(particleSpacing))
        throw std::runtime_error("surface: particle spacing must be a positive number");
    if (!(params.cellSize > 0.0f) || !(params.kernelRadius > 0.0f))
        throw std::runtime_error("surface: cellSize and kernelRadius must be positive");
    if (!(params.isoLevel > 0.0f)) throw std::runtime_error("surface: isoLevel must be positive");
    FieldSettings s;
    s.sampleSpacing = params.cellSize * particleSpacing;
    s.radius = params.kernelRadius * particleSpacing;
    s.invRadiusSquared = 1.0f / (s.radius * s.radius);
    s.weight = metaball::fractionWeight(particleSpacing, s.radius);
    s.isoLevel = params.isoLevel;
    s.positionLimit = 0.5f * static_cast<float>(kBrickCoordLimit) * kBrickSize * params.cellSize *
                      particleSpacing;
    if (clipBox != nullptr) {
        s.hasClip = 1;
        s.clipBox = *clipBox;
        for (int a = 0; a < 3; ++a) {
            s.clipCellLo[a] = static_cast<int>(std::ceil(clipBox->lo[a] / s.sampleSpacing)) - 1;
            s.clipCellHi[a] = static_cast<int>(std::floor(clipBox->hi[a] / s.sampleSpacing));
        }
    }
    return s;
}

// Timestamps between the stages of one extraction.
class StageEvents {
  public:
    static constexpr int kCount = 6;
    StageEvents() {
        for (cudaEvent_t& e : m_events) {
            const cudaError_t status = cudaEventCreate(&e);
            if (status != cudaSuccess) {
                destroyCreated();  // a constructor that throws runs no destructor
                FS_CUDA_CHECK(status);
            }
        }
    }
    ~StageEvents() { destroyCreated(); }
    StageEvents(const StageEvents&) = delete;
    StageEvents& operator=(const StageEvents&) = delete;

    void record(int i, cudaStream_t stream) { FS_CUDA_CHECK(cudaEventRecord(m_events[i], stream)); }
    // Milliseconds from event i to i + 1; both have completed.
    double elapsedMs(int i) const {
        float ms = 0.0f;
        FS_CUDA_CHECK(cudaEventElapsedTime(&ms, m_events[i], m_events[i + 1]));
        return ms;
    }

  private:
    void destroyCreated() noexcept {
        for (cudaEvent_t e : m_events) {
            if (e != nullptr) FS_CUDA_CHECK_NOTHROW(cudaEventDestroy(e));
        }
    }

    std::array<cudaEvent_t, kCount> m_events{};
};

// Makes a device current before the members that allocate on it are constructed.
struct DeviceBinding {
    explicit DeviceBinding(int cudaDevice) { FS_CUDA_CHECK(cudaSetDevice(cudaDevice)); }
};

}  // namespace

struct CudaSurfaceExtractor::Impl {
    DeviceBinding binding;
    int device = 0;
    int smCount = 1;
    std::size_t brickCapacity = 0;

    DeviceArray<FrameReport> report;
    DeviceArray<Aabb> bounds;
    DeviceArray<BinGrid> grid;
    DeviceArray<unsigned char> temp;
    DeviceArray<std::uint32_t> binKeys[2], particleOrder[2], binStart, binEnd;
    DeviceArray<float4> sortedPositions;
    DeviceArray<std::uint64_t> brickTable, brickKeys;
    DeviceArray<float> samples;
    DeviceArray<std::uint32_t> cellOffsets;
    DeviceArray<int> neighbours;
    DeviceArray<unsigned long long> brickVertices, brickTriangles, vertexOffsets, triangleOffsets;
    PinnedHost<FrameReport> hostReport;

    // The host-mesh path's own output buffers.
    DeviceArray<Vec3> meshPositions, meshNormals;
    DeviceArray<std::uint32_t> meshIndices;

    bool timing = false;
    StageEvents events;
    CudaSurfaceStageTimes times;
    int hostSyncs = 0;

    Workspace ws;

    explicit Impl(int cudaDevice) : binding(cudaDevice), device(cudaDevice) {
        FS_CUDA_CHECK(cudaDeviceGetAttribute(&smCount, cudaDevAttrMultiProcessorCount, device));
        report.reserve(1);
        bounds.reserve(1);
        grid.reserve(1);
        ws.smCount = smCount;
        ws.report = report.data();
        ws.bounds = bounds.data();
        ws.grid = grid.data();
    }

    void reserveTemp(std::size_t bytes) {
        temp.reserve(bytes);
        ws.temp = temp.data();
        ws.tempBytes = temp.capacity();
    }

    void reserveParticles(std::size_t count) {
        for (int i = 0; i < 2; ++i) {
            binKeys[i].reserve(count);
            particleOrder[i].reserve(count);
            ws.binKeys[i] = binKeys[i].data();
            ws.particleOrder[i] = particleOrder[i].data();
        }
        sortedPositions.reserve(count);
        ws.sortedPositions = sortedPositions.data();
        // At least as many bin slots as particles; fixed by the capacity so it only grows.
        ws.slotBits = std::max(10, ceilLog2(binKeys[0].capacity()));
        const std::size_t slots = std::size_t{1} << ws.slotBits;
        binStart.reserve(slots);
        binEnd.reserve(slots);
        ws.binStart = binStart.data();
        ws.binEnd = binEnd.data();
        ws.particleCount = count;
        reserveTemp(binningTempBytes(count, ws.slotBits));
    }

    void reserveBricks(std::size_t capacity) {
        brickCapacity = std::max(brickCapacity, capacity);
        ws.brickCapacity = brickCapacity;
        // Twice the capacity keeps the hash set at most half full while it fits.
        ws.brickTableBits = ceilLog2(2 * brickCapacity);
        const std::size_t slots = std::size_t{1} << ws.brickTableBits;
        brickTable.reserve(slots);
        brickKeys.reserve(slots);
        samples.reserve(brickCapacity * kBrickSampleCount);
        cellOffsets.reserve(brickCapacity * kBrickSampleCount);
        neighbours.reserve(brickCapacity * 27);
        for (DeviceArray<unsigned long long>* a :
             {&brickVertices, &brickTriangles, &vertexOffsets, &triangleOffsets})
            a->reserve(brickCapacity + 1);
        ws.brickTable = brickTable.data();
        ws.brickKeys = brickKeys.data();
        ws.samples = samples.data();
        ws.cellOffsets = cellOffsets.data();
        ws.neighbours = neighbours.data();
        ws.brickVertices = brickVertices.data();
        ws.brickTriangles = brickTriangles.data();
        ws.vertexOffsets = vertexOffsets.data();
        ws.triangleOffsets = triangleOffsets.data();
        reserveTemp(
            std::max(brickListTempBytes(ws.brickTableBits), meshScanTempBytes(brickCapacity)));
    }

    void mark(int stage, cudaStream_t stream) {
        if (timing) events.record(stage, stream);
    }

    SurfaceCounts extract(const Vec3* positions, std::size_t count, float particleSpacing,
                          const SurfaceParams& params, const Aabb* clipBox, cudaStream_t stream,
                          const DeviceMeshBuffers& buffers) {
        const FieldSettings settings = makeSettings(particleSpacing, params, clipBox);
        if (count > UINT32_MAX) throw std::runtime_error("surface: too many particles");
        hostSyncs = 0;
        times = {};
        if (count == 0) return {};
        FS_CUDA_CHECK(cudaSetDevice(device));
        reserveParticles(count);
        reserveBricks(std::max(kMinBrickCapacity, count / kParticlesPerBrickGuess));
        const MeshOutput out{buffers.positions, buffers.normals, buffers.indices,
                             buffers.vertexCapacity, buffers.indexCapacity};

        mark(0, stream);
        binParticles(ws, positions, settings, stream);
        mark(1, stream);
        const FrameReport& r = *hostReport.get();
        for (int growth = 0;; ++growth) {
            listOccupiedBricks(ws, settings, stream);
            mark(2, stream);
            sampleField(ws, settings, stream);
            mark(3, stream);
            countMesh(ws, settings, out, stream);
            mark(4, stream);
            writeMesh(ws, settings, out, stream);
            mark(5, stream);
            FS_CUDA_CHECK(cudaMemcpyAsync(hostReport.get(), ws.report, sizeof(FrameReport),
                                          cudaMemcpyDeviceToHost, stream));
            FS_CUDA_CHECK(cudaStreamSynchronize(stream));
            ++hostSyncs;
            if (r.flags & kFlagBadPosition)
                throw std::runtime_error("surface: particle " + std::to_string(r.firstBadParticle) +
                                         " has a non-finite or out-of-range position");
            FLUID_SURFACE_CHECK((r.flags & kFlagMeshError) == 0);
            if ((r.flags & kFlagBrickOverflow) == 0) break;
            if (growth == kMaxBrickGrowths)
                throw std::runtime_error(
                    "surface: occupied bricks keep outgrowing the scratch space");
            reserveBricks(std::max<std::size_t>(2 * brickCapacity, 2 * r.bricksFound));
        }
        if (timing) {
            times.binningMs = events.elapsedMs(0);
            times.brickMarkingMs = events.elapsedMs(1);
            times.fieldMs = events.elapsedMs(2);
            times.classifyScanMs = events.elapsedMs(3);
            times.writeMs = events.elapsedMs(4);
        }
        SurfaceCounts counts;
        counts.vertices = r.vertices;
        counts.indices = 3 * r.triangles;
        counts.fits = r.fits != 0;
        counts.occupiedBricks = r.brickCount;
        return counts;
    }

    DeviceMeshBuffers ownBuffers() const {
        return {meshPositions.data(), meshNormals.data(), meshIndices.data(),
                meshPositions.capacity(), meshIndices.capacity()};
    }

    SurfaceStats extractToHost(const Vec3* positions, std::size_t count, float particleSpacing,
                               const SurfaceParams& params, const Aabb* clipBox,
                               cudaStream_t stream, TriangleMesh& mesh) {
        SurfaceCounts counts =
            extract(positions, count, particleSpacing, params, clipBox, stream, ownBuffers());
        int syncs = hostSyncs;
        if (!counts.fits) {
            meshPositions.reserve(counts.vertices);
            meshNormals.reserve(counts.vertices);
            meshIndices.reserve(counts.indices);
            counts =
                extract(positions, count, particleSpacing, params, clipBox, stream, ownBuffers());
            syncs += hostSyncs;
            FLUID_SURFACE_CHECK(counts.fits);
        }
        mesh.positions.resize(counts.vertices);
        mesh.normals.resize(counts.vertices);
        mesh.indices.resize(counts.indices);
        if (counts.vertices > 0) {
            FS_CUDA_CHECK(cudaMemcpyAsync(mesh.positions.data(), meshPositions.data(),
                                          counts.vertices * sizeof(Vec3), cudaMemcpyDeviceToHost,
                                          stream));
            FS_CUDA_CHECK(cudaMemcpyAsync(mesh.normals.data(), meshNormals.data(),
                                          counts.vertices * sizeof(Vec3), cudaMemcpyDeviceToHost,
                                          stream));
        }
        if (counts.indices > 0)
            FS_CUDA_CHECK(cudaMemcpyAsync(mesh.indices.data(), meshIndices.data(),
                                          counts.indices * sizeof(std::uint32_t),
                                          cudaMemcpyDeviceToHost, stream));
        FS_CUDA_CHECK(cudaStreamSynchronize(stream));
        hostSyncs = syncs + 1;
        SurfaceStats stats;
        stats.occupiedBricks = counts.occupiedBricks;
        stats.samplesEvaluated = counts.samplesEvaluated();
        stats.triangles = counts.triangles();
        stats.vertices = counts.vertices;
        return stats;
    }
};

CudaSurfaceExtractor::CudaSurfaceExtractor(int cudaDevice)
    : m_impl(std::make_unique<Impl>(cudaDevice)) {}

CudaSurfaceExtractor::~CudaSurfaceExtractor() = default;

SurfaceCounts CudaSurfaceExtractor::extract(const Vec3* devicePositions, std::size_t count,
                                            float particleSpacing, const SurfaceParams& params,
                                            const Aabb* clipBox, cudaStream_t stream,
                                            const DeviceMeshBuffers& out) {
    return m_impl->extract(devicePositions, count, particleSpacing, params, clipBox, stream, out);
}

SurfaceStats CudaSurfaceExtractor::extractToHost(const Vec3* devicePositions, std::size_t count,
                                                 float particleSpacing, const SurfaceParams& params,
                                                 const Aabb* clipBox, cudaStream_t stream,
                                                 TriangleMesh& out) {
    return m_impl->extractToHost(devicePositions, count, particleSpacing, params, clipBox, stream,
                                 out);
}

void CudaSurfaceExtractor::setStageTiming(bool enabled) {
    m_impl->timing = enabled;
}

const CudaSurfaceStageTimes& CudaSurfaceExtractor::lastStageTimes() const {
    return m_impl->times;
}

int CudaSurfaceExtractor::lastHostSyncs() const {
    return m_impl->hostSyncs;
}

namespace {

// Host positions in, host mesh out: uploads on a stream of its own.
class CudaHostSurfaceExtractor final : public SurfaceExtractor {
  public:
    explicit CudaHostSurfaceExtractor(int cudaDevice) : m_extractor(cudaDevice) {
        FS_CUDA_CHECK(cudaStreamCreateWithFlags(&m_stream, cudaStreamNonBlocking));
    }
    ~CudaHostSurfaceExtractor() override { FS_CUDA_CHECK_NOTHROW(cudaStreamDestroy(m_stream)); }
    CudaHostSurfaceExtractor(const CudaHostSurfaceExtractor&) = delete;
    CudaHostSurfaceExtractor& operator=(const CudaHostSurfaceExtractor&) = delete;

    SurfaceStats extract(const Vec3* positions, std::size_t count, float particleSpacing,
                         const SurfaceParams& params, const Aabb* clipBox,
                         TriangleMesh& out) override {
        m_positions.reserve(count);
        if (count > 0)
            FS_CUDA_CHECK(cudaMemcpyAsync(m_positions.data(), positions, count * sizeof(Vec3),
                                          cudaMemcpyHostToDevice, m_stream));
        return m_extractor.extractToHost(m_positions.data(), count, particleSpacing, params,
                                         clipBox, m_stream, out);
    }

  private:
    CudaSurfaceExtractor m_extractor;
    cudaStream_t m_stream = nullptr;
    DeviceArray<Vec3> m_positions;
};

}  // namespace

std::unique_ptr<SurfaceExtractor> makeCudaSurfaceExtractor(int cudaDevice) {
    return std::make_unique<CudaHostSurfaceExtractor>(cudaDevice);
}

}  // namespace fluid
