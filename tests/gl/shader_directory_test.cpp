#include "engine/gl/shader_directory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "engine/gl/egl_context.h"
#include "engine/gl/graphics_error.h"
#include "engine/gl/shader_program.h"

namespace fluid {
namespace {

namespace fs = std::filesystem;

// A fresh empty folder under the system temp folder, removed afterwards.
class TempDir {
  public:
    explicit TempDir(const std::string& name)
        : m_path(fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
        fs::remove_all(m_path);
        fs::create_directories(m_path);
    }
    ~TempDir() { fs::remove_all(m_path); }
    const fs::path& path() const { return m_path; }

  private:
    fs::path m_path;
};

// FLUIDSIM_SHADER_DIR set (value) or unset (nullopt) for one test, restored afterwards.
class ScopedShaderDirEnv {
  public:
    explicit ScopedShaderDirEnv(const std::optional<std::string>& value) {
        if (const char* old = std::getenv("FLUIDSIM_SHADER_DIR")) m_old = old;
        if (value) {
            setenv("FLUIDSIM_SHADER_DIR", value->c_str(), 1);
        } else {
            unsetenv("FLUIDSIM_SHADER_DIR");
        }
    }
    ~ScopedShaderDirEnv() {
        if (m_old) {
            setenv("FLUIDSIM_SHADER_DIR", m_old->c_str(), 1);
        } else {
            unsetenv("FLUIDSIM_SHADER_DIR");
        }
    }

  private:
    std::optional<std::string> m_old;
};

void writeFile(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

TEST(ShaderDirectory, FallsBackToTheSourceTree) {
    const ScopedShaderDirEnv env(std::nullopt);
    const fs::path dir = resolveShaderDirectory(rendererShaderFiles());
    EXPECT_TRUE(fs::equivalent(dir, FLUIDSIM_SOURCE_SHADER_DIR)) << dir;
}

TEST(ShaderDirectory, EnvironmentVariableWins) {
    const TempDir temp("fluidsim-shaders-env");
    for (const std::string& file : rendererShaderFiles()) {
        fs::copy_file(fs::path(FLUIDSIM_SOURCE_SHADER_DIR) / file, temp.path() / file);
    }
    const ScopedShaderDirEnv env(temp.path().string());
    EXPECT_EQ(resolveShaderDirectory(rendererShaderFiles()), temp.path());
}

TEST(ShaderDirectory, EnvironmentVariableWithoutTheFilesIsAnError) {
    const TempDir temp("fluidsim-shaders-empty");
    const ScopedShaderDirEnv env(temp.path().string());
    try {
        resolveShaderDirectory(rendererShaderFiles());
        FAIL() << "expected GraphicsError";
    } catch (const GraphicsError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("FLUIDSIM_SHADER_DIR"), std::string::npos) << message;
        EXPECT_NE(message.find("common.glsl"), std::string::npos) << message;
    }
}

TEST(ShaderDirectory, NoFolderWithTheFilesIsAnError) {
    const ScopedShaderDirEnv env(std::nullopt);
    EXPECT_THROW(resolveShaderDirectory({"no-such-shader.frag"}), GraphicsError);
}

TEST(ShaderProgram, CompileErrorNamesTheFileAndShowsTheLog) {
    const auto context = EglContext::create(-1);
    const TempDir temp("fluidsim-shaders-broken");
    writeFile(temp.path() / "ok.vert", "void main() { gl_Position = vec4(0.0); }\n");
    writeFile(temp.path() / "broken.frag", "out vec4 c;\nvoid main() { c = undefinedThing; }\n");
    try {
        ShaderProgram program(
            temp.path(), {{GL_VERTEX_SHADER, {"ok.vert"}}, {GL_FRAGMENT_SHADER, {"broken.frag"}}});
        FAIL() << "expected GraphicsError";
    } catch (const GraphicsError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("broken.frag"), std::string::npos) << message;
        EXPECT_NE(message.find("undefinedThing"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}

TEST(ShaderProgram, MissingFileIsAnError) {
    const auto context = EglContext::create(-1);
    const TempDir temp("fluidsim-shaders-missing");
    EXPECT_THROW(ShaderProgram(temp.path(), {{GL_VERTEX_SHADER, {"absent.vert"}}}), GraphicsError);
}

}  // namespace
}  // namespace fluid
