#pragma once

#include <filesystem>

#include "engine/gl/gl_handle.h"
#include "engine/gl/shader_program.h"

namespace fluid {

// The environment the water reflects (and sees through where refraction leaves the screen): an
// RGBA16F cubemap with mipmaps (rough water reads blurrier levels) of what the reflection probe
// sees, rgb the linear radiance and alpha the distance from the probe to it, m (the sky:
// kProbeSkyDistance in common.glsl), so the water shader can correct the parallax. ReflectionProbe
// fills it face by face.
class EnvironmentMap {
  public:
    EnvironmentMap(const std::filesystem::path& shaderDir, int faceSizePx);

    // Writes face `face` (GL_TEXTURE_CUBE_MAP_POSITIVE_X + face) from a render of it: its
    // single-sample colour and depth textures, faceSize() square; the sky without the sun disc
    // where the depth is 1. Needs the face's Frame uniforms bound. Leaves the framebuffer
    // binding, viewport and texture units 0 and 1 changed.
    void drawFace(int face, GLuint sceneColor, GLuint sceneDepth);
    // Once all six faces are drawn: the blurrier levels.
    void generateMipmaps();

    GLuint texture() const { return m_cube.id(); }
    int faceSize() const { return m_faceSize; }

  private:
    ShaderProgram m_program;
    int m_faceSize;
    GlHandle m_cube;
    GlHandle m_framebuffer;
    GlHandle m_emptyVertexArray;
};

}  // namespace fluid
