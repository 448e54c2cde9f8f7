#pragma once
// The thesis' volume format (OSCVR .vol, appendix B.3.1): a text header
//   \raw header_size width height depth channels channel_size endianess
//   raw_filename
// and the voxels in a separate raw file (relative to the header's folder),
// after header_size bytes, x fastest. channel_size 1 (8-bit) or 2 (16-bit);
// endianess 0 little, 1 big (ignored for 8-bit). The header holds no spacing
// and no patient geometry: the reader is told the spacing, and warns.

#include "core/Result.h"
#include "core/Volume.h"

#include <filesystem>
#include <string>
#include <vector>

namespace volfocus::io {

struct VolReadOptions {
    glm::dvec3 spacingMm{1.0};
    bool spacingGiven = false;  // otherwise a warning says 1 mm was assumed
    // 16-bit data as two's complement (as VolFocus writes it) or unsigned.
    bool signed16 = true;
    std::size_t maxBytes = std::size_t{4} << 30;
};

struct VolRead {
    Volume volume;
    std::vector<std::string> warnings;
};

Result<VolRead> readVolFile(const std::filesystem::path& header, const VolReadOptions& options = {});

struct VolWriteOptions {
    int channelSize = 2;  // 1: the value range is mapped linearly onto 0..255 (lossy)
    bool bigEndian = false;
};

// Writes `header` and, beside it, the raw file named after it (.raw), both
// to temporary names first.
Result<void> writeVolFile(const std::filesystem::path& header, const Volume& volume,
                          const VolWriteOptions& options = {});

}  // namespace volfocus::io
