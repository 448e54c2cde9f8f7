#include "io/VolFile.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace volfocus::io {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
constexpr std::string_view kSpace = " \t\r\n\v\f";

// The word at the start of `rest`, taken off it; like istream's >>, it may
// lie lines further on.
std::string_view takeWord(std::string_view& rest) {
    rest.remove_prefix(std::min(rest.size(), rest.find_first_not_of(kSpace)));
    const std::string_view word = rest.substr(0, rest.find_first_of(kSpace));
    rest.remove_prefix(word.size());
    return word;
}

}  // namespace

Result<VolRead> readVolFile(const fs::path& header, const VolReadOptions& options) {
    VOLFOCUS_TRY(auto text, readFile(header, kMaxHeaderBytes));
    std::string_view rest = text;
    bool readable = takeWord(rest) == "\\raw";
    long long fields[7] = {};
    for (long long& field : fields) {
        const Result<long long> number = parseWholeNumber<long long>(takeWord(rest));
        readable = readable && number.ok();
        if (number) field = *number;
    }
    const auto [headerSize, width, height, depth, channels, channelSize, endian] = fields;
    if (!readable) {
        return Error{format("'{}' is not a .vol header: it must start with '\\raw' and seven numbers "
                            "(header size, width, height, depth, channels, channel size, endianness).",
                            header.string())};
    }
    rest.remove_prefix(std::min(rest.size(), rest.find_first_not_of(kSpace)));
    std::string rawName(rest.substr(0, rest.find('\n')));
    while (!rawName.empty() && (rawName.back() == '\r' || rawName.back() == ' ')) rawName.pop_back();
    if (rawName.empty()) {
        return Error{format("'{}' names no raw data file on its second line.", header.string())};
    }
    const auto bad = [&](const std::string& what) { return Error{format("'{}' {}.", header.string(), what)}; };
    if (width < 1 || height < 1 || depth < 1 || width > kMaxVolumeDimension || height > kMaxVolumeDimension ||
        depth > kMaxVolumeDimension) {
        return bad(format("declares {} x {} x {} voxels; each side must be 1 to {}", width, height, depth,
                          kMaxVolumeDimension));
    }
    if (channels != 1) return bad(format("has {} channels; VolFocus reads single-channel volumes", channels));
    if (channelSize != 1 && channelSize != 2) {
        return bad(format("has a channel size of {} bytes; it must be 1 (8-bit) or 2 (16-bit)", channelSize));
    }
    if (endian != 0 && endian != 1) return bad(format("has endianness {}; it must be 0 (little) or 1 (big)", endian));
    if (headerSize < 0) return bad(format("has a negative header size, {}", headerSize));

    const std::size_t count =
        static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(depth);
    const std::size_t dataBytes = count * static_cast<std::size_t>(channelSize);
    if (count * sizeof(int16_t) > options.maxBytes) {
        return bad(
            format("needs {} MB; the import limit is {} MB", (count * sizeof(int16_t)) >> 20, options.maxBytes >> 20));
    }
    const fs::path raw = fs::path(rawName).is_absolute() ? fs::path(rawName) : header.parent_path() / rawName;
    std::error_code ec;
    const auto rawSize = fs::file_size(raw, ec);
    if (ec)
        return Error{format("Cannot read the raw data '{}' of '{}': {}.", raw.string(), header.string(), ec.message())};
    const auto needed = static_cast<std::uintmax_t>(headerSize) + dataBytes;
    if (rawSize < needed) {
        return Error{format("'{}' has {} bytes, but '{}' needs {} ({} header bytes and {} x {} x {} voxels of {} "
                            "bytes).",
                            raw.string(), rawSize, header.string(), needed, headerSize, width, height, depth,
                            channelSize)};
    }
    std::vector<unsigned char> bytes(dataBytes);
    std::ifstream file(raw, std::ios::binary);
    file.seekg(static_cast<std::streamoff>(headerSize));
    if (!file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(dataBytes))) {
        return Error{format("Cannot read '{}'.", raw.string())};
    }

    std::vector<std::string> warnings;
    std::vector<int16_t> voxels(count);
    std::size_t clamped = 0;
    if (channelSize == 1) {
        for (std::size_t i = 0; i < count; ++i) voxels[i] = static_cast<int16_t>(bytes[i]);
        warnings.push_back("The volume has 8-bit values (0 to 255), not Hounsfield units.");
    } else {
        const bool big = endian == 1;
        for (std::size_t i = 0; i < count; ++i) {
            const unsigned lo = bytes[2 * i + (big ? 1 : 0)];
            const unsigned hi = bytes[2 * i + (big ? 0 : 1)];
            const auto word = static_cast<std::uint16_t>(lo | (hi << 8));
            if (options.signed16) {
                voxels[i] = static_cast<int16_t>(word >= 0x8000 ? static_cast<int>(word) - 0x10000 : word);
            } else {
                clamped += word > 32767 ? 1u : 0u;
                voxels[i] = static_cast<int16_t>(std::min<unsigned>(word, 32767));
            }
        }
    }
    if (clamped > 0) {
        warnings.push_back(format("{} voxels above 32767 were clamped to 32767.", clamped));
    }
    if (!options.spacingGiven) {
        warnings.push_back("A .vol header carries no voxel spacing; 1 mm was assumed along each axis.");
    }
    warnings.push_back("A .vol header carries no patient orientation; the volume was taken as axial LPS.");
    auto volume = Volume::create(
        makeAxisAlignedGeometry({static_cast<int>(width), static_cast<int>(height), static_cast<int>(depth)},
                                options.spacingMm),
        std::move(voxels));
    if (!volume) return Error{format("'{}': {}", header.string(), volume.error().message)};
    return VolRead{std::move(volume).value(), std::move(warnings)};
}

Result<void> writeVolFile(const fs::path& header, const Volume& volume, const VolWriteOptions& options) {
    if (options.channelSize != 1 && options.channelSize != 2) {
        return Error{format("A .vol channel size of {} bytes cannot be written; use 1 or 2.", options.channelSize)};
    }
    const auto voxels = volume.voxels();
    std::string raw(voxels.size() * static_cast<std::size_t>(options.channelSize), '\0');
    if (options.channelSize == 1) {
        const double lo = volume.huRange().min;
        const double span = std::max(1.0, static_cast<double>(volume.huRange().max) - lo);
        for (std::size_t i = 0; i < voxels.size(); ++i) {
            raw[i] = static_cast<char>(static_cast<unsigned char>(std::lround((voxels[i] - lo) / span * 255.0)));
        }
    } else {
        for (std::size_t i = 0; i < voxels.size(); ++i) {
            const auto word = static_cast<std::uint16_t>(voxels[i]);
            const auto lo = static_cast<char>(word & 0xFF);
            const auto hi = static_cast<char>(word >> 8);
            raw[2 * i] = options.bigEndian ? hi : lo;
            raw[2 * i + 1] = options.bigEndian ? lo : hi;
        }
    }
    fs::path rawPath = header;
    rawPath.replace_extension(".raw");
    VOLFOCUS_TRY(writeFileAtomically(rawPath, raw));
    const glm::ivec3 n = volume.dimensions();
    const std::string text = format("\\raw 0 {} {} {} 1 {} {}\n{}\n", n.x, n.y, n.z, options.channelSize,
                                    options.channelSize == 2 && options.bigEndian ? 1 : 0, rawPath.filename().string());
    return writeFileAtomically(header, text);
}

}  // namespace volfocus::io
