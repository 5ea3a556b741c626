// Drawing from the renderer-owned fluid geometry buffers (what CUDA writes into), simulated by
// writing the buffers with glNamedBufferSubData.
#include <glad/gl.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "engine/gl/egl_context.h"
#include "engine/gl/fluid_geometry_buffers.h"
#include "engine/gl/renderer.h"
#include "tests/gl/test_frames.h"
#include "tests/gl/test_meshes.h"

namespace fluid {
namespace {

class GpuGeometryTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { s_context = EglContext::create(-1); }
    static void TearDownTestSuite() { s_context.reset(); }

    // Fills a whole buffer store with a byte pattern: stale data a draw must not reach.
    static void fillWithJunk(GLuint buffer) {
        GLint64 bytes = 0;
        glGetNamedBufferParameteri64v(buffer, GL_BUFFER_SIZE, &bytes);
        const std::vector<std::uint8_t> junk(static_cast<std::size_t>(bytes), 0x7f);
        glNamedBufferSubData(buffer, 0, bytes, junk.data());
        ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    }

    template <typename T>
    static void write(GLuint buffer, const std::vector<T>& data) {
        glNamedBufferSubData(buffer, 0, static_cast<GLsizeiptr>(data.size() * sizeof(T)),
                             data.data());
        ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    }

    static std::unique_ptr<EglContext> s_context;
};

std::unique_ptr<EglContext> GpuGeometryTest::s_context;

TEST_F(GpuGeometryTest, MeshFromOwnBuffersEqualsUploadedMesh) {
    const TriangleMesh sphere = test::makeIcosphere({0.1f, -0.1f, 0.0f}, 0.6f, 4);
    RenderFrameInputs frame = test::frameLookingAtOrigin();
    ImageRgba8 uploaded, fromBuffers, empty;
    {
        Renderer reference(test::smallFrameSettings(4));
        reference.render(frame, empty);
        frame.fluidSurface = &sphere;
        reference.render(frame, uploaded);
    }
    ASSERT_NE(uploaded.pixels, empty.pixels);

    Renderer renderer(test::smallFrameSettings(4));
    FluidGeometryBuffers& buffers = renderer.fluidGeometryBuffers();
    // Room for twice the mesh, all of it junk first: only the counted elements may be drawn.
    buffers.reserve(2 * sphere.positions.size(), 2 * sphere.indices.size(), 0);
    for (GLuint b : {buffers.positionBuffer(), buffers.normalBuffer(), buffers.indexBuffer()}) {
        fillWithJunk(b);
    }
    write(buffers.positionBuffer(), sphere.positions);
    write(buffers.normalBuffer(), sphere.normals);
    write(buffers.indexBuffer(), sphere.indices);
    const RenderStats before = renderer.stats();

    const GpuFluidGeometry gpu{sphere.positions.size(), sphere.indices.size(), 0};
    frame.fluidSurface = nullptr;
    frame.gpuGeometry = &gpu;
    renderer.render(frame, fromBuffers);
    EXPECT_EQ(fromBuffers.pixels, uploaded.pixels);
    // The async path draws the same from the same buffers.
    renderer.renderAsync(frame);
    ImageRgba8 async;
    ASSERT_TRUE(renderer.collectFrame(async, true));
    EXPECT_EQ(async.pixels, uploaded.pixels);
    EXPECT_EQ(renderer.stats().bufferAllocations, before.bufferAllocations) << "no uploads";
}

TEST_F(GpuGeometryTest, ParticlesFromOwnBufferEqualUploadedParticles) {
    const std::vector<Vec3> particles = {
        {0.0f, 0.0f, 0.0f}, {-0.5f, 0.3f, 0.1f}, {0.4f, -0.2f, -0.3f}};
    RenderFrameInputs frame = test::frameLookingAtOrigin();
    frame.particleRadius = 0.08f;  // m
    ImageRgba8 uploaded, fromBuffers;
    {
        Renderer reference(test::smallFrameSettings(4));
        frame.particlePositions = particles.data();
        frame.particleCount = particles.size();
        reference.render(frame, uploaded);
    }

    Renderer renderer(test::smallFrameSettings(4));
    FluidGeometryBuffers& buffers = renderer.fluidGeometryBuffers();
    buffers.reserve(0, 0, 1000);
    fillWithJunk(buffers.particleBuffer());
    write(buffers.particleBuffer(), particles);
    const GpuFluidGeometry gpu{0, 0, particles.size()};
    frame.particlePositions = nullptr;
    frame.particleCount = 0;
    frame.gpuGeometry = &gpu;
    renderer.render(frame, fromBuffers);
    EXPECT_EQ(fromBuffers.pixels, uploaded.pixels);
}

TEST_F(GpuGeometryTest, ReserveGrowsGeometricallyAndKeepsBufferNames) {
    Renderer renderer(test::smallFrameSettings(1));
    FluidGeometryBuffers& buffers = renderer.fluidGeometryBuffers();
    const GLuint positions = buffers.positionBuffer();
    const GLuint indices = buffers.indexBuffer();

    EXPECT_TRUE(buffers.reserve(10000, 60000, 0));  // 120 kB and 240 kB: above the 64 KiB floor
    EXPECT_EQ(buffers.vertexCapacity(), 10000u);
    EXPECT_EQ(buffers.indexCapacity(), 60000u);
    const std::size_t generation = buffers.generation();

    EXPECT_FALSE(buffers.reserve(9000, 60000, 0)) << "a smaller frame reallocates nothing";
    EXPECT_FALSE(buffers.reserve(10000, 1, 0));
    EXPECT_EQ(buffers.generation(), generation);

    EXPECT_TRUE(buffers.reserve(10001, 60000, 0));
    EXPECT_EQ(buffers.vertexCapacity(), 15000u) << "grows by half, not to the exact size";
    EXPECT_EQ(buffers.indexCapacity(), 60000u) << "only the buffer that was short grows";
    EXPECT_GT(buffers.generation(), generation);
    EXPECT_FALSE(buffers.reserve(15000, 60000, 0));

    EXPECT_TRUE(buffers.reserve(100000, 60000, 0));
    EXPECT_EQ(buffers.vertexCapacity(), 100000u) << "a large jump allocates what is needed";
    EXPECT_EQ(buffers.positionBuffer(), positions) << "GL names survive growth";
    EXPECT_EQ(buffers.indexBuffer(), indices);

    GLint64 bytes = 0;
    glGetNamedBufferParameteri64v(positions, GL_BUFFER_SIZE, &bytes);
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    EXPECT_EQ(bytes, static_cast<GLint64>(100000 * sizeof(Vec3))) << "GL agrees";
}

TEST_F(GpuGeometryTest, CountsBeyondTheBuffersAreRejected) {
    Renderer renderer(test::smallFrameSettings(1));
    renderer.fluidGeometryBuffers().reserve(100, 300, 100);
    const std::size_t vertices = renderer.fluidGeometryBuffers().vertexCapacity();
    const std::size_t indices = renderer.fluidGeometryBuffers().indexCapacity();
    RenderFrameInputs frame = test::frameLookingAtOrigin();
    ImageRgba8 image;
    const GpuFluidGeometry tooManyVertices{vertices + 1, 3, 0};
    frame.gpuGeometry = &tooManyVertices;
    EXPECT_THROW(renderer.render(frame, image), std::invalid_argument);
    const GpuFluidGeometry tooManyIndices{3, indices - indices % 3 + 3, 0};
    frame.gpuGeometry = &tooManyIndices;
    EXPECT_THROW(renderer.render(frame, image), std::invalid_argument);
    const GpuFluidGeometry partialTriangle{3, 4, 0};
    frame.gpuGeometry = &partialTriangle;
    EXPECT_THROW(renderer.render(frame, image), std::invalid_argument);
}

}  // namespace
}  // namespace fluid
