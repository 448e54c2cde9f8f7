#pragma once
// The mapping effect of the framework (5.3.1) along one axis, in normalized
// coordinates. The renderer needs the inverse (displayed x' -> original x,
// fig. 5.1); the forward direction places overlays and checks round trips.
//
// The thesis formulas break at the edges of the volume; this model does not:
// for every parameter accepted, inverse and forward are finite, continuous,
// monotonic non-decreasing maps of [0,1] onto [0,1] with 0 -> 0 and 1 -> 1.
// How each break is repaired is written next to the formula it repairs.

#include "core/FocusRegion.h"
#include "core/Result.h"

namespace volfocus {

enum class MappingKind { None, Bifocal, Fisheye, VolumeLens };

const char* toString(MappingKind kind);

struct MappingParams {
    MappingKind kind = MappingKind::None;
    double magnification = 2.5;  // bifocal and lens: >= 1 (5.3.1.1)
    double distortion = 1.5;     // fisheye d: >= 0, no magnification at 0 (5.3.1.2)
    // Lens transition ring, as a fraction of the magnified half-size, laid
    // outside the magnified focus region; > 0, since a zero-width ring would
    // tear the image (see AxisMapping.cpp).
    double lensTransition = 0.25;

    bool operator==(const MappingParams&) const = default;
};

// No context is ever squeezed to less than this fraction of its size: it
// bounds the magnification that a focus near an edge can get (see
// effectiveMagnification) and keeps the inverse Lipschitz.
inline constexpr double kMinContextScale = 0.1;

// The mapping of one axis with everything derived from the parameters
// computed once: plain data, evaluated by the free functions below.
struct AxisMapping {
    MappingKind kind = MappingKind::None;
    double centre = 0.5;    // x_f, a fixed point of every mapping
    double focusMin = 0.5;  // original focus interval, clipped to [0,1]
    double focusMax = 0.5;
    double displayedMin = 0.5;  // forward image of the focus interval
    double displayedMax = 0.5;
    // Magnification actually applied on the low and high side of the centre;
    // smaller than requested when the magnified region would not fit.
    double magnificationMinus = 1.0;
    double magnificationPlus = 1.0;
    double distortion = 0.0;  // fisheye d
    double lensMin = 0.5;     // displayed outer edge of the lens ring
    double lensMax = 0.5;

    bool magnificationClamped(double requested) const;

    bool operator==(const AxisMapping&) const = default;
};

// Rejects non-finite or out-of-range parameters with a sentence naming them.
Result<void> validateMappingParams(const MappingParams& params);

Result<AxisMapping> makeAxisMapping(const MappingParams& params, AxisFocus focus);

// Displayed -> original. Real is float or double, so the float evaluation a
// shader would do can be compared with the double one.
template <typename Real>
Real inverseMap(const AxisMapping& mapping, Real displayed);

// Original -> displayed.
double forwardMap(const AxisMapping& mapping, double original);

// The lens weight of 6.8's mask channel: 1 in the magnified region, falling
// smoothly (C1) to 0 across the transition ring, 0 outside. 1 for the other kinds,
// which apply everywhere.
template <typename Real>
Real mappingMask(const AxisMapping& mapping, Real displayed);

// The offset channel of 6.8: displayed - original, as the shader subtracts it.
// For the lens the offset already carries this axis' own mask, so that
// x = x' - offset_x * mask_y * mask_z holds for all kinds.
template <typename Real>
Real mappingOffset(const AxisMapping& mapping, Real displayed);

}  // namespace volfocus
