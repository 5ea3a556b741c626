#include "engine/gl/reflection_probe.h"

#include <glm/gtc/matrix_transform.hpp>

#include "engine/gl/camera_matrices.h"
#include "engine/gl/gl_check.h"

namespace fluid {

namespace {

constexpr GLuint kFrameUniformBinding = 0;  // "binding = 0" of the Frame block in common.glsl
// As for the main camera: 24-bit-class depth precision caps far / near.
constexpr float kMaxFarOverNear = 2.0e4f;

const LightingDesc& lightingOf(const RenderFrameInputs& inputs) {
    static const LightingDesc kDefaultLighting;
    return inputs.lighting != nullptr ? *inputs.lighting : kDefaultLighting;
}

bool sameLighting(const LightingDesc& a, const LightingDesc& b) {
    return a.sunDirection == b.sunDirection && a.sunColor == b.sunColor &&
           a.sunIntensity == b.sunIntensity && a.skyZenith == b.skyZenith &&
           a.skyHorizon == b.skyHorizon;
}

bool samePlacement(const MeshPlacement& a, const MeshPlacement& b) {
    return a.position == b.position && a.rotationDegrees == b.rotationDegrees && a.scale == b.scale;
}

bool sameMesh(const SceneMesh& a, const SceneMesh& b) {
    return a.geometry == b.geometry && a.material.texture == b.material.texture &&
           a.material.baseColor == b.material.baseColor &&
           a.material.roughness == b.material.roughness && samePlacement(a.placement, b.placement);
}

bool sameMeshes(const std::vector<SceneMesh>& a, const std::vector<SceneMesh>* b) {
    const std::size_t count = b != nullptr ? b->size() : 0;
    if (a.size() != count) return false;
    for (std::size_t i = 0; i < count; ++i) {
        if (!sameMesh(a[i], (*b)[i])) return false;
    }
    return true;
}

glm::vec3 toGlm(const Vec3& v) {
    return {v.x, v.y, v.z};
}

// Forward and up of each face, GL's cubemap order: up is -t of the face (see cubeFaceView).
struct FaceAxes {
    glm::vec3 forward;
    glm::vec3 up;
};
constexpr FaceAxes kFaceAxes[6] = {
    {{1, 0, 0}, {0, -1, 0}},  {{-1, 0, 0}, {0, -1, 0}}, {{0, 1, 0}, {0, 0, 1}},
    {{0, -1, 0}, {0, 0, -1}}, {{0, 0, 1}, {0, -1, 0}},  {{0, 0, -1}, {0, -1, 0}},
};

}  // namespace

Vec3 reflectionProbePosition(const Aabb& domain) {
    return domain.center();
}

glm::mat4 cubeFaceView(int face, const glm::vec3& eye) {
    const FaceAxes& axes = kFaceAxes[face];
    return glm::lookAt(eye, eye + axes.forward, axes.up);
}

ReflectionProbe::ReflectionProbe(EnvironmentMap& environment, RenderPass& floor, RenderPass& meshes)
    : m_environment(environment),
      m_floor(floor),
      m_meshes(meshes),
      m_target(environment.faceSize(), environment.faceSize(), 1),
      m_copy(environment.faceSize(), environment.faceSize()) {
    for (GlHandle& buffer : m_faceUniforms) {
        buffer = GlHandle(GlObjectType::Buffer);
        glNamedBufferData(buffer.id(), sizeof(FrameUniforms), nullptr, GL_DYNAMIC_DRAW);
    }
    FLUID_GL_CHECK("allocate reflection probe uniforms");
}

bool ReflectionProbe::stale(const RenderFrameInputs& inputs) const {
    return !m_shown || !sameLighting(m_shown->lighting, lightingOf(inputs)) ||
           !(m_shown->domain.lo == inputs.domain.lo && m_shown->domain.hi == inputs.domain.hi) ||
           !sameMeshes(m_shown->meshes, inputs.meshes);
}

void ReflectionProbe::draw(const RenderFrameInputs& inputs, const FrameUniforms& frame) {
    const Aabb& domain = inputs.domain;
    const glm::vec3 eye = toGlm(reflectionProbePosition(domain));
    // The floor reaches the horizon fog: the far plane takes all of it in, as the main camera's.
    CameraMatrices camera;
    camera.farM = 1.5f * floorHalfSize(domain) + length(domain.size());
    camera.nearM = camera.farM / kMaxFarOverNear;
    camera.projection = glm::perspective(glm::radians(90.0f), 1.0f, camera.nearM, camera.farM);
    const bool hasMeshes = inputs.meshes != nullptr && !inputs.meshes->empty();
    const auto size = static_cast<float>(m_environment.faceSize());

    for (int face = 0; face < 6; ++face) {
        camera.view = cubeFaceView(face, eye);
        FrameUniforms u = frame;
        u.view = camera.view;
        u.projection = camera.projection;
        u.viewProjection = camera.projection * camera.view;
        u.inverseViewProjection = glm::inverse(u.viewProjection);
        u.cameraPosition = glm::vec4(eye, 1.0f);
        u.viewport = {size, size, 0.0f, 0.0f};
        const GLuint buffer = m_faceUniforms[static_cast<std::size_t>(face)].id();
        glNamedBufferSubData(buffer, 0, sizeof(FrameUniforms), &u);
        glBindBufferBase(GL_UNIFORM_BUFFER, kFrameUniformBinding, buffer);
        FLUID_GL_CHECK("upload probe face uniforms");

        const FrameContext context{inputs, camera, m_target, {}};
        m_target.clearScene();
        m_floor.draw(context);
        if (hasMeshes) m_meshes.draw(context);
        m_copy.draw(context);
        m_environment.drawFace(face, m_copy.colorTexture(), m_copy.depthTexture());
    }
    m_environment.generateMipmaps();
    FLUID_GL_CHECK("draw reflection probe");

    Shown shown{lightingOf(inputs), domain, {}};
    if (inputs.meshes != nullptr) shown.meshes = *inputs.meshes;
    m_shown = std::move(shown);
    ++m_drawCount;
}

}  // namespace fluid
