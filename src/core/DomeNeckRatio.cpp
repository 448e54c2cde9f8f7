#include "core/DomeNeckRatio.h"

#include "core/Format.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volfocus {

const char* toString(NeckClass neck) {
    switch (neck) {
    case NeckClass::Narrow: return "narrow neck";
    case NeckClass::Wide: return "wide neck";
    case NeckClass::Borderline: return "borderline neck";
    }
    return "";
}

namespace {
// A width over the neck's, and the range it may lie in with each known to
// its tolerance (validateWidths keeps the neck wider than its own).
struct RatioRange {
    double ratio, lowest, highest;
};
RatioRange ratioRange(Width a, Width neck) {
    return {a.mm / neck.mm, std::max(0.0, a.mm - a.toleranceMm) / (neck.mm + neck.toleranceMm),
            (a.mm + a.toleranceMm) / (neck.mm - neck.toleranceMm)};
}

Result<void> validateWidths(Width a, Width neck) {
    for (const Width& w : {a, neck})
        if (!std::isfinite(w.mm) || !std::isfinite(w.toleranceMm) || w.mm < 0.0 || w.toleranceMm < 0.0)
            return Error{format("A width of {} mm, known to {} mm, is not a width.", w.mm, w.toleranceMm)};
    if (neck.mm <= neck.toleranceMm) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "The neck's two points are %.2f mm apart, within the %.2f mm that placing them allows; "
                      "place them on either side of the neck.",
                      neck.mm, neck.toleranceMm);
        return Error{text};
    }
    return success();
}
}  // namespace

Width widthBetween(const VolumeGeometry& g, glm::dvec3 fromLps, glm::dvec3 toLps) {
    const glm::dvec3 d = toLps - fromLps;
    const double mm = glm::length(d);
    if (!(mm > 0.0)) return {mm, std::max({g.spacingMm.x, g.spacingMm.y, g.spacingMm.z})};
    // A voxel's extent along d: the sum of its edges' lengths projected on d.
    double extent = 0.0;
    for (int axis = 0; axis < 3; ++axis) extent += std::abs(glm::dot(glm::dvec3(g.voxelToLps[axis]), d / mm));
    return {mm, extent};
}

Result<DomeNeckRatio> domeNeckRatio(Width dome, Width neck) {
    VOLFOCUS_TRY(validateWidths(dome, neck));
    DomeNeckRatio r;
    r.dome = dome;
    r.neck = neck;
    const RatioRange range = ratioRange(dome, neck);
    r.ratio = range.ratio;
    r.lowestRatio = range.lowest;
    r.highestRatio = range.highest;
    const bool surelyWide = neck.mm - neck.toleranceMm >= kWideNeckMm || r.highestRatio < kWideNeckRatio;
    const bool surelyNarrow = neck.mm + neck.toleranceMm < kWideNeckMm && r.lowestRatio >= kWideNeckRatio;
    r.neckClass = surelyWide ? NeckClass::Wide : surelyNarrow ? NeckClass::Narrow : NeckClass::Borderline;
    return r;
}

Width domeHeight(const VolumeGeometry& g, glm::dvec3 neckFromLps, glm::dvec3 neckToLps, glm::dvec3 farWallLps) {
    return widthBetween(g, 0.5 * (neckFromLps + neckToLps), farWallLps);
}

Result<AspectRatio> aspectRatio(Width height, Width neck) {
    VOLFOCUS_TRY(validateWidths(height, neck));
    AspectRatio r;
    r.height = height;
    r.neck = neck;
    const RatioRange range = ratioRange(height, neck);
    r.ratio = range.ratio;
    r.lowestRatio = range.lowest;
    r.highestRatio = range.highest;
    return r;
}

std::string aspectRatioText(const AspectRatio& r) {
    char text[96];
    std::snprintf(text, sizeof text, "aspect ratio %.2f (%.2f-%.2f)", r.ratio, r.lowestRatio, r.highestRatio);
    return text;
}

std::string aspectRatioReference(const AspectRatio& r) {
    char text[200];
    if (r.highestRatio <= kLowAspectRatio) {
        std::snprintf(text, sizeof text, "<= %.2f: found in 45 %% of unruptured and 7 %% of ruptured aneurysms (%s)",
                      kLowAspectRatio, kAspectRatioSource);
    } else if (r.lowestRatio > kHighAspectRatio) {
        std::snprintf(text, sizeof text, "> %.2f: 20 times the odds of rupture of <= %.2f (%s)", kHighAspectRatio,
                      kLowAspectRatio, kAspectRatioSource);
    } else {
        std::snprintf(text, sizeof text,
                      "%s: <= %.2f in 45 %% of unruptured and 7 %% of ruptured aneurysms; > %.2f: 20 times the odds "
                      "of rupture",
                      kAspectRatioSource, kLowAspectRatio, kHighAspectRatio);
    }
    return text;
}

std::string domeNeckText(const DomeNeckRatio& r) {
    char text[96];
    std::snprintf(text, sizeof text, "dome/neck %.2f (%.2f-%.2f), %s", r.ratio, r.lowestRatio, r.highestRatio,
                  toString(r.neckClass));
    return text;
}

}  // namespace volfocus
