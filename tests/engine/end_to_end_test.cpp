// End to end through the fluidsim binary on the CPU backend and Mesa's software OpenGL.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "engine/io/png_writer.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

namespace fs = std::filesystem;

std::string tinyScene() {
    return (test::sourceDir() / "scenes/tiny.json").string();
}

std::string render(const std::string& arguments) {
    return test::fluidsimBinary() + " render " + tinyScene() + " --quiet " + arguments;
}

TEST(EndToEnd, Mp4HasExactFrameCountDurationAndFormat) {
    test::TempDirectory dir("e2e_mp4");
    const fs::path mp4 = dir.path() / "tiny.mp4";
    const auto result = test::runCommand(render("--threads 2 --out " + mp4.string()));
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const auto probe = test::runCommand(
        "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
        "stream=codec_name,pix_fmt,nb_read_frames,width,height:format=duration -of json " +
        mp4.string());
    ASSERT_EQ(probe.exitCode, 0) << probe.output;
    const auto info = nlohmann::json::parse(probe.output);
    const auto& stream = info["streams"][0];
    EXPECT_EQ(stream["codec_name"], "h264");
    EXPECT_EQ(stream["pix_fmt"], "yuv420p");
    EXPECT_EQ(stream["width"], 64);
    EXPECT_EQ(stream["height"], 48);
    EXPECT_EQ(stream["nb_read_frames"], "12");  // tiny.json: 12 frames at 24 fps
    EXPECT_NEAR(std::stod(info["format"]["duration"].get<std::string>()), 0.5, 1e-3);
    // Nothing but the finished file is left behind.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

// The scene may ask for 16 samples (the most any GL offers); a GL that offers fewer (llvmpipe: 4)
// gets the scene's error, naming the value to change, and nothing is written. A GL that offers 16
// renders the clip.
TEST(EndToEnd, MoreSamplesThanTheGlOffersIsTheScenesError) {
    test::TempDirectory dir("e2e_msaa");
    const fs::path mp4 = dir.path() / "tiny.mp4";
    const auto result =
        test::runCommand(render("--frames 1 --set /output/msaa=16 --out " + mp4.string() +
                                " --stats " + (dir.path() / "stats.csv").string()));
    if (result.exitCode == 0) {
        EXPECT_TRUE(fs::is_regular_file(mp4)) << result.output;
        return;
    }
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_THAT(result.output,
                testing::MatchesRegex("fluidsim: error: .*scenes/tiny.json: /output/msaa: 16 "
                                      "samples, but this OpenGL \\(.+\\) offers at most [1-8]\n"));
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

// Screen-space bounding box of a world-space box seen by the scene camera, in pixels.
struct PixelBox {
    int x0, y0, x1, y1;
};
PixelBox project(glm::vec3 lo, glm::vec3 hi, glm::vec3 eye, glm::vec3 target, float fovY, int w,
                 int h) {
    const glm::mat4 viewProj =
        glm::perspective(glm::radians(fovY), float(w) / float(h), 0.01f, 100.0f) *
        glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    PixelBox box{w, h, 0, 0};
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y,
                          corner & 4 ? hi.z : lo.z);
        const glm::vec4 clip = viewProj * glm::vec4(p, 1.0f);
        const float sx = (clip.x / clip.w * 0.5f + 0.5f) * float(w);
        const float sy = (0.5f - clip.y / clip.w * 0.5f) * float(h);  // rows top to bottom
        box.x0 = std::min(box.x0, int(std::floor(sx)));
        box.y0 = std::min(box.y0, int(std::floor(sy)));
        box.x1 = std::max(box.x1, int(std::ceil(sx)));
        box.y1 = std::max(box.y1, int(std::ceil(sy)));
    }
    return box;
}

TEST(EndToEnd, PngFramesShowFluidWhereTheBlockIs) {
    test::TempDirectory dir("e2e_png");
    const fs::path withFluid = dir.path() / "with", without = dir.path() / "without";
    // Refraction off: this checks where the fluid is drawn, and 10 cm of clear water barely
    // changes the floor seen through it.
    const std::string common =
        "--frames 1 --size 160x120 --set /output/mp4= --set /material/refraction=false --png ";
    auto result = test::runCommand(render(common + withFluid.string()));
    ASSERT_EQ(result.exitCode, 0) << result.output;
    result = test::runCommand(render(common + without.string() + " --set '/fluid=[]'"));
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const ImageRgba8 a = readPng(withFluid / "frame_00000.png");
    const ImageRgba8 b = readPng(without / "frame_00000.png");
    ASSERT_EQ(a.width, 160);
    ASSERT_EQ(a.height, 120);

    // tiny.json: fluid block [0,0.1]x[0,0.2]x[0,0.1] m, camera (0.2,0.25,0.75) -> (0.2,0.08,0.1),
    // 40°. The surface may stand up to one spacing (0.01 m) outside the block.
    const PixelBox expected = project({-0.01f, -0.01f, -0.01f}, {0.11f, 0.21f, 0.11f},
                                      {0.2f, 0.25f, 0.75f}, {0.2f, 0.08f, 0.1f}, 40.0f, 160, 120);
    int changed = 0, changedInside = 0, blueInside = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::uint8_t* p = a.pixel(x, y);
            const std::uint8_t* q = b.pixel(x, y);
            const int difference =
                std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]);
            if (difference < 24) continue;
            ++changed;
            const bool inside = x >= expected.x0 - 2 && x <= expected.x1 + 2 &&
                                y >= expected.y0 - 2 && y <= expected.y1 + 2;
            changedInside += inside;
            blueInside += inside && p[2] > p[0];
        }
    const int boxArea = (expected.x1 - expected.x0) * (expected.y1 - expected.y0);
    // Fluid covers a good part of its projected box, nearly nothing outside it (shadows and
    // reflections aside), and looks like water (more blue than red).
    EXPECT_GT(changedInside, boxArea / 3) << "box " << boxArea << " changed " << changed;
    EXPECT_GT(changedInside, changed * 9 / 10);
    EXPECT_GT(blueInside, changedInside * 8 / 10);
}

// A mesh obstacle moved wholly outside the tank stops no water: the render goes on and says so
// on one line; the shipped scene renders without it.
TEST(EndToEnd, RenderWarnsOfAnObstacleOutsideTheDomain) {
    test::TempDirectory dir("e2e_outside");
    const std::string obstacles = (test::sourceDir() / "scenes/dam_break_obstacles.json").string();
    const std::string common =
        test::fluidsimBinary() + " render " + obstacles +
        " --quiet --frames 1 --size 64x36 --set /solver/spacing=0.05 --out " +
        (dir.path() / "o.mp4").string();
    const std::string warning =
        "fluidsim: warning: 1 obstacle lies wholly outside the domain and stops no water\n";
    const auto moved = test::runCommand(common + " --set /meshes/0/position/2=-100");
    EXPECT_EQ(moved.exitCode, 0) << moved.output;
    EXPECT_EQ(moved.output, warning);
    const auto shipped = test::runCommand(common);
    EXPECT_EQ(shipped.exitCode, 0) << shipped.output;
    EXPECT_EQ(shipped.output, "");
}

// Both solvers run on either backend: --backend cuda plans DFSPH on the CUDA backend where a
// device is present, and is a one-line user error naming the flag where none is (each outcome
// checked where it applies).
TEST(EndToEnd, CudaBackendPlansDfsphOrSaysWhyNot) {
    const auto result =
        test::runCommand(render("--backend cuda --set '/solver/method=\"dfsph\"' --plan"));
    if (result.exitCode == 1) {
        EXPECT_EQ(result.output.rfind("fluidsim: error: --backend cuda: ", 0), 0u) << result.output;
        EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
        return;
    }
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("CUDA backend"), std::string::npos) << result.output;
}

TEST(EndToEnd, InterruptedRenderLeavesNoFinishedLookingFile) {
    test::TempDirectory dir("e2e_interrupt");
    const fs::path mp4 = dir.path() / "long.mp4";
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const std::string binary = test::fluidsimBinary(), scene = tinyScene(), out = mp4.string();
        execl(binary.c_str(), binary.c_str(), "render", scene.c_str(), "--quiet", "--frames",
              "100000", "--out", out.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    // Wait until the encoder has started writing, then interrupt as a user's Ctrl-C would.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline &&
           std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()) == 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_EQ(kill(child, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_FALSE(fs::exists(mp4));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0)
        << "a temporary file was left behind";
}

// Sends the child a Ctrl-C's SIGINT and expects it to exit with 130 within `limit`.
void expectExitOnInterruptWithin(pid_t child, std::chrono::seconds limit, const char* what) {
    ASSERT_EQ(kill(child, SIGINT), 0);
    const std::optional<int> status = test::waitStatusWithin(child, limit);
    ASSERT_TRUE(status) << what << " ran on for " << limit.count() << " s after SIGINT";
    ASSERT_TRUE(WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 130);
}

// Ctrl-C during `validate`, whose cases run for up to minutes: the solver stops at its next
// substep (exit 130) and no plot is written for the case it was running. Until the solvers
// checked every substep, validate checked between 10 ms chunks of simulated time, which at fine
// took up to 8 s of the DFSPH column (18.7 s in one run of this test).
TEST(EndToEnd, InterruptedValidationStopsPromptly) {
    test::TempDirectory dir("e2e_validate_interrupt");
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const int quiet = open("/dev/null", O_WRONLY);
        dup2(quiet, STDOUT_FILENO);
        dup2(quiet, STDERR_FILENO);
        const std::string binary = test::fluidsimBinary(), out = dir.path().string();
        execl(binary.c_str(), binary.c_str(), "validate", "hydrostatic", "--resolution", "default",
              "--solver", "dfsph", "--out", out.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // into the case's run
    expectExitOnInterruptWithin(child, std::chrono::seconds(10), "validate");
    EXPECT_FALSE(fs::exists(dir.path() / "hydrostatic.png"));
}

// Ctrl-C while a scene's obstacles are prepared: a soup of 12 000 overlapping triangles in a
// 0.1 mm cube, whose every face lies on the same lines, takes the inside test about 15 s on the
// 2-core CPU (all but ignoring Ctrl-C until the render loop, before these loops polled).
TEST(EndToEnd, InterruptWhilePreparingAnObstacleSoupStopsThere) {
    test::TempDirectory dir("e2e_soup_interrupt");
    {
        std::ofstream mesh(dir.path() / "soup.obj");
        std::uint32_t seed = 7u;
        const auto coordinate = [&seed](double base) {
            seed = seed * 1664525u + 1013904223u;
            return base + 1e-4 * static_cast<double>(seed >> 8) / 16777216.0;
        };
        constexpr int triangles = 12000;
        for (int corner = 0; corner < 3 * triangles; ++corner)
            mesh << "v " << coordinate(0.1) << " " << coordinate(0.05) << " " << coordinate(0.1)
                 << "\n";
        for (int t = 0; t < triangles; ++t)
            mesh << "f " << 3 * t + 1 << " " << 3 * t + 2 << " " << 3 * t + 3 << "\n";
        std::ofstream scene(dir.path() / "soup.json");
        scene << R"({"domain": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]},
                     "fluid": [{"min": [0, 0, 0], "max": [0.2, 0.04, 0.2]}],
                     "solver": {"spacing": 0.02},
                     "meshes": [{"file": "soup.obj"}],
                     "output": {"frames": 1, "width": 64, "height": 48}})";
    }
    const fs::path log = dir.path() / "stderr.txt";
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(err, STDERR_FILENO);
        const std::string binary = test::fluidsimBinary(),
                          scene = (dir.path() / "soup.json").string(),
                          out = (dir.path() / "soup.mp4").string();
        execl(binary.c_str(), binary.c_str(), "render", scene.c_str(), "--quiet", "--out",
              out.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into the mesh's preparation
    expectExitOnInterruptWithin(child, std::chrono::seconds(60), "the render");
    std::ifstream text(log);
    const std::string message((std::istreambuf_iterator<char>(text)),
                              std::istreambuf_iterator<char>());
    EXPECT_EQ(message.rfind("fluidsim: interrupted while ", 0), 0u) << message;
    EXPECT_FALSE(fs::exists(dir.path() / "soup.mp4"));
}

}  // namespace
}  // namespace fluid
