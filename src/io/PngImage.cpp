#include "io/PngImage.h"

#include "core/AtomicFile.h"
#include "core/Format.h"

#include <png.h>

#include <cstring>

namespace volfocus::io {

namespace {

png_uint_32 formatFor(int channels) {
    switch (channels) {
    case 1: return PNG_FORMAT_GRAY;
    case 2: return PNG_FORMAT_GA;
    case 3: return PNG_FORMAT_RGB;
    case 4: return PNG_FORMAT_RGBA;
    default: return 0;
    }
}

// Frees the decoder's state on every path out.
struct PngImageGuard {
    png_image image;
    PngImageGuard() {
        std::memset(&image, 0, sizeof image);
        image.version = PNG_IMAGE_VERSION;
    }
    ~PngImageGuard() { png_image_free(&image); }
    PngImageGuard(const PngImageGuard&) = delete;
    PngImageGuard& operator=(const PngImageGuard&) = delete;
};

}  // namespace

Result<void> validateImage(const Image& image) {
    if (image.channels < 1 || image.channels > 4) {
        return Error{format("An image has {} channels; it must have 1 to 4.", image.channels)};
    }
    if (image.width < 1 || image.height < 1 ||
        static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) > kMaxPngPixels) {
        return Error{format("An image of {} x {} pixels cannot be stored; each side must be at least 1 "
                            "and the image at most {} pixels.",
                            image.width, image.height, kMaxPngPixels)};
    }
    const std::size_t expected = static_cast<std::size_t>(image.height) * image.rowBytes();
    if (image.pixels.size() != expected) {
        return Error{format("An image of {} x {} pixels with {} channels needs {} bytes but holds {}.", image.width,
                            image.height, image.channels, expected, image.pixels.size())};
    }
    return success();
}

Result<std::string> encodePng(const Image& image) {
    VOLFOCUS_TRY(validateImage(image));
    PngImageGuard guard;
    guard.image.width = static_cast<png_uint_32>(image.width);
    guard.image.height = static_cast<png_uint_32>(image.height);
    guard.image.format = formatFor(image.channels);
    png_alloc_size_t size = 0;
    const auto stride = static_cast<png_int_32>(image.rowBytes());
    if (!png_image_write_to_memory(&guard.image, nullptr, &size, 0, image.pixels.data(), stride, nullptr)) {
        return Error{format("Cannot encode a PNG image: {}.", guard.image.message)};
    }
    std::string bytes(size, '\0');
    if (!png_image_write_to_memory(&guard.image, bytes.data(), &size, 0, image.pixels.data(), stride, nullptr)) {
        return Error{format("Cannot encode a PNG image: {}.", guard.image.message)};
    }
    bytes.resize(size);
    return bytes;
}

Result<Image> decodePng(std::string_view bytes, std::string_view source, int channels) {
    if (channels < 0 || channels > 4) {
        return Error{format("Cannot decode '{}' to {} channels; use 0 to 4.", source, channels)};
    }
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (bytes.size() < sizeof kSignature || std::memcmp(bytes.data(), kSignature, sizeof kSignature) != 0) {
        return Error{format("'{}' is not a PNG image: it does not start with the PNG signature.", source)};
    }
    PngImageGuard guard;
    if (!png_image_begin_read_from_memory(&guard.image, bytes.data(), bytes.size())) {
        return Error{format("'{}' is not a readable PNG image: {}.", source, guard.image.message)};
    }
    const std::size_t pixelCount =
        static_cast<std::size_t>(guard.image.width) * static_cast<std::size_t>(guard.image.height);
    if (pixelCount > kMaxPngPixels) {
        return Error{format("'{}' declares {} x {} pixels; at most {} pixels are read.", source, guard.image.width,
                            guard.image.height, kMaxPngPixels)};
    }
    if (channels == 0) {
        channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(guard.image.format));
    }
    guard.image.format = formatFor(channels);
    Image image = Image::blank(static_cast<int>(guard.image.width), static_cast<int>(guard.image.height), channels);
    // Composite onto black when alpha is dropped, as the kiosk's background is.
    png_color background{0, 0, 0};
    if (!png_image_finish_read(&guard.image, &background, image.pixels.data(),
                               static_cast<png_int_32>(image.rowBytes()), nullptr)) {
        return Error{format("'{}' is a damaged PNG image: {}.", source, guard.image.message)};
    }
    if (PNG_IMAGE_FAILED(guard.image)) {
        return Error{format("'{}' is a damaged PNG image: {}.", source, guard.image.message)};
    }
    return image;
}

Result<void> writePng(const std::filesystem::path& path, const Image& image) {
    auto bytes = encodePng(image);
    if (!bytes) return Error{format("Cannot write '{}': {}", path.string(), bytes.error().message)};
    return writeFileAtomically(path, *bytes);
}

Result<Image> readPng(const std::filesystem::path& path, int channels) {
    // A PNG compresses at best about 1000:1; a larger file than this could
    // not decode within kMaxPngPixels anyway.
    VOLFOCUS_TRY(auto bytes, readFile(path, kMaxPngPixels * 4 + 65536));
    return decodePng(bytes, path.string(), channels);
}

}  // namespace volfocus::io
