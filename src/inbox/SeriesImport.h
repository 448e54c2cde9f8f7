#pragma once
// A series that has settled in the spool becomes a case in the library,
// through the importer volfocus-import uses (io/DicomCaseImport.h) and
// writeCase (atomic: a temporary folder renamed into place).
//
// The case id is made from what the series says, never from the patient:
// STUDYDATE-MODALITY-SERIESNUMBER-KEY, KEY being the first 8 hex digits of
// the series' key (InboxLog.h), such as "20240312-CT-3-9f1c2ab4". A case is
// never overwritten: when that folder exists and holds the same series with
// the same volume checksum, the series was sent again and is skipped; any
// other case there keeps its place and the new one gets "-2", "-3" ... .

#include "core/Result.h"
#include "io/DicomImport.h"

#include <filesystem>
#include <string>

namespace volfocus::inbox {

struct SpooledSeries;

struct SeriesImportOutcome {
    enum class Kind { written, alreadyInLibrary, failed };
    Kind kind = Kind::failed;
    std::string caseId;   // written or alreadyInLibrary
    std::string message;  // failed: why, a sentence
    int slices = 0;
};

SeriesImportOutcome importSpooledSeries(const SpooledSeries& series, const std::filesystem::path& library,
                                        const io::ImportLimits& limits = {});

}  // namespace volfocus::inbox
