#include "core/FocusRegion.h"

#include "core/Format.h"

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

}  // namespace volfocus
