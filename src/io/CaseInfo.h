#pragma once
// Everything case.json says about a case besides the voxels: who and what
// it is, where it came from, how it was made regular, and what the importer
// warned about. The volume's own geometry and value range come from the
// Volume (core/Volume.h) and are written beside these.

#include "core/FocusRegion.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::io {

inline constexpr int kCaseSchemaVersion = 1;

struct WindowPreset {
    std::string name;  // Window Center & Width Explanation (0028,1055), may be empty
    double centre = 0.0;
    double width = 1.0;
};

struct CaseInfo {
    std::string patientName;        // (0010,0010)
    std::string patientId;          // (0010,0020)
    std::string studyDate;          // (0008,0020), YYYYMMDD
    std::string studyDescription;   // (0008,1030)
    std::string studyUid;           // (0020,000D)
    std::string seriesUid;          // (0020,000E)
    std::string seriesDescription;  // (0008,103E)
    std::string modality;           // (0008,0060)
    int seriesNumber = 0;           // (0020,0011)
    // The rest of the source's DICOM identity, kept so that results sent
    // back to the PACS land in its study and refer to its images (issue 27).
    // Empty in cases imported before they were kept.
    std::string patientBirthDate;              // (0010,0030)
    std::string patientSex;                    // (0010,0040)
    std::string studyTime;                     // (0008,0030)
    std::string studyId;                       // (0020,0010)
    std::string accessionNumber;               // (0008,0050)
    std::string referringPhysician;            // (0008,0090)
    std::string frameOfReferenceUid;           // (0020,0052)
    std::string sopClassUid;                   // (0008,0016) of the series' images
    std::string characterSet;                  // (0008,0005): the names above are in it, as read
    std::vector<std::string> sopInstanceUids;  // (0008,0018) of each image
    std::vector<WindowPreset> windows;
    // True when the slices were resampled onto a regular grid (gantry tilt,
    // variable spacing).
    bool resampled = false;
    std::vector<std::string> warnings;
    std::string sourceKind;  // "dicom", "phantom", "vol", "image-set"
    std::string source;      // the path imported, or the phantom's size
    int sourceFiles = 0;
    // Where the case should open: the phantom knows its aneurysm.
    std::optional<glm::dvec3> aneurysmCentreVoxel;
    std::optional<double> aneurysmRadiusMm;
    std::optional<FocusRegion> defaultFocus;
    // Voxels the body mask (core/BodyMask.h) hides in the 3D view: the
    // table and head holder. CT only; 0 for other modalities.
    std::int64_t outsideBodyVoxels = 0;
    // The render preset the 3D view opens with (core/RenderPreset.h): the
    // importer picks it from the modality and the value range
    // (defaultPreset); empty in cases written before presets, which then
    // pick it the same way when they load.
    std::string preset;
};

}  // namespace volfocus::io
