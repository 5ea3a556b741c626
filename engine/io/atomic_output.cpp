#include "engine/io/atomic_output.h"

#include <string>
#include <system_error>
#include <utility>

#include "engine/io/output_error.h"

namespace fluid {

namespace {

// Creates `dir` if it is missing; `subject` (what needs the folder) starts the messages.
void ensureDirectory(const std::filesystem::path& dir, const std::string& subject) {
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) {
        throw OutputError(subject + ": cannot create directory " + dir.string() + ": " +
                          error.message());
    }
    if (!std::filesystem::is_directory(dir, error)) {
        throw OutputError(subject + ": " + dir.string() + " is not a directory");
    }
}

}  // namespace

void createParentDirectory(const std::filesystem::path& path) {
    const std::filesystem::path parent = path.parent_path();
    if (!parent.empty()) ensureDirectory(parent, path.string());
}

void createOutputDirectory(const std::filesystem::path& dir) {
    ensureDirectory(dir, "output folder");
}

std::filesystem::path partialPathFor(const std::filesystem::path& finalPath) {
    // Built by appending: GCC 12 reports a false -Wrestrict on `"." + std::string`.
    std::string name = ".";
    name += finalPath.filename().string();
    name += ".partial";
    return finalPath.parent_path() / name;
}

PendingFile::PendingFile(std::filesystem::path finalPath)
    : m_finalPath(std::move(finalPath)), m_temporaryPath(partialPathFor(m_finalPath)) {
    if (m_finalPath.filename().empty()) {
        throw OutputError(m_finalPath.string() + ": output path names a directory, not a file");
    }
    createParentDirectory(m_finalPath);
}

PendingFile::PendingFile(PendingFile&& other) noexcept
    : m_finalPath(std::move(other.m_finalPath)),
      m_temporaryPath(std::move(other.m_temporaryPath)),
      m_committed(other.m_committed) {
    // The moved-from object must not remove the temporary it no longer owns.
    other.m_committed = true;
}

PendingFile::~PendingFile() {
    abandon();
}

void PendingFile::commit() {
    if (m_committed) {
        return;
    }
    std::error_code error;
    std::filesystem::rename(m_temporaryPath, m_finalPath, error);
    if (error) {
        throw OutputError(m_finalPath.string() + ": cannot rename " + m_temporaryPath.string() +
                          " into place: " + error.message());
    }
    m_committed = true;
}

void PendingFile::abandon() noexcept {
    if (m_committed) {
        return;
    }
    std::error_code ignored;  // Best effort: nothing useful can be done if removal fails.
    std::filesystem::remove(m_temporaryPath, ignored);
}

}  // namespace fluid
