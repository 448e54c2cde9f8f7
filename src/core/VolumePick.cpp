#include "core/VolumePick.h"

#include "core/Camera.h"
#include "core/DisplayedPoint.h"
#include "core/Format.h"

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>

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

Result<std::vector<bool>> hiddenRulerPieces(const VolumeGeometry& g, const Camera& camera,
                                            const std::optional<FocusContext>& effects, int width, int height,
                                            glm::dvec3 fromLps, glm::dvec3 toLps, int segments, const PickAt& pickAt) {
    const CameraFrame frame = cameraFrame(camera);
    const auto depth = [&](glm::dvec3 p) { return glm::dot(p - frame.eye, frame.forward); };
    const double tolerance = std::max({g.spacingMm.x, g.spacingMm.y, g.spacingMm.z});
    std::vector<bool> hidden(static_cast<std::size_t>(std::max(segments, 0)), false);
    for (int i = 0; i < segments; ++i) {
        const glm::dvec3 p = glm::mix(fromLps, toLps, (i + 0.5) / segments);
        VOLFOCUS_TRY(const glm::dvec3 shown, displayedPatientPoint(g, effects, p));
        const auto pixel = projectToScreen(camera, width, height, shown);
        if (!pixel || pixel->x < 0.0 || pixel->y < 0.0 || pixel->x >= width || pixel->y >= height) continue;
        VOLFOCUS_TRY(const VolumePick pick, pickAt(*pixel));
        hidden[static_cast<std::size_t>(i)] = pick.lps && depth(pick.displayedLps) < depth(shown) - tolerance;
    }
    return hidden;
}

std::string pickText(const VolumePick& pick) {
    if (!pick.lps) return pick.missed;
    char text[128];
    std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f) mm, opacity %.2f", pick.lps->x, pick.lps->y, pick.lps->z,
                  pick.opacity);
    return text;
}

}  // namespace volfocus
