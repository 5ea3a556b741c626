#pragma once

// Command-line lists shared by the CPU and CUDA SPH benchmarks: "--particles=6859,59319".
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace fluid::bench {

inline std::vector<std::string> splitList(const char* text) {
    std::vector<std::string> items;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) items.push_back(item);
    return items;
}

// A positive whole number, or 0 when the text is not one.
inline long parsePositive(const std::string& text) {
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    return text.empty() || *end != '\0' || value <= 0 ? 0 : value;
}

// Positive whole numbers, or an empty list when any item is not one.
inline std::vector<long> parsePositiveList(const char* text) {
    std::vector<long> values;
    for (const std::string& item : splitList(text)) {
        const long value = parsePositive(item);
        if (value == 0) return {};
        values.push_back(value);
    }
    return values;
}

}  // namespace fluid::bench
