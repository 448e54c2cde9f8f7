#pragma once
// The outbox: a folder of DICOM objects waiting to go to the PACS (issue 27).
// The kiosk and volfocus-render write into it; volfocus-outbox sends from
// it. Its layout is the state both read:
//   DIR/NAME.dcm          waiting to be sent
//   DIR/sent/NAME.dcm     the PACS answered success
//   DIR/failed/NAME.dcm   the PACS refused it for good (or it is no DICOM
//                         object), with DIR/failed/NAME.dcm.reason.txt
//                         saying why
// Each object is written under a temporary name (NAME.dcm.tmp-XXXXXX),
// flushed to disk and renamed, so the sender never sees half an object; its
// SOP Instance UID is fixed in the file, so sending it again after a crash
// stores the same instance, never a second one.

#include "core/Result.h"
#include "io/CaseInfo.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace volfocus::io {

inline constexpr const char* kOutboxSent = "sent";
inline constexpr const char* kOutboxFailed = "failed";
inline constexpr const char* kOutboxReasonSuffix = ".reason.txt";

// Whether results of `info`'s case can go to a PACS: it must come from a
// DICOM study (a phantom, a .vol or a picture set has none to put them in).
// The error is the sentence saying why nothing is written.
Result<void> checkResultsStudy(const CaseInfo& info);

// Creates DIR, DIR/sent and DIR/failed where they are missing.
Result<void> prepareOutbox(const std::filesystem::path& dir);

// A name in DIR that is a write in progress (or one a crash ended), which
// the sender leaves alone.
bool isOutboxTemporary(std::string_view fileName);

// Moves `file` (in DIR) to DIR/`subfolder`, syncing both folders so that the
// move survives a power cut; with a reason, writes NAME.reason.txt beside it
// first.
Result<std::filesystem::path> moveInOutbox(const std::filesystem::path& file, std::string_view subfolder,
                                           std::string_view reason = {});

}  // namespace volfocus::io
