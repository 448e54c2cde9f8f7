#pragma once
// The crop box: the part of the volume a user keeps, in the volume's
// normalized texture coordinates. It is also the domain of the focus+context
// effects (FocusContext::domain): their [0,1] spans the box, so a mapping
// never moves cropped-away tissue into view, and magnifying makes room
// within what is shown.

#include "core/Result.h"

#include <glm/vec3.hpp>

namespace volfocus {

// min < max per axis, within [0, 1].
struct CropBox {
    glm::dvec3 min{0.0};
    glm::dvec3 max{1.0};

    glm::dvec3 size() const { return max - min; }
    bool operator==(const CropBox&) const = default;
};

// Refused, with the axis and its bounds, unless 0 <= min < max <= 1 on
// every axis (NaN is refused).
Result<void> validateCrop(const CropBox& crop);

// Inside [0,1] on every axis: a point of the box's own coordinates (or of
// the volume's texture coordinates) that lies in it. NaN is outside.
inline bool insideUnitBox(glm::dvec3 p) {
    return p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 1.0 && p.z >= 0.0 && p.z <= 1.0;
}

// Volume texture coordinates -> [0,1] of the box, and back.
inline glm::dvec3 toBox(const CropBox& box, glm::dvec3 volume) { return (volume - box.min) / box.size(); }
inline glm::dvec3 fromBox(const CropBox& box, glm::dvec3 inBox) { return box.min + inBox * box.size(); }

}  // namespace volfocus
