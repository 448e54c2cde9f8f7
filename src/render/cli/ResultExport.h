#pragma once
// volfocus-render --export-dicom DIR (issue 27): the rendered picture as a
// secondary capture and, with --measure, --dome or --neck, its
// measurements as a TID 1500 report, written into DIR as an outbox
// (io/Outbox.h) for volfocus-outbox to send.

#include "core/Image.h"
#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace volfocus {

// Which of a run's measurements are which, in the order it made them:
// --measure's first, then --dome's, --neck's and --height's (from the
// neck's centre to the dome's far wall).
struct MeasurementOrder {
    std::size_t distances = 0;
    bool dome = false;
    bool neck = false;
    bool height = false;
};

struct ViewExport {
    const Image& picture;
    std::string description;                // what the picture shows: its Series Description
    std::optional<std::string> distortion;  // the mapping's name, where one is on
    const VolumeGeometry& geometry;         // each width's tolerance is a voxel's extent along it
    const std::vector<std::pair<glm::dvec3, glm::dvec3>>& measurements;
    MeasurementOrder order;
};

// The case the picture is of: nothing is written, and the error says why,
// for one without a study (`source` null: a phantom).
Result<void> checkDicomExport(const io::CaseInfo* source);

// The files written, the capture first.
Result<std::vector<std::filesystem::path>> exportView(const std::filesystem::path& outbox, const io::CaseInfo& source,
                                                      const ViewExport& view);

}  // namespace volfocus
