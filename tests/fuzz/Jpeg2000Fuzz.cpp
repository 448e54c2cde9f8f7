// One JPEG 2000 frame through io/Jpeg2000Frame.h and the real OpenJPEG, the
// bytes as the importer hands them over from a fragment. Each input is
// decoded against a few DICOM headers: the one its own SIZ marker describes
// (so that most inputs get past the size check into the decoder) and two
// fixed ones chosen by its first bytes. Any input gives exactly the words
// the header declares, each within Bits Allocated, or an error with a
// message.

#include "FuzzSupport.h"
#include "io/Jpeg2000Frame.h"

#include <algorithm>
#include <span>

namespace {

using volfocus::io::DicomPixelFormat;

std::uint32_t bigEndian32(const uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
           static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}

DicomPixelFormat pixelFormat(int columns, int rows, int bitsStored, bool isSigned) {
    DicomPixelFormat f;
    f.columns = columns;
    f.rows = rows;
    f.bitsStored = bitsStored;
    f.bitsAllocated = bitsStored > 8 ? 16 : 8;
    f.highBit = bitsStored - 1;
    f.pixelRepresentation = isSigned ? 1 : 0;
    return f;
}

// ISO/IEC 15444-1 A.5.1: after SOC, SIZ, Lsiz and Rsiz come Xsiz, Ysiz,
// XOsiz, YOsiz (bytes 8 to 23) and, after the tiles and Csiz, Ssiz of the
// first component at byte 42 (sign bit, precision - 1). Sides are capped
// at 1024 so that a few bytes cannot make each run decode a huge image.
DicomPixelFormat declaredBySiz(const uint8_t* data, size_t size) {
    if (size < 43) return pixelFormat(64, 64, 16, true);
    const std::uint32_t x = bigEndian32(data + 8), y = bigEndian32(data + 12);
    const std::uint32_t x0 = bigEndian32(data + 16), y0 = bigEndian32(data + 20);
    const auto side = [](std::uint32_t end, std::uint32_t origin) {
        const std::uint32_t n = end > origin ? end - origin : 0;
        return n >= 1 && n <= 1024 ? static_cast<int>(n) : 64;
    };
    const int precision = std::clamp((data[42] & 0x7F) + 1, 1, 16);
    return pixelFormat(side(x, x0), side(y, y0), precision, (data[42] & 0x80) != 0);
}

void decodeAs(std::span<const std::uint8_t> bytes, const DicomPixelFormat& format) {
    const auto words = volfocus::io::decodeJpeg2000Frame(bytes, format, "fuzz.j2k");
    if (!words) {
        volfocus::fuzz::requireMessage(words.error());
        return;
    }
    if (words->size() != static_cast<std::size_t>(format.rows) * static_cast<std::size_t>(format.columns)) std::abort();
    const std::uint32_t limit = 1u << format.bitsAllocated;
    if (std::any_of(words->begin(), words->end(), [&](std::uint16_t w) { return w >= limit; })) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    const DicomPixelFormat siz = declaredBySiz(data, size);
    decodeAs(bytes, siz);
    const std::uint8_t choice = size > 4 ? data[4] : 0;
    decodeAs(bytes, pixelFormat(siz.columns, siz.rows, (choice & 1) ? 12 : 8, (choice & 2) != 0));
    decodeAs(bytes, pixelFormat(siz.rows, siz.columns, 16, (choice & 4) != 0));
    return 0;
}
