#pragma once
// The highlighting effect (5.3.3): a per-axis highlight value in [0,1],
// multiplied over the axes, that tints the voxel colour towards a user colour
// with the colourising method of eq. 5.5.

#include "core/Attenuation.h"
#include "core/Result.h"

#include <glm/vec3.hpp>

namespace volfocus {

struct HighlightParams {
    bool enabled = false;
    EffectFunction function = EffectFunction::Quadratic;
    // The thesis' alternative: a constant 1 inside the displayed focus region
    // and 0 outside, instead of the fall-off around the centre.
    bool restrictToFocus = false;
    glm::dvec3 colour{0.0, 1.0, 0.0};  // normalized RGB

    bool operator==(const HighlightParams&) const = default;
};

Result<void> validateHighlightParams(const HighlightParams& params);

// One axis: max(1 - 2 |x_f - x'|, 0)^k, or the focus-region constant.
template <typename Real>
Real highlight(const HighlightParams& params, Real centre, Real focusMin, Real focusMax, Real displayed);

// Eq. 5.5: V = max(V - (1 - H) * h, 0), which keeps the voxel's own shading
// instead of replacing it by H as a linear blend would.
glm::dvec3 colourise(glm::dvec3 voxelColour, glm::dvec3 highlightColour, double amount);

}  // namespace volfocus
