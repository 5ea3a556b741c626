#include "engine/gl/opaque_copy_pass.h"

#include "engine/gl/gl_check.h"

namespace fluid {

OpaqueCopyPass::OpaqueCopyPass(int width, int height)
    : m_framebuffer(GlObjectType::Framebuffer),
      m_color(GlObjectType::Texture2D),
      m_depth(GlObjectType::Texture2D) {
    glTextureStorage2D(m_color.id(), 1, GL_RGBA16F, width, height);
    glTextureParameteri(m_color.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(m_color.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    // The same format as the scene's depth: depth blits copy, they do not convert.
    glTextureStorage2D(m_depth.id(), 1, GL_DEPTH_COMPONENT32F, width, height);
    glTextureParameteri(m_depth.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(m_depth.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    for (GLuint texture : {m_color.id(), m_depth.id()}) {
        glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glNamedFramebufferTexture(m_framebuffer.id(), GL_COLOR_ATTACHMENT0, m_color.id(), 0);
    glNamedFramebufferTexture(m_framebuffer.id(), GL_DEPTH_ATTACHMENT, m_depth.id(), 0);
    requireCompleteFramebuffer(m_framebuffer.id(), "opaque copy");
}

void OpaqueCopyPass::draw(const FrameContext& frame) {
    const RenderTarget& target = frame.target;
    const GLint w = target.width();
    const GLint h = target.height();
    glBlitNamedFramebuffer(target.sceneFramebuffer(), m_framebuffer.id(), 0, 0, w, h, 0, 0, w, h,
                           GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    FLUID_GL_CHECK("copy opaque scene (glBlitNamedFramebuffer)");
}

}  // namespace fluid
