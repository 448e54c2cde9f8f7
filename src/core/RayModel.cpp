#include "core/RayModel.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

namespace volfocus {

double opacityUnitMm(const VolumeGeometry& g) { return std::min({g.spacingMm.x, g.spacingMm.y, g.spacingMm.z}); }

double stepMm(const VolumeGeometry& g, double stepVoxels) { return stepVoxels * opacityUnitMm(g); }

double rayStartJitter(int x, int y) {
    // 0.06711056 * 2^24 and 0.00583715 * 2^24: m / 2^24 = fract(a x + b y).
    const std::uint32_t m =
        (static_cast<std::uint32_t>(x) * 1125906u + static_cast<std::uint32_t>(y) * 97930u) & 0xFFFFFFu;
    // 13564 / 2^8 = 52.984: the product's low 32 bits, shifted by 8, are
    // fract(52.984 m / 2^24) in 24 bits.
    return static_cast<double>((m * 13564u) >> 8) / 16777216.0;
}

std::optional<RayInterval> clipRayToBox(glm::dvec3 origin, glm::dvec3 direction, const CropBox& box) {
    RayInterval inside{0.0, std::numeric_limits<double>::infinity()};
    for (int a = 0; a < 3; ++a) {
        if (direction[a] == 0.0) {
            if (origin[a] < box.min[a] || origin[a] > box.max[a]) return std::nullopt;
            continue;
        }
        double t0 = (box.min[a] - origin[a]) / direction[a];
        double t1 = (box.max[a] - origin[a]) / direction[a];
        if (t0 > t1) std::swap(t0, t1);
        inside.enter = std::max(inside.enter, t0);
        inside.exit = std::min(inside.exit, t1);
    }
    if (!(inside.exit > inside.enter)) return std::nullopt;
    return inside;
}

int adaptiveSegmentUnits(double stretch) {
    int units = kAdaptiveSubdivision;
    // 1% slack: rounding must not halve the step of an unmapped ray.
    while (units > 1 && stretch > 1.01 * (kAdaptiveSubdivision / units)) units /= 2;
    return units;
}

}  // namespace volfocus
