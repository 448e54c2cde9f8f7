#pragma once
// One frame of JPEG 2000 pixel data (PS3.5 A.4.4, transfer syntaxes
// 1.2.840.10008.1.2.4.90/.91) or High-Throughput JPEG 2000 (A.4.11,
// .201/.202/.203), decoded with OpenJPEG. The bytes come from a file and are
// treated as hostile: the codestream must describe exactly the image the
// DICOM header declares (size, one component, signedness, a precision that
// fits), so the output is never larger than the header says and nothing is
// written past it.

#include "core/Result.h"
#include "io/DicomScan.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace volfocus::io {

// The frame's Rows x Columns stored words (row by row) as the uncompressed
// transfer syntaxes hold them: the value in the Bits Stored (0028,0101) bits
// ending at High Bit (0028,0102), two's complement when Pixel Representation
// (0028,0103) is 1. For 8 bits allocated every word is below 256.
//
// `codestream` is a raw J2K codestream (it starts with the SOC and SIZ
// markers FF 4F FF 51) or a JP2 file (some writers wrap the codestream in
// JP2 boxes). `fileName` names the file in error messages.
Result<std::vector<std::uint16_t>> decodeJpeg2000Frame(std::span<const std::uint8_t> codestream,
                                                       const DicomPixelFormat& format, const std::string& fileName);

}  // namespace volfocus::io
