#pragma once
// Files are written to a temporary name beside the target, flushed to disk
// and renamed over it, so a crash or a full disk never leaves a half file.

#include "core/Result.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace volfocus {

Result<void> writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file of at most `maxBytes`; larger files are refused before
// they are read.
Result<std::string> readFile(const std::filesystem::path& path, std::size_t maxBytes);

}  // namespace volfocus
