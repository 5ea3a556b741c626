#pragma once

#include "engine/gl/gl_handle.h"
#include "engine/io/image.h"

namespace fluid {

// The frame's two images. Passes draw linear radiance into the scene target: RGBA16F colour and
// 32-bit float depth, multisampled when samples > 1 (colour a multisample texture the tone-map
// pass reads sample by sample). The tone-map pass writes the display image, sRGB RGBA8, into the
// resolved texture, which readbacks read.
class RenderTarget {
  public:
    // Throws GraphicsError when the size or the sample count exceeds what the GL offers.
    RenderTarget(int width, int height, int samples);

    // The most samples a scene target may have in the current context: the smaller of
    // GL_MAX_SAMPLES and GL_MAX_COLOR_TEXTURE_SAMPLES (the colour is a multisample texture).
    static int maxSamples();

    // Binds the scene framebuffer and its viewport; clearScene() also clears it (black, depth 1).
    void bindScene() const;
    void clearScene() const;
    // Binds the resolved (display) framebuffer and its viewport.
    void bindResolved() const;
    // Reads the resolved image back synchronously, rows top to bottom.
    void readResolved(ImageRgba8& out) const;

    int width() const { return m_width; }
    int height() const { return m_height; }
    GLuint sceneFramebuffer() const { return m_sceneFramebuffer.id(); }
    // GL_TEXTURE_2D_MULTISAMPLE when samples > 1, else GL_TEXTURE_2D.
    GLuint sceneColorTexture() const { return m_sceneColor.id(); }
    // Framebuffer whose colour attachment 0 is the resolved texture (for readbacks).
    GLuint resolvedFramebuffer() const { return m_resolvedFramebuffer.id(); }

  private:
    int m_width;
    int m_height;
    GlHandle m_resolvedFramebuffer;
    GlHandle m_resolvedColor;  // texture, RGBA8 sRGB-encoded
    GlHandle m_sceneFramebuffer;
    GlHandle m_sceneColor;  // texture, RGBA16F linear
    GlHandle m_sceneDepth;  // renderbuffer, DEPTH_COMPONENT32F
};

}  // namespace fluid
