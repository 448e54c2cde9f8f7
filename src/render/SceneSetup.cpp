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
    // Chosen from bench/render's table (bench/render/README.md): half the
    // pixels and step 2 is 6.4-7.2x faster than full quality at 32.5-38.4 dB;
    // step 1 fell under 5x (4.6-5.2x) once empty space skipping made full
    // quality cheaper than the fixed per-pixel work of the coarse image.
    if (quality == Quality::Interactive) return {2, 2.0};
    return {1, 0.5};
}

} // namespace volfocus::render
