// Each class of bad scene gives its exact one-line message; through the binary, exit code 1.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/scene/scene_loader.h"
#include "tests/support/run_command.h"
#include "tests/support/scene_error.h"

namespace fluid {
namespace {

using nlohmann::json;

std::string errorOf(const json& scene) {
    return test::sceneErrorOf(scene, "scenes/x.json");
}

json minimalScene() {
    return json::parse(R"({
      "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluid": [{"min": [0, 0, 0], "max": [0.2, 0.4, 0.2]}],
      "solver": {"spacing": 0.02}
    })");
}

TEST(SceneValidation, MinimalSceneLoadsWithDefaults) {
    const SceneDesc scene = parseScene(minimalScene(), "scenes/x.json");
    EXPECT_EQ(scene.sph.fluidBlocks.size(), 1u);
    EXPECT_EQ(countParticles(scene.sph), 10u * 20u * 10u);
    EXPECT_EQ(scene.output.mp4Path, "render_out/x.mp4");
    EXPECT_FLOAT_EQ(scene.sph.particleSpacing, 0.02f);
}

TEST(SceneValidation, UnknownKeyIsAnErrorWithSuggestion) {
    json scene = minimalScene();
    scene["solver"]["cfll"] = 0.3;
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /solver/cfll: unknown key (did you mean \"cfl\"?)");
    scene = minimalScene();
    scene["colour_scheme"] = 1;
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /colour_scheme: unknown key");
}

// A JSON string may hold NUL (\u0000); a path cut short there would name another file, and a
// message printed as a C string would end there.
TEST(SceneValidation, NulInAStringOrKeyIsAnErrorSpelledOut) {
    json scene = minimalScene();
    scene["output"] = {{"mp4", std::string("out/a.mp4\0.junk", 16)}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /output/mp4: must not contain a NUL character (\\u0000)");
    scene = minimalScene();
    scene[std::string("descr\0iption", 12)] = "x";
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /descr\\u0000iption: unknown key (did you mean \"description\"?)");
}

TEST(SceneValidation, IntegerBeyondItsRangeIsWrittenInFull) {
    json scene = minimalScene();
    scene["output"] = {{"frames", 1000001}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /output/frames: must be in [1, 1000000], got 1000001");
}

TEST(SceneValidation, WrongTypeNamesTheType) {
    json scene = minimalScene();
    scene["solver"]["cfl"] = "fast";
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /solver/cfl: must be a number, got a string");
    scene = minimalScene();
    scene["gravity"] = {0, -9.81};
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /gravity: must be an array of 3 numbers [x, y, z]");
    scene = minimalScene();
    scene["output"] = {{"frames", 2.5}};
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /output/frames: must be an integer, got 2.5");
}

TEST(SceneValidation, OutOfRangeNamesTheRange) {
    json scene = minimalScene();
    scene["solver"]["cfl"] = 2;
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /solver/cfl: must be in (0, 1], got 2");
    scene = minimalScene();
    scene["solver"]["spacing"] = 0;
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /solver/spacing: must be in (0, 10], got 0");
    scene["solver"]["spacing"] = -0.02;  // open at 0, so not "[0, 10]"
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /solver/spacing: must be in (0, 10], got -0.02");
    scene["solver"]["spacing"] = 1e-46;  // a positive double, a zero float
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /solver/spacing: must be at least 1.2e-38 (a "
              "float's smallest normal), got 1e-46");
    // 1e39 is a finite double but no float: it must not reach the solver as infinity.
    scene = minimalScene();
    scene["gravity"] = {0, -1e39, 0};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /gravity/1: must be a finite number of at most 3.4e38 in magnitude");
    scene["gravity"] = {0, -1e20, 0};  // a float, but |g| overflowed: "no gravity"
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /gravity/1: must be within ±10000 m/s², got -1e+20");
    scene = minimalScene();
    scene["material"] = {{"color", {-5, 0.5, 0.5}}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /material/color/0: must be in [0, 1] (linear RGB), got -5");
    scene = minimalScene();
    scene["light"] = {{"sun_color", {2, 2, 2}}};  // a light may be brighter than 1
    EXPECT_EQ(errorOf(scene), "(no error)");
    scene["light"]["sky_zenith"] = {0, -1, 0};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /light/sky_zenith/1: must be in [0, 100] (linear RGB), got -1");
    // Half a spacing or more would let a particle leave its lattice cell.
    scene = minimalScene();
    scene["fluid"][0]["jitter"] = 0.5;
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /fluid/0/jitter: must be in [0, 0.45], got 0.5");
}

TEST(SceneValidation, BoxesMustBeOrderedAndInsideTheDomain) {
    json scene = minimalScene();
    scene["fluid"][0]["max"] = {0.2, -0.1, 0.2};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /fluid/0/max: must be greater than /fluid/0/min in y");
    scene = minimalScene();
    scene["fluid"][0]["max"] = {1.5, 0.4, 0.2};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /fluid/0/max: must lie inside /domain (x is above /domain/max)");
    scene = minimalScene();
    scene["fluid"][0].erase("min");
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /fluid/0/min: is required for a fluid block");
}

TEST(SceneValidation, OutputRules) {
    json scene = minimalScene();
    scene["output"] = {{"width", 641}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /output/width: must be even for H.264 MP4 output, got 641");
    scene["output"]["mp4"] = "";  // PNG-only output may have odd sizes
    EXPECT_EQ(errorOf(scene), "(no error)");
    scene = minimalScene();
    scene["output"] = {{"frames", 10}, {"duration", 2.0}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /output/frames: give either frames or duration, not both");
    scene = minimalScene();
    scene["output"] = {{"duration", 2.0}, {"fps", 24}};
    EXPECT_EQ(parseScene(scene, "x.json").output.frameCount, 48);
    scene["output"]["fps"] = 1000;  // 10⁸ frames, outside /output/frames' range
    scene["output"]["duration"] = 1e5;
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /output/duration: gives 100000000 frames at this "
              "fps, more than 1000000");
    scene["output"]["duration"] = 2.0;
    scene["output"]["fps"] = 1e-300;  // passed, and the encoder failed at the end
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /output/fps: must be in [0.001, 1000], got 1e-300");
}

TEST(SceneValidation, UnitMistakesAreCaught) {
    json scene = minimalScene();
    scene["solver"]["spacing"] = 0.00002;  // 20 µm: 10000 x 20000 x 10000 particles
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /solver/spacing: gives 2e+12 particles, more than the limit "
              "of 64000000 (is the spacing in metres?)");
}

TEST(SceneValidation, SpeedOfSoundNeedsGravityOrMotion) {
    json scene = minimalScene();
    scene["gravity"] = {0, 0, 0};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /material/speed_of_sound: must be set (> 0) when there is no "
              "gravity and no moving fluid to derive it from");
    scene["material"] = {{"speed_of_sound", 20}};
    EXPECT_EQ(errorOf(scene), "(no error)");
}

// The neighbour grid's limits are the scene's: found when the scene loads (so --plan reports
// them), not when the solver starts.
TEST(SceneValidation, DomainTooLargeForTheNeighbourGridIsTheScenesError) {
    json scene = minimalScene();
    scene["domain"]["max"] = {100, 10, 10};
    const std::string message = errorOf(scene);
    EXPECT_EQ(message.rfind("scenes/x.json: /domain: neighbour grid: ", 0), 0u) << message;
    EXPECT_NE(message.find("needs 1.5625e+08 cells (limit 67108864)"), std::string::npos)
        << message;
}

// Checked per keyframe when the scene loads: the renderer found it only at that frame, naming
// neither the file nor the keyframe.
TEST(SceneValidation, CameraKeyframeMustNotLookAtItsOwnPosition) {
    json scene = minimalScene();
    scene["camera"] = {
        {"keyframes", {{{"time", 0}, {"position", {1, 1, 1}}, {"target", {1, 1, 1}}}}}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /camera/keyframes/0/target: must differ from "
              "/camera/keyframes/0/position");
}

TEST(SceneValidation, CameraKeyframesMustIncreaseInTime) {
    json scene = minimalScene();
    scene["camera"] = {{"keyframes", json::array({{{"time", 1.0}}, {{"time", 0.5}}})}};
    EXPECT_EQ(errorOf(scene),
              "scenes/x.json: /camera/keyframes/1/time: must be greater than the previous "
              "keyframe's time");
}

TEST(SceneOverrides, SetReplacesAnyKeyAndIsValidated) {
    json scene = minimalScene();
    applyOverride(scene, "/solver/cfl=0.3");
    applyOverride(scene, "/output/mp4=out/a.mp4");
    const SceneDesc desc = parseScene(scene, "x.json");
    EXPECT_FLOAT_EQ(desc.sph.cflFactor, 0.3f);
    EXPECT_EQ(desc.output.mp4Path, "out/a.mp4");
    applyOverride(scene, "/solver/cfl=abc");
    EXPECT_EQ(errorOf(scene), "scenes/x.json: /solver/cfl: must be a number, got a string");
    try {
        applyOverride(scene, "solver/cfl=0.3");
        FAIL() << "expected an error";
    } catch (const SceneError& error) {
        EXPECT_STREQ(error.what(),
                     "--set solver/cfl=0.3: the key must be a JSON pointer starting with '/'");
    }
}

std::string overrideError(json scene, const std::string& assignment) {
    try {
        applyOverride(scene, assignment);
    } catch (const SceneError& error) {
        return error.what();
    }
    return "(no error)";
}

// An array index must name an entry (nlohmann would pad the array with nulls), and a number cannot
// become an object; a missing key or a whole missing section is added.
TEST(SceneOverrides, SetNamesWhatIsNotThere) {
    const json scene = minimalScene();
    EXPECT_EQ(overrideError(scene, "/fluid/5/min=[0,0,0]"),
              "--set /fluid/5/min=[0,0,0]: /fluid: \"5\" is not an index of its 1 entry (\"-\" "
              "appends)");
    EXPECT_EQ(overrideError(scene, "/fluid/x/min=[0,0,0]"),
              "--set /fluid/x/min=[0,0,0]: /fluid: \"x\" is not an index of its 1 entry (\"-\" "
              "appends)");
    EXPECT_EQ(overrideError(scene, "/solver/spacing/x=1"),
              "--set /solver/spacing/x=1: /solver/spacing is a number, not an object or array");
    EXPECT_EQ(overrideError(scene, "/solver/~2=1"),
              "--set /solver/~2=1: parse error: escape character '~' must be followed with '0' "
              "or '1'");
    EXPECT_EQ(overrideError(scene, "/material/color=[0.1,0.2,0.3]"), "(no error)");
    // null unsets a key, so another may take its place.
    json timed = minimalScene();
    timed["output"] = {{"frames", 10}};
    applyOverride(timed, "/output/frames=null");
    applyOverride(timed, "/output/duration=2");
    EXPECT_EQ(parseScene(timed, "x.json").output.frameCount, 60);
    EXPECT_EQ(overrideError(scene, "/fluid/-={\"min\":[0,0.5,0],\"max\":[0.2,0.6,0.2]}"),
              "(no error)");
}

class SceneFileTest : public ::testing::Test {
  protected:
    test::TempDirectory dir{"scene_validation"};
    std::string write(const std::string& name, const std::string& text) {
        const auto path = dir.path() / name;
        std::ofstream(path) << text;
        return path.string();
    }
};

TEST_F(SceneFileTest, InvalidJsonNamesLineAndColumn) {
    const std::string path = write("broken.json", "{\n  \"solver\": {\n    \"cfl\": ,\n  }\n}\n");
    const auto result = test::runCommand(test::fluidsimBinary() + " render " + path + " --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + path + ":3:12: invalid JSON\n");
}

TEST_F(SceneFileTest, NumberBeyondDoubleRangeIsTheScenesError) {
    const std::string path = write("huge.json", R"({"solver": {"spacing": 1e999}})");
    const auto result = test::runCommand(test::fluidsimBinary() + " render " + path + " --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + path + ": number overflow parsing '1e999'\n");
}

// Flags that set /output keys work on a scene that has no "output" object.
TEST_F(SceneFileTest, OutputFlagsWorkWithoutAnOutputSection) {
    const std::string path = write("no_output.json", R"({
      "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluid": [{"min": [0, 0, 0], "max": [0.2, 0.4, 0.2]}],
      "solver": {"spacing": 0.05}
    })");
    const auto result = test::runCommand(test::fluidsimBinary() + " render " + path +
                                         " --frames 2 --size 64x48 --plan");
    EXPECT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("64x48"), std::string::npos) << result.output;
}

TEST_F(SceneFileTest, BadScenesExitWithCodeOneAndOneLine) {
    const std::string path = write("typo.json", R"({"solver": {"spacng": 0.02}})");
    const auto result = test::runCommand(test::fluidsimBinary() + " render " + path + " --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + path +
                                 ": /solver/spacng: unknown key (did you mean \"spacing\"?)\n");
    const auto missing = test::runCommand(test::fluidsimBinary() + " render /nonexistent.json");
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_EQ(missing.output,
              "fluidsim: error: /nonexistent.json: cannot open scene file (No such file or "
              "directory)\n");
}

TEST_F(SceneFileTest, BadFlagsExitWithCodeOne) {
    const std::string scene = (test::sourceDir() / "scenes/tiny.json").string();
    auto result =
        test::runCommand(test::fluidsimBinary() + " render " + scene + " --size 64by48 --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output,
              "fluidsim: error: --size: expected WIDTHxHEIGHT, e.g. 1280x720, got \"64by48\"\n");
    result = test::runCommand(test::fluidsimBinary() + " render " + scene + " --backend gpu");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_NE(result.output.find("--backend"), std::string::npos) << result.output;
    result = test::runCommand(test::fluidsimBinary() + " render " + scene + " --size 65x48 --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + scene +
                                 ": /output/width: must be even for H.264 MP4 output, got 65\n");
}

// Command-line errors are one line naming the subcommand's --help; unknown subcommands and
// flags are named as such (CLI11 said "A subcommand is required" for all three).
TEST_F(SceneFileTest, CommandLineErrorsAreOneLineNamingWhatIsWrong) {
    const std::string binary = test::fluidsimBinary();
    const std::string scene = (test::sourceDir() / "scenes/tiny.json").string();
    auto result = test::runCommand(binary + " frobnicate");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output,
              "fluidsim: error: unknown subcommand \"frobnicate\" (render, info, "
              "compare, validate, bench) (see 'fluidsim --help')\n");
    result = test::runCommand(binary + " bench foo");
    EXPECT_EQ(result.output,
              "fluidsim: error: bench: unknown subcommand \"foo\" (accuracy) (see "
              "'fluidsim bench --help')\n");
    result = test::runCommand(binary + " render " + scene + " --frames");
    EXPECT_EQ(result.output,
              "fluidsim: error: render: --frames: needs a value (see 'fluidsim render "
              "--help')\n");
    result = test::runCommand(binary + " render " + scene + " --frames 2 --frames 3");
    EXPECT_EQ(result.output,
              "fluidsim: error: render: --frames: given more than once (see 'fluidsim "
              "render --help')\n");
    result = test::runCommand(binary + " render " + scene + " --frames abc");
    EXPECT_EQ(result.output,
              "fluidsim: error: render: --frames: must be an integer in [1, 1000000], "
              "got \"abc\" (see 'fluidsim render --help')\n");
    result = test::runCommand(binary + " render '' --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output,
              "fluidsim: error: render: SCENE: must not be empty (see 'fluidsim render "
              "--help')\n");
    result = test::runCommand(binary + " validate --threads 100000");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output,
              "fluidsim: error: validate: --threads: must be an integer in [0, 1024], "
              "got \"100000\" (see 'fluidsim validate --help')\n");
}

// --out "" would otherwise fall back to the scene's MP4; one file under two names would be
// written twice (a mix of CSV and MP4), and --out onto the scene would replace it.
TEST_F(SceneFileTest, OutputPathsMustBeGivenAndDistinct) {
    const std::string binary = test::fluidsimBinary();
    const std::string scene = write("scene.json", R"({
      "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluid": [{"min": [0, 0, 0], "max": [0.2, 0.4, 0.2]}],
      "solver": {"spacing": 0.05},
      "output": {"frames": 2, "width": 64, "height": 48}
    })");
    auto result = test::runCommand(binary + " render " + scene + " --out '' --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_NE(result.output.find("--out: must not be empty"), std::string::npos) << result.output;
    const std::string same = (dir.path() / "same.out").string();
    result = test::runCommand(binary + " render " + scene + " --out " + same + " --stats " + same);
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + same +
                                 ": --out (/output/mp4) and --stats name the same file\n");
    EXPECT_FALSE(std::filesystem::exists(same));
    result = test::runCommand(binary + " render " + scene + " --quiet --out " + scene);
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + scene +
                                 ": --out (/output/mp4) and the scene file name the same file\n");
    EXPECT_NO_THROW(loadScene(scene)) << "the scene file was overwritten";
    // --plan reports what the render would refuse.
    std::filesystem::create_directory(dir.path() / "movie.mp4");
    result = test::runCommand(binary + " render " + scene + " --plan --out " +
                              (dir.path() / "movie.mp4").string());
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + (dir.path() / "movie.mp4").string() +
                                 ": is a directory; give a file name\n");
    // One PNG per frame: --stats onto a frame's name left the CSV there as frame_00000.png.
    const std::string frames = (dir.path() / "frames").string();
    result = test::runCommand(binary + " render " + scene + " --quiet --png " + frames +
                              " --stats " + frames + "/frame_00000.png");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + frames +
                                 "/frame_00000.png: --stats has the name of a --png (/output/png) "
                                 "frame in that folder\n");
}

TEST(ShippedScenes, AllExampleScenesAreValid) {
    for (const auto& entry : std::filesystem::directory_iterator(test::sourceDir() / "scenes")) {
        if (entry.path().extension() != ".json") continue;
        EXPECT_NO_THROW(loadScene(entry.path().string())) << entry.path();
    }
}

}  // namespace
}  // namespace fluid
