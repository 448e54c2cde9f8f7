#pragma once
// What Measure and Dome/neck modes place: two patient points in LPS
// millimetres, each the tissue a picked pixel showed (core/SliceScreen.h:
// through the inverse mapping). Kept in patient space, not in pixels, so that
// it survives zoom, pan, a mapping switched on or off and a resume, and so
// that its length is the true distance however distorted the view it was
// picked on.
//
// Dome/neck mode places an aneurysm's dome width, then its neck width, then
// the dome's height: from the neck's centre (its from end, placed by the
// tool) to a point on the dome's far wall. A neck is read against the dome
// placed just before it, a height against the neck before it
// (core/DomeNeckRatio.h: the dome/neck ratio, the aspect ratio), so that
// they need no bond of their own and a dragged end changes a ratio at once.

#include "core/DomeNeckRatio.h"
#include "core/Result.h"
#include "core/Volume.h"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace volfocus::ui {

enum class MeasurementKind { Distance, DomeWidth, NeckWidth, DomeHeight };
inline constexpr int kMeasurementKindCount = 4;
const char* toString(MeasurementKind kind);  // "distance", "dome", "neck", "height": the view state's words

struct Measurement {
    glm::dvec3 fromLps{0.0};
    glm::dvec3 toLps{0.0};
    MeasurementKind kind = MeasurementKind::Distance;

    double distanceMm() const { return glm::distance(fromLps, toLps); }
    bool operator==(const Measurement&) const = default;
};

// The dome the neck at `neck` is read against: the dome width right before
// it. None for a distance, a dome, or a neck with no dome before it.
std::optional<std::size_t> domeOfNeck(const std::vector<Measurement>& measurements, std::size_t neck);

// The neck at `neck` against its dome, each width known to a voxel of
// `geometry` along it; refused for a neck with no dome before it, or one too
// narrow to read.
Result<DomeNeckRatio> domeNeckRatioOf(const std::vector<Measurement>& measurements, std::size_t neck,
                                      const VolumeGeometry& geometry);

// The neck the height at `height` is read against: the neck width right
// before it. None for anything else.
std::optional<std::size_t> neckOfHeight(const std::vector<Measurement>& measurements, std::size_t height);

// The height at `height` over its neck (core/DomeNeckRatio.h, aspectRatio),
// the height known to a voxel of `geometry` along it.
Result<AspectRatio> aspectRatioOf(const std::vector<Measurement>& measurements, std::size_t height,
                                  const VolumeGeometry& geometry);

}  // namespace volfocus::ui
