#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/scene/scene_error.h"
#include "engine/scene/scene_loader.h"

namespace fluid::test {

// The one-line error parseScene gives `scene` as file `file`, or "(no error)" if it loads.
inline std::string sceneErrorOf(const nlohmann::json& scene, const std::string& file) {
    try {
        parseScene(scene, file);
    } catch (const SceneError& error) {
        return error.what();
    }
    return "(no error)";
}

}  // namespace fluid::test
