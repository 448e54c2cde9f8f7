#include "core/SliceScreen.h"

#include "core/CropBox.h"
#include "core/DisplayedPoint.h"
#include "core/Format.h"

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

namespace {

bool onImage(const SliceScreen& s, glm::dvec2 p) {
    return p.x >= 0.0 && p.y >= 0.0 && p.x <= s.width && p.y <= s.height;
}

glm::dvec3 transformPoint(const glm::dmat4& m, glm::dvec3 p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

std::string lpsText(glm::dvec3 p) { return format("({}, {}, {}) mm", p.x, p.y, p.z); }

}  // namespace

Result<glm::dvec3> patientPointAt(const SliceScreen& s, glm::dvec2 pixel) {
    if (!onImage(s, pixel)) {
        return Error{format("The point ({}, {}) is off the {} view of {} x {} pixels.", pixel.x, pixel.y,
                            toString(s.view.orientation), s.width, s.height)};
    }
    const glm::dvec3 displayed = transformPoint(lpsToTexture(s.geometry), slicePoint(s.view, s.width, s.height, pixel));
    if (!insideUnitBox(displayed)) {
        return Error{format("The point ({}, {}) of the {} view is outside the volume.", pixel.x, pixel.y,
                            toString(s.view.orientation))};
    }
    const glm::dvec3 original = s.effects ? evaluateEffectsInVolume(*s.effects, displayed).original : displayed;
    return transformPoint(textureToLps(s.geometry), original);
}

double sliceHalfThicknessMm(const SliceScreen& s) {
    // The voxel's extent along the normal: |A^-1 n| voxels per mm inverted,
    // with A the linear part of voxelToLps.
    const glm::dvec3 normal = sliceBasis(s.view.orientation).normal;
    const glm::dmat3 toVoxel = glm::inverse(glm::dmat3(s.geometry.voxelToLps));
    const glm::dvec3 perMm = toVoxel * normal;
    const double voxelsPerMm = std::max({std::abs(perMm.x), std::abs(perMm.y), std::abs(perMm.z)});
    return 0.5 / voxelsPerMm;
}

Result<glm::dvec2> pixelShowing(const SliceScreen& s, glm::dvec3 lps) {
    if (!insideUnitBox(transformPoint(lpsToTexture(s.geometry), lps))) {
        return Error{format("The point {} is outside the volume.", lpsText(lps))};
    }
    VOLFOCUS_TRY(auto displayed, displayedPatientPoint(s.geometry, s.effects, lps));
    const glm::dvec3 normal = sliceBasis(s.view.orientation).normal;
    const double off = glm::dot(displayed - s.view.centreLps, normal);
    const double limit = sliceHalfThicknessMm(s);
    if (std::abs(off) > limit) {
        return Error{format("The point {} is not on this {} slice: it is shown {} mm from its plane (at most {} mm "
                            "counts as on it).",
                            lpsText(lps), toString(s.view.orientation), std::abs(off), limit)};
    }
    const glm::dvec2 pixel = sliceScreenPoint(s.view, s.width, s.height, displayed);
    if (!onImage(s, pixel)) {
        return Error{format("The point {} is on this {} slice but off the image, at pixel ({}, {}).", lpsText(lps),
                            toString(s.view.orientation), pixel.x, pixel.y)};
    }
    return pixel;
}

std::vector<glm::dvec2> segmentOnSlice(const SliceScreen& s, glm::dvec3 fromLps, glm::dvec3 toLps, int segments) {
    segments = std::max(segments, 1);
    std::vector<glm::dvec2> curve;
    curve.reserve(static_cast<std::size_t>(segments) + 1);
    for (int i = 0; i <= segments; ++i) {
        const glm::dvec3 p = glm::mix(fromLps, toLps, static_cast<double>(i) / segments);
        auto displayed = displayedPatientPoint(s.geometry, s.effects, p);
        curve.push_back(sliceScreenPoint(s.view, s.width, s.height, displayed ? *displayed : p));
    }
    return curve;
}

}  // namespace volfocus
