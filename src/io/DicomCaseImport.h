#pragma once
// What volfocus-import and volfocus-inbox share: a DICOM source (a folder
// searched recursively, a DICOMDIR or one file) made into a volume and the
// CaseInfo that writeCase (io/CaseFile.h) stores beside it. Both programs
// import through these two calls, so a case pushed by the PACS is the same
// case, byte for byte, as one imported from a CD of the same series.

#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"
#include "io/DicomImport.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::io {

struct DicomCaseRequest {
    std::optional<std::string> series;  // a Series Instance UID or Series Number; none: chooseSeries picks
    ImportLimits limits;
};

// Sentences for the operator, kept apart because volfocus-import prints the
// first list even when the import then fails.
struct DicomCaseNotes {
    std::vector<std::string> skipped;  // files the scan passed over (scanDicom)
    std::vector<std::string> choice;   // why this series (chooseSeries); also in the case's warnings
};

// Scans `source`, chooses the series and imports it; info.source is the
// absolute path of `source`.
Result<ImportedCase> importDicomCase(const std::filesystem::path& source, const DicomCaseRequest& request,
                                     DicomCaseNotes& notes);

// What a case needs besides the import: the body mask's count of hidden
// voxels (CT only, its threshold is in HU) and the render preset for the
// modality and value range. `threads` as ImportLimits::threads.
Result<void> completeCaseInfo(const Volume& volume, CaseInfo& info, int threads = 0);

}  // namespace volfocus::io
