#include "engine/io/atomic_output.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "engine/io/output_error.h"
#include "tests/io/temp_dir.h"

namespace fluid {
namespace {

using test::TempDir;

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PendingFile, TemporaryIsHiddenPartialBesideFinal) {
    TempDir dir;
    PendingFile pending(dir / "movie.mp4");
    EXPECT_EQ(pending.finalPath(), dir / "movie.mp4");
    EXPECT_EQ(pending.temporaryPath(), dir / ".movie.mp4.partial");
    EXPECT_EQ(partialPathFor("out/frame_00001.png"), "out/.frame_00001.png.partial");
    EXPECT_TRUE(dir.entries().empty()) << "constructing creates no file";
}

// ".NAME.partial" is 9 bytes longer than NAME: names of 247 to 255 bytes, which a file system
// takes, had failed with "File name too long" at the temporary.
TEST(PendingFile, LongestNamesGetTemporariesWithinTheLimit) {
    TempDir dir;
    for (const std::size_t length : {246u, 247u, 255u}) {
        const std::string name = std::string(length - 4, 'a') + ".mp4";
        PendingFile pending(dir / name);
        const std::string temporary = pending.temporaryPath().filename().string();
        EXPECT_LE(temporary.size(), kMaxFileNameBytes) << length;
        EXPECT_EQ(temporary.front(), '.');
        EXPECT_EQ(temporary.substr(temporary.size() - 8), ".partial");
        writeText(pending.temporaryPath(), "complete");
        pending.commit();
        EXPECT_EQ(readText(dir / name), "complete") << length;
    }
    // Two long names with one start get different temporaries.
    const std::string start(250, 'b');
    EXPECT_NE(partialPathFor(dir / (start + "1.png")), partialPathFor(dir / (start + "2.png")));
    // A cut keeps UTF-8 characters whole: 'é' is 2 bytes.
    std::string accented;
    while (accented.size() < 250) accented += "\xc3\xa9";
    const std::string cut = partialPathFor(dir / accented).filename().string();
    const std::size_t hash = cut.rfind('-');
    ASSERT_NE(hash, std::string::npos);
    EXPECT_EQ((hash - 1) % 2, 0u) << "a character was cut in two";
    // A name no file system takes is refused before any work.
    EXPECT_THROW(PendingFile(dir / std::string(kMaxFileNameBytes + 1, 'c')), OutputError);
}

TEST(PendingFile, CommitRenamesTemporaryOntoFinal) {
    TempDir dir;
    PendingFile pending(dir / "a.txt");
    writeText(pending.temporaryPath(), "complete");
    pending.commit();
    EXPECT_TRUE(pending.committed());
    EXPECT_EQ(readText(dir / "a.txt"), "complete");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

TEST(PendingFile, CommitReplacesOlderOutput) {
    TempDir dir;
    writeText(dir / "a.txt", "old");
    {
        PendingFile pending(dir / "a.txt");
        writeText(pending.temporaryPath(), "new");
        pending.commit();
    }
    EXPECT_EQ(readText(dir / "a.txt"), "new");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

TEST(PendingFile, DestroyedUncommittedRemovesTemporaryAndKeepsOlderOutput) {
    TempDir dir;
    writeText(dir / "a.txt", "old");
    {
        PendingFile pending(dir / "a.txt");
        writeText(pending.temporaryPath(), "half written");
    }
    EXPECT_EQ(readText(dir / "a.txt"), "old");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

TEST(PendingFile, AbandonRemovesTemporaryAtOnce) {
    TempDir dir;
    PendingFile pending(dir / "a.txt");
    writeText(pending.temporaryPath(), "x");
    pending.abandon();
    EXPECT_TRUE(dir.entries().empty());
}

TEST(PendingFile, CommitWithoutTemporaryThrowsNamingPath) {
    TempDir dir;
    PendingFile pending(dir / "a.txt");
    try {
        pending.commit();
        FAIL() << "commit of a missing temporary succeeded";
    } catch (const OutputError& error) {
        EXPECT_NE(std::string(error.what()).find((dir / "a.txt").string()), std::string::npos)
            << error.what();
    }
    EXPECT_FALSE(pending.committed());
}

TEST(PendingFile, MovedFromDoesNotRemoveTemporary) {
    TempDir dir;
    PendingFile first(dir / "a.txt");
    writeText(first.temporaryPath(), "data");
    {
        PendingFile second(std::move(first));
        second.commit();
    }
    EXPECT_EQ(readText(dir / "a.txt"), "data");
}

TEST(PendingFile, CreatesMissingParentDirectories) {
    TempDir dir;
    PendingFile pending(dir / "x" / "y" / "a.txt");
    EXPECT_TRUE(std::filesystem::is_directory(dir / "x" / "y"));
}

TEST(PendingFile, ParentThatIsAFileIsAnOutputErrorNamingPath) {
    TempDir dir;
    writeText(dir / "file", "not a directory");
    const std::filesystem::path target = dir / "file" / "a.txt";
    try {
        PendingFile pending(target);
        FAIL() << "no error for a parent that is a file";
    } catch (const OutputError& error) {
        EXPECT_EQ(std::string(error.what()).rfind(target.string() + ": ", 0), 0u) << error.what();
    }
}

std::string pendingFileError(const std::filesystem::path& path) {
    try {
        PendingFile pending(path);
    } catch (const OutputError& error) {
        return error.what();
    }
    return "(no error)";
}

// rename() would replace a device or pipe with a regular file (as root, --out /dev/null), and
// onto a directory it fails only once the whole run is done: both are refused at the start.
TEST(PendingFile, RefusesToReplaceADirectoryOrAPipe) {
    TempDir dir;
    std::filesystem::create_directory(dir / "frames");
    EXPECT_EQ(pendingFileError(dir / "frames"),
              (dir / "frames").string() + ": is a directory; give a file name");
    ASSERT_EQ(mkfifo((dir / "pipe").c_str(), 0600), 0);
    EXPECT_EQ(pendingFileError(dir / "pipe"),
              (dir / "pipe").string() +
                  ": is not a regular file (a device, pipe or socket); not replacing it");
    EXPECT_TRUE(std::filesystem::is_fifo(dir / "pipe"));
    writeText(dir / "old.mp4", "older output");
    EXPECT_EQ(pendingFileError(dir / "old.mp4"), "(no error)");
}

// A stale temporary left as a symlink sent the output onto its target (an input scene, even);
// left as a pipe it blocked the writer. It is removed first.
TEST(PendingFile, StaleTemporaryIsRemovedNotWrittenThrough) {
    TempDir dir;
    writeText(dir / "scene.json", "{}");
    std::filesystem::create_symlink(dir / "scene.json", partialPathFor(dir / "out.mp4"));
    {
        PendingFile pending(dir / "out.mp4");
        writeText(pending.temporaryPath(), "video");
        pending.commit();
    }
    EXPECT_EQ(readText(dir / "scene.json"), "{}");
    EXPECT_EQ(readText(dir / "out.mp4"), "video");
    EXPECT_FALSE(std::filesystem::is_symlink(dir / "out.mp4"));
}

TEST(RequireDistinctOutputs, NamesBothRolesOfOneFile) {
    TempDir dir;
    writeText(dir / "scene.json", "{}");
    std::filesystem::create_directory(dir / "sub");
    try {
        requireDistinctOutputs({{"--out", dir / "sub" / ".." / "scene.json"}, {"--stats", ""}},
                               {{"the scene file", dir / "scene.json"}});
        FAIL() << "--out onto the scene file was accepted";
    } catch (const OutputError& error) {
        EXPECT_EQ(std::string(error.what()), (dir / "sub" / ".." / "scene.json").string() +
                                                 ": --out and the scene file name the same file");
    }
    // Neither exists yet: compared by name.
    EXPECT_THROW(requireDistinctOutputs({{"--out", dir / "a.out"}, {"--stats", dir / "a.out"}}, {}),
                 OutputError);
    EXPECT_NO_THROW(requireDistinctOutputs({{"--out", dir / "a.mp4"}, {"--stats", dir / "a.csv"}},
                                           {{"the scene file", dir / "scene.json"}}));
}

}  // namespace
}  // namespace fluid
