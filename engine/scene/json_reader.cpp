#include "engine/scene/json_reader.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "engine/scene/scene_error.h"

namespace fluid {

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

// 12 significant digits: a limit such as 1000000 reads as itself, not as 1e+06.
std::string formatNumber(double value) {
    std::ostringstream out;
    out << std::setprecision(12) << value;
    return out.str();
}

// NUL, which a JSON string may hold as \u0000, written out: a message is printed as a C string.
std::string withVisibleNul(const std::string& text) {
    std::string out;
    for (const char c : text) out += c == '\0' ? std::string("\\u0000") : std::string(1, c);
    return out;
}

const char* typeName(const nlohmann::json& value) {
    if (value.is_number()) return "a number";
    if (value.is_string()) return "a string";
    if (value.is_boolean()) return "a boolean";
    if (value.is_array()) return "an array";
    if (value.is_object()) return "an object";
    return "null";
}

}  // namespace

std::string closestKey(const std::string& key, const std::set<std::string>& known) {
    std::string best;
    std::size_t bestDistance = 3;
    for (const auto& candidate : known) {
        const std::size_t distance = editDistance(key, candidate);
        if (distance < bestDistance) {
            bestDistance = distance;
            best = candidate;
        }
    }
    return best;
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& value, std::string file,
                                   std::string pointer)
    : m_value(value), m_file(std::move(file)), m_pointer(std::move(pointer)) {
    if (!m_value.is_object())
        fail(m_pointer.empty() ? "/" : m_pointer,
             std::string("must be an object, got ") + typeName(m_value));
}

void JsonObjectReader::fail(const std::string& pointer, const std::string& message) const {
    throw SceneError(m_file + ": " + withVisibleNul(pointer) + ": " + withVisibleNul(message));
}

// A key set to null counts as absent: `--set /output/frames=null` unsets it (so that
// `--set /output/duration=2` can take its place).
const nlohmann::json* JsonObjectReader::find(const std::string& key) {
    m_known.insert(key);
    const auto it = m_value.find(key);
    return it == m_value.end() || it->is_null() ? nullptr : &*it;
}

bool JsonObjectReader::has(const std::string& key) {
    return find(key) != nullptr;
}

double JsonObjectReader::number(const std::string& key, double fallback, double min, double max) {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    if (!value->is_number())
        fail(pointerOf(key), std::string("must be a number, got ") + typeName(*value));
    const double x = value->get<double>();
    if (!std::isfinite(x) || x < min || x > max)
        fail(pointerOf(key), "must be in [" + formatNumber(min) + ", " + formatNumber(max) +
                                 "], got " + formatNumber(x));
    return x;
}

double JsonObjectReader::positiveNumber(const std::string& key, double fallback, double max) {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    if (!value->is_number())
        fail(pointerOf(key), std::string("must be a number, got ") + typeName(*value));
    const double x = value->get<double>();
    if (!std::isfinite(x) || !(x > 0.0) || x > max)
        fail(pointerOf(key), "must be in (0, " + formatNumber(max) + "], got " + formatNumber(x));
    // The solver takes floats: 1e-46 is a positive double but rounds to a zero float.
    if (!(static_cast<float>(x) >= std::numeric_limits<float>::min()))
        fail(pointerOf(key),
             "must be at least 1.2e-38 (a float's smallest normal), got " + formatNumber(x));
    return x;
}

int JsonObjectReader::integer(const std::string& key, int fallback, int min, int max) {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    if (!value->is_number_integer() &&
        !(value->is_number_float() && std::floor(value->get<double>()) == value->get<double>()))
        fail(pointerOf(key),
             std::string("must be an integer, got ") +
                 (value->is_number() ? formatNumber(value->get<double>()) : typeName(*value)));
    const double x = value->get<double>();
    if (x < min || x > max)
        fail(pointerOf(key), "must be in [" + std::to_string(min) + ", " + std::to_string(max) +
                                 "], got " + formatNumber(x));
    return static_cast<int>(x);
}

bool JsonObjectReader::boolean(const std::string& key, bool fallback) {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    if (!value->is_boolean())
        fail(pointerOf(key), std::string("must be true or false, got ") + typeName(*value));
    return value->get<bool>();
}

std::string JsonObjectReader::string(const std::string& key, const std::string& fallback) {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    if (!value->is_string())
        fail(pointerOf(key), std::string("must be a string, got ") + typeName(*value));
    // A path cut short at the NUL would name another file than the one written.
    const std::string text = value->get<std::string>();
    if (text.find('\0') != std::string::npos)
        fail(pointerOf(key), "must not contain a NUL character (\\u0000)");
    return text;
}

std::string JsonObjectReader::choice(const std::string& key, const std::string& fallback,
                                     const std::vector<std::string>& allowed) {
    const std::string value = string(key, fallback);
    if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return value;
    std::string list;
    for (const auto& option : allowed) list += (list.empty() ? "\"" : ", \"") + option + "\"";
    fail(pointerOf(key), "must be one of " + list + ", got \"" + value + "\"");
}

Vec3 JsonObjectReader::vec3(const std::string& key, const Vec3& fallback) {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    if (!value->is_array() || value->size() != 3)
        fail(pointerOf(key), "must be an array of 3 numbers [x, y, z]");
    Vec3 result;
    for (int i = 0; i < 3; ++i) {
        const auto& component = (*value)[static_cast<std::size_t>(i)];
        // Checked as a float too: 1e39 is a finite double but overflows to infinity here.
        const float x = component.is_number() ? component.get<float>() : 0.0f;
        if (!component.is_number() || !std::isfinite(component.get<double>()) || !std::isfinite(x))
            fail(pointerOf(key) + "/" + std::to_string(i),
                 "must be a finite number of at most 3.4e38 in magnitude");
        result[i] = x;
    }
    return result;
}

Vec3 JsonObjectReader::colour(const std::string& key, const Vec3& fallback, float max,
                              const std::string& what) {
    const Vec3 rgb = vec3(key, fallback);
    for (int i = 0; i < 3; ++i)
        if (!(rgb[i] >= 0.0f && rgb[i] <= max))
            fail(pointerOf(key) + "/" + std::to_string(i), "must be in [0, " + formatNumber(max) +
                                                               "] " + what + ", got " +
                                                               formatNumber(rgb[i]));
    return rgb;
}

const nlohmann::json& JsonObjectReader::child(const std::string& key) {
    static const nlohmann::json kNull;
    const nlohmann::json* value = find(key);
    return value ? *value : kNull;
}

void JsonObjectReader::finish() {
    for (const auto& item : m_value.items()) {
        if (m_known.count(item.key())) continue;
        const std::string suggestion = closestKey(item.key(), m_known);
        fail(pointerOf(item.key()),
             "unknown key" +
                 (suggestion.empty() ? std::string() : " (did you mean \"" + suggestion + "\"?)"));
    }
}

}  // namespace fluid
