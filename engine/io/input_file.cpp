#include "engine/io/input_file.h"

#include "engine/io/output_error.h"

namespace fluid {

void requireInputFile(const std::filesystem::path& path, const std::string& what) {
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (std::filesystem::is_regular_file(status)) return;
    const std::string name = path.string();
    if (std::filesystem::is_directory(status))
        throw InputError(name + ": is a directory, not a " + what);
    if (status.type() == std::filesystem::file_type::not_found)
        throw InputError(name + ": no such " + what);
    // status() fails for a missing file too (above); any other failure, such as a directory on
    // the way that may not be searched, is reported as it is.
    if (error) throw InputError(name + ": cannot read: " + error.message());
    throw InputError(name + ": not a regular file (a device, pipe or socket)");
}

}  // namespace fluid
