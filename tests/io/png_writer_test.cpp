#include "engine/io/png_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "engine/io/output_error.h"
#include "tests/io/temp_dir.h"

namespace fluid {
namespace {

using test::TempDir;

// Every channel varies, alpha included, so a dropped or swapped channel shows.
ImageRgba8 pattern(int width, int height) {
    ImageRgba8 image;
    image.resize(width, height);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        image.pixels[i] = static_cast<std::uint8_t>((i * 37 + i / 4 * 11) % 256);
    }
    return image;
}

TEST(Png, RoundTripIsExact) {
    TempDir dir;
    const ImageRgba8 image = pattern(37, 23);
    writePng(dir / "a.png", image);
    const ImageRgba8 back = readPng(dir / "a.png");
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.pixels, image.pixels);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.png"}) << "no temporary left";
}

TEST(Png, OverwritesOlderFile) {
    TempDir dir;
    writePng(dir / "a.png", pattern(8, 8));
    const ImageRgba8 second = pattern(5, 3);
    writePng(dir / "a.png", second);
    EXPECT_EQ(readPng(dir / "a.png").pixels, second.pixels);
}

TEST(Png, FramePathNamesFramesAndCreatesDirectory) {
    TempDir dir;
    EXPECT_EQ(framePath(dir / "frames", 42), dir / "frames" / "frame_00042.png");
    EXPECT_TRUE(std::filesystem::is_directory(dir / "frames"));
    EXPECT_EQ(framePath(dir / "frames", 0).filename(), "frame_00000.png");
    EXPECT_EQ(framePath(dir / "frames", 123456).filename(), "frame_123456.png");
}

TEST(Png, MissingFileIsInputErrorNamingPath) {
    TempDir dir;
    try {
        readPng(dir / "missing.png");
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), (dir / "missing.png").string() + ": no such file");
    }
}

TEST(Png, DirectoryIsNamedAsOne) {
    TempDir dir;
    std::filesystem::create_directory(dir / "frames.png");
    try {
        readPngOrJpeg(dir / "frames.png");
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  (dir / "frames.png").string() + ": is a directory, not a texture file");
    }
}

TEST(Png, CorruptFileIsInputError) {
    TempDir dir;
    std::ofstream(dir / "bad.png", std::ios::binary) << "\x89PNG\r\n\x1a\n but then garbage";
    try {
        readPng(dir / "bad.png");
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(
            std::string(error.what()).rfind((dir / "bad.png").string() + ": not a readable PNG", 0),
            0u)
            << error.what();
    }
}

// Textures: the message names the format the file announces. stb tries every decoder and had
// reported whichever failed last, so a cut JPEG could read as "not a readable PNG or JPEG".
TEST(Png, TextureMessagesNameTheFormatOfTheFile) {
    TempDir dir;
    const auto messageFor = [&](const std::string& name, const std::string& bytes) {
        std::ofstream(dir / name, std::ios::binary) << bytes;
        try {
            readPngOrJpeg(dir / name);
        } catch (const InputError& error) {
            return std::string(error.what());
        }
        return std::string("(no error)");
    };
    const std::string cutJpeg("\xff\xd8\xff\xe0\x00\x10JFIF\x00", 11);  // SOI, JFIF header
    EXPECT_EQ(messageFor("cut.jpg", cutJpeg),
              (dir / "cut.jpg").string() + ": not a readable JPEG (no SOF)");
    EXPECT_EQ(messageFor("cut.png", "\x89PNG\r\n\x1a\n")
                  .rfind((dir / "cut.png").string() + ": not a readable PNG (", 0),
              0u);
    EXPECT_EQ(messageFor("anim.jpg", "GIF89a"),
              (dir / "anim.jpg").string() +
                  ": not a PNG or JPEG image (it starts with neither "
                  "one's signature)");
    EXPECT_EQ(messageFor("empty.png", ""), (dir / "empty.png").string() +
                                               ": not a PNG or JPEG image (it starts with neither "
                                               "one's signature)");
}

TEST(Png, UnwritablePathIsOutputError) {
    TempDir dir;
    std::ofstream(dir / "file") << "x";
    EXPECT_THROW(writePng(dir / "file" / "a.png", pattern(2, 2)), OutputError);
}

}  // namespace
}  // namespace fluid
