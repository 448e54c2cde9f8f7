#include "core/VolumePick.h"

#include "core/Camera.h"
#include "core/Format.h"

#include <glm/mat4x4.hpp>

#include <cstdio>

namespace volfocus {

Result<VolumePick> pickVolume(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                              glm::dvec2 point, ReferenceQuality quality) {
    VolumePick pick;
    if (!(point.x >= 0.0 && point.y >= 0.0 && point.x < width && point.y < height)) {
        pick.missed = format("The point ({}, {}) is off the 3D view of {} x {} pixels; there is nothing to pick.",
                             point.x, point.y, width, height);
        return pick;
    }
    VOLFOCUS_TRY(const ReferenceRayStop stop,
                 walkReferenceRay(volume, params, width, height, point, kPickOpacity, quality));
    const bool mip = params.raycast.mode == CompositeMode::Mip;
    pick.opacity = stop.opacity;
    if (!stop.crossesCrop) {
        pick.missed = format("The ray through ({}, {}) passes beside the volume's crop box; there is nothing to pick.",
                             point.x, point.y);
        return pick;
    }
    if (!stop.reached) {
        pick.missed = mip ? format("The ray through ({}, {}) meets nothing the MIP shows; there is nothing to pick.",
                                   point.x, point.y)
                          : format("The ray through ({}, {}) gathers an opacity of {}, under the {} a pick needs; it "
                                   "shows nothing solid enough to pick.",
                                   point.x, point.y, stop.opacity, kPickOpacity);
        return pick;
    }
    const glm::dmat4 toLps = textureToLps(volume.geometry());
    pick.lps = glm::dvec3(toLps * glm::dvec4(stop.original, 1.0));
    pick.displayedLps = glm::dvec3(toLps * glm::dvec4(stop.displayed, 1.0));
    return pick;
}

std::string pickText(const VolumePick& pick) {
    if (!pick.lps) return pick.missed;
    char text[128];
    std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f) mm, opacity %.2f", pick.lps->x, pick.lps->y, pick.lps->z,
                  pick.opacity);
    return text;
}

}  // namespace volfocus
