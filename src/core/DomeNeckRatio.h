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

}  // namespace volfocus
