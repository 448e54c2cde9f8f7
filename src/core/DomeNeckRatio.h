#pragma once
// The dome-to-neck ratio of a saccular aneurysm: the dome's width against
// the width of its neck, the two numbers the choice of clip (or of coils)
// reads. A neck of 4 mm or more, or a ratio under 2, is the definition of a
// wide neck that most of the literature uses.
//
// Each width is the distance between two points a user placed on a view,
// each within `pointToleranceMm` of where they meant (half a voxel: a view
// shows no finer). A width is then known to +-2 tolerances, and the ratio
// only to a range; the class is read from that range, so that a neck near
// the limit is called borderline instead of either.

#include "core/Result.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <string>

namespace volfocus {

enum class NeckClass { Narrow, Wide, Borderline };
const char* toString(NeckClass neck);  // "narrow neck", "wide neck", "borderline neck"

inline constexpr double kWideNeckMm = 4.0;
inline constexpr double kWideNeckRatio = 2.0;

struct DomeNeckRatio {
    double domeMm = 0.0;
    double neckMm = 0.0;
    double ratio = 0.0;  // dome / neck
    // The ratio with each width off by up to 2 tolerances, the worst way.
    double lowestRatio = 0.0;
    double highestRatio = 0.0;
    NeckClass neck = NeckClass::Borderline;
};

// Half of a voxel's longest side: how far from the tissue meant a point
// placed on a view may be.
inline double pointToleranceMm(glm::dvec3 spacingMm) { return 0.5 * std::max({spacingMm.x, spacingMm.y, spacingMm.z}); }

// Refused when a width is not finite or the neck is no wider than its own
// uncertainty (the ratio would have no upper bound).
Result<DomeNeckRatio> domeNeckRatio(double domeMm, double neckMm, double pointToleranceMm);

// "dome/neck 1.44 (1.20-1.80), wide neck".
std::string domeNeckText(const DomeNeckRatio& r);

}  // namespace volfocus
