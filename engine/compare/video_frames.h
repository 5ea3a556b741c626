#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "engine/io/image.h"

namespace fluid {

// Decodes the best video stream of a file (MP4, MKV, ... whatever libavformat reads) frame by
// frame into 8-bit sRGB RGBA, honouring the stream's YUV matrix (BT.709, BT.601, BT.2020) and
// range (limited or full).
class VideoFrameReader {
  public:
    // Opens the file and its decoder. Throws InputError naming the path if the file is missing,
    // not a readable container or has no decodable video stream.
    explicit VideoFrameReader(const std::filesystem::path& path);
    ~VideoFrameReader();
    VideoFrameReader(const VideoFrameReader&) = delete;
    VideoFrameReader& operator=(const VideoFrameReader&) = delete;

    // Decodes the next frame into `image` (resized to the frame's size) and returns true, or
    // returns false at the end of the stream. Throws InputError for corrupt data.
    bool readFrame(ImageRgba8& image);

    int width() const;   // px, of the stream as declared by the container
    int height() const;  // px
    const std::filesystem::path& path() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

// Why libav does not read `path` as a file with a video stream ("End of file", "no video
// stream"); empty if it does, whether or not this build can decode that stream.
std::string whyNotAVideo(const std::filesystem::path& path);

}  // namespace fluid
