// The mesh pass on llvmpipe: a mesh appears where its placement projects, in its material's
// colour and texture, lit by the frame's sun, inside the copy the water refracts; it is
// uploaded once; `fluidsim render` lights it with the sun keyframes of each frame's time.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <memory>

#include "engine/gl/camera_matrices.h"
#include "engine/gl/egl_context.h"
#include "engine/gl/renderer.h"
#include "engine/io/png_writer.h"
#include "engine/mesh/mesh_import.h"
#include "tests/gl/test_meshes.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

constexpr int kWidth = 64;   // px
constexpr int kHeight = 48;  // px
const Aabb kTank{{-1.0f, 0.0f, -1.0f}, {1.0f, 1.0f, 1.0f}};
const CameraPose kCamera{{0.0f, 0.6f, 2.5f}, {0.0f, 0.25f, 0.0f}, 45.0f};

// A unit cube standing on y = 0, centred on the y axis, counter-clockwise from outside; as a
// file, so the test goes through the importer as scenes do.
const char* kCubeObj =
    "v -0.5 0 -0.5\nv 0.5 0 -0.5\nv 0.5 1 -0.5\nv -0.5 1 -0.5\n"
    "v -0.5 0 0.5\nv 0.5 0 0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
    "f 1/1/1 4/4/1 3/3/1 2/2/1\nf 5/1/2 6/2/2 7/3/2 8/4/2\nf 1/1/3 2/2/3 6/3/3 5/4/3\n"
    "f 4/1/4 8/4/4 7/3/4 3/2/4\nf 1/1/5 5/2/5 8/3/5 4/4/5\nf 2/1/6 3/4/6 7/3/6 6/2/6\n";

struct Rgb {
    double r = 0, g = 0, b = 0;
    double sum() const { return r + g + b; }
};

// Mean colour of the 3x3 pixels around the projection of a world point.
Rgb colourAt(const ImageRgba8& image, const Vec3& world, const CameraPose& camera) {
    const CameraMatrices m = cameraMatrices(camera, kTank, float(kWidth) / float(kHeight));
    const glm::vec4 clip = m.projection * m.view * glm::vec4(world.x, world.y, world.z, 1.0f);
    const int x = int((clip.x / clip.w * 0.5f + 0.5f) * float(image.width));
    const int y = int((0.5f - clip.y / clip.w * 0.5f) * float(image.height));  // rows top down
    Rgb mean;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const std::uint8_t* p = image.pixel(std::clamp(x + dx, 0, image.width - 1),
                                                std::clamp(y + dy, 0, image.height - 1));
            mean.r += p[0] / 9.0;
            mean.g += p[1] / 9.0;
            mean.b += p[2] / 9.0;
        }
    return mean;
}

class MeshRenderTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        s_dir = std::make_unique<test::TempDirectory>("mesh_render");
        std::ofstream(s_dir->path() / "cube.obj") << kCubeObj;
        s_cube = std::make_shared<const MeshData>(importMesh(s_dir->path() / "cube.obj"));
        s_context = EglContext::create(-1);
        RenderSettings settings;
        settings.width = kWidth;
        settings.height = kHeight;
        settings.msaaSamples = 1;
        s_renderer = std::make_unique<Renderer>(settings);
    }
    static void TearDownTestSuite() {
        s_renderer.reset();
        s_context.reset();
        s_dir.reset();
    }

    // A 0.5 m cube turned 45° about Y, so the camera sees a left and a right face.
    static SceneMesh cube(const Vec3& color) {
        SceneMesh mesh;
        mesh.file = "cube.obj";
        mesh.geometry = s_cube;
        mesh.placement.scale = {0.5f, 0.5f, 0.5f};
        mesh.placement.rotationDegrees = {0.0f, 45.0f, 0.0f};
        mesh.material.baseColor = color;
        return mesh;
    }

    static ImageRgba8 render(const std::vector<SceneMesh>* meshes,
                             const TriangleMesh* water = nullptr,
                             const LightingDesc* lighting = nullptr) {
        RenderFrameInputs inputs;
        inputs.camera = kCamera;
        inputs.domain = kTank;
        inputs.meshes = meshes;
        inputs.fluidSurface = water;
        inputs.lighting = lighting;
        ImageRgba8 image;
        s_renderer->render(inputs, image);
        return image;
    }

    static inline std::unique_ptr<test::TempDirectory> s_dir;
    static inline std::shared_ptr<const MeshData> s_cube;
    static inline std::unique_ptr<EglContext> s_context;
    static inline std::unique_ptr<Renderer> s_renderer;
};

// Centres of the two faces the camera sees, and a point of the floor beside the cube.
const Vec3 kLeftFace{-0.125f, 0.2f, 0.125f};
const Vec3 kRightFace{0.125f, 0.2f, 0.125f};
const Vec3 kFloorBeside{0.6f, 0.0f, 0.3f};

TEST_F(MeshRenderTest, MeshAppearsWhereItsPlacementProjects) {
    const ImageRgba8 empty = render(nullptr);
    const std::vector<SceneMesh> meshes = {cube({0.8f, 0.05f, 0.05f})};
    const ImageRgba8 image = render(&meshes);
    for (const Vec3& face : {kLeftFace, kRightFace}) {
        const Rgb c = colourAt(image, face, kCamera);
        EXPECT_GT(c.r, c.g + 60.0) << "red cube face";
        EXPECT_GT(c.r, c.b + 60.0);
        const Rgb floor = colourAt(empty, face, kCamera);
        EXPECT_LT(std::abs(floor.r - floor.b), 25.0) << "the grey floor was there before";
    }
    // Away from the cube the frame is the same as without it.
    const Rgb beside = colourAt(image, kFloorBeside, kCamera);
    const Rgb besideEmpty = colourAt(empty, kFloorBeside, kCamera);
    EXPECT_NEAR(beside.sum(), besideEmpty.sum(), 3.0);
    // The cube is 0.5 m tall: a point above it shows what was there without it.
    const Vec3 aboveCube{0.0f, 0.75f, 0.0f};
    EXPECT_NEAR(colourAt(image, aboveCube, kCamera).sum(),
                colourAt(empty, aboveCube, kCamera).sum(), 3.0);
}

TEST_F(MeshRenderTest, PassRunsOnlyWithMeshesAfterTheFloor) {
    render(nullptr);
    const auto& without = s_renderer->lastPasses();
    EXPECT_EQ(std::find(without.begin(), without.end(), RenderPassId::Meshes), without.end());
    const std::vector<SceneMesh> none;
    render(&none);
    EXPECT_EQ(std::count(s_renderer->lastPasses().begin(), s_renderer->lastPasses().end(),
                         RenderPassId::Meshes),
              0);
    const std::vector<SceneMesh> meshes = {cube({0.5f, 0.5f, 0.5f})};
    render(&meshes);
    const std::vector<RenderPassId>& passes = s_renderer->lastPasses();
    ASSERT_GE(passes.size(), 3u);
    EXPECT_EQ(passes[0], RenderPassId::Opaque);
    EXPECT_EQ(passes[1], RenderPassId::Meshes);
    EXPECT_EQ(passes[2], RenderPassId::Sky);
}

TEST_F(MeshRenderTest, UploadedOncePerMesh) {
    const std::size_t before = s_renderer->stats().meshUploads;
    // Geometry the renderer has not seen yet, as two scene entries of one file would load it.
    std::vector<SceneMesh> meshes = {cube({0.5f, 0.5f, 0.5f}), cube({0.2f, 0.2f, 0.8f})};
    for (SceneMesh& mesh : meshes) mesh.geometry = std::make_shared<const MeshData>(*s_cube);
    meshes[1].placement.position = {-0.6f, 0.0f, 0.0f};
    for (int frame = 0; frame < 3; ++frame) {
        meshes[0].placement.position.x = 0.1f * float(frame);  // moving costs no upload
        render(&meshes);
    }
    EXPECT_EQ(s_renderer->stats().meshUploads, before + 2);
    meshes[1].geometry = std::make_shared<const MeshData>(*s_cube);  // different data: upload
    render(&meshes);
    EXPECT_EQ(s_renderer->stats().meshUploads, before + 3);
}

TEST_F(MeshRenderTest, TextureIsMultipliedIntoTheBaseColour) {
    std::vector<SceneMesh> meshes = {cube({1.0f, 1.0f, 1.0f})};
    auto green = std::make_shared<ImageRgba8>();
    green->resize(4, 4);
    for (std::size_t i = 0; i < green->pixels.size(); i += 4) {
        green->pixels[i + 1] = 200;
        green->pixels[i + 3] = 255;
    }
    meshes[0].material.texture = green;
    const Rgb c = colourAt(render(&meshes), kLeftFace, kCamera);
    EXPECT_GT(c.g, c.r + 60.0) << "white base colour x green texture";
    EXPECT_GT(c.g, c.b + 60.0);
}

TEST_F(MeshRenderTest, TheSunLightsTheFaceTurnedToIt) {
    const std::vector<SceneMesh> meshes = {cube({0.6f, 0.6f, 0.6f})};
    LightingDesc fromLeft;
    fromLeft.sunDirection = Vec3{1.0f, -0.4f, 0.0f} / length(Vec3{1.0f, -0.4f, 0.0f});
    LightingDesc fromRight = fromLeft;
    fromRight.sunDirection.x = -fromRight.sunDirection.x;
    const ImageRgba8 left = render(&meshes, nullptr, &fromLeft);
    const ImageRgba8 right = render(&meshes, nullptr, &fromRight);
    EXPECT_GT(colourAt(left, kLeftFace, kCamera).sum(),
              colourAt(left, kRightFace, kCamera).sum() + 60.0);
    EXPECT_GT(colourAt(right, kRightFace, kCamera).sum(),
              colourAt(right, kLeftFace, kCamera).sum() + 60.0);
}

TEST_F(MeshRenderTest, WaterRefractsTheMesh) {
    // 0.35 m of water over the tank floor; the cube's lower part is under it.
    const TriangleMesh water =
        test::makeWavySlab({-1.0f, 0.0f, -1.0f}, {1.0f, 0.35f, 1.0f}, 0.01f, 0.5f, 16);
    const std::vector<SceneMesh> meshes = {cube({0.9f, 0.05f, 0.05f})};
    const Vec3 underwater{0.0f, 0.1f, 0.177f};
    const Rgb withMesh = colourAt(render(&meshes, &water), underwater, kCamera);
    const Rgb withoutMesh = colourAt(render(nullptr, &water), underwater, kCamera);
    const auto& passes = s_renderer->lastPasses();
    ASSERT_NE(std::find(passes.begin(), passes.end(), RenderPassId::OpaqueCopy), passes.end());
    EXPECT_GT(withoutMesh.b, withoutMesh.r) << "blue water over the grey floor";
    EXPECT_GT(withMesh.r, withMesh.b + 20.0) << "the red cube seen through the water";
}

TEST(MeshRenderCli, EachFrameUsesTheInterpolatedSun) {
    test::TempDirectory dir("mesh_render_cli");
    std::ofstream(dir.path() / "cube.obj") << kCubeObj;
    // No fluid, a fixed camera: only the sun moves, from lighting the left face to the right.
    const auto writeScene = [&](const std::string& light) {
        std::ofstream(dir.path() / "scene.json") << R"({
          "domain": {"min": [-1, 0, -1], "max": [1, 1, 1]},
          "meshes": [{"file": "cube.obj", "scale": 0.5, "rotation": [0, 45, 0],
                      "material": {"base_color": [0.6, 0.6, 0.6]}}],
          "camera": {"position": [0, 0.6, 2.5], "target": [0, 0.25, 0]},
          "light": )" + light + R"(,
          "output": {"fps": 1, "frames": 3, "width": 64, "height": 48, "msaa": 1, "mp4": ""}
        })";
    };
    const auto renderFrames = [&](const std::string& pngDir) {
        const auto result =
            test::runCommand(test::fluidsimBinary() + " render " +
                             (dir.path() / "scene.json").string() + " -q --png " + pngDir);
        EXPECT_EQ(result.exitCode, 0) << result.output;
    };
    writeScene(R"({"sun_keyframes": [{"time": 0, "direction": [0.8, -0.6, 0]},
                                    {"time": 2, "direction": [-0.8, -0.6, 0]}]})");
    renderFrames((dir.path() / "moving").string());
    const ImageRgba8 first = readPng(framePath(dir.path() / "moving", 0));
    const ImageRgba8 middle = readPng(framePath(dir.path() / "moving", 1));
    const ImageRgba8 last = readPng(framePath(dir.path() / "moving", 2));
    const double contrastFirst =
        colourAt(first, kLeftFace, kCamera).sum() - colourAt(first, kRightFace, kCamera).sum();
    const double contrastMiddle =
        colourAt(middle, kLeftFace, kCamera).sum() - colourAt(middle, kRightFace, kCamera).sum();
    const double contrastLast =
        colourAt(last, kLeftFace, kCamera).sum() - colourAt(last, kRightFace, kCamera).sum();
    EXPECT_GT(contrastFirst, 60.0) << "sun from the left lights the left face";
    EXPECT_LT(contrastLast, -60.0) << "then from the right";
    EXPECT_LT(std::abs(contrastMiddle), 20.0) << "overhead halfway: both faces alike";

    writeScene(R"({"sun_direction": [0.8, -0.6, 0]})");
    renderFrames((dir.path() / "fixed").string());
    EXPECT_EQ(readPng(framePath(dir.path() / "fixed", 0)).pixels,
              readPng(framePath(dir.path() / "fixed", 2)).pixels)
        << "without keyframes nothing changes between frames";
}

}  // namespace
}  // namespace fluid
