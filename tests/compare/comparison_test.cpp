#include "engine/compare/comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/compare/image_metrics.h"
#include "engine/compare/video_frames.h"
#include "engine/io/mp4_writer.h"
#include "engine/io/output_error.h"
#include "engine/io/png_writer.h"
#include "tests/compare/test_images.h"
#include "tests/support/run_command.h"

namespace fluid {
namespace {

using test::TempDirectory;

constexpr int kWidth = 96;   // px
constexpr int kHeight = 64;  // px

// Frame i of a short clip: the test pattern moved right by 2·i pixels; `redFrame` (if >= 0) gets
// a strong red cast.
ImageRgba8 clipFrame(int i, int redFrame) {
    const ImageRgba8 frame = test::shiftedRight(test::sharpPattern(kWidth, kHeight), 2 * i);
    return i == redFrame ? test::colourShifted(frame, 80, -40, -40) : frame;
}

void writeClip(const std::filesystem::path& path, int frames, int redFrame = -1) {
    Mp4Writer writer(path, kWidth, kHeight, 24.0, 12, "ultrafast");
    for (int i = 0; i < frames; ++i) writer.writeFrame(clipFrame(i, redFrame));
    writer.finish();
}

std::string messageOf(const std::function<void()>& action) {
    try {
        action();
    } catch (const InputError& error) {
        return error.what();
    }
    return "no InputError";
}

TEST(VideoFrameReader, DecodesEveryFrameCloseToTheEncodedImage) {
    TempDirectory dir("compare_decode");
    const auto path = dir.path() / "clip.mp4";
    writeClip(path, 5);
    VideoFrameReader reader(path);
    EXPECT_EQ(reader.width(), kWidth);
    EXPECT_EQ(reader.height(), kHeight);
    ImageRgba8 frame;
    int count = 0;
    while (reader.readFrame(frame)) {
        ASSERT_EQ(frame.width, kWidth);
        ASSERT_EQ(frame.height, kHeight);
        // crf 12 and 4:2:0 chroma leave a few code values of error on sharp coloured edges;
        // decoding with the wrong YUV matrix or range would cost far more.
        EXPECT_GT(psnrRgb(clipFrame(count, -1), frame), 30.0) << "frame " << count;
        ++count;
    }
    EXPECT_EQ(count, 5);
    EXPECT_FALSE(reader.readFrame(frame));
}

// A relative path such as "take:2.mp4" reads to libav as the protocol "take" unless it is
// given as a "file:" URL.
TEST(VideoFrameReader, OpensARelativePathWhoseNameHasAColon) {
    TempDirectory dir("compare_colon");
    writeClip(dir.path() / "take:2.mp4", 2);
    const std::filesystem::path workingDirectory = std::filesystem::current_path();
    std::filesystem::current_path(dir.path());
    std::string error;
    ImageRgba8 frame;
    try {
        VideoFrameReader reader("take:2.mp4");
        EXPECT_TRUE(reader.readFrame(frame));
    } catch (const InputError& e) {
        error = e.what();
    }
    std::filesystem::current_path(workingDirectory);
    EXPECT_EQ(error, "");
    EXPECT_EQ(frame.width, kWidth);
}

TEST(CompareFiles, VideoAgainstItselfIsIdenticalFrameByFrame) {
    TempDirectory dir("compare_same_video");
    const auto path = dir.path() / "clip.mp4";
    writeClip(path, 4);
    const Comparison comparison = compareFiles(path, path, {});
    EXPECT_EQ(comparison.kind, MediaKind::Video);
    EXPECT_EQ(comparison.width, kWidth);
    ASSERT_EQ(comparison.frames.size(), 4u);
    for (const FrameMetrics& frame : comparison.frames) {
        EXPECT_TRUE(std::isinf(frame.psnrDb));
        EXPECT_DOUBLE_EQ(frame.ssim, 1.0);
        EXPECT_EQ(frame.flipMean, 0.0);
    }
}

TEST(CompareFiles, FindsTheFrameThatDiffers) {
    TempDirectory dir("compare_videos");
    writeClip(dir.path() / "a.mp4", 5);
    writeClip(dir.path() / "b.mp4", 5, 3);
    CompareSettings settings;
    settings.keepWorstErrorMap = true;
    int reported = 0;
    settings.onFrame = [&](const FrameMetrics& metrics) { EXPECT_EQ(metrics.frame, reported++); };
    const Comparison comparison =
        compareFiles(dir.path() / "a.mp4", dir.path() / "b.mp4", settings);
    ASSERT_EQ(comparison.frames.size(), 5u);
    EXPECT_EQ(reported, 5);
    EXPECT_EQ(comparison.worstFlipFrame, 3);
    EXPECT_EQ(comparison.worstFlip.errorMap.size(), static_cast<std::size_t>(kWidth * kHeight));
    EXPECT_GT(comparison.frames[3].flipMean, 0.1);
    EXPECT_LT(comparison.frames[3].psnrDb, 25.0);
    // The same encoder settings on the same frames give the same bitstream.
    EXPECT_TRUE(std::isinf(comparison.frames[0].psnrDb));
}

TEST(CompareFiles, DifferentFrameCountsAreAnInputError) {
    TempDirectory dir("compare_counts");
    writeClip(dir.path() / "a.mp4", 5);
    writeClip(dir.path() / "b.mp4", 3);
    const std::string message =
        messageOf([&] { compareFiles(dir.path() / "a.mp4", dir.path() / "b.mp4", {}); });
    EXPECT_NE(message.find("frame counts differ (5 and 3)"), std::string::npos) << message;
}

TEST(CompareFiles, BadInputsAreInputErrors) {
    TempDirectory dir("compare_bad");
    const auto png = dir.path() / "a.png";
    writePng(png, test::sharpPattern(kWidth, kHeight));
    writeClip(dir.path() / "clip.mp4", 2);
    const auto garbage = dir.path() / "garbage.mp4";
    std::ofstream(garbage) << "this is not a video";

    EXPECT_NE(messageOf([&] {
                  compareFiles(png, dir.path() / "missing.png", {});
              }).find("missing.png: no such file"),
              std::string::npos);
    EXPECT_NE(messageOf([&] {
                  compareFiles(png, dir.path() / "clip.mp4", {});
              }).find("compare two PNGs or two videos"),
              std::string::npos);
    EXPECT_NE(messageOf([&] { compareFiles(garbage, garbage, {}); }).find("garbage.mp4: "),
              std::string::npos);
    EXPECT_EQ(detectMediaKind(png), MediaKind::Png);
    EXPECT_EQ(detectMediaKind(dir.path() / "clip.mp4"), MediaKind::Video);
    EXPECT_NE(messageOf([&] {
                  detectMediaKind(garbage);
              }).find("garbage.mp4: neither a PNG image nor a readable video ("),
              std::string::npos);
}

TEST(CompareFiles, PngPairOfDifferentSizesIsAnInputError) {
    TempDirectory dir("compare_png_sizes");
    writePng(dir.path() / "a.png", test::sharpPattern(64, 48));
    writePng(dir.path() / "b.png", test::sharpPattern(48, 64));
    const std::string message =
        messageOf([&] { compareFiles(dir.path() / "a.png", dir.path() / "b.png", {}); });
    EXPECT_NE(message.find("images differ in size (64x48 and 48x64)"), std::string::npos)
        << message;
}

}  // namespace
}  // namespace fluid
