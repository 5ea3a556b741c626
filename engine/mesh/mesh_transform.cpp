#include "engine/mesh/mesh_transform.h"

#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace fluid {

glm::mat4 meshModelMatrix(const MeshPlacement& placement) {
    const Vec3& p = placement.position;
    const Vec3& r = placement.rotationDegrees;
    const Vec3& s = placement.scale;
    glm::mat4 model = glm::translate(glm::mat4(1.0f), glm::vec3(p.x, p.y, p.z));
    // Applied right to left to a point: scale, then X, Y and Z rotations.
    model = glm::rotate(model, glm::radians(r.z), glm::vec3(0.0f, 0.0f, 1.0f));
    model = glm::rotate(model, glm::radians(r.y), glm::vec3(0.0f, 1.0f, 0.0f));
    model = glm::rotate(model, glm::radians(r.x), glm::vec3(1.0f, 0.0f, 0.0f));
    return glm::scale(model, glm::vec3(s.x, s.y, s.z));
}

Aabb placedBounds(const MeshData& mesh, const MeshPlacement& placement) {
    const glm::mat4 model = meshModelMatrix(placement);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    Aabb box{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
    for (const Vec3& p : mesh.positions) {
        const glm::vec4 world = model * glm::vec4(p.x, p.y, p.z, 1.0f);
        box.lo = minVec(box.lo, {world.x, world.y, world.z});
        box.hi = maxVec(box.hi, {world.x, world.y, world.z});
    }
    return box;
}

ObstacleMesh placedObstacle(const MeshData& mesh, const MeshPlacement& placement) {
    const glm::mat4 model = meshModelMatrix(placement);
    const auto world = [&](std::uint32_t index) {
        const Vec3& p = mesh.positions[index];
        const glm::vec4 w = model * glm::vec4(p.x, p.y, p.z, 1.0f);
        return Vec3{w.x, w.y, w.z};
    };
    ObstacleMesh obstacle;
    obstacle.triangles.reserve(mesh.triangleCount());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        obstacle.triangles.push_back(
            {world(mesh.indices[t]), world(mesh.indices[t + 1]), world(mesh.indices[t + 2])});
    }
    return obstacle;
}

}  // namespace fluid
