#include "engine/gl/water_back_face_pass.h"

#include "engine/gl/gl_check.h"

namespace fluid {

WaterBackFacePass::WaterBackFacePass(const std::filesystem::path& shaderDir,
                                     const FluidGeometryBuffers& buffers, int width, int height)
    : m_program(shaderDir, {{GL_VERTEX_SHADER, {"common.glsl", "fluid.vert"}},
                            {GL_FRAGMENT_SHADER, {"common.glsl", "water_back.frag"}}}),
      m_mesh(buffers),
      m_framebuffer(GlObjectType::Framebuffer),
      m_depth(GlObjectType::Texture2D),
      m_normal(GlObjectType::Texture2D),
      m_width(width),
      m_height(height) {
    glTextureStorage2D(m_depth.id(), 1, GL_DEPTH_COMPONENT32F, width, height);
    glTextureParameteri(m_depth.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(m_depth.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTextureStorage2D(m_normal.id(), 1, GL_RGBA16F, width, height);
    glTextureParameteri(m_normal.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(m_normal.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    for (GLuint texture : {m_depth.id(), m_normal.id()}) {
        glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glNamedFramebufferTexture(m_framebuffer.id(), GL_DEPTH_ATTACHMENT, m_depth.id(), 0);
    glNamedFramebufferTexture(m_framebuffer.id(), GL_COLOR_ATTACHMENT0, m_normal.id(), 0);
    requireCompleteFramebuffer(m_framebuffer.id(), "water back-face");
}

void WaterBackFacePass::draw(const FrameContext& frame) {
    glBindFramebuffer(GL_FRAMEBUFFER, m_framebuffer.id());
    glViewport(0, 0, m_width, m_height);
    const GLfloat nothing = 0.0f;
    const GLfloat noNormal[] = {0.0f, 0.0f, 0.0f, 0.0f};
    glClearNamedFramebufferfv(m_framebuffer.id(), GL_DEPTH, 0, &nothing);
    glClearNamedFramebufferfv(m_framebuffer.id(), GL_COLOR, 0, noNormal);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    m_program.use();
    m_mesh.draw(frame.fluid);
    glDepthFunc(GL_LESS);
    FLUID_GL_CHECK("draw water back faces");
}

}  // namespace fluid
