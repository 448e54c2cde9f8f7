#include "core/FocusRegion.h"

#include "core/Format.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <cmath>

namespace volfocus {

Result<NormalizedFocus> normalizeFocus(const FocusRegion& focus, const VolumeGeometry& geometry) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    if (auto valid = validateGeometry(geometry); !valid) {
        return valid.error();
    }
    const glm::dvec3 extent = geometry.extentMm();
    NormalizedFocus out;
    for (int a = 0; a < 3; ++a) {
        const double c = focus.centreMm[a];
        const double h = focus.halfSizeMm[a];
        if (!std::isfinite(c) || c < 0.0 || c > extent[a]) {
            return Error{format("The focus centre is at {} mm along {}; it must lie inside the volume, "
                                "0 to {} mm.",
                                c, kAxis[a], extent[a])};
        }
        if (!std::isfinite(h) || h < 0.0) {
            return Error{format("The focus half-size along {} is {} mm; it must be 0 or more.", kAxis[a], h)};
        }
        out.axis[a] = {c / extent[a], h / extent[a]};
    }
    return out;
}

FocusRegion focusAroundVoxel(const VolumeGeometry& geometry, glm::dvec3 voxelIndex, double halfSizeMm) {
    return {(voxelIndex + 0.5) * geometry.spacingMm, glm::dvec3(halfSizeMm)};
}

glm::dvec3 focusCentreLps(const VolumeGeometry& geometry, const FocusRegion& focus) {
    const glm::dvec3 voxel = focus.centreMm / geometry.spacingMm - 0.5;
    return glm::dvec3(geometry.voxelToLps * glm::dvec4(voxel, 1.0));
}

Result<FocusRegion> focusCentredAt(const FocusRegion& focus, const VolumeGeometry& geometry, glm::dvec3 centreLps) {
    const glm::dvec3 voxel(glm::inverse(geometry.voxelToLps) * glm::dvec4(centreLps, 1.0));
    const glm::dvec3 centreMm = (voxel + 0.5) * geometry.spacingMm;
    const glm::dvec3 extent = geometry.extentMm();
    for (int a = 0; a < 3; ++a) {
        if (!(centreMm[a] >= 0.0 && centreMm[a] <= extent[a])) {
            return Error{format("The focus centre ({}, {}, {}) mm is outside the volume: it falls at voxel ({}, {}, "
                                "{}) of {} x {} x {}.",
                                centreLps.x, centreLps.y, centreLps.z, voxel.x, voxel.y, voxel.z, geometry.dimensions.x,
                                geometry.dimensions.y, geometry.dimensions.z)};
        }
    }
    return FocusRegion{centreMm, focus.halfSizeMm};
}

}  // namespace volfocus
