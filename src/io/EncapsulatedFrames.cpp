#include "io/EncapsulatedFrames.h"

#include "core/Format.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcpixseq.h>
#include <dcmtk/dcmdata/dcpxitem.h>

#include <algorithm>
#include <map>

namespace volfocus::io {

namespace {

// Item tag and length precede every fragment (PS3.5 A.4, Table A.4-1).
constexpr std::uint64_t kItemHeaderBytes = 8;

bool itemBytes(DcmPixelSequence& sequence, unsigned long index, const Uint8*& data, Uint32& length) {
    DcmPixelItem* item = nullptr;
    if (sequence.getItem(item, index).bad() || !item) return false;
    length = item->getLength();
    Uint8* bytes = nullptr;
    if (length > 0 && (item->getUint8Array(bytes).bad() || !bytes)) return false;
    data = bytes;
    return true;
}

// Basic Offset Table entries (little-endian Uint32, PS3.5 A.4): each frame's
// first byte counted from the first fragment's item tag.
std::vector<std::uint64_t> offsetTable(DcmPixelSequence& sequence) {
    const Uint8* data = nullptr;
    Uint32 length = 0;
    std::vector<std::uint64_t> offsets;
    if (!itemBytes(sequence, 0, data, length) || length % 4 != 0) return offsets;
    for (Uint32 i = 0; i + 3 < length; i += 4) {
        offsets.push_back(static_cast<std::uint64_t>(data[i]) | static_cast<std::uint64_t>(data[i + 1]) << 8 |
                          static_cast<std::uint64_t>(data[i + 2]) << 16 |
                          static_cast<std::uint64_t>(data[i + 3]) << 24);
    }
    return offsets;
}

std::vector<FragmentRange> rangesFromStarts(const std::vector<unsigned long>& starts, unsigned long items) {
    std::vector<FragmentRange> ranges;
    for (std::size_t f = 0; f < starts.size(); ++f) {
        const unsigned long end = f + 1 < starts.size() ? starts[f + 1] : items;
        ranges.push_back({starts[f], end - starts[f]});
    }
    return ranges;
}

// The fragments the offset table points at, if it has one entry per frame
// and each entry is the start of a fragment, in increasing order.
std::vector<unsigned long> startsFromOffsets(DcmPixelSequence& sequence, int frames) {
    const std::vector<std::uint64_t> offsets = offsetTable(sequence);
    if (offsets.size() != static_cast<std::size_t>(frames)) return {};
    std::map<std::uint64_t, unsigned long> fragmentAt;
    std::uint64_t position = 0;
    for (unsigned long i = 1; i < sequence.card(); ++i) {
        DcmPixelItem* item = nullptr;
        if (sequence.getItem(item, i).bad() || !item) return {};
        fragmentAt[position] = i;
        position += kItemHeaderBytes + item->getLength();
    }
    std::vector<unsigned long> starts;
    for (const std::uint64_t offset : offsets) {
        const auto it = fragmentAt.find(offset);
        if (it == fragmentAt.end() || (!starts.empty() && it->second <= starts.back())) return {};
        starts.push_back(it->second);
    }
    return starts;
}

// ISO/IEC 15444-1 A.4.1, A.5.1: SOC then SIZ open every codestream.
std::vector<unsigned long> startsFromCodestreams(DcmPixelSequence& sequence) {
    std::vector<unsigned long> starts;
    for (unsigned long i = 1; i < sequence.card(); ++i) {
        const Uint8* data = nullptr;
        Uint32 length = 0;
        if (itemBytes(sequence, i, data, length) && length >= 4 && data[0] == 0xFF && data[1] == 0x4F &&
            data[2] == 0xFF && data[3] == 0x51)
            starts.push_back(i);
    }
    return starts;
}

}  // namespace

Result<std::vector<FragmentRange>> locateFrames(DcmPixelSequence& sequence, int frames, const std::string& fileName) {
    const unsigned long items = sequence.card();
    const unsigned long fragments = items > 0 ? items - 1 : 0;
    if (fragments == 0) return Error{format("'{}' has encapsulated pixel data without any fragment.", fileName)};
    if (frames < 1) return Error{format("'{}' declares {} frames (0028,0008).", fileName, frames)};
    if (auto starts = startsFromOffsets(sequence, frames); !starts.empty() && starts.front() == 1) {
        return rangesFromStarts(starts, items);
    }
    if (fragments == static_cast<unsigned long>(frames)) {
        std::vector<FragmentRange> ranges;
        for (unsigned long i = 1; i < items; ++i) ranges.push_back({i, 1});
        return ranges;
    }
    if (frames == 1) return std::vector<FragmentRange>{{1, fragments}};
    if (auto starts = startsFromCodestreams(sequence);
        starts.size() == static_cast<std::size_t>(frames) && starts.front() == 1) {
        return rangesFromStarts(starts, items);
    }
    return Error{format("'{}' has {} fragments of pixel data for {} frames (0028,0008), and neither its Basic "
                        "Offset Table nor the fragments themselves tell which belong to which frame.",
                        fileName, fragments, frames)};
}

Result<std::vector<std::uint8_t>> frameBytes(DcmPixelSequence& sequence, FragmentRange range,
                                             const std::string& fileName) {
    std::vector<std::uint8_t> bytes;
    for (unsigned long i = range.first; i < range.first + range.count; ++i) {
        const Uint8* data = nullptr;
        Uint32 length = 0;
        if (!itemBytes(sequence, i, data, length)) {
            return Error{format("Cannot read fragment {} of the pixel data of '{}'.", i, fileName)};
        }
        if (length > 0) bytes.insert(bytes.end(), data, data + length);
    }
    return bytes;
}

}  // namespace volfocus::io
