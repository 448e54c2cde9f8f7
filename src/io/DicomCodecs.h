#pragma once
// DCMTK's decoders for the compressed transfer syntaxes a CT may arrive in:
// JPEG (baseline to lossless, dcmjpeg), JPEG-LS (dcmjpls) and RLE (dcmdata).
// JPEG 2000 has no decoder in DCMTK and is refused by name.

#include <string>

namespace volfocus {

// Registers the decoders once per process; safe to call from any thread.
void ensureDicomCodecs();

// True for the syntaxes the importer can decode.
bool isSupportedTransferSyntax(const std::string& uid);

}  // namespace volfocus
