#include "engine/gl/environment_map.h"

#include <bit>

#include "engine/gl/gl_check.h"

namespace fluid {

namespace {
// The "binding =" of each sampler in environment.frag.
constexpr GLuint kSceneColorUnit = 0;
constexpr GLuint kSceneDepthUnit = 1;
}  // namespace

EnvironmentMap::EnvironmentMap(const std::filesystem::path& shaderDir, int faceSizePx)
    : m_program(shaderDir, {{GL_VERTEX_SHADER, {"common.glsl", "fullscreen.vert"}},
                            {GL_FRAGMENT_SHADER, {"common.glsl", "environment.frag"}}}),
      m_faceSize(faceSizePx),
      m_cube(GlObjectType::TextureCubeMap),
      m_framebuffer(GlObjectType::Framebuffer),
      m_emptyVertexArray(GlObjectType::VertexArray) {
    const auto levels = static_cast<GLsizei>(std::bit_width(static_cast<unsigned>(faceSizePx)));
    glTextureStorage2D(m_cube.id(), levels, GL_RGBA16F, faceSizePx, faceSizePx);
    glTextureParameteri(m_cube.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(m_cube.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum axis : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTextureParameteri(m_cube.id(), axis, GL_CLAMP_TO_EDGE);
    }
    FLUID_GL_CHECK("create environment cubemap");
}

void EnvironmentMap::drawFace(int face, GLuint sceneColor, GLuint sceneDepth) {
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    m_program.use();
    glBindVertexArray(m_emptyVertexArray.id());
    glBindTextureUnit(kSceneColorUnit, sceneColor);
    glBindTextureUnit(kSceneDepthUnit, sceneDepth);
    glNamedFramebufferTextureLayer(m_framebuffer.id(), GL_COLOR_ATTACHMENT0, m_cube.id(), 0, face);
    requireCompleteFramebuffer(m_framebuffer.id(), "environment cubemap face");
    glBindFramebuffer(GL_FRAMEBUFFER, m_framebuffer.id());
    glViewport(0, 0, m_faceSize, m_faceSize);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    FLUID_GL_CHECK("draw environment cubemap face");
}

void EnvironmentMap::generateMipmaps() {
    glGenerateTextureMipmap(m_cube.id());
    FLUID_GL_CHECK("environment cubemap mipmaps");
}

}  // namespace fluid
