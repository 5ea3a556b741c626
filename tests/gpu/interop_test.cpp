// CUDA-OpenGL interop of the renderer's fluid buffers (engine/gl/cuda_gl_interop.h) and the
// asynchronous readback on a real GPU: CUDA writes meshes and particles into the mapped GL
// buffers, the renderer draws them, and the pixels must equal those of the same geometry
// uploaded from the host. Also times the map -> write -> unmap round trip. Needs CUDA device 0
// with its NVIDIA EGL device; run by tests/gpu/run.sh, not by CTest. Lines starting with
// "summary:" are collected by run.sh.
#include <cuda_runtime_api.h>
#include <glad/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/gl/cuda_gl_interop.h"
#include "engine/gl/egl_context.h"
#include "engine/gl/renderer.h"
#include "sim/cuda/cuda_check.h"
#include "tests/gl/test_frames.h"
#include "tests/gl/test_meshes.h"
#include "tests/gpu/interop_kernels.h"

namespace fluid {
namespace {

using Clock = std::chrono::steady_clock;

// $FLUIDSIM_SHADER_DIR when set, else the bundle's shaders/ beside gpu-tests/, else the
// resolver's defaults (the source tree).
std::filesystem::path shaderDirectory() {
    if (std::getenv("FLUIDSIM_SHADER_DIR") != nullptr) return {};
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error) return {};
    const std::filesystem::path bundled = exe.parent_path().parent_path() / "shaders";
    return std::filesystem::is_regular_file(bundled / "common.glsl", error)
               ? bundled
               : std::filesystem::path{};
}

RenderSettings settings(int width, int height) {
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.msaaSamples = 4;
    s.shaderDir = shaderDirectory();
    return s;
}

TriangleMesh translated(TriangleMesh mesh, const Vec3& offset) {
    for (Vec3& p : mesh.positions) p = p + offset;
    return mesh;
}

int differingPixels(const ImageRgba8& a, const ImageRgba8& b) {
    if (a.pixels.size() != b.pixels.size()) return -1;
    int count = 0;
    for (std::size_t i = 0; i < a.pixels.size(); i += 4) {
        count += !std::equal(&a.pixels[i], &a.pixels[i] + 4, &b.pixels[i]);
    }
    return count;
}

// Device copy of a host array, freed on destruction.
template <typename T>
class DeviceArray {
  public:
    explicit DeviceArray(const std::vector<T>& host) : m_count(host.size()) {
        void* data = nullptr;
        FS_CUDA_CHECK(cudaMalloc(&data, bytes()));
        m_data = static_cast<T*>(data);
        FS_CUDA_CHECK(cudaMemcpy(m_data, host.data(), bytes(), cudaMemcpyHostToDevice));
    }
    ~DeviceArray() { FS_CUDA_CHECK_NOTHROW(cudaFree(m_data)); }
    DeviceArray(const DeviceArray&) = delete;
    DeviceArray& operator=(const DeviceArray&) = delete;

    const T* data() const { return m_data; }
    std::size_t size() const { return m_count; }
    std::size_t bytes() const { return m_count * sizeof(T); }

  private:
    T* m_data = nullptr;
    std::size_t m_count;
};

// A mesh kept on the device, written into the mapped buffers the way a CUDA extractor would.
struct DeviceMesh {
    explicit DeviceMesh(const TriangleMesh& mesh)
        : positions(mesh.positions), normals(mesh.normals), indices(mesh.indices) {}
    DeviceArray<Vec3> positions;
    DeviceArray<Vec3> normals;
    DeviceArray<std::uint32_t> indices;
};

class InteropTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        try {
            FS_CUDA_CHECK(cudaSetDevice(0));
            s_context = EglContext::create(0);
            std::printf("EGL %s on %s; GL %s, %s\n", s_context->eglVendor().c_str(),
                        s_context->deviceDescription().c_str(), s_context->glRenderer().c_str(),
                        s_context->glVersion().c_str());
        } catch (const std::exception& e) {
            s_setupError = e.what();
        }
    }
    static void TearDownTestSuite() { s_context.reset(); }

    void SetUp() override {
        ASSERT_TRUE(s_setupError.empty()) << s_setupError;
        FS_CUDA_CHECK(cudaStreamCreate(&m_stream));
    }
    void TearDown() override {
        if (m_stream != nullptr) FS_CUDA_CHECK_NOTHROW(cudaStreamDestroy(m_stream));
    }

    // Positions through the translate kernel, normals and indices device to device: one map.
    void writeMesh(CudaGlMeshBuffers& interop, const DeviceMesh& mesh, const Vec3& offset) {
        const MappedFluidGeometry mapped = interop.map(m_stream);
        ASSERT_GE(mapped.vertexCapacity, mesh.positions.size());
        ASSERT_GE(mapped.indexCapacity, mesh.indices.size());
        test::launchTranslate(mesh.positions.data(), mesh.positions.size(), offset,
                              mapped.positions, m_stream);
        FS_CUDA_CHECK(cudaMemcpyAsync(mapped.normals, mesh.normals.data(), mesh.normals.bytes(),
                                      cudaMemcpyDeviceToDevice, m_stream));
        FS_CUDA_CHECK(cudaMemcpyAsync(mapped.indices, mesh.indices.data(), mesh.indices.bytes(),
                                      cudaMemcpyDeviceToDevice, m_stream));
        interop.unmap();
    }

    static ImageRgba8 renderUploaded(const RenderSettings& s, const TriangleMesh& mesh) {
        Renderer renderer(s);
        RenderFrameInputs frame = test::frameLookingAtOrigin();
        frame.fluidSurface = &mesh;
        ImageRgba8 image;
        renderer.render(frame, image);
        return image;
    }

    static ImageRgba8 renderGpu(Renderer& renderer, const GpuFluidGeometry& gpu) {
        RenderFrameInputs frame = test::frameLookingAtOrigin();
        frame.gpuGeometry = &gpu;
        ImageRgba8 image;
        renderer.render(frame, image);
        return image;
    }

    static std::unique_ptr<EglContext> s_context;
    static std::string s_setupError;
    cudaStream_t m_stream = nullptr;
};

std::unique_ptr<EglContext> InteropTest::s_context;
std::string InteropTest::s_setupError;

TEST_F(InteropTest, MeshWrittenByCudaEqualsUploadedMesh) {
    const RenderSettings s = settings(320, 240);
    const TriangleMesh sphere = test::makeIcosphere({0, 0, 0}, 0.5f, 4);
    const Vec3 offset{0.15f, -0.1f, 0.05f};
    const ImageRgba8 expected = renderUploaded(s, translated(sphere, offset));

    Renderer renderer(s);
    CudaGlMeshBuffers interop(renderer.fluidGeometryBuffers());
    interop.reserve(sphere.positions.size(), sphere.indices.size(), 0);
    const DeviceMesh deviceMesh(sphere);
    writeMesh(interop, deviceMesh, offset);
    const ImageRgba8 image =
        renderGpu(renderer, {sphere.positions.size(), sphere.indices.size(), 0});
    EXPECT_EQ(differingPixels(image, expected), 0);

    const ImageRgba8 background = renderGpu(renderer, {});
    EXPECT_GT(differingPixels(image, background), 1000) << "the sphere was drawn";
}

TEST_F(InteropTest, GrowthReRegistersAndTheNewStoresAreDrawn) {
    const RenderSettings s = settings(320, 240);
    const TriangleMesh small = test::makeIcosphere({0, 0, 0}, 0.3f, 2);  // 162 vertices
    const TriangleMesh large = test::makeIcosphere({0, 0, 0}, 0.6f, 6);  // 40962 vertices
    const Vec3 offset{-0.2f, 0.1f, 0.0f};
    const ImageRgba8 expectedSmall = renderUploaded(s, translated(small, offset));
    const ImageRgba8 expectedLarge = renderUploaded(s, translated(large, offset));
    const DeviceMesh deviceSmall(small);
    const DeviceMesh deviceLarge(large);

    Renderer renderer(s);
    CudaGlMeshBuffers interop(renderer.fluidGeometryBuffers());
    EXPECT_EQ(interop.registrations(), 1);
    EXPECT_FALSE(interop.reserve(small.positions.size(), small.indices.size(), 0))
        << "the minimum stores already hold the small mesh";
    writeMesh(interop, deviceSmall, offset);
    EXPECT_EQ(
        differingPixels(renderGpu(renderer, {small.positions.size(), small.indices.size(), 0}),
                        expectedSmall),
        0);

    EXPECT_TRUE(interop.reserve(large.positions.size(), large.indices.size(), 0));
    EXPECT_EQ(interop.registrations(), 2);
    writeMesh(interop, deviceLarge, offset);
    EXPECT_EQ(
        differingPixels(renderGpu(renderer, {large.positions.size(), large.indices.size(), 0}),
                        expectedLarge),
        0);

    EXPECT_FALSE(interop.reserve(small.positions.size(), small.indices.size(), 0));
    writeMesh(interop, deviceSmall, offset);
    EXPECT_EQ(
        differingPixels(renderGpu(renderer, {small.positions.size(), small.indices.size(), 0}),
                        expectedSmall),
        0);
    EXPECT_EQ(interop.registrations(), 2) << "a smaller frame re-registers nothing";
}

TEST_F(InteropTest, ParticlesCopiedIntoTheMappedBufferEqualUploadedParticles) {
    const RenderSettings s = settings(320, 240);
    std::vector<Vec3> particles;
    for (int i = 0; i < 200; ++i) {
        const float t = static_cast<float>(i) / 200.0f;
        particles.push_back({-0.8f + 1.6f * t, 0.5f * std::sin(12.0f * t), 0.3f - 0.6f * t});
    }
    RenderFrameInputs frame = test::frameLookingAtOrigin();
    frame.particleRadius = 0.03f;  // m
    ImageRgba8 expected, image;
    {
        Renderer reference(s);
        frame.particlePositions = particles.data();
        frame.particleCount = particles.size();
        reference.render(frame, expected);
    }

    Renderer renderer(s);
    CudaGlMeshBuffers interop(renderer.fluidGeometryBuffers());
    interop.reserve(0, 0, particles.size());
    const DeviceArray<Vec3> deviceParticles(particles);
    const MappedFluidGeometry mapped = interop.map(m_stream);
    ASSERT_GE(mapped.particleCapacity, particles.size());
    FS_CUDA_CHECK(cudaMemcpyAsync(mapped.particles, deviceParticles.data(), deviceParticles.bytes(),
                                  cudaMemcpyDeviceToDevice, m_stream));
    interop.unmap();

    const GpuFluidGeometry gpu{0, 0, particles.size()};
    frame.particlePositions = nullptr;
    frame.particleCount = 0;
    frame.gpuGeometry = &gpu;
    renderer.render(frame, image);
    EXPECT_EQ(differingPixels(image, expected), 0);
}

TEST_F(InteropTest, AsyncReadbackEqualsSynchronousFramesInOrder) {
    Renderer renderer(settings(1280, 720));
    constexpr int kFrames = 6;
    std::vector<TriangleMesh> spheres;
    for (int i = 0; i < kFrames; ++i) {
        spheres.push_back(
            test::makeIcosphere({-0.5f + 0.2f * static_cast<float>(i), 0.0f, 0.0f}, 0.4f, 4));
    }
    RenderFrameInputs frame = test::frameLookingAtOrigin();
    std::vector<ImageRgba8> expected(kFrames), collected;
    for (int i = 0; i < kFrames; ++i) {
        frame.fluidSurface = &spheres[i];
        renderer.render(frame, expected[i]);
    }
    ImageRgba8 image;
    for (int i = 0; i < kFrames; ++i) {
        frame.fluidSurface = &spheres[i];
        renderer.renderAsync(frame);
        while (renderer.collectFrame(image, false)) collected.push_back(image);
    }
    while (renderer.collectFrame(image, true)) collected.push_back(image);
    ASSERT_EQ(collected.size(), expected.size());
    for (int i = 0; i < kFrames; ++i) {
        EXPECT_EQ(differingPixels(collected[i], expected[i]), 0) << "frame " << i;
    }
}

double medianMicroseconds(std::vector<double> samples) {
    std::sort(samples.begin(), samples.end());
    return samples[samples.size() / 2];
}

TEST_F(InteropTest, MapWriteUnmapRoundTripTime) {
    Renderer renderer(settings(1280, 720));
    CudaGlMeshBuffers interop(renderer.fluidGeometryBuffers());
    const TriangleMesh sphere = test::makeIcosphere({0, 0, 0}, 0.5f, 6);  // 40962 vertices
    interop.reserve(sphere.positions.size(), sphere.indices.size(), 0);
    const DeviceMesh deviceMesh(sphere);
    glFinish();
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

    constexpr int kWarmup = 10;
    constexpr int kRuns = 200;
    std::vector<double> roundTrip, mapUnmapOnly;
    for (int run = 0; run < kWarmup + kRuns; ++run) {
        const auto start = Clock::now();
        const MappedFluidGeometry mapped = interop.map(m_stream);
        test::launchTranslate(deviceMesh.positions.data(), deviceMesh.positions.size(),
                              {0.01f, 0, 0}, mapped.positions, m_stream);
        interop.unmap();
        FS_CUDA_CHECK(cudaStreamSynchronize(m_stream));
        const auto middle = Clock::now();
        interop.map(m_stream);
        interop.unmap();
        FS_CUDA_CHECK(cudaStreamSynchronize(m_stream));
        const auto end = Clock::now();
        if (run < kWarmup) continue;
        roundTrip.push_back(std::chrono::duration<double, std::micro>(middle - start).count());
        mapUnmapOnly.push_back(std::chrono::duration<double, std::micro>(end - middle).count());
    }
    const double roundTripUs = medianMicroseconds(roundTrip);
    const double mapUnmapUs = medianMicroseconds(mapUnmapOnly);
    std::printf(
        "summary: interop map+kernel+unmap+sync %.0f us median (%zu vertices, 4 "
        "buffers, %d runs); map+unmap+sync alone %.0f us\n",
        roundTripUs, sphere.positions.size(), kRuns, mapUnmapUs);
    // A sanity bound, far above the ~330 us measured on an H200: beyond it something serialises.
    EXPECT_LT(roundTripUs, 3000.0);
}

TEST_F(InteropTest, PipelinedFrameTime) {
    // Per frame: CUDA writes the mesh into the mapped buffers, the renderer draws it and queues
    // the readback; finished frames are collected without waiting, as the pipeline does.
    Renderer renderer(settings(1280, 720));
    CudaGlMeshBuffers interop(renderer.fluidGeometryBuffers());
    const TriangleMesh sphere = test::makeIcosphere({0, 0, 0}, 0.5f, 6);
    interop.reserve(sphere.positions.size(), sphere.indices.size(), 0);
    const DeviceMesh deviceMesh(sphere);
    const GpuFluidGeometry gpu{sphere.positions.size(), sphere.indices.size(), 0};
    RenderFrameInputs frame = test::frameLookingAtOrigin();
    frame.gpuGeometry = &gpu;
    ImageRgba8 image;

    constexpr int kFrames = 60;
    const auto syncStart = Clock::now();
    for (int i = 0; i < kFrames; ++i) {
        writeMesh(interop, deviceMesh, {0.002f * static_cast<float>(i), 0, 0});
        renderer.render(frame, image);
    }
    const double syncMs =
        std::chrono::duration<double, std::milli>(Clock::now() - syncStart).count() / kFrames;

    int collected = 0;
    const auto asyncStart = Clock::now();
    for (int i = 0; i < kFrames; ++i) {
        writeMesh(interop, deviceMesh, {0.002f * static_cast<float>(i), 0, 0});
        renderer.renderAsync(frame);
        while (renderer.collectFrame(image, false)) ++collected;
    }
    while (renderer.collectFrame(image, true)) ++collected;
    const double asyncMs =
        std::chrono::duration<double, std::milli>(Clock::now() - asyncStart).count() / kFrames;
    EXPECT_EQ(collected, kFrames);
    std::printf(
        "summary: interop frame 1280x720 msaa 4, %zu-triangle mesh: render() %.2f ms, "
        "renderAsync+collect %.2f ms (%d readback buffers)\n",
        sphere.indices.size() / 3, syncMs, asyncMs, renderer.settings().readbackBuffers);
}

// The EGL device chosen for CUDA device 0 is the NVIDIA one whose EGL_CUDA_DEVICE_NV is 0, or,
// where the driver enumerates no EGL device and CUDA sees one GPU, NVIDIA's surfaceless display
// (egl_context.cpp). Moved here from tests/gl: it needs the NVIDIA driver, which CI does not have.
TEST(EglContextOnNvidia, MatchesTheCudaDevice) {
    const auto context = EglContext::create(0);
    EXPECT_NE(context->deviceDescription().find("CUDA device 0"), std::string::npos)
        << context->deviceDescription();
    EXPECT_NE(context->glVendor().find("NVIDIA"), std::string::npos) << context->glVendor();
}

}  // namespace
}  // namespace fluid
