#pragma once

#include <filesystem>
#include <string>

namespace fluid {

// Throws InputError unless `path` names a regular file (or a link to one), with a one-line
// message saying what it is instead: "X: is a directory, not a mesh file", "X: no such mesh
// file", "X: not a regular file (a device, pipe or socket)". `what` names the expected file
// ("mesh file", "texture file", "file").
void requireInputFile(const std::filesystem::path& path, const std::string& what);

}  // namespace fluid
