#include "engine/compare/comparison.h"

#include <array>
#include <fstream>
#include <string>

#include "engine/compare/image_metrics.h"
#include "engine/compare/video_frames.h"
#include "engine/io/input_file.h"
#include "engine/io/output_error.h"
#include "engine/io/png_writer.h"
#include "sim/core/stop_request.h"

namespace fluid {
namespace {

std::string kindName(MediaKind kind) {
    return kind == MediaKind::Png ? "a PNG image" : "a video";
}

// Measures one pair and folds it into `comparison`.
void addFrame(Comparison& comparison, int frame, const ImageRgba8& a, const ImageRgba8& b,
              const CompareSettings& settings) {
    FrameMetrics metrics;
    metrics.frame = frame;
    metrics.meanSquaredError = meanSquaredErrorRgb(a, b);
    metrics.psnrDb = psnrFromMeanSquaredError(metrics.meanSquaredError);
    metrics.ssim = meanSsim(a, b, settings.pool);
    FlipResult flip = computeFlip(a, b, settings.pixelsPerDegree, settings.pool);
    metrics.flipMean = flip.mean;
    metrics.flipMax = flip.max;
    const bool worst = comparison.frames.empty() ||
                       metrics.flipMean > comparison.frames[comparison.worstFlipFrame].flipMean;
    if (worst) {
        comparison.worstFlipFrame = static_cast<int>(comparison.frames.size());
        if (settings.keepWorstErrorMap) comparison.worstFlip = std::move(flip);
    }
    comparison.frames.push_back(metrics);
    if (settings.onFrame) settings.onFrame(metrics);
}

bool hasPngSignature(const std::filesystem::path& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path.string() + ": cannot open for reading");
    constexpr std::array<char, 8> kPngSignature = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
    std::array<char, 8> start{};
    file.read(start.data(), static_cast<std::streamsize>(start.size()));
    return file.gcount() == 8 && start == kPngSignature;
}

int countRemainingFrames(VideoFrameReader& reader, ImageRgba8& scratch) {
    int count = 0;
    while (reader.readFrame(scratch)) ++count;
    return count;
}

void compareVideos(Comparison& comparison, const std::filesystem::path& pathA,
                   const std::filesystem::path& pathB, const CompareSettings& settings) {
    VideoFrameReader readerA(pathA);
    VideoFrameReader readerB(pathB);
    const std::string pair = pathA.string() + " and " + pathB.string();
    comparison.width = readerA.width();
    comparison.height = readerA.height();
    ImageRgba8 frameA;
    ImageRgba8 frameB;
    for (int frame = 0;; ++frame) {
        if (stopRequested()) {
            throw Interrupted("compare interrupted at frame " + std::to_string(frame));
        }
        const bool hasA = readerA.readFrame(frameA);
        const bool hasB = readerB.readFrame(frameB);
        if (!hasA && !hasB) break;
        if (hasA != hasB) {
            // Decode the rest of the longer one so the message can give both counts.
            const int countA = frame + (hasA ? 1 + countRemainingFrames(readerA, frameA) : 0);
            const int countB = frame + (hasB ? 1 + countRemainingFrames(readerB, frameB) : 0);
            // A container whose frames are cut off (a truncated file) opens and decodes none.
            if (frame == 0) {
                throw InputError((hasA ? pathB : pathA).string() +
                                 ": no video frame could be decoded (a truncated or damaged "
                                 "file?)");
            }
            throw InputError(pair + ": frame counts differ (" + std::to_string(countA) + " and " +
                             std::to_string(countB) + ")");
        }
        requireSameSize(frameA, frameB, pair + ", frame " + std::to_string(frame));
        comparison.width = frameA.width;
        comparison.height = frameA.height;
        addFrame(comparison, frame, frameA, frameB, settings);
    }
    if (comparison.frames.empty()) throw InputError(pair + ": the videos have no frames");
}

}  // namespace

MediaKind detectMediaKind(const std::filesystem::path& path) {
    requireInputFile(path, "file");
    std::error_code error;
    if (std::filesystem::file_size(path, error) == 0 && !error)
        throw InputError(path.string() + ": is empty");
    if (hasPngSignature(path)) return MediaKind::Png;
    // A video only if libav finds a video stream, so that a stray JSON or empty file is not
    // reported as "a video" next to a PNG.
    const std::string notAVideo = whyNotAVideo(path);
    if (notAVideo.empty()) return MediaKind::Video;
    throw InputError(path.string() + ": neither a PNG image nor a readable video (" + notAVideo +
                     ")");
}

Comparison compareFiles(const std::filesystem::path& a, const std::filesystem::path& b,
                        const CompareSettings& settings) {
    Comparison comparison;
    comparison.kind = detectMediaKind(a);
    const MediaKind kindB = detectMediaKind(b);
    if (kindB != comparison.kind) {
        throw InputError(a.string() + " is " + kindName(comparison.kind) + " but " + b.string() +
                         " is " + kindName(kindB) + ": compare two PNGs or two videos");
    }
    if (comparison.kind == MediaKind::Video) {
        compareVideos(comparison, a, b, settings);
        return comparison;
    }
    const ImageRgba8 imageA = readPng(a);
    const ImageRgba8 imageB = readPng(b);
    requireSameSize(imageA, imageB, a.string() + " and " + b.string());
    comparison.width = imageA.width;
    comparison.height = imageA.height;
    addFrame(comparison, 0, imageA, imageB, settings);
    return comparison;
}

}  // namespace fluid
