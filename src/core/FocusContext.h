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

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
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

// The inverse mapping's Jacobian, J[b][a] = d original_a / d displayed_b
// (GLM's column b), that shading takes normals through (core/Shading.h).
// From the three texels and the slopes of their (offset, mask) channels per
// unit of the domain's coordinate; by 6.8's original_a = x'_a - offset_a
// mask_b mask_c (in the domain's [0,1], which differ from the volume's by
// the domain's size per axis):
//   J[a][a] = 1 - offset_a' mask_b mask_c
//   J[b][a] = -(size_a / size_b) offset_a mask_b' mask_c      (a != b)
// Only the volume lens has masks that vary, so only it has terms off the
// diagonal. The clamp to the domain's faces is left out: it only holds a
// point on a face.
template <typename Real>
glm::mat<3, 3, Real> combineJacobian(const EffectTexel<Real> (&texels)[3], const glm::vec<2, Real> (&slopes)[3],
                                     glm::vec<3, Real> domainSize);

// The slopes of one axis' offset and mask channels at a displayed point of
// the domain, by central differences of evaluateAxis (one-sided at 0 and 1).
glm::dvec2 axisSlopes(const FocusContext& context, int axis, double displayed);

// The exact Jacobian at a displayed point of the volume's texture
// coordinates, the slopes by central differences of evaluateAxis; the
// identity outside the domain, where the effects are.
glm::dmat3 mappingJacobianInVolume(const FocusContext& context, glm::dvec3 displayed);

}  // namespace volfocus
