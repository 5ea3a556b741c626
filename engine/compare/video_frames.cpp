#include "engine/compare/video_frames.h"

#include <cctype>
#include <string>

#include "engine/io/input_file.h"
#include "engine/io/libav_support.h"
#include "engine/io/output_error.h"

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
}

namespace fluid {
namespace {

struct FormatContextDeleter {
    void operator()(AVFormatContext* context) const { avformat_close_input(&context); }
};
using FormatContextPtr = std::unique_ptr<AVFormatContext, FormatContextDeleter>;

// Opens the container and quiets libav: on a damaged file it logs a dozen "[h264 @ 0x...]"
// lines before we can say, in one line, what failed, some of them as fatal (mjpeg's "No JPEG
// data found in image"). A level someone set on purpose is left alone. Returns libav's error
// code.
int openContainer(const std::filesystem::path& path, FormatContextPtr& format) {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_QUIET);
    // The "file:" prefix keeps a path containing ':' from being read as a protocol.
    const std::string url = "file:" + path.string();
    AVFormatContext* rawFormat = nullptr;
    const int opened = avformat_open_input(&rawFormat, url.c_str(), nullptr, nullptr);
    format.reset(rawFormat);
    return opened;
}

// swscale's name for the frame's YUV matrix. Unspecified streams get the usual guess: BT.709
// for HD sizes, BT.601 below.
int swsColourspace(const AVFrame& frame) {
    switch (frame.colorspace) {
        case AVCOL_SPC_BT709:
            return SWS_CS_ITU709;
        case AVCOL_SPC_BT470BG:
        case AVCOL_SPC_SMPTE170M:
            return SWS_CS_ITU601;
        case AVCOL_SPC_SMPTE240M:
            return SWS_CS_SMPTE240M;
        case AVCOL_SPC_BT2020_NCL:
        case AVCOL_SPC_BT2020_CL:
            return SWS_CS_BT2020;
        default:
            return frame.height >= 720 ? SWS_CS_ITU709 : SWS_CS_ITU601;
    }
}

bool isFullRange(const AVFrame& frame) {
    const auto format = static_cast<AVPixelFormat>(frame.format);
    return frame.color_range == AVCOL_RANGE_JPEG || format == AV_PIX_FMT_YUVJ420P ||
           format == AV_PIX_FMT_YUVJ422P || format == AV_PIX_FMT_YUVJ444P;
}

}  // namespace

struct VideoFrameReader::Impl {
    std::filesystem::path path;
    std::unique_ptr<AVFormatContext, FormatContextDeleter> format;
    std::unique_ptr<AVCodecContext, CodecContextDeleter> decoder;
    std::unique_ptr<AVFrame, FrameDeleter> frame;
    std::unique_ptr<AVPacket, PacketDeleter> packet;
    std::unique_ptr<SwsContext, SwsContextDeleter> converter;
    int streamIndex = -1;
    bool flushing = false;  // the demuxer is exhausted and the decoder has been told so
    bool finished = false;

    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(path.string() + ": " + message);
    }
    void check(int result, const char* what) const {
        if (result < 0) fail(std::string(what) + ": " + avErrorText(result));
    }

    // Sends the next packet of our stream to the decoder, or the end-of-stream flush.
    void feedDecoder() {
        for (;;) {
            const int read = av_read_frame(format.get(), packet.get());
            if (read == AVERROR_EOF) {
                check(avcodec_send_packet(decoder.get(), nullptr), "cannot flush the decoder");
                flushing = true;
                return;
            }
            check(read, "cannot read the next packet (truncated or corrupt file?)");
            const bool ours = packet->stream_index == streamIndex;
            const int sent = ours ? avcodec_send_packet(decoder.get(), packet.get()) : 0;
            av_packet_unref(packet.get());
            check(sent, "cannot decode a video packet (corrupt file?)");
            if (ours) return;
        }
    }

    void convert(ImageRgba8& image) {
        const AVFrame& f = *frame;
        const auto sourceFormat = static_cast<AVPixelFormat>(f.format);
        converter.reset(sws_getCachedContext(converter.release(), f.width, f.height, sourceFormat,
                                             f.width, f.height, AV_PIX_FMT_RGBA,
                                             SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT,
                                             nullptr, nullptr, nullptr));
        if (!converter) {
            const char* name = av_get_pix_fmt_name(sourceFormat);
            fail(std::string("cannot convert frames of pixel format ") +
                 (name != nullptr ? name : "unknown") + " to RGBA");
        }
        const int* matrix = sws_getCoefficients(swsColourspace(f));
        const int* rgbMatrix = sws_getCoefficients(SWS_CS_DEFAULT);
        // sws_setColorspaceDetails returns -1 for formats whose matrix it cannot change, e.g.
        // RGB sources, which need none; only YUV sources are checked.
        const int details = sws_setColorspaceDetails(
            converter.get(), matrix, isFullRange(f) ? 1 : 0, rgbMatrix, 1, 0, 1 << 16, 1 << 16);
        const AVPixFmtDescriptor* descriptor = av_pix_fmt_desc_get(sourceFormat);
        const bool isRgb = descriptor != nullptr && (descriptor->flags & AV_PIX_FMT_FLAG_RGB) != 0;
        if (details < 0 && !isRgb) fail("cannot set the YUV to RGB conversion");

        image.resize(f.width, f.height);
        std::uint8_t* destination[4] = {image.pixels.data(), nullptr, nullptr, nullptr};
        const int destinationStride[4] = {4 * f.width, 0, 0, 0};
        const int rows = sws_scale(converter.get(), f.data, f.linesize, 0, f.height, destination,
                                   destinationStride);
        if (rows != f.height) {
            fail("cannot convert a decoded frame to RGBA (sws_scale gave " + std::to_string(rows) +
                 " of " + std::to_string(f.height) + " rows)");
        }
    }
};

VideoFrameReader::VideoFrameReader(const std::filesystem::path& path)
    : m_impl(std::make_unique<Impl>()) {
    Impl& impl = *m_impl;
    impl.path = path;
    requireInputFile(path, "video file");

    const int opened = openContainer(path, impl.format);
    if (opened < 0) impl.fail("not a readable video file (" + avErrorText(opened) + ")");
    impl.check(avformat_find_stream_info(impl.format.get(), nullptr),
               "cannot read the stream information");

    const AVCodec* codec = nullptr;
    const int stream =
        av_find_best_stream(impl.format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (stream == AVERROR_STREAM_NOT_FOUND) impl.fail("has no video stream");
    if (stream == AVERROR_DECODER_NOT_FOUND || codec == nullptr) {
        impl.fail("no decoder for its video stream");
    }
    impl.check(stream, "cannot select the video stream");
    impl.streamIndex = stream;

    impl.decoder.reset(avcodec_alloc_context3(codec));
    if (!impl.decoder) impl.fail("cannot allocate a decoder");
    impl.check(
        avcodec_parameters_to_context(impl.decoder.get(), impl.format->streams[stream]->codecpar),
        "cannot configure the decoder");
    impl.check(avcodec_open2(impl.decoder.get(), codec, nullptr), "cannot open the decoder");
    if (impl.decoder->width <= 0 || impl.decoder->height <= 0) {
        impl.fail("video stream has no frame size");
    }

    impl.frame.reset(av_frame_alloc());
    impl.packet.reset(av_packet_alloc());
    if (!impl.frame || !impl.packet) impl.fail("out of memory");
}

VideoFrameReader::~VideoFrameReader() = default;

namespace {

std::string upperCase(std::string text) {
    for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return text;
}

// The image format of libav's still-image demuxers ("JPEG" for "jpeg_pipe", "BMP" for
// "bmp_pipe"), "" for a container of moving pictures. libav reads a still image as a video of one
// frame.
std::string stillImageFormat(const AVInputFormat& format) {
    const std::string name = format.name;
    const std::string suffix = "_pipe";
    if (name.size() <= suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
        return "";
    return upperCase(name.substr(0, name.size() - suffix.size()));
}

// "a JPEG image; compare takes …", "an EXR image; …".
std::string notPng(const std::string& format) {
    const bool vowel = !format.empty() && std::string("AEIOU").find(format[0]) != std::string::npos;
    return (vowel ? "an " : "a ") + format + " image; compare takes PNG images, which are lossless";
}

}  // namespace

std::string whyNotAVideo(const std::filesystem::path& path) {
    FormatContextPtr format;
    const int opened = openContainer(path, format);
    if (opened < 0) return avErrorText(opened);
    const std::string image = stillImageFormat(*format->iformat);
    if (!image.empty()) return notPng(image);
    // Some containers (MPEG-TS) declare their streams only in the packets.
    const int probed = avformat_find_stream_info(format.get(), nullptr);
    // libav's image2 demuxer reads the formats it knows by the file name only (TGA), and is its
    // fallback for any file named as an image (.png, .jpg): an image only where a frame decoded,
    // giving the stream a size.
    if (std::string(format->iformat->name) == "image2") {
        const AVCodecParameters* still =
            format->nb_streams > 0 ? format->streams[0]->codecpar : nullptr;
        if (probed < 0 || still == nullptr || still->width <= 0)
            return "no image or video format found in its content; only its name is an image's";
        return notPng(upperCase(avcodec_get_name(still->codec_id)));
    }
    if (probed < 0) return avErrorText(probed);
    const int stream = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    return stream >= 0 ? "" : "no video stream";
}

bool VideoFrameReader::readFrame(ImageRgba8& image) {
    Impl& impl = *m_impl;
    while (!impl.finished) {
        const int received = avcodec_receive_frame(impl.decoder.get(), impl.frame.get());
        if (received == 0) {
            impl.convert(image);
            av_frame_unref(impl.frame.get());
            return true;
        }
        if (received == AVERROR_EOF) {
            impl.finished = true;
        } else if (received == AVERROR(EAGAIN)) {
            // After the flush the decoder owes either frames or EOF; wanting input then is its
            // fault, not the file's.
            if (impl.flushing) impl.fail("the decoder asked for input after the end of stream");
            impl.feedDecoder();
        } else {
            impl.check(received, "cannot decode a video frame (corrupt file?)");
        }
    }
    return false;
}

int VideoFrameReader::width() const {
    return m_impl->decoder->width;
}
int VideoFrameReader::height() const {
    return m_impl->decoder->height;
}
const std::filesystem::path& VideoFrameReader::path() const {
    return m_impl->path;
}

}  // namespace fluid
