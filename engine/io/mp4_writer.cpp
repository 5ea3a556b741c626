#include "engine/io/mp4_writer.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/io/atomic_output.h"
#include "engine/io/libav_support.h"
#include "engine/io/output_error.h"

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

namespace fluid {
namespace {

struct FormatContextDeleter {
    // Runs only for a file that is abandoned (finish() closes a finished one and checks it), and
    // the temporary is removed after it, so a failed close loses nothing.
    void operator()(AVFormatContext* context) const {
        if (context->pb != nullptr) {
            avio_closep(&context->pb);
        }
        avformat_free_context(context);
    }
};

// An exact rational for the frame rate: 30 → 30/1, 29.97 → 2997/100, so that frame i's time
// stamp i·(1/rate) and N frames' duration N/rate have no rounding drift.
AVRational frameRateRational(double fps) {
    return av_d2q(fps, 100000);
}

}  // namespace

struct Mp4Writer::Impl {
    // Declared first so it is destroyed last: libav closes the temporary before it is removed.
    PendingFile pending;
    int width;
    int height;
    AVRational frameRate{};
    std::unique_ptr<AVFormatContext, FormatContextDeleter> format;
    std::unique_ptr<AVCodecContext, CodecContextDeleter> encoder;
    AVStream* stream = nullptr;  // owned by `format`
    std::unique_ptr<AVFrame, FrameDeleter> frame;
    std::unique_ptr<AVPacket, PacketDeleter> packet;
    std::unique_ptr<SwsContext, SwsContextDeleter> converter;
    std::int64_t nextPts = 0;  // in encoder time base = 1 / frame rate, so pts = frame index
    bool finished = false;
    bool failed = false;

    Impl(std::filesystem::path path, int w, int h)
        : pending(std::move(path)), width(w), height(h) {}

    const std::filesystem::path& path() const { return pending.finalPath(); }

    [[noreturn]] void fail(const std::string& message) {
        failed = true;
        throw OutputError(path().string() + ": " + message);
    }
    void check(int result, const char* what) {
        if (result < 0) {
            fail(std::string(what) + ": " + avErrorText(result));
        }
    }

    void open(double fps, int crf, const std::string& preset);
    void drainPackets();
};

void Mp4Writer::Impl::open(double fps, int crf, const std::string& preset) {
    // libav's per-file statistics at the default level are noise on a user's terminal; errors
    // still show. A level someone set on purpose is left alone.
    if (av_log_get_level() == AV_LOG_INFO) {
        av_log_set_level(AV_LOG_ERROR);
    }
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (codec == nullptr) {
        fail("this FFmpeg build has no libx264 encoder (install libavcodec with libx264)");
    }
    frameRate = frameRateRational(fps);
    if (frameRate.num <= 0 || frameRate.den <= 0) {
        fail("frame rate " + std::to_string(fps) + " can't be represented");
    }

    // The temporary name has no .mp4 extension, so the container is named explicitly. The
    // "file:" prefix keeps a path containing ':' from being read as a protocol.
    const std::string url = "file:" + pending.temporaryPath().string();
    AVFormatContext* rawFormat = nullptr;
    check(avformat_alloc_output_context2(&rawFormat, nullptr, "mp4", url.c_str()),
          "cannot create MP4 muxer");
    format.reset(rawFormat);

    stream = avformat_new_stream(format.get(), nullptr);
    if (stream == nullptr) {
        fail("cannot create video stream");
    }
    encoder.reset(avcodec_alloc_context3(codec));
    if (!encoder) {
        fail("cannot allocate libx264 encoder");
    }
    encoder->width = width;
    encoder->height = height;
    encoder->pix_fmt = AV_PIX_FMT_YUV420P;
    encoder->time_base = av_inv_q(frameRate);
    encoder->framerate = frameRate;
    encoder->sample_aspect_ratio = AVRational{1, 1};
    encoder->color_range = AVCOL_RANGE_MPEG;
    encoder->colorspace = AVCOL_SPC_BT709;
    encoder->color_primaries = AVCOL_PRI_BT709;
    encoder->color_trc = AVCOL_TRC_BT709;
    encoder->thread_count = 0;  // x264 picks its thread count from the machine
    if ((format->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
        encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    check(av_opt_set(encoder->priv_data, "preset", preset.c_str(), 0), "cannot set x264 preset");
    check(av_opt_set_double(encoder->priv_data, "crf", crf, 0), "cannot set x264 crf");
    const int opened = avcodec_open2(encoder.get(), codec, nullptr);
    if (opened < 0) {
        fail("cannot open libx264 encoder (preset \"" + preset + "\", crf " + std::to_string(crf) +
             "): " + avErrorText(opened));
    }

    check(avcodec_parameters_from_context(stream->codecpar, encoder.get()),
          "cannot copy encoder parameters");
    stream->time_base = encoder->time_base;  // the muxer may refine it in write_header
    stream->avg_frame_rate = frameRate;

    check(avio_open(&format->pb, url.c_str(), AVIO_FLAG_WRITE), "cannot open for writing");
    AVDictionary* options = nullptr;
    // +faststart moves the index to the front so players can start before the download ends.
    check(av_dict_set(&options, "movflags", "+faststart", 0), "cannot set MP4 options");
    const int header = avformat_write_header(format.get(), &options);
    // The muxer removes the options it used; one left over was not applied.
    const int unusedOptions = av_dict_count(options);
    av_dict_free(&options);
    check(header, "cannot write MP4 header");
    if (unusedOptions != 0) fail("the MP4 muxer did not accept movflags=+faststart");

    frame.reset(av_frame_alloc());
    packet.reset(av_packet_alloc());
    if (!frame || !packet) {
        fail("out of memory allocating frame buffers");
    }
    frame->format = AV_PIX_FMT_YUV420P;
    frame->width = width;
    frame->height = height;
    check(av_frame_get_buffer(frame.get(), 0), "cannot allocate frame");

    // Full-resolution chroma input and accurate rounding: cheap next to x264, and avoids
    // colour fringes on the thin bright edges (highlights, caustics) a fluid render has.
    converter.reset(sws_getContext(
        width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
        SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP, nullptr, nullptr, nullptr));
    if (!converter) {
        fail("cannot create RGBA to yuv420p converter");
    }
    // RGB is full range by definition; the output is BT.709 limited range (16..235), matching
    // the colour tags set on the encoder above.
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    // -1 on failure, not an AVERROR code, so it gets a plain message.
    if (sws_setColorspaceDetails(converter.get(), bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0) {
        fail("cannot set the BT.709 RGBA to yuv420p conversion");
    }
}

void Mp4Writer::Impl::drainPackets() {
    for (;;) {
        const int received = avcodec_receive_packet(encoder.get(), packet.get());
        if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) {
            return;
        }
        check(received, "encoding failed");
        // Every packet is one frame at a constant rate; the last one's duration sets the
        // file's duration, so it is stated rather than left for the muxer to guess.
        packet->duration = 1;
        av_packet_rescale_ts(packet.get(), encoder->time_base, stream->time_base);
        packet->stream_index = stream->index;
        check(av_interleaved_write_frame(format.get(), packet.get()), "cannot write frame");
    }
}

Mp4Writer::Mp4Writer(std::filesystem::path path, int width, int height, double fps, int crf,
                     const std::string& preset) {
    const std::string name = path.string();
    if (width <= 0 || height <= 0) {
        throw OutputError(name + ": video size must be positive, got " + std::to_string(width) +
                          "x" + std::to_string(height));
    }
    if (width % 2 != 0 || height % 2 != 0) {
        throw OutputError(name + ": H.264 with yuv420p needs even width and height, got " +
                          std::to_string(width) + "x" + std::to_string(height));
    }
    if (!std::isfinite(fps) || fps <= 0.0) {
        throw OutputError(name + ": frame rate must be positive, got " + std::to_string(fps));
    }
    if (crf < 0 || crf > 51) {
        throw OutputError(name + ": crf must be in 0..51, got " + std::to_string(crf));
    }
    m_impl = std::make_unique<Impl>(std::move(path), width, height);
    m_impl->open(fps, crf, preset);
}

Mp4Writer::~Mp4Writer() = default;

void Mp4Writer::writeFrame(const ImageRgba8& image) {
    Impl& impl = *m_impl;
    if (impl.finished) {
        throw std::logic_error("Mp4Writer::writeFrame after finish() for " + path().string());
    }
    if (impl.failed) {
        throw OutputError(path().string() + ": cannot continue after an earlier error");
    }
    if (image.width != impl.width || image.height != impl.height ||
        image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
        throw OutputError(path().string() + ": frame " + std::to_string(impl.nextPts) + " is " +
                          std::to_string(image.width) + "x" + std::to_string(image.height) +
                          ", the video is " + std::to_string(impl.width) + "x" +
                          std::to_string(impl.height));
    }
    // The encoder may still hold a reference to the previous frame's buffers.
    impl.check(av_frame_make_writable(impl.frame.get()), "cannot reuse frame buffer");
    const std::uint8_t* source[1] = {image.pixels.data()};
    const int sourceStride[1] = {image.width * 4};
    const int rows = sws_scale(impl.converter.get(), source, sourceStride, 0, image.height,
                               impl.frame->data, impl.frame->linesize);
    if (rows != image.height) {
        impl.fail("RGBA to yuv420p conversion failed (sws_scale gave " + std::to_string(rows) +
                  " of " + std::to_string(image.height) + " rows)");
    }
    impl.frame->pts = impl.nextPts;
    impl.check(avcodec_send_frame(impl.encoder.get(), impl.frame.get()), "encoding failed");
    ++impl.nextPts;
    impl.drainPackets();
}

void Mp4Writer::finish() {
    Impl& impl = *m_impl;
    if (impl.finished) {
        return;
    }
    if (impl.failed) {
        throw OutputError(path().string() + ": cannot finish after an earlier error");
    }
    if (impl.nextPts == 0) {
        impl.fail("no frames were written");
    }
    // A null frame asks the encoder for the frames it still holds (lookahead, B-frames).
    impl.check(avcodec_send_frame(impl.encoder.get(), nullptr), "cannot flush encoder");
    impl.drainPackets();
    impl.check(av_write_trailer(impl.format.get()), "cannot finish MP4");
    impl.check(avio_closep(&impl.format->pb), "cannot close file");
    impl.pending.commit();
    impl.finished = true;
}

int Mp4Writer::framesWritten() const {
    return static_cast<int>(m_impl->nextPts);
}

const std::filesystem::path& Mp4Writer::path() const {
    return m_impl->path();
}

}  // namespace fluid
