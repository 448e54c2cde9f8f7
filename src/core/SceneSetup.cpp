#include "core/SceneSetup.h"

namespace volfocus {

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
    // Chosen from bench/render's table (bench/render/README.md, with the
    // levels it was chosen over): a third of the pixels per axis at step 1 is
    // 8.4-10.5x faster than full quality, at 32.7-36.4 dB with all effects
    // and 31.3-35.0 dB without. Half the pixels is only 4.6-5.2x faster at
    // step 1, and at step 2 leaves the plain small phantom at 26.7 dB.
    if (quality == Quality::Interactive) return {3, 1.0};
    return {1, 0.5};
}

}  // namespace volfocus
