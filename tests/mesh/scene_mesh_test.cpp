// The scene's "meshes" and "light/sun_keyframes": what they load into, each error's one-line
// message (file + JSON pointer), and the sun's interpolation between keyframes.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/io/png_writer.h"
#include "engine/mesh/mesh_transform.h"
#include "sim/obstacles/triangle_bins.h"
#include "engine/plan/frame_plan.h"
#include "engine/scene/scene_loader.h"
#include "engine/scene/sun_path.h"
#include "tests/support/run_command.h"
#include "tests/support/scene_error.h"

namespace fluid {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Scene files name meshes relative to themselves: this one "lives" in scenes/.
const std::string kSceneFile = (test::sourceDir() / "scenes" / "x.json").string();

json sceneWithMeshes(const json& meshes) {
    json scene = json::parse(R"({
      "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluid": [{"min": [0, 0, 0], "max": [0.2, 0.4, 0.2]}],
      "solver": {"spacing": 0.02}
    })");
    scene["meshes"] = meshes;
    return scene;
}

std::string errorOf(const json& scene) {
    return test::sceneErrorOf(scene, kSceneFile);
}

TEST(SceneMeshes, FullEntryLoadsGeometryTextureAndPlacement) {
    const SceneDesc scene = parseScene(sceneWithMeshes(json::parse(R"([
      {"file": "assets/steps.obj", "position": [0.5, 0, 0.25], "rotation": [0, 90, 0],
       "scale": [1, 2, 0.5],
       "material": {"base_color": [0.9, 0.5, 0.1], "roughness": 0.3, "texture": "assets/stone.png"},
       "obstacle": false},
      {"file": "assets/rock.glb", "scale": 2}
    ])")),
                                       kSceneFile);
    ASSERT_EQ(scene.meshes.size(), 2u);
    const SceneMesh& steps = scene.meshes[0];
    EXPECT_EQ(fs::path(steps.file), test::sourceDir() / "scenes" / "assets" / "steps.obj");
    ASSERT_NE(steps.geometry, nullptr);
    EXPECT_EQ(steps.geometry->triangleCount(), 36u);
    EXPECT_EQ(steps.placement.position, Vec3(0.5f, 0.0f, 0.25f));
    EXPECT_EQ(steps.placement.rotationDegrees, Vec3(0.0f, 90.0f, 0.0f));
    EXPECT_EQ(steps.placement.scale, Vec3(1.0f, 2.0f, 0.5f));
    EXPECT_EQ(steps.material.baseColor, Vec3(0.9f, 0.5f, 0.1f));
    EXPECT_FLOAT_EQ(steps.material.roughness, 0.3f);
    ASSERT_NE(steps.material.texture, nullptr);
    EXPECT_EQ(steps.material.texture->width, 64);
    EXPECT_FALSE(steps.obstacle);

    const SceneMesh& rock = scene.meshes[1];
    EXPECT_EQ(rock.placement.scale, Vec3(2.0f, 2.0f, 2.0f));
    EXPECT_EQ(rock.placement.position, Vec3());
    EXPECT_TRUE(rock.obstacle) << "obstacle defaults to true";
    EXPECT_EQ(rock.material.texture, nullptr);
    EXPECT_FLOAT_EQ(rock.material.roughness, 0.6f);
}

// Obstacle meshes reach the solver placed in the world, one ObstacleMesh per mesh; "obstacle":
// false ones are drawn only.
TEST(SceneMeshes, ObstaclesReachTheSolverPlaced) {
    const std::string file = (test::sourceDir() / "scenes" / "dam_break_obstacles.json").string();
    const SceneDesc scene = loadScene(file);
    ASSERT_EQ(scene.sph.obstacles.size(), 3u);
    for (std::size_t m = 0; m < 3; ++m) {
        const SceneMesh& mesh = scene.meshes[m];
        const ObstacleMesh& obstacle = scene.sph.obstacles[m];
        ASSERT_EQ(obstacle.triangles.size(), mesh.geometry->triangleCount());
        const Aabb expected = placedBounds(*mesh.geometry, mesh.placement);
        const Aabb bounds = boundsOf(obstacle.triangles);
        for (int axis = 0; axis < 3; ++axis) {
            EXPECT_NEAR(bounds.lo[axis], expected.lo[axis], 1e-6f) << mesh.file;
            EXPECT_NEAR(bounds.hi[axis], expected.hi[axis], 1e-6f) << mesh.file;
        }
    }
    // The rock, turned 30° about y and placed at x = 0.98: world, not file coordinates.
    EXPECT_GT(scene.sph.obstacles[1].triangles[0].a.x, 0.7f);
    // Away from periodic faces by a smoothing radius (0.04 m at h = 2·0.02): the steps end at
    // x = 1.59, the domain at 1.6.
    json periodic = readSceneJson(file);
    applyOverride(periodic, "/domain/periodic=[true,false,false]");
    EXPECT_EQ(test::sceneErrorOf(periodic, file),
              file + ": /meshes/2/position: puts " + scene.meshes[2].file +
                  " within 0.04 m (a smoothing radius) of the faces of the periodic x axis; an "
                  "obstacle must stay that far inside them");
    const SceneDesc drawnOnly = loadScene(file, {"/meshes/1/obstacle=false"});
    ASSERT_EQ(drawnOnly.sph.obstacles.size(), 2u);
    EXPECT_EQ(drawnOnly.sph.obstacles[1].triangles.size(),
              drawnOnly.meshes[2].geometry->triangleCount());
}

TEST(SceneMeshes, NoMeshesByDefault) {
    json scene = sceneWithMeshes(json::array());
    EXPECT_TRUE(parseScene(scene, kSceneFile).meshes.empty());
    scene.erase("meshes");
    EXPECT_TRUE(parseScene(scene, kSceneFile).meshes.empty());
}

TEST(SceneMeshes, ErrorsNameFileAndPointer) {
    const std::string prefix = kSceneFile + ": /meshes/0/";
    const std::string assets = (test::sourceDir() / "scenes" / "assets").string();
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(R"([{"position": [0, 0, 0]}])"))),
              prefix + "file: is required");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(R"([{"file": "assets/nope.obj"}])"))),
              prefix + "file: " + assets + "/nope.obj: no such mesh file");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(R"([{"file": "assets/stone.png"}])"))),
              prefix + "file: " + assets +
                  "/stone.png: unsupported mesh format \".png\" (use one of .obj, .ply, .stl, "
                  ".gltf, .glb, .fbx)");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(R"([{"file": "assets/rock.glb", "scael": 2}])"))),
              prefix + "scael: unknown key (did you mean \"scale\"?)");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(R"([{"file": "assets/rock.glb", "scale": 0}])"))),
              prefix + "scale: must be in (0, 10000], got 0");
    EXPECT_EQ(errorOf(sceneWithMeshes(
                  json::parse(R"([{"file": "assets/rock.glb", "scale": [1, -1, 1]}])"))),
              prefix + "scale/1: must be in (0, 10000] (mirroring is not supported)");
    EXPECT_EQ(
        errorOf(sceneWithMeshes(json::parse(R"([{"file": "assets/rock.glb", "scale": "big"}])"))),
        prefix + "scale: must be a number or an array of 3 numbers");
    {
        // Finite in the file, past the float range once scaled.
        test::TempDirectory dir("mesh_huge");
        const fs::path huge = dir.path() / "huge.obj";
        std::ofstream(huge) << "v 0 0 0\nv 1e36 0 0\nv 0 1e36 0\nf 1 2 3\n";
        json entry = json::parse(R"([{"scale": 10000}])");
        entry[0]["file"] = huge.string();
        EXPECT_EQ(errorOf(sceneWithMeshes(entry)),
                  prefix + "scale: places " + huge.string() +
                      " beyond the float range (scale or position too large)");
    }
    EXPECT_EQ(errorOf(sceneWithMeshes(
                  json::parse(R"([{"file": "assets/rock.glb", "rotation": [0, 90]}])"))),
              prefix + "rotation: must be an array of 3 numbers [x, y, z]");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(
                  R"([{"file": "assets/rock.glb", "material": {"base_color": [1, 2, 0]}}])"))),
              prefix + "material/base_color/1: must be in [0, 1] (linear RGB albedo), got 2");
    EXPECT_EQ(errorOf(sceneWithMeshes(
                  json::parse(R"([{"file": "assets/rock.glb", "material": {"roughnes": 0.2}}])"))),
              prefix + "material/roughnes: unknown key (did you mean \"roughness\"?)");
    EXPECT_EQ(
        errorOf(sceneWithMeshes(json::parse(
            R"([{"file": "assets/rock.glb", "material": {"texture": "assets/stone.png"}}])"))),
        prefix + "material/texture: needs texture coordinates, and " + assets +
            "/rock.glb has none");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(
                  R"([{"file": "assets/steps.obj", "material": {"texture": "assets/no.png"}}])"))),
              prefix + "material/texture: " + assets + "/no.png: no such texture file");
    EXPECT_EQ(errorOf(sceneWithMeshes(
                  json::parse(R"([{"file": "assets/rock.glb", "obstacle": "yes"}])"))),
              prefix + "obstacle: must be true or false, got a string");
    EXPECT_EQ(errorOf(sceneWithMeshes(json::parse(R"({"file": "assets/rock.glb"})"))),
              kSceneFile + ": /meshes: must be an array of meshes");
}

// OpenGL 4.5 guarantees 16384 texels a side; a wider texture failed only at the first frame,
// with a bare GL_INVALID_VALUE.
TEST(SceneMeshes, TextureWiderThanOpenGlGuaranteesIsTheScenesError) {
    test::TempDirectory dir("scene_mesh_wide_texture");
    ImageRgba8 wide;
    wide.resize(16385, 1);
    const std::string texture = (dir.path() / "wide.png").string();
    writePng(texture, wide);
    const json meshes = {{{"file", "assets/steps.obj"}, {"material", {{"texture", texture}}}}};
    EXPECT_EQ(errorOf(sceneWithMeshes(meshes)), kSceneFile +
                                                    ": /meshes/0/material/texture: " + texture +
                                                    ": is 16385x1, more than 16384 px a side");
}

TEST(SceneMeshes, BadMeshFileReachesTheCliAsOneLine) {
    test::TempDirectory dir("scene_bad_mesh");
    {
        std::ofstream(dir.path() / "junk.glb") << "definitely not a glTF file";
        json scene = sceneWithMeshes(json::parse(R"([{"file": "junk.glb"}])"));
        std::ofstream(dir.path() / "scene.json") << scene.dump();
    }
    const auto result = test::runCommand(test::fluidsimBinary() + " render " +
                                         (dir.path() / "scene.json").string() + " --plan");
    EXPECT_EQ(result.exitCode, 1) << result.output;
    const std::string expected = "fluidsim: error: " + (dir.path() / "scene.json").string() +
                                 ": /meshes/0/file: " + (dir.path() / "junk.glb").string() +
                                 ": cannot read mesh (";
    EXPECT_EQ(result.output.rfind(expected, 0), 0u) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
}

TEST(SceneMeshes, PlanShowsTheMeshPassAndWhy) {
    const SceneDesc withMeshes =
        loadScene((test::sourceDir() / "scenes" / "dam_break_obstacles.json").string(), {});
    const FramePlan plan = makeFramePlan(withMeshes, Backend::Cpu, 1);
    const auto meshes = std::find_if(plan.passes.begin(), plan.passes.end(),
                                     [](const PlannedPass& p) { return p.name == "meshes"; });
    ASSERT_NE(meshes, plan.passes.end());
    EXPECT_TRUE(meshes->runs);
    EXPECT_EQ(meshes->detail,
              "3 meshes, 1398 triangles, drawn opaque before the water (it refracts them), "
              "uploaded once; the water flows around them (boundary particles, face collision)");
    const auto render = std::find_if(plan.passes.begin(), plan.passes.end(),
                                     [](const PlannedPass& p) { return p.name == "render"; });
    EXPECT_NE(render->detail.find("passes: opaque, meshes, sky, far glass, opaque copy"),
              std::string::npos)
        << render->detail;
    const auto probe = std::find_if(plan.passes.begin(), plan.passes.end(),
                                    [](const PlannedPass& p) { return p.name == "probe"; });
    ASSERT_NE(probe, plan.passes.end());
    EXPECT_NE(probe->detail.find("redrawn each frame (sun keyframes)"), std::string::npos)
        << probe->detail;

    const SceneDesc without = loadScene((test::sourceDir() / "scenes" / "tiny.json").string(), {});
    const FramePlan plain = makeFramePlan(without, Backend::Cpu, 1);
    const auto skipped = std::find_if(plain.passes.begin(), plain.passes.end(),
                                      [](const PlannedPass& p) { return p.name == "meshes"; });
    ASSERT_NE(skipped, plain.passes.end());
    EXPECT_FALSE(skipped->runs);
    EXPECT_EQ(skipped->detail, "the scene has no meshes");
}

json sceneWithSunKeys(const json& keys) {
    json scene = sceneWithMeshes(json::array());
    scene["light"] = {{"sun_keyframes", keys}};
    return scene;
}

TEST(SunKeyframes, LoadNormalised) {
    const SceneDesc scene = parseScene(sceneWithSunKeys(json::parse(R"([
      {"time": 0, "direction": [0, -2, 0]}, {"time": 2, "direction": [3, 0, 0]}])")),
                                       kSceneFile);
    ASSERT_EQ(scene.lighting.sunKeyframes.size(), 2u);
    EXPECT_EQ(scene.lighting.sunKeyframes[0].direction, Vec3(0.0f, -1.0f, 0.0f));
    EXPECT_EQ(scene.lighting.sunKeyframes[1].direction, Vec3(1.0f, 0.0f, 0.0f));
    EXPECT_DOUBLE_EQ(scene.lighting.sunKeyframes[1].time, 2.0);
}

TEST(SunKeyframes, Errors) {
    const std::string prefix = kSceneFile + ": /light/sun_keyframes/1/";
    EXPECT_EQ(
        errorOf(sceneWithSunKeys(json::parse(
            R"([{"time": 1, "direction": [0, -1, 0]}, {"time": 1, "direction": [1, -1, 0]}])"))),
        prefix + "time: must be greater than the previous keyframe's time");
    EXPECT_EQ(errorOf(sceneWithSunKeys(
                  json::parse(R"([{"time": 0, "direction": [0, -1, 0]}, {"time": 1}])"))),
              prefix + "direction: is required");
    EXPECT_EQ(
        errorOf(sceneWithSunKeys(json::parse(
            R"([{"time": 0, "direction": [0, -1, 0]}, {"time": 1, "direction": [0, 0, 0]}])"))),
        prefix + "direction: must not be the zero vector");
    EXPECT_EQ(
        errorOf(sceneWithSunKeys(json::parse(
            R"([{"time": 0, "direction": [0, -1, 0]}, {"time": 1, "direction": [0.1, 1, 0]}])"))),
        prefix +
            "direction: must be less than 120 degrees from the previous keyframe's "
            "direction (add a keyframe in between)");
    EXPECT_EQ(errorOf(sceneWithSunKeys(json::parse(
                  R"([{"time": 0, "direction": [0, -1, 0]}, {"time": 1, "dir": [1, -1, 0]}])"))),
              prefix + "direction: is required");
    EXPECT_EQ(errorOf(sceneWithSunKeys(json::parse(R"({"time": 0})"))),
              kSceneFile + ": /light/sun_keyframes: must be an array of keyframes");
}

TEST(SunKeyframes, InterpolateSmoothlyThroughTheKeys) {
    LightingDesc lighting;
    lighting.sunDirection = {0.0f, -1.0f, 0.0f};
    EXPECT_EQ(sunDirectionAt(lighting, 5.0), lighting.sunDirection) << "no keys: fixed sun";
    const float s = std::sqrt(0.5f);
    lighting.sunKeyframes = {{0.0, {1.0f, 0.0f, 0.0f}},
                             {1.0, {s, -s, 0.0f}},
                             {2.0, {0.0f, -1.0f, 0.0f}},
                             {3.0, {-s, -s, 0.0f}}};
    // Held before the first and after the last key, exact at every key.
    EXPECT_EQ(sunDirectionAt(lighting, -1.0), Vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(sunDirectionAt(lighting, 9.0), Vec3(-s, -s, 0.0f));
    for (const SunKeyframe& key : lighting.sunKeyframes) {
        const Vec3 d = sunDirectionAt(lighting, key.time + 1e-9);
        EXPECT_NEAR(length(d - key.direction), 0.0f, 1e-6f) << key.time;
    }
    // Always unit length, turning monotonically in the xy plane (45° per second), continuous.
    double previousAngle = 0.0;
    Vec3 previous = sunDirectionAt(lighting, 0.0);
    for (int i = 1; i <= 300; ++i) {
        const double t = i * 0.01;
        const Vec3 d = sunDirectionAt(lighting, t);
        EXPECT_NEAR(length(d), 1.0f, 1e-5f) << t;
        EXPECT_NEAR(d.z, 0.0f, 1e-6f);
        const double angle = std::atan2(-d.y, d.x);  // 0 at +x, π/2 straight down
        EXPECT_GT(angle, previousAngle - 1e-9) << t;
        EXPECT_LT(length(d - previous), 0.02f) << "no jump at " << t;
        previousAngle = angle;
        previous = d;
    }
    // Halfway between two keys 45° apart the spline lies close to the arc's midpoint.
    const Vec3 mid = sunDirectionAt(lighting, 1.5);
    EXPECT_NEAR(std::atan2(-mid.y, mid.x), 3.0 * M_PI / 8.0, 0.02);
    // lightingAt bakes the direction into a keyframe-free frame lighting.
    const LightingDesc frame = lightingAt(lighting, 1.5);
    EXPECT_EQ(frame.sunDirection, mid);
    EXPECT_TRUE(frame.sunKeyframes.empty());
    EXPECT_EQ(frame.sunColor, lighting.sunColor);
}

}  // namespace
}  // namespace fluid
