#include "engine/gl/render_target.h"

#include <algorithm>
#include <string>

#include "engine/gl/gl_check.h"
#include "engine/gl/graphics_error.h"

namespace fluid {

namespace {

GLint glInteger(GLenum name) {
    GLint value = 0;
    glGetIntegerv(name, &value);
    FLUID_GL_CHECK("glGetIntegerv");
    return value;
}

}  // namespace

int RenderTarget::maxSamples() {
    return std::min(glInteger(GL_MAX_SAMPLES), glInteger(GL_MAX_COLOR_TEXTURE_SAMPLES));
}

RenderTarget::RenderTarget(int width, int height, int samples) : m_width(width), m_height(height) {
    const GLint maxSize = glInteger(GL_MAX_RENDERBUFFER_SIZE);
    if (width < 1 || height < 1 || width > maxSize || height > maxSize) {
        throw GraphicsError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is outside 1.." + std::to_string(maxSize) + " px");
    }
    const int most = maxSamples();
    if (samples < 1 || samples > most) {
        throw GraphicsError("msaa samples " + std::to_string(samples) + " is outside 1.." +
                            std::to_string(most) + " (GL_MAX_SAMPLES of this GL)");
    }

    m_resolvedFramebuffer = GlHandle(GlObjectType::Framebuffer);
    m_resolvedColor = GlHandle(GlObjectType::Texture2D);
    glTextureStorage2D(m_resolvedColor.id(), 1, GL_RGBA8, width, height);
    glTextureParameteri(m_resolvedColor.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(m_resolvedColor.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glNamedFramebufferTexture(m_resolvedFramebuffer.id(), GL_COLOR_ATTACHMENT0,
                              m_resolvedColor.id(), 0);

    m_sceneFramebuffer = GlHandle(GlObjectType::Framebuffer);
    m_sceneDepth = GlHandle(GlObjectType::Renderbuffer);
    if (samples > 1) {
        m_sceneColor = GlHandle(GlObjectType::Texture2DMultisample);
        glTextureStorage2DMultisample(m_sceneColor.id(), samples, GL_RGBA16F, width, height,
                                      GL_TRUE);
        glNamedRenderbufferStorageMultisample(m_sceneDepth.id(), samples, GL_DEPTH_COMPONENT32F,
                                              width, height);
    } else {
        m_sceneColor = GlHandle(GlObjectType::Texture2D);
        glTextureStorage2D(m_sceneColor.id(), 1, GL_RGBA16F, width, height);
        glNamedRenderbufferStorage(m_sceneDepth.id(), GL_DEPTH_COMPONENT32F, width, height);
    }
    glNamedFramebufferTexture(m_sceneFramebuffer.id(), GL_COLOR_ATTACHMENT0, m_sceneColor.id(), 0);
    glNamedFramebufferRenderbuffer(m_sceneFramebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                   m_sceneDepth.id());
    FLUID_GL_CHECK("create render target");
    requireCompleteFramebuffer(m_resolvedFramebuffer.id(), "resolve");
    requireCompleteFramebuffer(m_sceneFramebuffer.id(), "scene");
}

void RenderTarget::bindScene() const {
    glBindFramebuffer(GL_FRAMEBUFFER, m_sceneFramebuffer.id());
    glViewport(0, 0, m_width, m_height);
    FLUID_GL_CHECK("bind scene target");
}

void RenderTarget::clearScene() const {
    bindScene();
    const GLfloat clearColor[] = {0.0f, 0.0f, 0.0f, 1.0f};
    const GLfloat clearDepth = 1.0f;
    glClearNamedFramebufferfv(m_sceneFramebuffer.id(), GL_COLOR, 0, clearColor);
    glClearNamedFramebufferfv(m_sceneFramebuffer.id(), GL_DEPTH, 0, &clearDepth);
    FLUID_GL_CHECK("clear scene target");
}

void RenderTarget::bindResolved() const {
    glBindFramebuffer(GL_FRAMEBUFFER, m_resolvedFramebuffer.id());
    glViewport(0, 0, m_width, m_height);
    FLUID_GL_CHECK("bind resolved target");
}

void RenderTarget::readResolved(ImageRgba8& out) const {
    if (out.width != m_width || out.height != m_height) out.resize(m_width, m_height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m_resolvedFramebuffer.id());
    glNamedFramebufferReadBuffer(m_resolvedFramebuffer.id(), GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, m_width, m_height, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
    FLUID_GL_CHECK("read back frame (glReadPixels)");
    // GL's rows run bottom to top; images run top to bottom.
    const std::size_t rowBytes = static_cast<std::size_t>(m_width) * 4;
    for (int y = 0; y < m_height / 2; ++y) {
        auto top = out.pixels.begin() + static_cast<std::ptrdiff_t>(y * rowBytes);
        auto bottom =
            out.pixels.begin() + static_cast<std::ptrdiff_t>((m_height - 1 - y) * rowBytes);
        std::swap_ranges(top, top + static_cast<std::ptrdiff_t>(rowBytes), bottom);
    }
}

}  // namespace fluid
