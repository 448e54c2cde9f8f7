#include "io/JpegImage.h"

#include "core/AtomicFile.h"
#include "core/Format.h"

// jpeglib.h needs FILE and size_t declared first.
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <jpeglib.h>
#include <memory>

namespace volfocus::io {

namespace {

// libjpeg reports fatal errors through error_exit, which must not return:
// it jumps back to the setjmp in the decoder with the message kept.
struct ErrorManager {
    jpeg_error_mgr base;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};

void onError(j_common_ptr info) {
    auto* manager = reinterpret_cast<ErrorManager*>(info->err);
    (*info->err->format_message)(info, manager->message);
    std::longjmp(manager->jump, 1);
}

void onMessage(j_common_ptr, int) {}  // warnings: the image decodes regardless

}  // namespace

Result<Image> decodeJpegGrey(std::string_view bytes, std::string_view source) {
    if (bytes.size() < 3 || static_cast<unsigned char>(bytes[0]) != 0xFF ||
        static_cast<unsigned char>(bytes[1]) != 0xD8) {
        return Error{format("'{}' is not a JPEG image: it does not start with the JPEG marker.", source)};
    }
    // Locals changed between setjmp and a longjmp are indeterminate after
    // it, so the image lives on the heap behind a pointer that never changes.
    const auto image = std::make_unique<Image>();
    jpeg_decompress_struct info;
    ErrorManager errors;
    info.err = jpeg_std_error(&errors.base);
    errors.base.error_exit = onError;
    errors.base.emit_message = onMessage;
    if (setjmp(errors.jump)) {
        jpeg_destroy_decompress(&info);
        return Error{format("'{}' is a damaged JPEG image: {}.", source, errors.message)};
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&info, TRUE);
    if (static_cast<std::size_t>(info.image_width) * info.image_height > kMaxPngPixels) {
        const auto w = info.image_width;
        const auto h = info.image_height;
        jpeg_destroy_decompress(&info);
        return Error{format("'{}' declares {} x {} pixels; at most {} pixels are read.", source, w, h, kMaxPngPixels)};
    }
    info.out_color_space = JCS_GRAYSCALE;
    jpeg_start_decompress(&info);
    image->width = static_cast<int>(info.output_width);
    image->height = static_cast<int>(info.output_height);
    image->channels = 1;
    image->pixels.resize(image->rowBytes() * static_cast<std::size_t>(image->height));
    while (info.output_scanline < info.output_height) {
        JSAMPROW row = image->row(static_cast<int>(info.output_scanline));
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return std::move(*image);
}

Result<Image> readJpegGrey(const std::filesystem::path& path) {
    VOLFOCUS_TRY(auto bytes, readFile(path, kMaxPngPixels + 65536));
    return decodeJpegGrey(bytes, path.string());
}

Result<std::string> encodeJpeg(const Image& image, int quality) {
    VOLFOCUS_TRY(validateImage(image));
    if (image.channels != 1 && image.channels != 3) {
        return Error{format("A JPEG image has 1 or 3 channels, not {}.", image.channels)};
    }
    struct Output {
        unsigned char* buffer = nullptr;
        unsigned long size = 0;
        ~Output() { std::free(buffer); }
    };
    const auto output = std::make_unique<Output>();  // see decodeJpegGrey
    jpeg_compress_struct info;
    ErrorManager errors;
    info.err = jpeg_std_error(&errors.base);
    errors.base.error_exit = onError;
    errors.base.emit_message = onMessage;
    if (setjmp(errors.jump)) {
        jpeg_destroy_compress(&info);
        return Error{format("Cannot encode a JPEG image: {}.", errors.message)};
    }
    jpeg_create_compress(&info);
    jpeg_mem_dest(&info, &output->buffer, &output->size);
    info.image_width = static_cast<JDIMENSION>(image.width);
    info.image_height = static_cast<JDIMENSION>(image.height);
    info.input_components = image.channels;
    info.in_color_space = image.channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_set_defaults(&info);
    jpeg_set_quality(&info, quality, TRUE);
    jpeg_start_compress(&info, TRUE);
    while (info.next_scanline < info.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(image.row(static_cast<int>(info.next_scanline)));
        jpeg_write_scanlines(&info, &row, 1);
    }
    jpeg_finish_compress(&info);
    jpeg_destroy_compress(&info);
    return std::string(reinterpret_cast<const char*>(output->buffer), output->size);
}

}  // namespace volfocus::io
