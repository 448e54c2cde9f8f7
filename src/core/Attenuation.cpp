#include "core/Attenuation.h"

#include "core/Format.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

const char* toString(AttenuationMode mode) {
    switch (mode) {
    case AttenuationMode::Off: return "off";
    case AttenuationMode::Distance: return "distance";
    case AttenuationMode::Viewpoint: return "viewpoint";
    }
    return "unknown";
}

const char* toString(EffectFunction function) {
    switch (function) {
    case EffectFunction::Linear: return "linear";
    case EffectFunction::Quadratic: return "quadratic";
    case EffectFunction::Cubic: return "cubic";
    }
    return "unknown";
}

Result<void> validateAttenuationParams(const AttenuationParams& p) {
    const int f = static_cast<int>(p.function);
    if (f < 1 || f > 3) {
        return Error{format("The attenuation function {} is not linear (1), quadratic (2) or cubic (3).", f)};
    }
    if (!std::isfinite(p.viewpointPower) || p.viewpointPower < 1.0 || p.viewpointPower > 64.0) {
        return Error{format("The viewpoint attenuation power is {}; it must be between 1 and 64.", p.viewpointPower)};
    }
    if (!std::isfinite(p.regionFraction) || p.regionFraction < 0.0 || p.regionFraction > 1.0) {
        return Error{format("The attenuation region fraction is {}; it must be between 0 and 1.", p.regionFraction)};
    }
    return success();
}

namespace {

// Eq. 5.3 on one side: the distance from the volume edge, `fromEdge`, over
// the distance from the edge to the focus edge, `edgeToFocus`, after both
// lose the attenuation region `a * edgeToFocus`; clamped to [0, 1].
// Where eq. 5.3 divides by zero (a = 1, or a focus touching the edge so
// that the side has no length) the ramp becomes a step at the focus edge.
template <typename Real>
Real ramp(Real fromEdge, Real edgeToFocus, Real a) {
    const Real span = (Real(1) - a) * edgeToFocus;
    if (!(span > Real(0))) {
        return fromEdge < edgeToFocus ? Real(0) : Real(1);
    }
    return std::clamp((fromEdge - a * edgeToFocus) / span, Real(0), Real(1));
}

template <typename Real>
Real integerPower(Real v, int k) {
    Real r = v;
    for (int i = 1; i < k; ++i) r *= v;
    return r;
}

}  // namespace

template <typename Real>
Real attenuation(const AttenuationParams& p, Real focusMin, Real focusMax, Real gaze, Real x) {
    if (p.mode == AttenuationMode::Off || (x >= focusMin && x <= focusMax)) {
        return Real(1);
    }
    const Real a = static_cast<Real>(p.regionFraction);
    const bool low = x < focusMin;
    const Real r = low ? ramp(x, focusMin, a) : ramp(Real(1) - x, Real(1) - focusMax, a);
    if (p.mode == AttenuationMode::Distance) {
        return integerPower(r, static_cast<int>(p.function));
    }
    // Eq. 5.4: only the side facing the viewer is attenuated, by as much as
    // the gaze points along this axis; gaze 0 (viewer on a perpendicular
    // axis) attenuates nothing, and the limit is continuous in the gaze.
    const bool facesViewer = low ? gaze < Real(0) : gaze > Real(0);
    if (!facesViewer) {
        return Real(1);
    }
    const Real g = std::min(std::abs(gaze), Real(1));
    const Real v = (Real(1) - g) + r * g;
    return std::clamp(static_cast<Real>(std::pow(v, static_cast<Real>(p.viewpointPower))), Real(0), Real(1));
}

template float attenuation<float>(const AttenuationParams&, float, float, float, float);
template double attenuation<double>(const AttenuationParams&, double, double, double, double);

}  // namespace volfocus
