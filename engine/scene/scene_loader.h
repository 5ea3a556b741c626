#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene/scene_desc.h"
#include "engine/scene/scene_error.h"
#include "engine/scene/scene_file.h"

namespace fluid {

// Reads and validates a scene file. `overrides` are "POINTER=VALUE" strings (--set) applied to
// the JSON before validation, so they obey the same rules as the file. Throws SceneError.
SceneDesc loadScene(const std::string& path, const std::vector<std::string>& overrides = {});

// Validates an already parsed scene; `file` names it in messages.
SceneDesc parseScene(const nlohmann::json& root, const std::string& file);

// Applies one "POINTER=VALUE" override; VALUE is JSON when it parses as JSON, else a string.
void applyOverride(nlohmann::json& root, const std::string& assignment);

// Number of particles the scene's fluid blocks hold (lattice at the particle spacing).
std::size_t countParticles(const SphParams& sph);

}  // namespace fluid
