#include "core/FocusContext.h"

#include "core/Format.h"

#include <glm/common.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

Result<void> setGaze(FocusContext& context, glm::dvec3 focusToViewerMm) {
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(focusToViewerMm[a])) {
            return Error{"The direction from the focus to the viewer is not finite."};
        }
    }
    const double length = glm::length(focusToViewerMm);
    context.gaze = length > 0.0 ? focusToViewerMm / length : glm::dvec3(0.0);
    return success();
}

Result<FocusContext> makeFocusContext(const FocusContextParams& params, const NormalizedFocus& focus,
                                      glm::dvec3 focusToViewerMm, const CropBox& domain) {
    VOLFOCUS_TRY(validateAttenuationParams(params.attenuation));
    VOLFOCUS_TRY(validateHighlightParams(params.highlight));
    for (int a = 0; a < 3; ++a) {
        if (!(domain.min[a] >= 0.0 && domain.max[a] <= 1.0 && domain.min[a] < domain.max[a])) {
            return Error{format("The effects' domain runs from {} to {} along axis {}; it needs 0 <= min < max <= 1.",
                                domain.min[a], domain.max[a], a)};
        }
    }
    FocusContext context;
    context.params = params;
    context.domain = domain;
    const glm::dvec3 size = domain.size();
    for (int a = 0; a < 3; ++a) {
        const AxisFocus inDomain{std::clamp((focus.axis[a].centre - domain.min[a]) / size[a], 0.0, 1.0),
                                 focus.axis[a].halfSize / size[a]};
        VOLFOCUS_TRY(auto mapping, makeAxisMapping(params.mapping, inDomain));
        context.axes[a] = mapping;
    }
    VOLFOCUS_TRY(setGaze(context, focusToViewerMm));
    return context;
}

namespace {
// Outside [0,1] (a ray sample past the crop box) reads as the nearest face,
// as a clamped texture does; NaN reads as 0.
template <typename Real>
Real insideVolume(Real x) {
    return x > Real(0) ? std::min(x, Real(1)) : Real(0);
}
}  // namespace

template <typename Real>
EffectTexel<Real> evaluateAxis(const FocusContext& context, int axis, Real x) {
    x = insideVolume(x);
    const AxisMapping& m = context.axes[axis];
    const Real lo = static_cast<Real>(m.displayedMin);
    const Real hi = static_cast<Real>(m.displayedMax);
    EffectTexel<Real> t;
    t.offset = mappingOffset(m, x);
    t.mask = mappingMask(m, x);
    t.attenuation = attenuation(context.params.attenuation, lo, hi, static_cast<Real>(context.gaze[axis]), x);
    t.highlight = highlight(context.params.highlight, static_cast<Real>(m.centre), lo, hi, x);
    return t;
}

template <typename Real>
EffectSample<Real> combineAxes(const EffectTexel<Real> (&t)[3], glm::vec<3, Real> displayed) {
    const glm::vec<3, Real> disp(t[0].offset * t[1].mask * t[2].mask, t[1].offset * t[0].mask * t[2].mask,
                                 t[2].offset * t[0].mask * t[1].mask);
    for (int a = 0; a < 3; ++a) displayed[a] = insideVolume(displayed[a]);
    EffectSample<Real> s;
    s.original = glm::clamp(displayed - disp, glm::vec<3, Real>(0), glm::vec<3, Real>(1));
    s.attenuation = t[0].attenuation * t[1].attenuation * t[2].attenuation;
    s.highlight = t[0].highlight * t[1].highlight * t[2].highlight;
    return s;
}

template <typename Real>
EffectSample<Real> evaluateEffects(const FocusContext& context, glm::vec<3, Real> displayed) {
    const EffectTexel<Real> t[3] = {evaluateAxis(context, 0, displayed.x), evaluateAxis(context, 1, displayed.y),
                                    evaluateAxis(context, 2, displayed.z)};
    return combineAxes(t, displayed);
}

EffectSample<double> evaluateEffectsInVolume(const FocusContext& context, glm::dvec3 displayed) {
    const glm::dvec3 inDomain = toBox(context.domain, displayed);
    for (int a = 0; a < 3; ++a) {
        if (!(inDomain[a] >= 0.0 && inDomain[a] <= 1.0)) return {displayed, 1.0, 0.0};
    }
    EffectSample<double> s = evaluateEffects(context, inDomain);
    s.original = fromBox(context.domain, s.original);
    return s;
}

template <typename Real>
glm::mat<3, 3, Real> combineJacobian(const EffectTexel<Real> (&t)[3], const glm::vec<2, Real> (&slope)[3],
                                     glm::vec<3, Real> size) {
    glm::mat<3, 3, Real> j(Real(1));
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3;
        const int c = (a + 2) % 3;
        j[a][a] = Real(1) - slope[a].x * t[b].mask * t[c].mask;
        j[b][a] = -(size[a] / size[b]) * t[a].offset * slope[b].y * t[c].mask;
        j[c][a] = -(size[a] / size[c]) * t[a].offset * slope[c].y * t[b].mask;
    }
    return j;
}

glm::dvec2 axisSlopes(const FocusContext& context, int axis, double x) {
    // A step that resolves the lens ring and the bifocal's knots to well
    // under a LUT texel (1/1023), and keeps rounding far below the slope.
    constexpr double h = 1e-5;
    const double lo = std::max(x - h, 0.0);
    const double hi = std::min(x + h, 1.0);
    const EffectTexel<double> tLo = evaluateAxis(context, axis, lo);
    const EffectTexel<double> tHi = evaluateAxis(context, axis, hi);
    return glm::dvec2(tHi.offset - tLo.offset, tHi.mask - tLo.mask) / (hi - lo);
}

glm::dmat3 mappingJacobianInVolume(const FocusContext& context, glm::dvec3 displayed) {
    const glm::dvec3 inDomain = toBox(context.domain, displayed);
    for (int a = 0; a < 3; ++a) {
        if (!(inDomain[a] >= 0.0 && inDomain[a] <= 1.0)) return glm::dmat3(1.0);
    }
    EffectTexel<double> texels[3];
    glm::dvec2 slopes[3];
    for (int a = 0; a < 3; ++a) {
        texels[a] = evaluateAxis(context, a, inDomain[a]);
        slopes[a] = axisSlopes(context, a, inDomain[a]);
    }
    return combineJacobian(texels, slopes, context.domain.size());
}

template EffectTexel<float> evaluateAxis<float>(const FocusContext&, int, float);
template EffectTexel<double> evaluateAxis<double>(const FocusContext&, int, double);
template EffectSample<float> combineAxes<float>(const EffectTexel<float> (&)[3], glm::vec3);
template EffectSample<double> combineAxes<double>(const EffectTexel<double> (&)[3], glm::dvec3);
template glm::mat3 combineJacobian<float>(const EffectTexel<float> (&)[3], const glm::vec2 (&)[3], glm::vec3);
template glm::dmat3 combineJacobian<double>(const EffectTexel<double> (&)[3], const glm::dvec2 (&)[3], glm::dvec3);
template EffectSample<float> evaluateEffects<float>(const FocusContext&, glm::vec3);
template EffectSample<double> evaluateEffects<double>(const FocusContext&, glm::dvec3);

}  // namespace volfocus
