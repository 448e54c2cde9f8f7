#pragma once
// A slice view as it is on screen, and the way between its pixels and the
// patient's millimetres through whatever mapping it shows. A pixel shows
// the tissue at the inverse mapping of its displayed point (the slice
// renderers sample exactly that); so a point picked on a magnified view
// goes back to the voxel it shows, and a distance between two picked points
// is the true distance in the patient, however the view is distorted.
// The other way, a patient point appears where the forward mapping puts it
// (core/DisplayedPoint.h), and only if that displayed point lies on this
// slice.

#include "core/Camera.h"
#include "core/FocusContext.h"
#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace volfocus {

struct SliceScreen {
    SliceView view;  // orientation, centre and zoom (viewHeightMm)
    VolumeGeometry geometry;
    std::optional<FocusContext> effects;  // none: an undistorted view
    int width = 1;                        // pixels
    int height = 1;
};

// The patient point (LPS mm) that the pixel position `pixel` shows ((0, 0)
// the top-left corner, pixel centres at +0.5). Fails with the reason when
// the position shows no tissue: off the image, or outside the volume.
Result<glm::dvec3> patientPointAt(const SliceScreen& screen, glm::dvec2 pixel);

// How far from the slice plane a displayed point may lie and still count as
// shown by the slice: half the voxel spacing along the slice's normal.
double sliceHalfThicknessMm(const SliceScreen& screen);

// The pixel position showing the patient point `lps`. Fails with the reason
// when the point is outside the volume, lies off this slice (its displayed
// point is more than sliceHalfThicknessMm from the plane) or off the image.
Result<glm::dvec2> pixelShowing(const SliceScreen& screen, glm::dvec3 lps);

// A straight segment between two patient points as the slice shows it: a
// curve under a mapping, drawn as `segments` pieces (pixel positions, the
// component along the slice normal dropped).
std::vector<glm::dvec2> segmentOnSlice(const SliceScreen& screen, glm::dvec3 fromLps, glm::dvec3 toLps,
                                       int segments = 64);

}  // namespace volfocus
