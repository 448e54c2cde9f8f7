#pragma once
// The attenuation effect (5.3.2): an opacity factor per axis, 1 = original
// opacity, 0 = transparent, evaluated at the displayed coordinate and
// combined over the axes as a product (eq. 5.2).

#include "core/Result.h"

namespace volfocus {

enum class AttenuationMode { Off, Distance, Viewpoint };

// Linear, quadratic and cubic functions of the thesis are powers 1, 2 and 3.
enum class EffectFunction { Linear = 1, Quadratic = 2, Cubic = 3 };

const char* toString(AttenuationMode mode);
const char* toString(EffectFunction function);

struct AttenuationParams {
    AttenuationMode mode = AttenuationMode::Off;
    EffectFunction function = EffectFunction::Quadratic;  // distance-based
    double viewpointPower = 8.0;                          // eq. 5.4's p, 1 to 64
    // dist of eq. 5.3 as a fraction of the distance from each volume edge to
    // the displayed focus edge (the .sna's attendist / 10): 0 gives eq. 5.1,
    // 1 puts the attenuation region's start on the focus edge, which makes
    // everything outside the focus transparent.
    double regionFraction = 0.0;

    bool operator==(const AttenuationParams&) const = default;
};

Result<void> validateAttenuationParams(const AttenuationParams& params);

// One axis. `focusMin`/`focusMax` are the displayed focus interval,
// `gaze` this axis' component of the unit vector from the focus centre to
// the viewer (used by Viewpoint only).
template <typename Real>
Real attenuation(const AttenuationParams& params, Real focusMin, Real focusMax, Real gaze, Real displayed);

}  // namespace volfocus
