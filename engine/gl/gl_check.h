#pragma once

#include <glad/gl.h>

namespace fluid {

// Throws GraphicsError "file:line: what: GL_..." when GL has recorded errors (all are drained
// and named). Called through FLUID_GL_CHECK after each group of GL calls.
void checkGl(const char* what, const char* file, int line);

// Throws GraphicsError "<what> framebuffer incomplete (status 0x....)" unless `framebuffer` is
// complete; GL errors queued by the attachments before it are reported first, by name.
void requireCompleteFramebuffer(GLuint framebuffer, const char* what);

// FLUIDSIM_GL_DEBUG=1 asks for a debug context whose driver messages go to stderr.
bool glDebugRequested();
// Installs a synchronous GL debug-output callback that prints each driver message to stderr.
void installGlDebugOutput();

}  // namespace fluid

#define FLUID_GL_CHECK(what) ::fluid::checkGl((what), __FILE__, __LINE__)
