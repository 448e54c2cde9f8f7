#pragma once
// The focus region: a box around the aneurysm, set in millimetres so that it
// stays a box on anisotropic scans, and converted per axis to the normalized
// coordinates [0,1] in which the framework's effects live (ch. 5).

#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

namespace volfocus {

// Millimetres along the volume's own axes, measured from the outer edge of
// voxel 0: the centre of voxel i lies at (i + 0.5) * spacing.
struct FocusRegion {
    glm::dvec3 centreMm{0.0};
    glm::dvec3 halfSizeMm{0.0};
};

// One axis of the focus region in normalized coordinates: 0 and 1 are the
// outer faces of the first and last voxel (texture coordinates).
struct AxisFocus {
    double centre = 0.5;
    double halfSize = 0.0;
};

struct NormalizedFocus {
    AxisFocus axis[3];
};

// The centre must lie inside the volume and the half-size must be
// non-negative; a half-size reaching past the volume is allowed (the region
// is clipped to the volume by the effects).
Result<NormalizedFocus> normalizeFocus(const FocusRegion& focus, const VolumeGeometry& geometry);

// A focus region around the given voxel, `halfSizeMm` in every direction.
FocusRegion focusAroundVoxel(const VolumeGeometry& geometry, glm::dvec3 voxelIndex, double halfSizeMm);

// The focus centre in patient LPS millimetres; focusCentredAt's inverse.
glm::dvec3 focusCentreLps(const VolumeGeometry& geometry, const FocusRegion& focus);

// `focus` moved so that its centre is the patient point `centreLps` (LPS
// mm), its size kept; refused when the point is outside the volume.
Result<FocusRegion> focusCentredAt(const FocusRegion& focus, const VolumeGeometry& geometry, glm::dvec3 centreLps);

}  // namespace volfocus
