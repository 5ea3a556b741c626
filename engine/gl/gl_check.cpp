#include "engine/gl/gl_check.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/gl/graphics_error.h"

namespace fluid {

namespace {

// Name of an OpenGL error code, e.g. "GL_INVALID_OPERATION".
const char* glErrorName(GLenum error) {
    switch (error) {
        case GL_NO_ERROR:
            return "GL_NO_ERROR";
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        case GL_STACK_UNDERFLOW:
            return "GL_STACK_UNDERFLOW";
        case GL_STACK_OVERFLOW:
            return "GL_STACK_OVERFLOW";
        default:
            return "unknown GL error";
    }
}

}  // namespace

void checkGl(const char* what, const char* file, int line) {
    GLenum error = glGetError();
    if (error == GL_NO_ERROR) return;
    std::string names;
    // A bounded drain: a lost context can report errors forever.
    for (int i = 0; i < 8 && error != GL_NO_ERROR; ++i, error = glGetError()) {
        names += (names.empty() ? "" : ", ") + std::string(glErrorName(error));
    }
    throw GraphicsError(std::string(file) + ":" + std::to_string(line) + ": " + what + ": " +
                        names);
}

void requireCompleteFramebuffer(GLuint framebuffer, const char* what) {
    FLUID_GL_CHECK(what);
    const GLenum status = glCheckNamedFramebufferStatus(framebuffer, GL_FRAMEBUFFER);
    FLUID_GL_CHECK("glCheckNamedFramebufferStatus");
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        char code[16];
        std::snprintf(code, sizeof(code), "0x%04x", status);
        throw GraphicsError(std::string(what) + " framebuffer incomplete (status " + code + ")");
    }
}

bool glDebugRequested() {
    const char* value = std::getenv("FLUIDSIM_GL_DEBUG");
    return value != nullptr && std::strcmp(value, "1") == 0;
}

namespace {

void GLAPIENTRY printDebugMessage(GLenum /*source*/, GLenum type, GLuint id, GLenum severity,
                                  GLsizei /*length*/, const GLchar* message,
                                  const void* /*userParam*/) {
    const char* level = severity == GL_DEBUG_SEVERITY_HIGH     ? "high"
                        : severity == GL_DEBUG_SEVERITY_MEDIUM ? "medium"
                        : severity == GL_DEBUG_SEVERITY_LOW    ? "low"
                                                               : "note";
    std::fprintf(stderr, "GL debug (%s, type 0x%x, id %u): %s\n", level, type, id, message);
}

}  // namespace

void installGlDebugOutput() {
    glEnable(GL_DEBUG_OUTPUT);
    // Synchronous, so a message is printed from inside the offending call (useful in a debugger).
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(printDebugMessage, nullptr);
    FLUID_GL_CHECK("install GL debug output");
}

}  // namespace fluid
