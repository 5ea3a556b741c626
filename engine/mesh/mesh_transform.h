#pragma once

#include <glm/glm.hpp>

#include "engine/mesh/mesh_desc.h"
#include "sim/obstacles/obstacle_mesh.h"

namespace fluid {

// Model matrix of a placement: translate(position) · Rz · Ry · Rx · scale (see MeshPlacement).
glm::mat4 meshModelMatrix(const MeshPlacement& placement);

// World-space bounding box of the mesh's vertices once placed, m.
Aabb placedBounds(const MeshData& mesh, const MeshPlacement& placement);

// The mesh's triangles once placed, for the solver's obstacle collision. The scale is positive
// (the scene checks it), so the winding, and with it which side is outside, is kept.
ObstacleMesh placedObstacle(const MeshData& mesh, const MeshPlacement& placement);

}  // namespace fluid
