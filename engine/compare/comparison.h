#pragma once

#include <filesystem>
#include <functional>
#include <vector>

#include "engine/compare/flip.h"

namespace fluid {

class ThreadPool;

enum class MediaKind { Png, Video };

// PNG if the file starts with the PNG signature, else a video if libav finds a video stream in
// it. Throws InputError naming the path if it is missing, a directory, unreadable or neither.
MediaKind detectMediaKind(const std::filesystem::path& path);

// The metrics of one image pair (frame 0 for PNGs).
struct FrameMetrics {
    int frame = 0;
    double meanSquaredError = 0.0;  // RGB, 8-bit code values squared
    double psnrDb = 0.0;            // +infinity when identical
    double ssim = 0.0;
    double flipMean = 0.0;
    float flipMax = 0.0f;
};

struct CompareSettings {
    double pixelsPerDegree = kFlipDefaultPixelsPerDegree;  // FLIP's observer
    bool keepWorstErrorMap = false;  // keep the FLIP map of the frame with the highest mean
    ThreadPool* pool = nullptr;
    std::function<void(const FrameMetrics&)> onFrame;  // called as each frame is measured
};

struct Comparison {
    MediaKind kind = MediaKind::Png;
    int width = 0;   // px
    int height = 0;  // px
    std::vector<FrameMetrics> frames;
    int worstFlipFrame = 0;  // frame with the highest mean FLIP
    FlipResult worstFlip;    // its error map, if CompareSettings::keepWorstErrorMap
};

// Compares two PNGs, or two videos frame by frame, with PSNR, SSIM and FLIP (`a` is FLIP's
// reference). Throws InputError if the inputs are of different kinds, unreadable, of different
// sizes or (videos) have different frame counts, and Interrupted if SIGINT/SIGTERM arrives
// between frames.
Comparison compareFiles(const std::filesystem::path& a, const std::filesystem::path& b,
                        const CompareSettings& settings);

}  // namespace fluid
