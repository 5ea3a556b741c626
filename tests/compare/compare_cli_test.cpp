#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "engine/io/mp4_writer.h"
#include "engine/io/png_writer.h"
#include "tests/compare/test_images.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

using test::runCommand;
using test::TempDirectory;

std::string shellQuoted(const std::filesystem::path& path) {
    return "'" + path.string() + "'";
}

test::CommandResult compare(const std::filesystem::path& a, const std::filesystem::path& b,
                            const std::string& flags = "") {
    return runCommand(shellQuoted(test::fluidsimBinary()) + " compare " + shellQuoted(a) + " " +
                      shellQuoted(b) + " " + flags);
}

// The first line of the output: main's "fluidsim: error: ..." (a flag error adds a usage hint).
std::string firstLine(const std::string& output) {
    return output.substr(0, output.find('\n'));
}

std::string fileBytes(const std::filesystem::path& path) {
    std::ifstream file(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

class CompareCli : public ::testing::Test {
  protected:
    CompareCli() : m_dir("compare_cli") {
        m_image = test::sharpPattern(96, 64);
        writePng(path("a.png"), m_image);
        writePng(path("same.png"), m_image);
        // The pattern's darkest value is 20, so this is exactly 10 less on every channel.
        writePng(path("darker.png"), test::colourShifted(m_image, -10, -10, -10));
        writePng(path("small.png"), test::sharpPattern(64, 48));
    }
    std::filesystem::path path(const std::string& name) const { return m_dir.path() / name; }

    TempDirectory m_dir;
    ImageRgba8 m_image;
};

TEST_F(CompareCli, IdenticalImagesPass) {
    const auto result =
        compare(path("a.png"), path("same.png"), "--max-flip 0 --min-psnr 1000 --min-ssim 1");
    EXPECT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("PSNR  inf dB"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("PASS"), std::string::npos) << result.output;
}

TEST_F(CompareCli, ExceededThresholdExitsTwo) {
    // 10 code values on every channel: PSNR 20·log10(25.5) = 28.13 dB.
    const auto loose = compare(path("a.png"), path("darker.png"), "--min-psnr 28");
    EXPECT_EQ(loose.exitCode, 0) << loose.output;
    const auto strict = compare(path("a.png"), path("darker.png"), "--min-psnr 28.2");
    EXPECT_EQ(strict.exitCode, 2) << strict.output;
    EXPECT_NE(strict.output.find("FAIL: PSNR 28.13 dB < 28.2 dB"), std::string::npos)
        << strict.output;
    const auto flip = compare(path("a.png"), path("darker.png"), "--max-flip 0.001");
    EXPECT_EQ(flip.exitCode, 2) << flip.output;
    EXPECT_NE(flip.output.find("FAIL: FLIP"), std::string::npos) << flip.output;
    // Without thresholds the metrics are only reported.
    EXPECT_EQ(compare(path("a.png"), path("darker.png")).exitCode, 0);
}

TEST_F(CompareCli, UserErrorsExitOne) {
    const auto missing = compare(path("a.png"), path("missing.png"));
    EXPECT_EQ(missing.exitCode, 1) << missing.output;
    EXPECT_NE(missing.output.find("missing.png: no such file"), std::string::npos);
    const auto sizes = compare(path("a.png"), path("small.png"));
    EXPECT_EQ(sizes.exitCode, 1) << sizes.output;
    EXPECT_NE(sizes.output.find("images differ in size (96x64 and 64x48)"), std::string::npos)
        << sizes.output;
    EXPECT_EQ(compare(path("a.png"), path("same.png"), "--max-flip 2").exitCode, 1);
    // An empty --diff wrote no heat map, silently.
    const auto noDiff = compare(path("a.png"), path("same.png"), "--diff ''");
    EXPECT_EQ(noDiff.exitCode, 1) << noDiff.output;
    EXPECT_NE(noDiff.output.find("--diff: must not be empty"), std::string::npos) << noDiff.output;
    // An empty input is named as such, as render names one, not as a missing file ": no such file".
    const auto noInput = compare("", path("same.png"));
    EXPECT_EQ(noInput.exitCode, 1) << noInput.output;
    EXPECT_NE(noInput.output.find("A: must not be empty"), std::string::npos) << noInput.output;
}

// Each thread is started up front: --threads 100000 started ~32 000 and hung.
TEST_F(CompareCli, ThreadCountIsBoundedLikeRender) {
    EXPECT_EQ(compare(path("a.png"), path("same.png"), "--threads 1024").exitCode, 0);
    EXPECT_EQ(compare(path("a.png"), path("same.png"), "--threads 0").exitCode, 0);
    const auto tooMany = compare(path("a.png"), path("same.png"), "--threads 1025");
    EXPECT_EQ(tooMany.exitCode, 1) << tooMany.output;
    EXPECT_EQ(tooMany.output,
              "fluidsim: error: compare: --threads: must be an integer in [0, 1024], got "
              "\"1025\" (see 'fluidsim compare --help')\n");
}

// Every comparison with NaN is false, so a NaN threshold used to pass anything.
TEST_F(CompareCli, NonFiniteNumbersAreRefused) {
    for (const char* flag : {"--min-psnr", "--max-flip", "--min-ssim", "--ppd"}) {
        for (const char* value : {"nan", "inf"}) {
            const auto result =
                compare(path("a.png"), path("darker.png"), std::string(flag) + " " + value);
            EXPECT_EQ(result.exitCode, 1) << flag << " " << value << ": " << result.output;
            EXPECT_NE(firstLine(result.output).find(std::string(flag) + ": must be "),
                      std::string::npos)
                << result.output;
            EXPECT_EQ(result.output.find("PASS"), std::string::npos) << result.output;
        }
    }
    // 8-bit PSNR is never below 0 dB, so a negative minimum would pass anything too.
    EXPECT_EQ(compare(path("a.png"), path("darker.png"), "--min-psnr -1").exitCode, 1);
}

TEST_F(CompareCli, BadNumbersGetShortMessages) {
    const auto zero = compare(path("a.png"), path("same.png"), "--ppd 0");
    EXPECT_EQ(zero.exitCode, 1);
    EXPECT_EQ(zero.output,
              "fluidsim: error: compare: --ppd: must be a number above 0, at most 1000, "
              "got 0 (see 'fluidsim compare --help')\n");
    const auto word = compare(path("a.png"), path("same.png"), "--max-flip abc");
    EXPECT_EQ(word.exitCode, 1);
    EXPECT_EQ(word.output,
              "fluidsim: error: compare: --max-flip: 'abc' is not a number (see "
              "'fluidsim compare --help')\n");
    const auto negative = compare(path("a.png"), path("same.png"), "--threads -1");
    EXPECT_EQ(negative.exitCode, 1);
    EXPECT_LT(firstLine(negative.output).size(), 120u) << negative.output;
    // FLIP's filter radius overflows int near 1e10 pixels per degree.
    EXPECT_EQ(compare(path("a.png"), path("same.png"), "--ppd 1e12").exitCode, 1);
}

TEST_F(CompareCli, InputsThatAreNeitherPngNorVideoAreNamedSo) {
    writeBytes(path("scene.json"), "{\"frames\": 3}\n");
    writeBytes(path("empty.png"), "");
    std::filesystem::create_directory(path("folder"));
    const auto json = compare(path("a.png"), path("scene.json"));
    EXPECT_EQ(json.exitCode, 1) << json.output;
    EXPECT_EQ(json.output.find("is a video"), std::string::npos) << json.output;
    EXPECT_NE(json.output.find(path("scene.json").string() +
                               ": neither a PNG image nor a readable video ("),
              std::string::npos)
        << json.output;
    const auto empty = compare(path("a.png"), path("empty.png"));
    EXPECT_EQ(empty.exitCode, 1);
    EXPECT_EQ(empty.output, "fluidsim: error: " + path("empty.png").string() + ": is empty\n");
    // Text named as an image: libav's fallback by name must not make it one, nor log (mjpeg
    // logs its "No JPEG data found" as fatal).
    for (const char* name : {"text.png", "text.jpg"}) {
        writeBytes(path(name), "not an image\n");
        const auto text = compare(path(name), path("a.png"));
        EXPECT_EQ(text.exitCode, 1);
        EXPECT_EQ(text.output, "fluidsim: error: " + path(name).string() +
                                   ": neither a PNG image nor a readable video (no image or video "
                                   "format found in its content; only its name is an image's)\n");
    }
    const auto folder = compare(path("folder"), path("a.png"));
    EXPECT_EQ(folder.exitCode, 1);
    EXPECT_EQ(folder.output,
              "fluidsim: error: " + path("folder").string() + ": is a directory, not a file\n");
}

// A 2x2 24-bit BMP: libav reads any still image (BMP, JPEG, WebP) as a video of one frame.
std::string tinyBmp() {
    const auto le32 = [](std::uint32_t v) {
        return std::string{static_cast<char>(v), static_cast<char>(v >> 8),
                           static_cast<char>(v >> 16), static_cast<char>(v >> 24)};
    };
    const auto le16 = [](std::uint16_t v) {
        return std::string{static_cast<char>(v), static_cast<char>(v >> 8)};
    };
    const std::string pixels(16, '\x80');  // two rows of 2 pixels, each padded to 8 bytes
    return "BM" + le32(54 + 16) + le32(0) + le32(54) + le32(40) + le32(2) + le32(2) + le16(1) +
           le16(24) + le32(0) + le32(16) + le32(2835) + le32(2835) + le32(0) + le32(0) + pixels;
}

// Until libav's still-image readers were refused, two JPEGs compared as "64x48 videos, 1
// frames", and a lossy reference passed unnoticed.
TEST_F(CompareCli, StillImagesOtherThanPngAreRefused) {
    writeBytes(path("a.bmp"), tinyBmp());
    writeBytes(path("b.bmp"), tinyBmp());
    const auto result = compare(path("a.bmp"), path("b.bmp"));
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + path("a.bmp").string() +
                                 ": neither a PNG image nor a readable video (a BMP image; "
                                 "compare takes PNG images, which are lossless)\n");
    // A 2x2 24-bit TGA, which libav knows by its name only (its image2 reader).
    std::string tga(18, '\0');
    tga[2] = 2;  // uncompressed true colour
    tga[12] = 2;
    tga[14] = 2;  // 2x2
    tga[16] = 24;
    writeBytes(path("a.tga"), tga + std::string(12, '\x80'));
    const auto targa = compare(path("a.tga"), path("a.tga"));
    EXPECT_EQ(targa.exitCode, 1);
    EXPECT_EQ(targa.output, "fluidsim: error: " + path("a.tga").string() +
                                ": neither a PNG image nor a readable video (a TARGA image; "
                                "compare takes PNG images, which are lossless)\n");
}

TEST_F(CompareCli, CorruptPngMessagesGiveAPrintableReason) {
    const std::string png = fileBytes(path("a.png"));
    // Signature and IHDR only: stb then reads a chunk type of zero bytes, an empty reason.
    writeBytes(path("cut.png"), png.substr(0, 33));
    const auto cut = compare(path("a.png"), path("cut.png"));
    EXPECT_EQ(cut.exitCode, 1);
    EXPECT_EQ(cut.output, "fluidsim: error: " + path("cut.png").string() +
                              ": not a readable PNG (truncated or corrupt)\n");
    // One flipped bit in "IDAT": stb quotes the unknown chunk type, bytes and all.
    std::string flipped = png;
    flipped[flipped.find("IDAT") + 3] = static_cast<char>(0xd4);
    writeBytes(path("flipped.png"), flipped);
    const auto corrupt = compare(path("a.png"), path("flipped.png"));
    EXPECT_EQ(corrupt.exitCode, 1);
    EXPECT_NE(corrupt.output.find("not a readable PNG (IDA\\xd4 PNG chunk not known)"),
              std::string::npos)
        << corrupt.output;
    EXPECT_TRUE(std::all_of(corrupt.output.begin(), corrupt.output.end(), [](char c) {
        return c == '\n' || (c >= 0x20 && c < 0x7f);
    })) << corrupt.output;
}

TEST_F(CompareCli, DiffOntoAnInputIsRefused) {
    const std::string before = fileBytes(path("darker.png"));
    std::filesystem::create_symlink(path("darker.png"), path("link.png"));
    for (const std::filesystem::path& diff :
         {path("darker.png"), m_dir.path() / "." / "darker.png", path("link.png")}) {
        const auto result =
            compare(path("a.png"), path("darker.png"), "--diff " + shellQuoted(diff));
        EXPECT_EQ(result.exitCode, 1) << result.output;
        EXPECT_EQ(result.output, "fluidsim: error: --diff " + diff.string() + " is the input " +
                                     path("darker.png").string() +
                                     ", which the heat map would overwrite\n");
    }
    EXPECT_EQ(fileBytes(path("darker.png")), before);
}

TEST_F(CompareCli, DiffOntoADirectoryIsRefusedBeforeComparing) {
    std::filesystem::create_directory(path("out"));
    const auto result =
        compare(path("a.png"), path("darker.png"), "--diff " + shellQuoted(path("out")));
    EXPECT_EQ(result.exitCode, 1) << result.output;
    EXPECT_EQ(result.output, "fluidsim: error: " + path("out").string() +
                                 ": is a directory; --diff needs a PNG file name\n");
}

TEST_F(CompareCli, DiffWritesAHeatMapPng) {
    const auto result =
        compare(path("a.png"), path("darker.png"), "--diff " + shellQuoted(path("d/diff.png")));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    const ImageRgba8 diff = readPng(path("d/diff.png"));
    EXPECT_EQ(diff.width, 96);
    EXPECT_EQ(diff.height, 64);
}

TEST_F(CompareCli, JsonReportsEveryMetric) {
    const auto result = compare(path("a.png"), path("same.png"), "--json --min-ssim 0.99");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const nlohmann::json report = nlohmann::json::parse(result.output);
    EXPECT_EQ(report["kind"], "png");
    EXPECT_EQ(report["width"], 96);
    EXPECT_EQ(report["frame_count"], 1);
    EXPECT_EQ(report["frames"][0]["psnr_db"], "inf");
    EXPECT_EQ(report["frames"][0]["ssim"], 1.0);
    EXPECT_EQ(report["frames"][0]["flip_mean"], 0.0);
    EXPECT_EQ(report["thresholds"]["min_ssim"], 0.99);
    EXPECT_TRUE(report["thresholds"]["max_flip"].is_null());
    EXPECT_EQ(report["pass"], true);
}

TEST_F(CompareCli, HelpDocumentsTheExitCodes) {
    const auto result = runCommand(shellQuoted(test::fluidsimBinary()) + " compare --help");
    EXPECT_EQ(result.exitCode, 0);
    EXPECT_NE(result.output.find("2 = images differ beyond the thresholds; 1 = user error"),
              std::string::npos)
        << result.output;
}

TEST_F(CompareCli, VideosAreComparedFrameByFrame) {
    for (const char* name : {"a.mp4", "b.mp4"}) {
        Mp4Writer writer(path(name), 96, 64, 24.0, 18, "ultrafast");
        for (int i = 0; i < 3; ++i) {
            const ImageRgba8 frame = test::shiftedRight(m_image, 3 * i);
            writer.writeFrame(std::string(name) == "b.mp4" && i == 2
                                  ? test::colourShifted(frame, 0, 60, 0)
                                  : frame);
        }
        writer.finish();
    }
    const auto result = compare(path("a.mp4"), path("b.mp4"), "--max-flip 0.05");
    EXPECT_EQ(result.exitCode, 2) << result.output;
    EXPECT_NE(result.output.find("videos, 3 frames"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("(frame 2)"), std::string::npos) << result.output;
    const auto mixed = compare(path("a.png"), path("a.mp4"));
    EXPECT_EQ(mixed.exitCode, 1) << mixed.output;
}

// libav logs each problem of a damaged file ("[h264 @ 0x...]", a dozen lines); our one-line
// error already says what failed.
TEST_F(CompareCli, TruncatedVideoGivesOneErrorLineWithoutLibavLogging) {
    {
        Mp4Writer writer(path("a.mp4"), 96, 64, 24.0, 18, "ultrafast");
        for (int i = 0; i < 10; ++i) writer.writeFrame(test::shiftedRight(m_image, i));
        writer.finish();
    }
    const std::string video = fileBytes(path("a.mp4"));
    writeBytes(path("cut.mp4"), video.substr(0, video.size() / 2));
    const auto result = compare(path("a.mp4"), path("cut.mp4"));
    EXPECT_EQ(result.exitCode, 1) << result.output;
    EXPECT_EQ(result.output.find(" @ 0x"), std::string::npos) << result.output;
    const std::size_t errorLine =
        result.output.find("fluidsim: error: " + path("cut.mp4").string());
    ASSERT_NE(errorLine, std::string::npos) << result.output;
    EXPECT_EQ(result.output.find('\n', errorLine), result.output.size() - 1) << result.output;
}

// A Matroska file cut right after its header, at its first cluster: libav opens it and decodes
// no frame. It was "frame counts differ (30 and 0)".
TEST_F(CompareCli, VideoWithNoDecodableFrameIsNamed) {
    const std::string make =
        "ffmpeg -v error -y -f lavfi -i testsrc=size=64x48:rate=24 -frames:v "
        "30 -c:v libx264 " +
        path("v.mkv").string();
    ASSERT_EQ(test::runCommand(make).exitCode, 0);
    const std::string video = fileBytes(path("v.mkv"));
    const std::size_t cluster = video.find("\x1f\x43\xb6\x75");
    ASSERT_NE(cluster, std::string::npos) << "premise: the file has a cluster";
    writeBytes(path("cut.mkv"), video.substr(0, cluster + 4));
    const auto result = compare(path("v.mkv"), path("cut.mkv"));
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output, "fluidsim: error: " + path("cut.mkv").string() +
                                 ": no video frame could be decoded (a truncated or damaged "
                                 "file?)\n");
}

}  // namespace
}  // namespace fluid
