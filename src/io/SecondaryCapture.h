#pragma once
// A view as the PACS keeps it: a Secondary Capture Image Storage object
// (PS3.3 A.8.1), RGB, in the source series' study (issue 27). Its patient
// and study attributes are the source's; its Series and SOP Instance UIDs
// are new and fixed when it is written into the outbox (io/Outbox.h); the
// Source Image Sequence names the source's images. Where a mapping is on,
// the picture carries "DISTORTED - NOT TO SCALE" burned in and in the Image
// Comments: its proportions are not the patient's.

#include "core/Image.h"
#include "core/Result.h"
#include "io/CaseInfo.h"

#include <filesystem>
#include <optional>
#include <string>

namespace volfocus::io {

struct SecondaryCapture {
    Image picture;                  // RGB or RGBA, rows top to bottom; alpha is dropped
    std::string seriesDescription;  // (0008,103E): what it shows, at most 64 characters kept
    // The mapping's name ("fisheye", ...) where one distorts the view.
    std::optional<std::string> distortion;
};

struct WrittenObject {
    std::filesystem::path file;
    std::string sopInstanceUid;
    std::string seriesUid;
};

// Refused, with nothing written, for a case without a study
// (checkResultsStudy) or a picture that is not RGB or RGBA.
Result<WrittenObject> writeSecondaryCapture(const std::filesystem::path& outbox, const CaseInfo& source,
                                            SecondaryCapture capture);

}  // namespace volfocus::io
