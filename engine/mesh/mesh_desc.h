#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/image.h"
#include "sim/core/vec3.h"

namespace fluid {

struct TexCoord {
    float u = 0.0f;  // 0..1 left to right
    float v = 0.0f;  // 0..1 bottom to top (OpenGL convention, as assimp delivers it)
};

// Triangles of one mesh file in the file's own frame, all of its meshes merged. Float32
// positions and normals, uint32 indices, as the renderer uploads them.
struct MeshData {
    std::vector<Vec3> positions;         // m (see importMesh for units and axes)
    std::vector<Vec3> normals;           // unit, one per position
    std::vector<TexCoord> texCoords;     // one per position, or empty when the file has none
    std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise seen from outside
    Aabb bounds;                         // of positions, m

    std::size_t triangleCount() const { return indices.size() / 3; }
};

// How a mesh looks: the same lighting model as the floor (Lambert sun + sky, Blinn-Phong sun
// highlight), in linear light.
struct MeshMaterial {
    Vec3 baseColor{0.6f, 0.6f, 0.6f};  // linear RGB albedo, 0..1
    float roughness = 0.6f;            // 0 sharp highlight .. 1 matte
    std::string texturePath;           // PNG or JPG multiplied into baseColor; empty = none
    std::shared_ptr<const ImageRgba8> texture;  // decoded texturePath (sRGB-encoded), or null
};

// Where a mesh sits: world = position + R · (scale ⊙ p) for a point p of the file, with
// R = Rz · Ry · Rx (rotate about X first, then Y, then Z, all about the mesh's own origin).
struct MeshPlacement {
    Vec3 position{0.0f, 0.0f, 0.0f};         // m
    Vec3 rotationDegrees{0.0f, 0.0f, 0.0f};  // XYZ Euler angles, degrees
    Vec3 scale{1.0f, 1.0f, 1.0f};            // per axis, > 0
};

// One entry of the scene's "meshes".
struct SceneMesh {
    std::string file;  // as resolved against the scene file's folder
    MeshPlacement placement;
    MeshMaterial material;
    // The water flows around it (the scene loader hands it to the solver as an ObstacleMesh);
    // false: drawn only.
    bool obstacle = true;
    std::shared_ptr<const MeshData> geometry;  // loaded with the scene, never null once loaded
};

}  // namespace fluid
