#pragma once
// The forward direction of the mapping in 3D: where an original point of the
// volume is displayed. The renderers only ever need the inverse (displayed ->
// original, evaluateEffectsInVolume, fig. 5.1); a marker placed on a patient
// point (a measurement's end, a located point) needs this direction.
//
// For the bifocal and the fisheye mapping the axes are independent (6.8: every
// mask is 1), so the forward map is forwardMap per axis and exact. The volume
// lens couples them (original_a = x'_a - offset_a mask_b mask_c), so its
// forward map is solved, one axis at a time, from the per-axis forward map.

#include "core/FocusContext.h"
#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <optional>

namespace volfocus {

// How far (in the effects' domain, [0,1] per axis) the inverse of the returned
// displayed point may be from the original asked for.
inline constexpr double kDisplayedPointTolerance = 1e-9;

// The displayed point, in the volume's texture coordinates, whose inverse
// mapping is `original` (also texture coordinates). Outside the effects'
// domain (the crop box) the mapping is the identity. Fails, saying so, only
// when the lens' solution does not converge.
Result<glm::dvec3> displayedPoint(const FocusContext& context, glm::dvec3 original);

// The same in patient millimetres: where the patient point `lps` is shown
// (itself without effects).
Result<glm::dvec3> displayedPatientPoint(const VolumeGeometry& geometry, const std::optional<FocusContext>& effects,
                                         glm::dvec3 lps);

}  // namespace volfocus
