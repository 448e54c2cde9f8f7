#pragma once
// What the fuzz targets share: the input as text, the rule that every
// rejection carries a message, and a scratch folder for parsers that read
// files.

#include "core/Result.h"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

namespace volfocus::fuzz {

inline std::string_view asText(const uint8_t* data, size_t size) { return {reinterpret_cast<const char*>(data), size}; }

// A rejection without a message would leave the user with nothing to act on.
inline void requireMessage(const Error& error) {
    if (error.message.empty()) std::abort();
}

// A per-process folder in memory (/dev/shm where there is one).
inline const std::filesystem::path& scratchDir() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path base =
            std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
        auto d = base / ("volfocus-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

inline void writeFile(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// parse(format(parse(text))) must format to the same text again: what the
// viewer writes it reads back unchanged.
template <typename Parse, typename Format>
void requireStableRoundTrip(std::string_view text, Parse parse, Format format) {
    auto first = parse(text);
    if (!first) {
        requireMessage(first.error());
        return;
    }
    const std::string written = format(*first);
    auto second = parse(written);
    if (!second || format(*second) != written) std::abort();
}

}  // namespace volfocus::fuzz
