#pragma once
// The three effects of the framework (5.3) brought together for one focus
// region: per axis, what the GPU stores in one RGBA texel (6.8), and the 3D
// combination the shader performs with three such texels.

#include "core/Attenuation.h"
#include "core/AxisMapping.h"
#include "core/CropBox.h"
#include "core/FocusRegion.h"
#include "core/Highlighting.h"
#include "core/Result.h"

#include <glm/vec3.hpp>

namespace volfocus {

struct FocusContextParams {
    MappingParams mapping;
    AttenuationParams attenuation;
    HighlightParams highlight;

    bool operator==(const FocusContextParams&) const = default;
};

// Everything derived from the parameters, computed once per change. The
// effects live in normalized coordinates of `domain`, the crop box (DESIGN:
// "[0,1] of the (cropped) volume"): axes, LUTs and evaluateEffects take and
// give points of the domain; evaluateEffectsInVolume those of the volume.
struct FocusContext {
    FocusContextParams params;
    CropBox domain;
    AxisMapping axes[3];
    // Unit vector from the focus centre to the viewer, taken in millimetres so
    // that anisotropic voxels do not tilt it; zero when the viewer sits on the
    // focus centre, which turns viewpoint attenuation off.
    glm::dvec3 gaze{0.0};
};

// `focus` in normalized coordinates of the volume; it is taken into the
// domain, its centre clamped into it (a focus cropped away sits on the face).
Result<FocusContext> makeFocusContext(const FocusContextParams& params, const NormalizedFocus& focus,
                                      glm::dvec3 focusToViewerMm, const CropBox& domain = {});

// Only the gaze changed (the camera turned): the mappings stay.
Result<void> setGaze(FocusContext& context, glm::dvec3 focusToViewerMm);

// The four channels of one axis (fig. 6.7).
template <typename Real>
struct EffectTexel {
    Real offset = 0;       // displayed - original, lens mask included
    Real mask = 1;         // lens weight; 1 for the other mappings
    Real attenuation = 1;  // opacity factor
    Real highlight = 0;    // highlight amount
};

template <typename Real>
EffectTexel<Real> evaluateAxis(const FocusContext& context, int axis, Real displayed);

// The combined effect at one displayed point.
template <typename Real>
struct EffectSample {
    glm::vec<3, Real> original{0};  // where the volume is sampled
    Real attenuation = 1;           // eq. 5.2
    Real highlight = 0;             // highlight_xyz
};

// 6.8 steps 2-6: disp_x = offset_x * mask_y * mask_z (and cyclically),
// original = displayed - disp, attenuation and highlight as products.
template <typename Real>
EffectSample<Real> combineAxes(const EffectTexel<Real> (&texels)[3], glm::vec<3, Real> displayed);

// The exact (analytic) effect at a displayed point. Coordinates outside
// [0,1] read as the nearest face, NaN as 0: the result is always finite.
template <typename Real>
EffectSample<Real> evaluateEffects(const FocusContext& context, glm::vec<3, Real> displayed);

// The same for a displayed point in the volume's texture coordinates, the
// original point in them too: what the renderers sample. Outside the domain
// the effects are the identity (a slice shows the cropped-away tissue
// where it is, unmapped).
EffectSample<double> evaluateEffectsInVolume(const FocusContext& context, glm::dvec3 displayed);

} // namespace volfocus
