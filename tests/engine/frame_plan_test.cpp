// The frame plan runs only the passes some output needs, and says why the others are skipped.
#include "engine/plan/frame_plan.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "engine/scene/scene_loader.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

SceneDesc tinyScene(const std::vector<std::string>& overrides = {}) {
    return loadScene((test::sourceDir() / "scenes/tiny.json").string(), overrides);
}

const PlannedPass& pass(const FramePlan& plan, const std::string& name) {
    for (const auto& p : plan.passes)
        if (p.name == name) return p;
    throw std::runtime_error("no pass " + name);
}

TEST(FramePlan, DefaultSceneRunsEverythingForMp4) {
    const FramePlan plan = makeFramePlan(tinyScene(), Backend::Cpu, 2);
    EXPECT_TRUE(plan.simulate);
    EXPECT_TRUE(plan.extractSurface);
    EXPECT_TRUE(plan.render);
    EXPECT_TRUE(plan.writeMp4);
    EXPECT_FALSE(plan.writePng);
    EXPECT_FALSE(pass(plan, "png").runs);
}

TEST(FramePlan, ParticleExportOnlyNeedsNoGlContext) {
    const FramePlan plan = makeFramePlan(
        tinyScene({"/output/mp4=\"\"", "/output/particles=\"/tmp/p\""}), Backend::Cpu, 1);
    EXPECT_TRUE(plan.simulate);
    EXPECT_TRUE(plan.exportParticles);
    EXPECT_FALSE(plan.render);
    EXPECT_FALSE(plan.extractSurface);
    EXPECT_EQ(pass(plan, "render").detail, "no image output: no GL context is created");
    EXPECT_EQ(pass(plan, "surface").detail, "no image output (MP4 or PNG) is asked for");
}

TEST(FramePlan, SimLineNamesTheSceneSolver) {
    EXPECT_EQ(pass(makeFramePlan(tinyScene(), Backend::Cpu, 2), "sim").detail,
              "WCSPH, 2000 particles, CPU backend, 2 threads");
    EXPECT_EQ(
        pass(makeFramePlan(tinyScene({"/solver/method=\"dfsph\""}), Backend::Cpu, 2), "sim").detail,
        "DFSPH, 2000 particles, CPU backend, 2 threads");
}

// The count is the fill's: a second block of 2 000 lattice points, half of it over the first
// block, adds only its other half, where the lattices' count said 4 000.
TEST(FramePlan, ParticleCountIsTheFillsNotTheLattices) {
    const FramePlan plan =
        makeFramePlan(tinyScene({R"(/fluid/-={"min": [0.05, 0.0, 0.0], "max": [0.15, 0.2, 0.1]})"}),
                      Backend::Cpu, 2);
    EXPECT_EQ(plan.particleCount, 3000u);
}

// An OBJ box from lo to hi (m), its faces wound outward.
std::string boxObj(const Vec3& lo, const Vec3& hi) {
    std::ostringstream obj;
    for (int corner = 0; corner < 8; ++corner) {
        const int x = corner & 1, y = (corner >> 1) & 1, z = (corner >> 2) & 1;
        obj << "v " << (x ? hi.x : lo.x) << " " << (y ? hi.y : lo.y) << " " << (z ? hi.z : lo.z)
            << "\n";
    }
    // Corners numbered 1 + x + 2y + 4z.
    obj << "f 1 3 2\nf 2 3 4\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
           "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";
    return obj.str();
}

std::vector<std::string> warningsOf(const SceneDesc& scene) {
    return sceneWarnings(scene, makeFramePlan(scene, Backend::Cpu, 2));
}

// A fluid block inside an obstacle holds no particles: the render would show no water, so the
// plan says so; a scene with no fluid blocks is empty on purpose and gets no such warning.
TEST(FramePlan, FluidBlocksThatHoldNoParticlesAreNamed) {
    test::TempDirectory dir("plan_filled");
    {
        std::ofstream(dir.path() / "box.obj")
            << boxObj({0.02f, 0.02f, 0.02f}, {0.18f, 0.18f, 0.18f});
        std::ofstream scene(dir.path() / "scene.json");
        scene << R"({"domain": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]},
                    "fluid": [{"min": [0.05, 0.05, 0.05], "max": [0.15, 0.15, 0.15]}],
                    "solver": {"spacing": 0.01},
                    "meshes": [{"file": "box.obj"}]})";
    }
    const SceneDesc filled = loadScene((dir.path() / "scene.json").string());
    ASSERT_EQ(makeFramePlan(filled, Backend::Cpu, 2).particleCount, 0u);
    EXPECT_EQ(warningsOf(filled),
              std::vector<std::string>{
                  "the fluid blocks hold no particles (obstacles fill them, or they are thinner "
                  "than the particle spacing): the render shows no water"});
    SceneDesc empty = filled;
    empty.sph.fluidBlocks.clear();
    EXPECT_TRUE(warningsOf(empty).empty());
}

// An obstacle placed wholly outside the tank (a position in the wrong units) stops nothing, and
// the plan says so.
std::string obstacleScene() {
    return (test::sourceDir() / "scenes/dam_break_obstacles.json").string();
}

TEST(FramePlan, ObstacleOutsideTheDomainIsNamed) {
    const SceneDesc moved = loadScene(obstacleScene(), {"/meshes/0/position/2=-100"});
    EXPECT_EQ(
        warningsOf(moved),
        std::vector<std::string>{"1 obstacle lies wholly outside the domain and stops no water"});
    std::ostringstream printed;
    printFramePlan(makeFramePlan(moved, Backend::Cpu, 2), moved, printed);
    EXPECT_NE(printed.str().find("\n  warning: 1 obstacle lies wholly outside the domain"),
              std::string::npos)
        << printed.str();
    EXPECT_TRUE(warningsOf(loadScene(obstacleScene())).empty());
}

// At a spacing of 0.12 m the column of the obstacle scene (10 cm across on a 4 cm plinth) is
// thinner than the spacing over most of its surface: the warning names it, with the share. The
// rock and the steps, and the scene at its own spacing and finer, are resolved.
TEST(FramePlan, ObstacleThinnerThanTheSpacingIsNamed) {
    const std::vector<std::string> coarse =
        warningsOf(loadScene(obstacleScene(), {"/solver/spacing=0.12"}));
    ASSERT_EQ(coarse.size(), 1u);
    const std::string start =
        "/meshes/0 (" + (test::sourceDir() / "scenes/assets/column.ply").string() + "): ";
    EXPECT_EQ(coarse[0].rfind(start, 0), 0u) << coarse[0];
    EXPECT_NE(coarse[0].find(" % of its surface lies on parts thinner than the particle spacing "
                             "(0.12 m), which SPH cannot resolve"),
              std::string::npos)
        << coarse[0];
    for (const char* spacing : {"/solver/spacing=0.05", "/solver/spacing=0.01"}) {
        EXPECT_TRUE(warningsOf(loadScene(obstacleScene(), {spacing})).empty()) << spacing;
    }
}

// A mesh that is only drawn comes first: the warning names the thin obstacle after it by its own
// index, /meshes/1, and the share is of that mesh alone.
TEST(FramePlan, ThinObstacleIsNamedByItsMeshIndex) {
    test::TempDirectory dir("plan_thin");
    {
        std::ofstream(dir.path() / "shelf.obj") << boxObj({0.0f, 0.1f, 0.0f}, {0.2f, 0.103f, 0.2f});
        std::ofstream scene(dir.path() / "scene.json");
        scene << R"({"domain": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.2]},
                    "fluid": [{"min": [0, 0.105, 0], "max": [0.2, 0.2, 0.2]}],
                    "solver": {"method": "dfsph", "spacing": 0.01},
                    "meshes": [{"file": ")"
              << (test::sourceDir() / "scenes/assets/column.ply").string()
              << R"(", "obstacle": false}, {"file": "shelf.obj"}]})";
    }
    const SceneDesc scene = loadScene((dir.path() / "scene.json").string());
    EXPECT_EQ(warningsOf(scene),
              std::vector<std::string>{
                  "/meshes/1 (" + (dir.path() / "shelf.obj").string() +
                  "): 100 % of its surface lies on parts thinner than the particle spacing (0.01 "
                  "m), which SPH cannot resolve: water beside them reads too dense; thicken them "
                  "or lower /solver/spacing"});
}

TEST(FramePlan, ParticleModeSkipsTheSurface) {
    const FramePlan plan = makeFramePlan(tinyScene({"/surface/mode=particles"}), Backend::Cpu, 1);
    EXPECT_TRUE(plan.render);
    EXPECT_FALSE(plan.extractSurface);
    EXPECT_EQ(pass(plan, "surface").detail,
              "surface.mode is \"particles\": particles are drawn directly");
}

TEST(FramePlan, RenderLineListsTheWaterPasses) {
    const std::string detail = pass(makeFramePlan(tinyScene(), Backend::Cpu, 1), "render").detail;
    EXPECT_NE(detail.find("passes: opaque, sky, far glass, opaque copy, water back faces, water, "
                          "near glass, tone map"),
              std::string::npos)
        << detail;
    EXPECT_EQ(detail.find("no refraction"), std::string::npos) << detail;
    // The sample count is the GL's to grant, which --plan (no GL context) cannot ask.
    const auto renderDetail = [](int samples) {
        SceneDesc scene = tinyScene();
        scene.output.msaaSamples = samples;
        return pass(makeFramePlan(scene, Backend::Cpu, 1), "render").detail;
    };
    EXPECT_NE(renderDetail(4).find("tone map + 4x MSAA resolve, readback"), std::string::npos)
        << renderDetail(4);
    EXPECT_NE(renderDetail(16).find("tone map + 16x MSAA resolve (more samples than Mesa's "
                                    "llvmpipe offers; the render checks this GL's limit)"),
              std::string::npos)
        << renderDetail(16);
    EXPECT_NE(renderDetail(1).find("tone map, readback"), std::string::npos) << renderDetail(1);
}

TEST(FramePlan, NoRefractionSkipsTheOpaqueCopy) {
    const std::string detail =
        pass(makeFramePlan(tinyScene({"/material/refraction=false"}), Backend::Cpu, 1), "render")
            .detail;
    EXPECT_EQ(detail.find("opaque copy,"), std::string::npos) << detail;
    EXPECT_EQ(detail.find("water back faces"), std::string::npos) << detail;
    EXPECT_NE(detail.find("no refraction: no opaque-scene copy"), std::string::npos) << detail;
}

TEST(FramePlan, PlanFlagPrintsTheTable) {
    const auto result = test::runCommand(test::fluidsimBinary() + " render " +
                                         (test::sourceDir() / "scenes/tiny.json").string() +
                                         " --plan --threads 2 --set /output/mp4=");
    EXPECT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("12 frames at 24 fps"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("run   sim       WCSPH, 2000 particles, CPU backend, 2 threads"),
              std::string::npos)
        << result.output;
    EXPECT_NE(result.output.find("skip  render    no image output"), std::string::npos)
        << result.output;
}

}  // namespace
}  // namespace fluid
