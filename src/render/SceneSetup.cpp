#include "render/SceneSetup.h"

namespace volfocus::render {

glm::dvec3 focusCentreLps(const VolumeGeometry& g, const FocusRegion& focus) {
    return glm::dvec3(textureToLps(g) * glm::dvec4(focus.centreMm / g.extentMm(), 1.0));
}

Result<FocusContext> focusContextForCamera(const VolumeGeometry& geometry, const FocusRegion& focus,
                                           const FocusContextParams& params, const Camera& camera,
                                           const CropBox& crop) {
    auto normalized = normalizeFocus(focus, geometry);
    if (!normalized) return normalized.error();
    return makeFocusContext(params, *normalized,
                            viewerDirectionInVolume(geometry, camera, focusCentreLps(geometry, focus)), crop);
}

const char* toString(Quality quality) { return quality == Quality::Full ? "full" : "interactive"; }

QualityLevel qualityLevel(Quality quality) {
    // Chosen from bench/render's table: see bench/render/README.md.
    if (quality == Quality::Interactive) return {2, 1.0};
    return {1, 0.5};
}

} // namespace volfocus::render
