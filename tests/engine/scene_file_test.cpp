// Reading a scene file: repeated keys, size, pipes and a signal while one waits for its writer.
#include "engine/scene/scene_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "engine/scene/scene_error.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

std::string duplicateIn(const std::string& text) {
    std::string duplicate;
    parseJsonFindingDuplicateKeys(text, duplicate);
    return duplicate;
}

TEST(SceneFile, RepeatedKeyIsNamedByItsPointer) {
    EXPECT_EQ(duplicateIn(R"({"solver": {"cfl": 0.3, "spacing": 0.02, "cfl": 0.5}})"),
              "/solver/cfl");
    // Array indices count every element before, nested arrays and objects included.
    EXPECT_EQ(duplicateIn(R"({"a": [1, [2, [3]], {"b": {}}, {"c": {"d": 1, "d": 2}}]})"),
              "/a/3/c/d");
    EXPECT_EQ(duplicateIn(R"({"x": [{"k": 1}, {"k": 1, "k": 2}], "y": 1})"), "/x/1/k");
    EXPECT_EQ(duplicateIn(R"({"m/n~": {"k": 1, "k": 1}})"), "/m~1n~0/k");
    EXPECT_EQ(duplicateIn(R"({"a": 1, "b": 2, "a": 3, "b": 4})"), "/a") << "the first repeat";
    EXPECT_EQ(duplicateIn(R"([{"a": 1}, {"a": 1}])"), "") << "one key in two objects";
    EXPECT_EQ(duplicateIn(R"({"a": {"k": 1}, "b": {"k": 1}, "k": 1})"), "");
}

class SceneFileRead : public ::testing::Test {
  protected:
    test::TempDirectory dir{"scene_file"};
    std::string write(const std::string& name, const std::string& text) {
        const auto path = dir.path() / name;
        std::ofstream(path) << text;
        return path.string();
    }
};

TEST_F(SceneFileRead, RepeatedKeyIsAOneLineError) {
    const std::string path = write(
        "twice.json", R"({"fluid": [{"min": [0, 0, 0], "max": [1, 1, 1], "min": [0, 0.5, 0]}]})");
    const auto result = test::runCommand(test::fluidsimBinary() + " render " + path + " --plan");
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + path +
                                 ": /fluid/0/min: appears twice in its object; keep one (JSON "
                                 "readers keep the last and drop the other silently)\n");
}

// /dev/zero never ends: without the cap the read filled the memory.
TEST_F(SceneFileRead, FileBeyondTheCapIsRefused) {
    try {
        readSceneText("/dev/zero");
        FAIL() << "read /dev/zero";
    } catch (const SceneError& error) {
        EXPECT_STREQ(error.what(),
                     "/dev/zero: larger than 16 MiB, which no scene file is (scenes are JSON of a "
                     "few kB; meshes and textures are files of their own)");
    }
    const std::string atCap = write("at_cap.json", std::string(kMaxSceneFileBytes, ' '));
    EXPECT_EQ(readSceneText(atCap).size(), kMaxSceneFileBytes);
}

TEST_F(SceneFileRead, SceneFromAPipeIsRead) {
    const std::string scene = (test::sourceDir() / "scenes/tiny.json").string();
    const auto result = test::runCommand("cat " + scene + " | " + test::fluidsimBinary() +
                                         " render /dev/stdin --plan");
    EXPECT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("Frame plan for /dev/stdin"), std::string::npos) << result.output;
}

// A named pipe nobody writes to blocks its reader; Ctrl-C must end the wait as it ends a render
// (exit 130), where it had given "cannot open scene file (Interrupted system call)", exit 1.
TEST_F(SceneFileRead, SignalWhileWaitingForAPipesWriterInterrupts) {
    const std::string fifo = (dir.path() / "scene.fifo").string();
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const std::string binary = test::fluidsimBinary();
        execl(binary.c_str(), binary.c_str(), "render", fifo.c_str(), "--plan",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    // Signalled once it waits in the open() for a writer: earlier, before its handlers are
    // installed, the signal would end it by the default action. The kernel's name for that wait
    // is wait_for_partner (pipe_wait before Linux 5.9, fifo_open where it is inlined).
    const auto waitsOnThePipe = [](const std::string& where) {
        return where == "wait_for_partner" || where == "pipe_wait" || where == "fifo_open";
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::string waitingIn;
    int earlyStatus = 0;
    while (!waitsOnThePipe(waitingIn) && std::chrono::steady_clock::now() < deadline &&
           waitpid(child, &earlyStatus, WNOHANG) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        std::ifstream wchan("/proc/" + std::to_string(child) + "/wchan");
        std::getline(wchan, waitingIn);
    }
    ASSERT_TRUE(waitsOnThePipe(waitingIn))
        << "never waited on the pipe (wchan \"" << waitingIn << "\")";
    ASSERT_EQ(kill(child, SIGINT), 0);
    const std::optional<int> status = test::waitStatusWithin(child, std::chrono::seconds(10));
    ASSERT_TRUE(status) << "still waiting on the pipe 10 s after SIGINT";
    ASSERT_TRUE(WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 130);
}

}  // namespace
}  // namespace fluid
