#include "engine/io/atomic_output.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <functional>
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

// Whether `a` and `b` name one file, existing or not (through links and "..", as far as the
// existing part of each path goes).
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code error;
    if (std::filesystem::exists(a, error) && std::filesystem::exists(b, error))
        return std::filesystem::equivalent(a, b, error);
    const auto canonical = [&error](const std::filesystem::path& p) {
        return std::filesystem::weakly_canonical(std::filesystem::absolute(p, error), error);
    };
    const std::filesystem::path canonicalA = canonical(a);
    if (error) return false;
    const std::filesystem::path canonicalB = canonical(b);
    return !error && canonicalA == canonicalB;
}

}  // namespace

void createParentDirectory(const std::filesystem::path& path) {
    const std::filesystem::path parent = path.parent_path();
    if (!parent.empty()) ensureDirectory(parent, path.string());
}

void createOutputDirectory(const std::filesystem::path& dir) {
    ensureDirectory(dir, "output folder");
}

void requireReplaceableOutput(const std::filesystem::path& finalPath) {
    const std::size_t nameBytes = finalPath.filename().string().size();
    if (nameBytes > kMaxFileNameBytes)
        throw OutputError(finalPath.string() + ": its file name is " + std::to_string(nameBytes) +
                          " bytes long, more than the " + std::to_string(kMaxFileNameBytes) +
                          " a file system takes");
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(finalPath, error);
    if (!std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) return;
    throw OutputError(
        finalPath.string() +
        (std::filesystem::is_directory(status)
             ? ": is a directory; give a file name"
             : ": is not a regular file (a device, pipe or socket); not replacing it"));
}

void requireDistinctOutputs(const std::vector<NamedPath>& outputs,
                            const std::vector<NamedPath>& inputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        if (outputs[i].path.empty()) continue;
        const auto clash = [&](const NamedPath& other) {
            if (other.path.empty() || !sameFile(outputs[i].path, other.path)) return;
            throw OutputError(outputs[i].path.string() + ": " + outputs[i].role + " and " +
                              other.role + " name the same file");
        };
        for (std::size_t j = i + 1; j < outputs.size(); ++j) clash(outputs[j]);
        for (const NamedPath& input : inputs) clash(input);
    }
}

void requireOutsideFrameSeries(const std::vector<FrameSeries>& series,
                               const std::vector<NamedPath>& files) {
    for (const FrameSeries& frames : series) {
        if (frames.folder.empty()) continue;
        for (const NamedPath& file : files) {
            if (file.path.empty()) continue;
            const std::string name = file.path.filename().string();
            const std::size_t digits =
                name.size() - std::min(name.size(), frames.prefix.size() + frames.extension.size());
            const bool frameName = digits > 0 && name.rfind(frames.prefix, 0) == 0 &&
                                   name.compare(name.size() - frames.extension.size(),
                                                std::string::npos, frames.extension) == 0 &&
                                   name.find_first_not_of("0123456789", frames.prefix.size()) ==
                                       name.size() - frames.extension.size();
            if (frameName &&
                sameFile(file.path.parent_path().empty() ? "." : file.path.parent_path(),
                         frames.folder))
                throw OutputError(file.path.string() + ": " + file.role + " has the name of a " +
                                  frames.role + " frame in that folder");
        }
    }
}

std::filesystem::path partialPathFor(const std::filesystem::path& finalPath) {
    const std::string finalName = finalPath.filename().string();
    const std::string suffix = ".partial";
    // Built by appending: GCC 12 reports a false -Wrestrict on `"." + std::string`.
    std::string name = ".";
    if (1 + finalName.size() + suffix.size() <= kMaxFileNameBytes) {
        name += finalName;
    } else {
        // Too long to take the dot and suffix: the name's start and a hash of all of it, so that
        // two long names that share a start still get temporaries of their own.
        char hash[24];
        std::snprintf(hash, sizeof hash, "-%016zx",
                      static_cast<std::size_t>(std::hash<std::string>{}(finalName)));
        std::size_t keep = kMaxFileNameBytes - 1 - std::strlen(hash) - suffix.size();
        // Cut between UTF-8 characters, not inside one.
        while (keep > 0 && (static_cast<unsigned char>(finalName[keep]) & 0xc0) == 0x80) --keep;
        name += finalName.substr(0, keep);
        name += hash;
    }
    name += suffix;
    return finalPath.parent_path() / name;
}

PendingFile::PendingFile(std::filesystem::path finalPath)
    : m_finalPath(std::move(finalPath)), m_temporaryPath(partialPathFor(m_finalPath)) {
    if (m_finalPath.filename().empty()) {
        throw OutputError(m_finalPath.string() + ": output path names a directory, not a file");
    }
    requireReplaceableOutput(m_finalPath);
    createParentDirectory(m_finalPath);
    // A stale temporary of an earlier run is removed, not written through: as a symlink it would
    // send the output onto its target (an input, even), as a pipe it would block the writer.
    std::error_code error;
    std::filesystem::remove(m_temporaryPath, error);
    if (error && error != std::errc::no_such_file_or_directory) {
        throw OutputError(m_finalPath.string() + ": cannot remove the stale temporary " +
                          m_temporaryPath.string() + ": " + error.message());
    }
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
    requireReplaceableOutput(m_finalPath);  // again: the path may have changed during a long run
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
