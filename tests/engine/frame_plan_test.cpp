// The frame plan runs only the passes some output needs, and says why the others are skipped.
#include "engine/plan/frame_plan.h"

#include <gtest/gtest.h>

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

// An obstacle placed wholly outside the tank (a position in the wrong units) stops nothing, and
// the plan says so.
std::string obstacleScene() {
    return (test::sourceDir() / "scenes/dam_break_obstacles.json").string();
}

TEST(FramePlan, ObstacleOutsideTheDomainIsNamed) {
    const FramePlan moved =
        makeFramePlan(loadScene(obstacleScene(), {"/meshes/0/position/2=-100"}), Backend::Cpu, 2);
    EXPECT_EQ(moved.warnings, std::vector<std::string>{
                                  "1 obstacle lies wholly outside the domain and stops no water"});
    std::ostringstream printed;
    printFramePlan(moved, loadScene(obstacleScene()), printed);
    EXPECT_NE(printed.str().find("\n  warning: 1 obstacle lies wholly outside the domain"),
              std::string::npos)
        << printed.str();
    EXPECT_TRUE(makeFramePlan(loadScene(obstacleScene()), Backend::Cpu, 2).warnings.empty());
}

// At a spacing of 0.1 m the column of the obstacle scene (10 cm across on a 4 cm plinth) is
// thinner than the spacing along most of its faces: the plan names it, with the share. The
// other two meshes and the scene at its own spacing are resolved.
TEST(FramePlan, ObstacleThinnerThanTheSpacingIsNamed) {
    const FramePlan coarse =
        makeFramePlan(loadScene(obstacleScene(), {"/solver/spacing=0.1"}), Backend::Cpu, 2);
    ASSERT_EQ(coarse.warnings.size(), 1u);
    const std::string& warning = coarse.warnings[0];
    const std::string start =
        "/meshes/0 (" + (test::sourceDir() / "scenes/assets/column.ply").string();
    EXPECT_EQ(warning.rfind(start, 0), 0u) << warning;
    EXPECT_NE(warning.find(" % of its surface lies on parts thinner than the particle spacing "
                           "(0.1 m), which SPH cannot resolve"),
              std::string::npos)
        << warning;
    for (const char* spacing : {"/solver/spacing=0.05", "/solver/spacing=0.01"}) {
        EXPECT_TRUE(
            makeFramePlan(loadScene(obstacleScene(), {spacing}), Backend::Cpu, 2).warnings.empty())
            << spacing;
    }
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
