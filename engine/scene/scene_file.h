#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace fluid {

// The most a scene file may hold. Scenes are JSON of a few kB (meshes and textures are files of
// their own); the cap keeps a wrong path (/dev/zero, a video) from filling the memory.
constexpr std::size_t kMaxSceneFileBytes = std::size_t{16} << 20;

// Reads a scene file's bytes, up to kMaxSceneFileBytes. Pipes work (process substitution,
// <(jq ...)); a signal while one waits for its writer ends the read with Interrupted, as it does
// a render. Throws SceneError for a missing, unreadable or too large file.
std::string readSceneText(const std::string& path);

// Parses JSON like nlohmann::json::parse (which throws its parse_error and out_of_range), and
// sets `duplicateKey` to the JSON pointer of the first key that appears twice in one object
// ("" if none): nlohmann keeps the last of them, so the first would be dropped unnoticed.
nlohmann::json parseJsonFindingDuplicateKeys(const std::string& text, std::string& duplicateKey);

// Reads and parses a scene file: syntax errors name line and column, a repeated key its JSON
// pointer. Throws SceneError.
nlohmann::json readSceneJson(const std::string& path);

// nlohmann's message without its "[json.exception.type.N] " prefix, which means nothing to a
// user.
std::string withoutJsonErrorId(const nlohmann::json::exception& error);

}  // namespace fluid
