#pragma once
// The CPU reference renderer: the oracle for the GPU renderer's tests and
// benchmarks. It renders the image model of core/RayModel.h in double
// precision with a fine step, the exact (analytic) effects of
// evaluateEffects and the exact transfer function ramps, and so defines what
// the GPU must approximate.

#include "core/BodyMask.h"
#include "core/Camera.h"
#include "core/CompositeMode.h"
#include "core/CropBox.h"
#include "core/FocusContext.h"
#include "core/Image.h"
#include "core/RayModel.h"
#include "core/RenderParams.h"
#include "core/RenderPreset.h"
#include "core/Result.h"
#include "core/Shading.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"

#include <glm/vec4.hpp>

#include <vector>

namespace volfocus {

struct ReferenceQuality {
    double stepVoxels = 0.125;
    // Off only to check a GPU path with the same switch off.
    bool adaptiveStep = true;
    // The oracle refines as the GPU does by default, on its finer step;
    // tests set the GPU's settings here to check that both take the same
    // samples.
    int refinePieces = 5;
    double refineOpacity = 0.1;
};

Result<RgbaImage> renderReferenceVolume(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                                        ReferenceQuality quality = {});

// Where one ray of renderReferenceVolume's picture stops when it stops at
// an accumulated opacity of `level` (a MIP: at its brightest sample), the
// walk core/VolumePick.h picks with.
struct ReferenceRayStop {
    bool crossesCrop = false;  // the ray meets the crop box at all
    bool reached = false;      // the opacity reached the level (a MIP: some sample shows)
    // Reached: the level; otherwise what the whole ray gathered (a MIP: the grey).
    double opacity = 0.0;
    glm::dvec3 displayed{0.0};  // texture coordinates, on the ray
    glm::dvec3 original{0.0};   // the inverse mapping of `displayed`
};

// The ray through the screen point `point` ((0, 0) the top-left corner, as
// pixelRay), jittered as the pixel holding it.
Result<ReferenceRayStop> walkReferenceRay(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                                          glm::dvec2 point, double level, ReferenceQuality quality = {});

Result<RgbaImage> renderReferenceSlice(const Volume& volume, const SliceRenderParams& params, int width, int height);

// Trilinear interpolation at a normalized texture coordinate, clamped to the
// edge texels, as GL_LINEAR with CLAMP_TO_EDGE samples a 3D texture.
double sampleTrilinear(const Volume& volume, glm::dvec3 texture);

// The gradient the shading takes, in HU per texture unit: central
// differences of sampleTrilinear one voxel either side along each axis.
glm::dvec3 centralGradient(const Volume& volume, glm::dvec3 texture);

}  // namespace volfocus
