#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fluid {

// Creates the parent directory of `path` if it is missing; throws OutputError if it can't.
void createParentDirectory(const std::filesystem::path& path);

// Creates the output folder `dir` if it is missing; throws OutputError if it can't. Commands
// that write only after minutes of work (validate, bench) call it first, so a bad --out fails
// at once.
void createOutputDirectory(const std::filesystem::path& dir);

// The longest file name (one path component) Linux file systems take, in bytes (NAME_MAX).
constexpr std::size_t kMaxFileNameBytes = 255;

// Throws OutputError unless `finalPath` is absent or a regular file, and names at most
// kMaxFileNameBytes: rename() replaces whatever has the name, so a directory failed only after
// the whole run, and a device or pipe (--out /dev/null, as root) was replaced by a regular file;
// a longer name failed at the rename too. PendingFile checks it when it is made and again before
// its rename.
void requireReplaceableOutput(const std::filesystem::path& finalPath);

// A file a command reads or writes, with the flag or role that names it in messages.
struct NamedPath {
    std::string role;  // e.g. "--out", "--stats", "the scene file"
    std::filesystem::path path;
};

// Throws OutputError when two outputs are the same file, or an output is one of the inputs:
// the output written last would replace the other (--out onto the scene file, --out and --stats
// onto one name). Empty paths are skipped.
void requireDistinctOutputs(const std::vector<NamedPath>& outputs,
                            const std::vector<NamedPath>& inputs);

// Files an output writes one per frame: FOLDER/PREFIXNNNNN.EXTENSION (frame_00012.png).
struct FrameSeries {
    std::string role;  // e.g. "--png"
    std::filesystem::path folder;
    std::string prefix;     // "frame_"
    std::string extension;  // ".png"
};

// Throws OutputError when one of `files` has the name of a frame of a series (empty folders are
// skipped): the frames would replace it (an input texture), or it theirs (--stats onto a frame).
void requireOutsideFrameSeries(const std::vector<FrameSeries>& series,
                               const std::vector<NamedPath>& files);

// The temporary name a pending output is written under: ".NAME.partial" in the same directory,
// so an unfinished file never looks like a finished .png/.mp4 and rename() stays atomic. A NAME
// too long for that (over 246 bytes) keeps its start and a hash of the whole, within 255 bytes.
std::filesystem::path partialPathFor(const std::filesystem::path& finalPath);

// "Write to a temporary name, rename when complete": the writer fills temporaryPath(), then
// commit() renames it onto finalPath() (replacing an older file). Destroyed without commit(),
// the temporary is removed, so a failed or interrupted write leaves no partial output.
class PendingFile {
  public:
    // Creates the parent directory if needed (OutputError if it can't). Creates no file itself.
    explicit PendingFile(std::filesystem::path finalPath);
    ~PendingFile();
    PendingFile(PendingFile&& other) noexcept;
    PendingFile& operator=(PendingFile&& other) = delete;
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    const std::filesystem::path& finalPath() const { return m_finalPath; }
    const std::filesystem::path& temporaryPath() const { return m_temporaryPath; }
    bool committed() const { return m_committed; }

    // Renames the (closed, complete) temporary onto the final path. Throws OutputError if the
    // temporary is missing or the rename fails; the temporary is then still removed later.
    void commit();

    // Removes the temporary now (no-op if it does not exist or was committed).
    void abandon() noexcept;

  private:
    std::filesystem::path m_finalPath;
    std::filesystem::path m_temporaryPath;
    bool m_committed = false;
};

}  // namespace fluid
