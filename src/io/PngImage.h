#pragma once
// 8-bit PNG files (core/Image.h): what the tests write when they look at a
// rendering, what the kiosk writes as a case thumbnail or snapshot, and what a
// numbered image set (7.2.1) is read from.

#include "core/Image.h"
#include "core/Result.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus::io {

// Refuses images whose declared size exceeds this before decoding them.
inline constexpr std::size_t kMaxPngPixels = std::size_t{1} << 28;

Result<void> validateImage(const Image& image);

// The PNG file contents of an image, and back. `source` names the data in
// error messages (normally the file name).
Result<std::string> encodePng(const Image& image);
// Decodes to `channels` (1 grey, 3 RGB, 4 RGBA; 0 keeps the file's own
// layout, palette images become RGB or RGBA); 16-bit files are reduced to
// 8 bits.
Result<Image> decodePng(std::string_view bytes, std::string_view source, int channels = 0);

// Written to a temporary name beside `path` and renamed (core/AtomicFile.h).
Result<void> writePng(const std::filesystem::path& path, const Image& image);
Result<Image> readPng(const std::filesystem::path& path, int channels = 0);

}  // namespace volfocus::io
