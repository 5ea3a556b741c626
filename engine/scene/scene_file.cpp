#include "engine/scene/scene_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <vector>

#include "engine/scene/scene_error.h"
#include "sim/core/stop_request.h"

namespace fluid {

namespace {

using nlohmann::json;

class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : m_fd(fd) {}
    ~FileDescriptor() {
        if (m_fd >= 0) ::close(m_fd);
    }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return m_fd; }

  private:
    int m_fd;
};

// Runs a system call, and again when a signal cut it short, unless a signal asked the program to
// stop: the handlers do not restart calls, so that Ctrl-C reaches a read waiting on a pipe. The
// request is checked before each call too, for a signal that came before the call. One that comes
// between that check and the call's wait is missed; the second Ctrl-C then ends the process (the
// handlers are one-shot).
template <typename SystemCall>
auto retryUnlessStopped(const std::string& path, SystemCall call) {
    for (;;) {
        if (stopRequested()) throw Interrupted("interrupted while reading the scene file " + path);
        const auto result = call();
        if (result >= 0 || errno != EINTR) return result;
    }
}

std::string systemErrorText(int error) {
    return std::strerror(error);
}

// JSON pointer escaping of one reference token (RFC 6901).
std::string pointerToken(const std::string& key) {
    std::string token;
    for (const char c : key) {
        if (c == '~')
            token += "~0";
        else if (c == '/')
            token += "~1";
        else
            token += c;
    }
    return token;
}

// A parser callback that tracks where it is in the document, as JSON pointer tokens, and notes
// the first key an object repeats.
class DuplicateKeyFinder {
  public:
    explicit DuplicateKeyFinder(std::string& duplicateKey) : m_duplicateKey(duplicateKey) {}

    bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
                m_levels.push_back(Level{false, 0, {}, {}});
                break;
            case json::parse_event_t::array_start:
                m_levels.push_back(Level{true, 0, {}, {}});
                break;
            case json::parse_event_t::key: {
                Level& object = m_levels.back();
                object.key = parsed.get<std::string>();
                if (!object.keys.insert(object.key).second && m_duplicateKey.empty())
                    m_duplicateKey = currentPointer();
                break;
            }
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                m_levels.pop_back();
                finishElement();
                break;
            case json::parse_event_t::value:
                finishElement();
                break;
        }
        return true;  // keep every value: the finder only watches
    }

  private:
    struct Level {
        bool isArray;
        std::size_t index;           // of the array element being read
        std::set<std::string> keys;  // of the object so far
        std::string key;             // of the object member being read
    };

    void finishElement() {
        if (!m_levels.empty() && m_levels.back().isArray) ++m_levels.back().index;
    }

    std::string currentPointer() const {
        std::string pointer;
        for (const Level& level : m_levels)
            pointer +=
                "/" + (level.isArray ? std::to_string(level.index) : pointerToken(level.key));
        return pointer;
    }

    std::vector<Level> m_levels;
    std::string& m_duplicateKey;
};

// "line:column" of a byte offset, as editors count them.
std::string lineAndColumn(const std::string& text, std::size_t offset) {
    offset = std::min(offset, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace

std::string readSceneText(const std::string& path) {
    std::error_code ignored;
    if (std::filesystem::is_directory(path, ignored))
        throw SceneError(path + ": is a directory, not a scene file");
    const FileDescriptor file(
        retryUnlessStopped(path, [&] { return ::open(path.c_str(), O_RDONLY | O_CLOEXEC); }));
    if (file.get() < 0)
        throw SceneError(path + ": cannot open scene file (" + systemErrorText(errno) + ")");
    std::string text;
    std::vector<char> buffer(std::size_t{64} << 10);
    for (;;) {
        const ssize_t count = retryUnlessStopped(
            path, [&] { return ::read(file.get(), buffer.data(), buffer.size()); });
        if (count < 0)
            throw SceneError(path + ": cannot read scene file (" + systemErrorText(errno) + ")");
        if (count == 0) return text;
        if (text.size() + static_cast<std::size_t>(count) > kMaxSceneFileBytes)
            throw SceneError(path + ": larger than " + std::to_string(kMaxSceneFileBytes >> 20) +
                             " MiB, which no scene file is (scenes are JSON of a few kB; meshes "
                             "and textures are files of their own)");
        text.append(buffer.data(), static_cast<std::size_t>(count));
    }
}

json parseJsonFindingDuplicateKeys(const std::string& text, std::string& duplicateKey) {
    duplicateKey.clear();
    return json::parse(text, DuplicateKeyFinder(duplicateKey));
}

json readSceneJson(const std::string& path) {
    const std::string text = readSceneText(path);
    json root;
    std::string duplicateKey;
    try {
        root = parseJsonFindingDuplicateKeys(text, duplicateKey);
    } catch (const json::parse_error& error) {
        // nlohmann reports a byte offset; line:column is what editors go to.
        throw SceneError(path + ":" + lineAndColumn(text, error.byte) + ": invalid JSON");
    } catch (const json::exception& error) {  // e.g. a number beyond double's range, 1e999
        throw SceneError(path + ": " + withoutJsonErrorId(error));
    }
    if (!duplicateKey.empty())
        throw SceneError(path + ": " + duplicateKey +
                         ": appears twice in its object; keep one (JSON readers keep the last "
                         "and drop the other silently)");
    return root;
}

std::string withoutJsonErrorId(const json::exception& error) {
    const std::string text = error.what();
    const std::size_t end = text.rfind("] ", text.find(' '));
    return text.rfind("[json.exception.", 0) == 0 && end != std::string::npos ? text.substr(end + 2)
                                                                              : text;
}

}  // namespace fluid
