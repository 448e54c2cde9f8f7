#pragma once
// A distance measured in Measure mode: two patient points in LPS
// millimetres, each the tissue a picked pixel showed (core/SliceScreen.h:
// through the inverse mapping). Kept in patient space, not in pixels, so that
// it survives zoom, pan, a mapping switched on or off and a resume, and so
// that its length is the true distance however distorted the view it was
// picked on.

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace volfocus::ui {

struct Measurement {
    glm::dvec3 fromLps{0.0};
    glm::dvec3 toLps{0.0};

    double distanceMm() const { return glm::distance(fromLps, toLps); }
    bool operator==(const Measurement&) const = default;
};

}  // namespace volfocus::ui
