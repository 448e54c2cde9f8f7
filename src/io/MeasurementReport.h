#pragma once
// The measurements of a view as the PACS keeps them: a Comprehensive 3D SR
// object holding a TID 1500 Measurement Report (PS3.16), made with DCMTK's
// dcmsr/cmr template classes (issue 27). Each length is one TID 1501
// measurement group: its value in mm (UCUM "mm"), its tolerance, and its two
// end points as a SCOORD3D polyline in the source series' Frame of
// Reference (0020,0052), so that a viewer can place it on the source
// images. The dome/neck ratio, its range and the neck's class
// (core/DomeNeckRatio.h) make one more group, the aspect ratio (height over
// neck) and its range another. A measurement made through a
// distortion carries a note saying so: the value is in true mm, the
// picture it was read off is not to scale.

#include "core/DomeNeckRatio.h"
#include "core/Result.h"
#include "io/CaseInfo.h"
#include "io/SecondaryCapture.h"

#include <glm/vec3.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::io {

struct MeasuredLength {
    std::string label;  // "dome", "neck", "distance 1": the group's Tracking Identifier
    glm::dvec3 fromLps{0.0};
    glm::dvec3 toLps{0.0};
    Width width;  // mm and the tolerance (core/DomeNeckRatio.h)
};

struct MeasurementReport {
    std::vector<MeasuredLength> lengths;
    std::optional<DomeNeckRatio> domeNeck;
    std::optional<AspectRatio> aspect;      // the height over the neck
    std::optional<std::string> distortion;  // the mapping's name where one was on
};

// Refused, with nothing written, for a case without a study
// (checkResultsStudy), one imported before the Frame of Reference was kept
// (its points would have no frame), or a report without measurements.
Result<WrittenObject> writeMeasurementReport(const std::filesystem::path& outbox, const CaseInfo& source,
                                             const MeasurementReport& report);

// A view's results, as the kiosk's Send to PACS and volfocus-render
// --export-dicom write them: the capture and, where the view has
// measurements, their report. Both are checked before either is written, so
// that a report refused (a case imported before the Frame of Reference was
// kept) leaves no lone capture behind. The objects written, the capture
// first.
Result<std::vector<WrittenObject>> writeViewResults(const std::filesystem::path& outbox, const CaseInfo& source,
                                                    SecondaryCapture capture, const MeasurementReport& report);

}  // namespace volfocus::io
