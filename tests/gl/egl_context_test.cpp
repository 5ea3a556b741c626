#include "engine/gl/egl_context.h"

#include <glad/gl.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "engine/gl/gl_check.h"
#include "engine/gl/graphics_error.h"

namespace fluid {
namespace {

// Sets an environment variable for one test and restores the previous value afterwards.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : m_name(name) {
        if (const char* old = std::getenv(name)) m_old = old;
        setenv(name, value, 1);
    }
    ~ScopedEnv() {
        if (m_old) {
            setenv(m_name.c_str(), m_old->c_str(), 1);
        } else {
            unsetenv(m_name.c_str());
        }
    }

  private:
    std::string m_name;
    std::optional<std::string> m_old;
};

TEST(EglContext, CreatesOpenGl45CoreContext) {
    const auto context = EglContext::create(-1);
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    EXPECT_GE(major * 10 + minor, 45) << context->glVersion();
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    EXPECT_FALSE(context->glRenderer().empty());
    EXPECT_FALSE(context->glVendor().empty());
    EXPECT_EQ(context->glVersion().rfind("4.", 0), 0u) << context->glVersion();
    EXPECT_EQ(context->eglVersion().rfind("1.", 0), 0u) << context->eglVersion();
    EXPECT_FALSE(context->eglVendor().empty());
    EXPECT_FALSE(context->deviceDescription().empty());
    std::printf("EGL %s (%s), %s; GL %s, %s, %s\n", context->eglVersion().c_str(),
                context->eglVendor().c_str(), context->deviceDescription().c_str(),
                context->glVersion().c_str(), context->glVendor().c_str(),
                context->glRenderer().c_str());
}

TEST(EglContext, IgnoresDisplayVariable) {
    // No X server listens on this display; a headless context must not try to reach it.
    const ScopedEnv display("DISPLAY", ":97");
    const auto context = EglContext::create(-1);
    EXPECT_FALSE(context->glRenderer().empty());
}

TEST(EglContext, CanBeCreatedAgainAfterDestruction) {
    EglContext::create(-1).reset();
    const auto context = EglContext::create(-1);
    GLint major = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    EXPECT_GE(major, 4);
}

TEST(EglContext, UnknownCudaDeviceIsAClearError) {
    try {
        EglContext::create(57);
        FAIL() << "expected GraphicsError";
    } catch (const GraphicsError& error) {
        EXPECT_NE(std::string(error.what()).find("CUDA device 57"), std::string::npos)
            << error.what();
    }
}

TEST(EglContext, NamesEglErrors) {
    EXPECT_STREQ(eglErrorName(EGL_BAD_MATCH), "EGL_BAD_MATCH");
    EXPECT_STREQ(eglErrorName(EGL_NOT_INITIALIZED), "EGL_NOT_INITIALIZED");
}

TEST(GlCheck, ThrowsWithFileLineCallAndErrorName) {
    const auto context = EglContext::create(-1);
    FLUID_GL_CHECK("clean state");
    // Binding a name never created is GL_INVALID_OPERATION in a core profile.
    glBindBuffer(GL_ARRAY_BUFFER, 987654);
    try {
        FLUID_GL_CHECK("bind unknown buffer");
        FAIL() << "expected GraphicsError";
    } catch (const GraphicsError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("egl_context_test.cpp:"), std::string::npos) << message;
        EXPECT_NE(message.find("bind unknown buffer"), std::string::npos) << message;
        EXPECT_NE(message.find("GL_INVALID_OPERATION"), std::string::npos) << message;
    }
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR)) << "the check drains the errors";
}

}  // namespace
}  // namespace fluid
