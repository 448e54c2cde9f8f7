#pragma once
// Writing one DCMTK file into the outbox (io/Outbox.h); for the writers in
// src/io only, which is why DCMTK appears in no public header.

#include "core/Result.h"
#include "io/CaseInfo.h"

#include <filesystem>
#include <string>

class DcmFileFormat;
class DcmItem;

namespace volfocus::io {

// `file` saved as DIR/`name` (explicit VR little endian): temporary name,
// fsync, rename, fsync of DIR. The path written.
Result<std::filesystem::path> writeToOutbox(const std::filesystem::path& dir, DcmFileFormat& file,
                                            const std::string& name);

// The source's patient and study attributes (Patient and General Study
// modules) copied into `item`, and the source's Specific Character Set.
Result<void> putSourceStudy(DcmItem& item, const CaseInfo& source);

// A new UID under DCMTK's site root.
std::string newDicomUid();

}  // namespace volfocus::io
