#include "core/DisplayedPoint.h"

#include "core/Camera.h"
#include "core/CropBox.h"
#include "core/Format.h"

#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

namespace {

// Largest component of |inverse(displayed) - original|, in the domain.
double residual(const FocusContext& context, glm::dvec3 displayed, glm::dvec3 original) {
    const glm::dvec3 r = evaluateEffects(context, displayed).original - original;
    return std::max({std::abs(r.x), std::abs(r.y), std::abs(r.z)});
}

// Axis a of the lens with the other two displayed coordinates held:
// original_a = x'_a - offset_a(x'_a) k, k = mask_b mask_c in [0, 1]. Both x'
// and x' - offset_a(x') (the axis' own inverse) are non-decreasing and map
// [0,1] onto [0,1], so the left side is too, and bisection finds x'_a.
double solveAxis(const FocusContext& context, int a, double k, double original) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double value = mid - evaluateAxis(context, a, mid).offset * k;
        (value < original ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// The lens: sweeps of one-axis solves (nonlinear Gauss-Seidel), which cannot
// leave [0,1]^3 and need no Jacobian; near the magnified focus of a strong
// lens the Jacobian's determinant falls to 1e-4, where Newton's steps fail.
glm::dvec3 solveLens(const FocusContext& context, glm::dvec3 d, glm::dvec3 original) {
    for (int sweep = 0; sweep < 400 && residual(context, d, original) > kDisplayedPointTolerance; ++sweep) {
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            const double k = evaluateAxis(context, b, d[b]).mask * evaluateAxis(context, c, d[c]).mask;
            d[a] = solveAxis(context, a, k, original[a]);
        }
    }
    return d;
}

}  // namespace

Result<glm::dvec3> displayedPoint(const FocusContext& context, glm::dvec3 original) {
    const glm::dvec3 inDomain = toBox(context.domain, original);
    if (!insideUnitBox(inDomain)) return original;
    // Bifocal and fisheye: the axes are independent and the per-axis forward
    // map is the answer; it also starts the lens' sweeps.
    glm::dvec3 d;
    for (int a = 0; a < 3; ++a) d[a] = forwardMap(context.axes[a], inDomain[a]);
    if (context.params.mapping.kind == MappingKind::VolumeLens) d = solveLens(context, d, inDomain);
    const double r = residual(context, d, inDomain);
    if (!(r <= kDisplayedPointTolerance)) {
        return Error{format("The displayed position of the texture point ({}, {}, {}) was not found: the {} "
                            "mapping's inverse misses it by {}.",
                            original.x, original.y, original.z, toString(context.params.mapping.kind), r)};
    }
    return fromBox(context.domain, d);
}

Result<glm::dvec3> displayedPatientPoint(const VolumeGeometry& geometry, const std::optional<FocusContext>& effects,
                                         glm::dvec3 lps) {
    if (!effects) return lps;
    VOLFOCUS_TRY(auto displayed, displayedPoint(*effects, glm::dvec3(lpsToTexture(geometry) * glm::dvec4(lps, 1.0))));
    return glm::dvec3(textureToLps(geometry) * glm::dvec4(displayed, 1.0));
}

}  // namespace volfocus
