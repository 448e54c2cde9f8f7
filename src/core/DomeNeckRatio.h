#pragma once
// The dome-to-neck ratio of a saccular aneurysm: the dome's width against
// the width of its neck, the two numbers the choice of clip (or of coils)
// reads. A neck of 4 mm or more, or a ratio under 2, is the definition of a
// wide neck that most of the literature uses.
//
// Each width is the distance between two points a user placed on a view.
// A view resolves a voxel and no finer, so each end may be half a voxel from
// the edge meant, and the width is known to one voxel's extent along it; the
// ratio then only to a range. The neck's class is read from that range, so
// that a neck near the limit is called borderline instead of either.

#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <string>

namespace volfocus {

enum class NeckClass { Narrow, Wide, Borderline };
const char* toString(NeckClass neck);  // "narrow neck", "wide neck", "borderline neck"

inline constexpr double kWideNeckMm = 4.0;
inline constexpr double kWideNeckRatio = 2.0;

// A width and how far off it may be, either way.
struct Width {
    double mm = 0.0;
    double toleranceMm = 0.0;
};

// Between two patient points: the tolerance is the extent of one of g's
// voxels along the segment (its longest side when the points coincide), so
// a width across thick slices is known less well than one within a slice.
Width widthBetween(const VolumeGeometry& g, glm::dvec3 fromLps, glm::dvec3 toLps);

struct DomeNeckRatio {
    Width dome;
    Width neck;
    double ratio = 0.0;  // dome / neck
    // The ratio with each width off by its tolerance, the worst way.
    double lowestRatio = 0.0;
    double highestRatio = 0.0;
    NeckClass neckClass = NeckClass::Borderline;
};

// Refused when a width is not finite or the neck is no wider than its own
// tolerance (the ratio would have no upper bound).
Result<DomeNeckRatio> domeNeckRatio(Width dome, Width neck);

// "dome/neck 1.41 (1.14-1.76), wide neck".
std::string domeNeckText(const DomeNeckRatio& r);

// The aspect ratio, the measure of rupture risk that no single slice shows:
// the dome's height, from the neck's centre (the middle of the neck's two
// points) to a point on the dome's far wall, over the neck's width (the
// "depth / neck" of Nader-Sepahi et al., Neurosurgery 2004). The neck's
// centre is known as well as either end (half a voxel), so the height too is
// known to one voxel's extent along it: domeHeight is widthBetween from the
// centre.
Width domeHeight(const VolumeGeometry& g, glm::dvec3 neckFromLps, glm::dvec3 neckToLps, glm::dvec3 farWallLps);

struct AspectRatio {
    Width height;
    Width neck;
    double ratio = 0.0;  // height / neck
    double lowestRatio = 0.0;
    double highestRatio = 0.0;
};

// Refused as domeNeckRatio refuses.
Result<AspectRatio> aspectRatio(Width height, Width neck);

// The published figure shown beside the ratio, as information and never as
// a verdict: in Weir et al., "The aspect ratio (dome/neck) of ruptured and
// unruptured aneurysms" (J Neurosurg 2003; 774 aneurysms in 532 patients),
// an aspect ratio of 1.38 or less was found in 45 % of the unruptured
// aneurysms and 7 % of the ruptured ones, and the odds of rupture above 3.47
// were 20 times those at 1.38 or less. (Weir measured the dome's largest
// dimension where this measures its height from the neck's centre; for a
// saccular dome over its neck the two are close.)
inline constexpr double kLowAspectRatio = 1.38;
inline constexpr double kHighAspectRatio = 3.47;
inline constexpr const char* kAspectRatioSource = "Weir et al., J Neurosurg 2003";

// "aspect ratio 1.05 (0.87-1.27)".
std::string aspectRatioText(const AspectRatio& r);
// Where the ratio's range lies against Weir's figures, as information:
// "<= 1.38: found in 45 % of unruptured and 7 % of ruptured aneurysms
// (Weir et al., J Neurosurg 2003)", and the like for the range above 3.47
// and between.
std::string aspectRatioReference(const AspectRatio& r);

}  // namespace volfocus
