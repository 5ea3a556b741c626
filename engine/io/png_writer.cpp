#include "engine/io/png_writer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include "engine/io/atomic_output.h"
#include "engine/io/input_file.h"
#include "engine/io/output_error.h"

// stb is compiled here only, with static linkage, so another module embedding stb can't clash at
// link time. Its own code is not warning-clean under our flags.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace fluid {
namespace {

struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

void appendToFile(void* context, void* data, int size) {
    // A short write sets the stream's error flag, which writePng checks before committing.
    std::fwrite(data, 1, static_cast<std::size_t>(size), static_cast<std::FILE*>(context));
}

}  // namespace

void writePng(const std::filesystem::path& path, const ImageRgba8& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
        throw std::invalid_argument(path.string() + ": image is " + std::to_string(image.width) +
                                    "x" + std::to_string(image.height) + " with " +
                                    std::to_string(image.pixels.size()) + " bytes");
    }
    PendingFile pending(path);
    // The file is opened here rather than by stb so that open and write errors have an errno.
    FilePtr file(std::fopen(pending.temporaryPath().c_str(), "wb"));
    if (!file) {
        throw OutputError(path.string() + ": cannot open for writing: " + std::strerror(errno));
    }
    const int ok = stbi_write_png_to_func(appendToFile, file.get(), image.width, image.height, 4,
                                          image.pixels.data(), image.width * 4);
    if (!ok) {
        throw OutputError(path.string() + ": PNG encoding failed");
    }
    const bool writeFailed = std::ferror(file.get()) != 0;
    const int savedErrno = errno;
    if (std::fclose(file.release()) != 0 || writeFailed) {
        throw OutputError(path.string() +
                          ": write failed: " + std::strerror(writeFailed ? savedErrno : errno));
    }
    pending.commit();
}

namespace {

// stb's failure reason, fit for a one-line message. For an unknown PNG chunk it quotes the
// chunk type, raw bytes of a corrupt file, which are escaped here; a file truncated after a
// chunk reads as a chunk type of zero bytes, which leaves the reason empty.
std::string printableReason(const char* reason) {
    std::string text;
    for (const char* c = reason != nullptr ? reason : ""; *c != '\0'; ++c) {
        const auto byte = static_cast<unsigned char>(*c);
        if (byte >= 0x20 && byte < 0x7f) {
            text += *c;
        } else {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
            text += escaped;
        }
    }
    return text.empty() ? "truncated or corrupt" : text;
}

// stb decodes both formats; `format` names the one the file announces in the message.
ImageRgba8 decodeImage(const std::filesystem::path& path, const char* format) {
    int width = 0;
    int height = 0;
    int channelsInFile = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> data(
        stbi_load(path.c_str(), &width, &height, &channelsInFile, 4), stbi_image_free);
    if (!data) {
        throw InputError(path.string() + ": not a readable " + format + " (" +
                         printableReason(stbi_failure_reason()) + ")");
    }
    ImageRgba8 image;
    image.resize(width, height);
    std::memcpy(image.pixels.data(), data.get(), image.pixels.size());
    return image;
}

enum class ImageSignature { Png, Jpeg, Other };

// The format a file's first bytes announce, so that messages name the decoder that failed (stb
// tries each and reports whichever failed last).
ImageSignature signatureOf(const std::filesystem::path& path) {
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static constexpr unsigned char kJpeg[3] = {0xff, 0xd8, 0xff};  // SOI, then a marker
    unsigned char head[8] = {};
    FilePtr file(std::fopen(path.c_str(), "rb"));
    if (!file)
        throw InputError(path.string() + ": cannot open for reading: " + std::strerror(errno));
    const std::size_t length = std::fread(head, 1, sizeof head, file.get());
    if (length == sizeof kPng && std::memcmp(head, kPng, sizeof kPng) == 0)
        return ImageSignature::Png;
    if (length >= sizeof kJpeg && std::memcmp(head, kJpeg, sizeof kJpeg) == 0)
        return ImageSignature::Jpeg;
    return ImageSignature::Other;
}

}  // namespace

ImageRgba8 readPng(const std::filesystem::path& path) {
    requireInputFile(path, "file");
    // stb also decodes JPEG; a regression comparison must not take a lossy file unnoticed.
    if (signatureOf(path) != ImageSignature::Png)
        throw InputError(path.string() + ": not a readable PNG (no PNG signature)");
    return decodeImage(path, "PNG");
}

ImageRgba8 readPngOrJpeg(const std::filesystem::path& path) {
    requireInputFile(path, "texture file");
    switch (signatureOf(path)) {
        case ImageSignature::Png:
            return decodeImage(path, "PNG");
        case ImageSignature::Jpeg:
            return decodeImage(path, "JPEG");
        case ImageSignature::Other:
            break;
    }
    throw InputError(path.string() +
                     ": not a PNG or JPEG image (it starts with neither one's signature)");
}

std::filesystem::path framePath(const std::filesystem::path& dir, int index) {
    if (index < 0) {
        throw std::invalid_argument("framePath: negative frame index " + std::to_string(index));
    }
    if (!dir.empty()) {
        std::error_code error;
        std::filesystem::create_directories(dir, error);
        if (error) {
            throw OutputError(dir.string() + ": cannot create directory: " + error.message());
        }
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", index);
    return dir / name;
}

}  // namespace fluid
