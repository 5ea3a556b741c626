#pragma once

#include <array>
#include <cstddef>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "engine/gl/environment_map.h"
#include "engine/gl/frame_uniforms.h"
#include "engine/gl/gl_handle.h"
#include "engine/gl/opaque_copy_pass.h"
#include "engine/gl/render_pass.h"
#include "engine/gl/render_target.h"

namespace fluid {

// Where the probe sees the surroundings from: the domain's centre. It does not move with the
// water (a probe that followed the surface would be redrawn every frame), it lies inside the
// box its parallax correction projects against, and it is as near to every wall as it can be,
// so what the probe cannot see from there (disocclusion) is least.
Vec3 reflectionProbePosition(const Aabb& domain);

// View matrix of cubemap face `face` (GL_TEXTURE_CUBE_MAP_POSITIVE_X + face) seen from `eye`:
// with a 90° square projection, NDC (s, t) maps to the direction of texel (s, t) of that face
// in GL's cubemap table (s right, t down the face), framebuffer row 0 being the face's t = -1
// row. A rotation: triangles keep their winding.
glm::mat4 cubeFaceView(int face, const glm::vec3& eye);

// The reflection probe: draws the opaque surroundings (the floor, the scene's meshes and the
// sky; not the tank's glass, which is thin, mostly transparent and would frame every
// reflection) into the EnvironmentMap from reflectionProbePosition(), six 90° views into a
// single-sample faceSize² target each. What the probe shows depends only on the lighting, the
// domain and the meshes, never on the camera: stale() says when it must be redrawn.
class ReflectionProbe {
  public:
    // floor and meshes are the renderer's FloorPass and MeshPass; they and environment must
    // outlive the probe.
    ReflectionProbe(EnvironmentMap& environment, RenderPass& floor, RenderPass& meshes);

    // Whether the cubemap does not show this frame's surroundings: never drawn, or the lighting,
    // the domain or the meshes (geometry, texture, placement, material) differ from the last
    // draw.
    bool stale(const RenderFrameInputs& inputs) const;
    // Redraws the six faces for this frame; `frame` is the frame's uniforms, of which each face
    // replaces the camera. Leaves the uniform buffer at binding 0, the framebuffer binding and
    // the viewport changed.
    void draw(const RenderFrameInputs& inputs, const FrameUniforms& frame);

    std::size_t drawCount() const { return m_drawCount; }

  private:
    struct Shown {
        LightingDesc lighting;
        Aabb domain;
        std::vector<SceneMesh> meshes;
    };

    EnvironmentMap& m_environment;
    RenderPass& m_floor;
    RenderPass& m_meshes;
    RenderTarget m_target;
    OpaqueCopyPass m_copy;  // the face's colour and depth as textures for EnvironmentMap
    std::array<GlHandle, 6> m_faceUniforms;  // FrameUniforms per face, uniform buffers
    std::optional<Shown> m_shown;
    std::size_t m_drawCount = 0;
};

}  // namespace fluid
