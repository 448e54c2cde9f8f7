#pragma once
// Writes a volume as a DICOM CT series (one CT Image Storage file per slice,
// explicit VR little endian) with DCMTK: the synthetic phantom becomes a
// series that the importer can be tested on end to end, at full size.
// Values in -1024..3071 HU are stored the way scanners store them, 12 bits
// unsigned with a Rescale Intercept of -1024; others as 16-bit signed.

#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"

#include <filesystem>

namespace volfocus::io {

struct DicomExportOptions {
    // File names IM1, IM2, ... IM10: their name order is not their slice
    // order, as on many CDs.
    std::string prefix = "IM";
};

// `dir` must exist and be empty or missing (it is created).
Result<int> writeDicomSeries(const std::filesystem::path& dir, const Volume& volume, const CaseInfo& info,
                             const DicomExportOptions& options = {});

}  // namespace volfocus::io
