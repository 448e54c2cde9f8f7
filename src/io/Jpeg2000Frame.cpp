#include "io/Jpeg2000Frame.h"

#include "core/Format.h"
#include "core/Volume.h"

#include <openjpeg.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>

namespace volfocus::io {

namespace {

// ISO/IEC 15444-1 A.4.1 and A.5.1: a codestream opens with SOC and SIZ.
constexpr std::uint8_t kCodestreamStart[] = {0xFF, 0x4F, 0xFF, 0x51};
// ISO/IEC 15444-1 I.5.1: the JP2 signature box.
constexpr std::uint8_t kJp2Signature[] = {0x00, 0x00, 0x00, 0x0C, 0x6A, 0x50, 0x20, 0x20, 0x0D, 0x0A, 0x87, 0x0A};

bool startsWith(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> prefix) {
    return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
}

std::optional<OPJ_CODEC_FORMAT> codecFor(std::span<const std::uint8_t> bytes) {
    if (startsWith(bytes, kCodestreamStart)) return OPJ_CODEC_J2K;
    if (startsWith(bytes, kJp2Signature)) return OPJ_CODEC_JP2;
    return std::nullopt;
}

std::string firstBytes(std::span<const std::uint8_t> bytes) {
    if (bytes.empty()) return "nothing (the frame is empty)";
    static constexpr char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (std::size_t i = 0; i < bytes.size() && i < 4; ++i) {
        if (i) out += ' ';
        out += kHex[bytes[i] >> 4];
        out += kHex[bytes[i] & 0x0F];
    }
    return out;
}

// OpenJPEG reads through callbacks; these serve it the frame in memory and
// never move outside it.
struct MemoryStream {
    std::span<const std::uint8_t> bytes;
    std::size_t position = 0;
};

OPJ_SIZE_T readBytes(void* buffer, OPJ_SIZE_T count, void* user) {
    auto& s = *static_cast<MemoryStream*>(user);
    const std::size_t left = s.bytes.size() - s.position;
    if (left == 0) return static_cast<OPJ_SIZE_T>(-1);  // OpenJPEG's end of stream
    const std::size_t n = std::min<std::size_t>(count, left);
    std::memcpy(buffer, s.bytes.data() + s.position, n);
    s.position += n;
    return n;
}

OPJ_OFF_T skipBytes(OPJ_OFF_T count, void* user) {
    auto& s = *static_cast<MemoryStream*>(user);
    const std::size_t left = s.bytes.size() - s.position;
    if (count < 0 || (count > 0 && left == 0)) return -1;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(count), left);
    s.position += n;
    return static_cast<OPJ_OFF_T>(n);
}

OPJ_BOOL seekTo(OPJ_OFF_T offset, void* user) {
    auto& s = *static_cast<MemoryStream*>(user);
    if (offset < 0 || static_cast<std::uint64_t>(offset) > s.bytes.size()) return OPJ_FALSE;
    s.position = static_cast<std::size_t>(offset);
    return OPJ_TRUE;
}

// OpenJPEG's errors and warnings, kept for the sentence that says why a
// frame was refused.
void collectMessage(const char* message, void* user) {
    auto& log = *static_cast<std::string*>(user);
    std::string text = message ? message : "";
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '.')) text.pop_back();
    if (text.empty()) return;
    log += log.empty() ? text : "; " + text;
}

struct CodecDeleter {
    void operator()(opj_codec_t* codec) const { opj_destroy_codec(codec); }
};
struct StreamDeleter {
    void operator()(opj_stream_t* stream) const { opj_stream_destroy(stream); }
};
struct ImageDeleter {
    void operator()(opj_image_t* image) const { opj_image_destroy(image); }
};
using Codec = std::unique_ptr<opj_codec_t, CodecDeleter>;
using Stream = std::unique_ptr<opj_stream_t, StreamDeleter>;
using Image = std::unique_ptr<opj_image_t, ImageDeleter>;

std::string because(const std::string& log) { return log.empty() ? "" : format(" (OpenJPEG: {})", log); }

Error componentError(const std::string& name, std::uint64_t components) {
    return Error{format("'{}' holds a JPEG 2000 image with {} components; a greyscale frame has one, as "
                        "(0028,0002) Samples per Pixel says.",
                        name, components)};
}

Error sizeError(const std::string& name, std::uint64_t columns, std::uint64_t rows, const DicomPixelFormat& fmt) {
    return Error{format("'{}' is a JPEG 2000 image of {} x {} pixels but (0028,0011) Columns and (0028,0010) Rows "
                        "say {} x {}.",
                        name, columns, rows, fmt.columns, fmt.rows)};
}

std::uint64_t bigEndian(std::span<const std::uint8_t> bytes, std::size_t at, int count) {
    std::uint64_t v = 0;
    for (int i = 0; i < count; ++i) v = v << 8 | bytes[at + static_cast<std::size_t>(i)];
    return v;
}

// Where the codestream starts: at once, or in a JP2 file inside its
// Contiguous Codestream box 'jp2c' (ISO/IEC 15444-1 I.4, I.5.4).
std::span<const std::uint8_t> codestreamOf(std::span<const std::uint8_t> bytes) {
    if (startsWith(bytes, kCodestreamStart)) return bytes;
    std::size_t at = 0;
    while (at + 8 <= bytes.size()) {
        std::uint64_t length = bigEndian(bytes, at, 4);
        std::size_t header = 8;
        if (length == 1 && at + 16 <= bytes.size()) {
            length = bigEndian(bytes, at + 8, 8);
            header = 16;
        }
        if (bigEndian(bytes, at + 4, 4) == 0x6A703263) return bytes.subspan(at + header);  // 'jp2c'
        if (length < header || length > bytes.size() - at) break;
        at += static_cast<std::size_t>(length);
    }
    return {};
}

// The SIZ marker segment (ISO/IEC 15444-1 A.5.1) read before OpenJPEG
// parses the header, which allocates per tile: the image must be the size
// the header declares, with one component, and tiles of about 32 x 32
// pixels or more, so that a few bytes cannot make it allocate for
// millions of tiles. A short or odd SIZ is left to OpenJPEG to refuse.
Result<void> checkSiz(std::span<const std::uint8_t> bytes, const DicomPixelFormat& fmt, const std::string& name) {
    const std::span<const std::uint8_t> c = codestreamOf(bytes);
    if (c.size() < 42 || !startsWith(c, kCodestreamStart)) return success();
    const std::uint64_t x = bigEndian(c, 8, 4), y = bigEndian(c, 12, 4), x0 = bigEndian(c, 16, 4),
                        y0 = bigEndian(c, 20, 4), tileX = bigEndian(c, 24, 4), tileY = bigEndian(c, 28, 4),
                        tileX0 = bigEndian(c, 32, 4), tileY0 = bigEndian(c, 36, 4), components = bigEndian(c, 40, 2);
    if (x <= x0 || y <= y0 || tileX == 0 || tileY == 0 || tileX0 > x0 || tileY0 > y0) return success();
    if (x - x0 != static_cast<std::uint64_t>(fmt.columns) || y - y0 != static_cast<std::uint64_t>(fmt.rows)) {
        return sizeError(name, x - x0, y - y0, fmt);
    }
    if (components != 1) return componentError(name, components);
    const std::uint64_t tiles = ((x - tileX0 + tileX - 1) / tileX) * ((y - tileY0 + tileY - 1) / tileY);
    // Tiles of 32 x 32 pixels, and one more row and column for the offsets.
    const std::uint64_t allowed =
        (static_cast<std::uint64_t>(fmt.columns) / 32 + 2) * (static_cast<std::uint64_t>(fmt.rows) / 32 + 2);
    if (tiles > allowed) {
        return Error{format("'{}' holds a JPEG 2000 frame of {} x {} pixels cut into {} tiles of {} x {}; VolFocus "
                            "refuses tiles smaller than 32 x 32 pixels.",
                            name, fmt.columns, fmt.rows, tiles, tileX, tileY)};
    }
    return success();
}

// The codestream's SIZ against the DICOM header, before anything is decoded:
// this bounds what OpenJPEG allocates by the size the header declares.
Result<void> checkHeader(const opj_image_t& image, const DicomPixelFormat& fmt, const std::string& name) {
    if (image.numcomps != 1) return componentError(name, image.numcomps);
    const opj_image_comp_t& c = image.comps[0];
    const std::uint64_t columns = image.x1 - std::min(image.x0, image.x1);
    const std::uint64_t rows = image.y1 - std::min(image.y0, image.y1);
    if (c.dx != 1 || c.dy != 1) {
        return Error{format("'{}' holds a JPEG 2000 image subsampled by {} x {}; a CT frame has one sample per "
                            "pixel.",
                            name, c.dx, c.dy)};
    }
    if (columns != static_cast<std::uint64_t>(fmt.columns) || rows != static_cast<std::uint64_t>(fmt.rows)) {
        return sizeError(name, columns, rows, fmt);
    }
    if (c.prec < 1 || c.prec > static_cast<OPJ_UINT32>(fmt.bitsAllocated)) {
        return Error{format("'{}' holds JPEG 2000 samples of {} bits, which do not fit the {} bits allocated "
                            "(0028,0100).",
                            name, c.prec, fmt.bitsAllocated)};
    }
    const bool isSigned = fmt.pixelRepresentation == 1;
    if ((c.sgnd != 0) != isSigned) {
        return Error{format("'{}' holds {} JPEG 2000 samples but (0028,0103) Pixel Representation is {} ({}).", name,
                            c.sgnd ? "signed" : "unsigned", fmt.pixelRepresentation,
                            isSigned ? "two's complement" : "unsigned")};
    }
    return success();
}

// Decoded samples as stored words. A codestream may declare more precision
// than Bits Stored (0028,0101) (GDCM writes 16 for 12-bit CT, as in
// ../shared/data/dicom/ts/9.dcm); that is accepted as long as every value
// fits Bits Stored, since masking a value that does not would change it.
Result<std::vector<std::uint16_t>> storedWords(const opj_image_t& image, const DicomPixelFormat& fmt,
                                               const std::string& name) {
    const opj_image_comp_t& c = image.comps[0];
    const std::size_t pixels = static_cast<std::size_t>(fmt.rows) * static_cast<std::size_t>(fmt.columns);
    if (!c.data || c.w != static_cast<OPJ_UINT32>(fmt.columns) || c.h != static_cast<OPJ_UINT32>(fmt.rows)) {
        return Error{format("'{}' holds a JPEG 2000 frame that decoded to {} x {} samples instead of {} x {}.", name,
                            c.w, c.h, fmt.columns, fmt.rows)};
    }
    const bool isSigned = fmt.pixelRepresentation == 1;
    const long low = isSigned ? -(1L << (fmt.bitsStored - 1)) : 0;
    const long high = isSigned ? (1L << (fmt.bitsStored - 1)) - 1 : (1L << fmt.bitsStored) - 1;
    const std::uint32_t mask = (1u << fmt.bitsStored) - 1u;
    // (0028,0102) High Bit: the stored bits end there (PS3.5 8.1.1).
    const int shift = fmt.highBit + 1 - fmt.bitsStored;
    std::vector<std::uint16_t> words(pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
        const long v = c.data[p];
        if (v < low || v > high) {
            return Error{format("'{}' holds a JPEG 2000 value of {} at column {}, row {}, outside the {} to {} "
                                "that (0028,0101) Bits Stored = {} allows.",
                                name, v, p % static_cast<std::size_t>(fmt.columns),
                                p / static_cast<std::size_t>(fmt.columns), low, high, fmt.bitsStored)};
        }
        words[p] = static_cast<std::uint16_t>((static_cast<std::uint32_t>(v) & mask) << shift);
    }
    return words;
}

Result<void> checkFormat(const DicomPixelFormat& fmt, const std::string& name) {
    if (fmt.rows < 1 || fmt.columns < 1 || fmt.rows > kMaxVolumeDimension || fmt.columns > kMaxVolumeDimension ||
        (fmt.bitsAllocated != 8 && fmt.bitsAllocated != 16) || fmt.bitsStored < 1 ||
        fmt.bitsStored > fmt.bitsAllocated || fmt.highBit < fmt.bitsStored - 1 || fmt.highBit >= fmt.bitsAllocated) {
        return Error{format("'{}' declares {} x {} pixels of {} bits stored in {} (high bit {}), which no JPEG 2000 "
                            "frame is decoded into.",
                            name, fmt.columns, fmt.rows, fmt.bitsStored, fmt.bitsAllocated, fmt.highBit)};
    }
    return success();
}

}  // namespace

Result<std::vector<std::uint16_t>> decodeJpeg2000Frame(std::span<const std::uint8_t> codestream,
                                                       const DicomPixelFormat& format, const std::string& fileName) {
    VOLFOCUS_TRY(checkFormat(format, fileName));
    const auto kind = codecFor(codestream);
    if (!kind) {
        return Error{volfocus::format("'{}' holds a frame that is not JPEG 2000: it starts with {}, not the "
                                      "codestream markers FF 4F FF 51 or a JP2 signature.",
                                      fileName, firstBytes(codestream))};
    }
    VOLFOCUS_TRY(checkSiz(codestream, format, fileName));
    MemoryStream memory{codestream};
    Stream stream(opj_stream_create(OPJ_J2K_STREAM_CHUNK_SIZE, OPJ_TRUE));
    Codec codec(opj_create_decompress(*kind));
    if (!stream || !codec) return Error{volfocus::format("OpenJPEG cannot start decoding '{}'.", fileName)};
    opj_stream_set_user_data(stream.get(), &memory, nullptr);
    opj_stream_set_user_data_length(stream.get(), codestream.size());
    opj_stream_set_read_function(stream.get(), readBytes);
    opj_stream_set_skip_function(stream.get(), skipBytes);
    opj_stream_set_seek_function(stream.get(), seekTo);
    std::string log;
    opj_set_error_handler(codec.get(), collectMessage, &log);
    opj_set_warning_handler(codec.get(), collectMessage, &log);
    opj_dparameters_t parameters;
    opj_set_default_decoder_parameters(&parameters);
    if (!opj_setup_decoder(codec.get(), &parameters)) {
        return Error{volfocus::format("OpenJPEG cannot start decoding '{}'{}.", fileName, because(log))};
    }
    opj_image_t* header = nullptr;
    const bool read = opj_read_header(stream.get(), codec.get(), &header);
    Image image(header);
    if (!read || !image) {
        return Error{
            volfocus::format("'{}' holds a JPEG 2000 frame whose header cannot be read{}.", fileName, because(log))};
    }
    VOLFOCUS_TRY(checkHeader(*image, format, fileName));
    if (!opj_decode(codec.get(), stream.get(), image.get()) || !opj_end_decompress(codec.get(), stream.get())) {
        return Error{
            volfocus::format("'{}' holds a JPEG 2000 frame that is truncated or damaged{}.", fileName, because(log))};
    }
    return storedWords(*image, format, fileName);
}

}  // namespace volfocus::io
