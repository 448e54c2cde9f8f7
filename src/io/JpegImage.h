#pragma once
// Baseline and progressive JPEG files through libjpeg(-turbo), for the
// numbered image sets of 7.2.1 (greyscale, or colour reduced to luminance).

#include "core/Result.h"
#include "io/PngImage.h"

#include <filesystem>
#include <string_view>

namespace volfocus::io {

// Decodes to one grey channel; `source` names the data in error messages.
Result<Image> decodeJpegGrey(std::string_view bytes, std::string_view source);
Result<Image> readJpegGrey(const std::filesystem::path& path);

// For tests and exports: an 8-bit grey or RGB image at `quality` (1-100).
Result<std::string> encodeJpeg(const Image& image, int quality);

}  // namespace volfocus::io
