#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sim/core/vec3.h"

namespace fluid {

// Reads one JSON object of a scene against the keys it may hold. Every accessor names the
// JSON pointer in its error; finish() rejects keys nobody asked for, so a typo never silently
// becomes a default ("did you mean" when a known key is close).
class JsonObjectReader {
  public:
    // `file` prefixes messages; `pointer` is this object's JSON pointer ("" for the root).
    JsonObjectReader(const nlohmann::json& value, std::string file, std::string pointer);
    JsonObjectReader(const JsonObjectReader&) = delete;
    JsonObjectReader& operator=(const JsonObjectReader&) = delete;

    bool has(const std::string& key);
    double number(const std::string& key, double fallback, double min, double max);
    // Like number() but the bound is exclusive: value must be > min.
    double positiveNumber(const std::string& key, double fallback, double max);
    int integer(const std::string& key, int fallback, int min, int max);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key, const std::string& fallback);
    std::string choice(const std::string& key, const std::string& fallback,
                       const std::vector<std::string>& allowed);
    Vec3 vec3(const std::string& key, const Vec3& fallback);
    // A linear RGB colour, each component in [0, max]; `what` ends the range message, e.g.
    // "(linear RGB albedo)".
    Vec3 colour(const std::string& key, const Vec3& fallback, float max, const std::string& what);
    // The sub-object or array at key (null json if absent); marks the key as known.
    const nlohmann::json& child(const std::string& key);
    std::string pointerOf(const std::string& key) const { return m_pointer + "/" + key; }
    const std::string& file() const { return m_file; }

    // Formats "file: pointer: message" as a SceneError.
    [[noreturn]] void fail(const std::string& pointer, const std::string& message) const;

    // Throws on keys that were never asked for; call it once every key has been read.
    void finish();

  private:
    const nlohmann::json* find(const std::string& key);

    const nlohmann::json& m_value;
    std::string m_file;
    std::string m_pointer;
    std::set<std::string> m_known;
};

// The known key closest to `key` by edit distance, or "" if none is within 2 edits.
std::string closestKey(const std::string& key, const std::set<std::string>& known);

}  // namespace fluid
