#pragma once
// Which fragments of encapsulated Pixel Data (PS3.5 A.4) make each frame.
// The first item of the pixel sequence is the Basic Offset Table; a frame
// may span several fragments. The frames are found, in this order, from the
// offset table when it has one entry per frame, from one fragment per frame
// when the fragment count equals Number of Frames (0028,0008), from all the
// fragments when there is one frame, or from the fragments that open with a
// JPEG 2000 codestream (FF 4F FF 51) when there is one per frame.

#include "core/Result.h"

#include <cstdint>
#include <string>
#include <vector>

class DcmPixelSequence;

namespace volfocus::io {

// Items `first` to `first + count - 1` of the pixel sequence (item 0 is the
// offset table, so `first` >= 1).
struct FragmentRange {
    unsigned long first = 1;
    unsigned long count = 1;
};

// One range per frame; `fileName` names the file in error messages.
Result<std::vector<FragmentRange>> locateFrames(DcmPixelSequence& sequence, int frames, const std::string& fileName);

// The frame's bytes: its fragments one after the other.
Result<std::vector<std::uint8_t>> frameBytes(DcmPixelSequence& sequence, FragmentRange range,
                                             const std::string& fileName);

}  // namespace volfocus::io
