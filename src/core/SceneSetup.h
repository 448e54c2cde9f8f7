#pragma once
// The few steps every user of the renderer repeats to set a scene up: the
// focus region's effects for the current camera (the gaze of viewpoint
// attenuation, eq. 5.4, follows the camera) and the quality levels.

#include "core/Camera.h"
#include "core/CropBox.h"
#include "core/FocusContext.h"
#include "core/FocusRegion.h"
#include "core/Result.h"
#include "core/Volume.h"

namespace volfocus {

// The effects span `crop` (FocusContext::domain): pass the 3D view's crop box.
Result<FocusContext> focusContextForCamera(const VolumeGeometry& geometry, const FocusRegion& focus,
                                           const FocusContextParams& params, const Camera& camera,
                                           const CropBox& crop = {});

// While the user moves, the 3D view drops to a fixed, coarser level (fewer
// pixels, larger step) and refines when input stops; fixed levels rather
// than a feedback loop on measured GPU time, which is unreliable.
enum class Quality { Full, Interactive };

const char* toString(Quality quality);

struct QualityLevel {
    int pixelDivisor = 1;  // render at (width / d) x (height / d), then scale up
    double stepVoxels = 0.5;
};

QualityLevel qualityLevel(Quality quality);

}  // namespace volfocus
