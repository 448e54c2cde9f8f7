#pragma once
// The compressed transfer syntaxes a CT may arrive in and who decodes them:
// DCMTK for JPEG (baseline to lossless, dcmjpeg), JPEG-LS (dcmjpls) and RLE
// (dcmdata); OpenJPEG (io/Jpeg2000Frame.h) for JPEG 2000 (PS3.5 A.4.4) and
// High-Throughput JPEG 2000 (A.4.11), which DCMTK's free build cannot decode.
// DCMTK 3.6.7 predates HTJ2K: it reads such a file's dataset by guessing its
// encoding, so the syntax is taken from the meta header (0002,0010).

#include <string>

namespace volfocus::io {

// Registers the decoders once per process; safe to call from any thread.
void ensureDicomCodecs();

// True for the syntaxes the importer can decode.
bool isSupportedTransferSyntax(const std::string& uid);

// JPEG 2000 (.90, .91) and HTJ2K (.201, .202, .203): decoded frame by frame
// with OpenJPEG rather than by DCMTK.
bool isJpeg2000TransferSyntax(const std::string& uid);

// True where the syntax allows lossy compression, so that the values may
// differ from what the scanner measured.
bool isLossyTransferSyntax(const std::string& uid);

// DCMTK's name for the syntax, or the standard's for the HTJ2K ones DCMTK
// 3.6.7 does not know.
std::string transferSyntaxName(const std::string& uid);

}  // namespace volfocus::io
