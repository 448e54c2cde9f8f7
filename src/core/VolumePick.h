#pragma once
// A pick in the 3D view: the patient point a screen point of the picture
// shows (DESIGN.md, Coordinates and safety). Along that point's ray, with the
// picture's own ray model (core/RayModel.h: crop, step, transfer function,
// attenuation, body mask, mapping), the first displayed point where the
// accumulated opacity reaches kPickOpacity; taken back through the inverse
// mapping to the original volume and from there to LPS millimetres. A ray
// that never gathers that much picks nothing, and says why.
//
// The walk is the CPU reference renderer's own (walkReferenceRay): one ray
// costs milliseconds on the CPU, so a click needs no second render target on
// the GPU, and the pick is the oracle's point by construction.
//
// The level: along a ray, the accumulated opacity A(t) is the share of an
// opaque pixel's colour gathered in front of t (eq. 2.3, front to back), so
// A = 1/2 is the median depth of what the pixel shows: half of the picture
// at that pixel lies in front of the point, half behind. At a sharp surface
// that is the surface; before a vessel wall it is not fooled by faint haze
// (as a low level is), and it stops in a thin wall a high level passes
// through. A ray whose pixel shows less than half cover picks nothing.
// A MIP has no depth of opacity: its pick is the sample that gives the
// pixel its grey, the brightest.

#include "core/ReferenceRenderer.h"
#include "core/RenderParams.h"
#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace volfocus {

inline constexpr double kPickOpacity = 0.5;

struct VolumePick {
    // The patient point picked (the original volume's), when there is one.
    std::optional<glm::dvec3> lps;
    // Where it is shown: on the screen point's ray, in the displayed volume
    // (LPS); it projects back to the screen point. A marker goes here.
    glm::dvec3 displayedLps{0.0};
    // The accumulated opacity at the point (kPickOpacity), or what the whole
    // ray gathered when it picks nothing; a MIP: the grey of its sample.
    double opacity = 0.0;
    // Why nothing is picked, as a sentence; empty when something is.
    std::string missed;
};

// The pick at screen point `point` ((0, 0) the top-left corner of the
// width x height 3D view, pixel centres at +0.5). Fails only for a scene the
// reference renderer refuses; a miss is a VolumePick without lps.
Result<VolumePick> pickVolume(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                              glm::dvec2 point, ReferenceQuality quality = {});

// "(12.3, -4.5, 6.7) mm, opacity 0.50" or the sentence saying why not.
std::string pickText(const VolumePick& pick);

// A ruler in the 3D view, depth-tested against the picture: the straight
// segment fromLps-toLps cut into `segments` pieces, each hidden where the
// picture shows a surface in front of its middle (displayed through the
// mapping): the pick at the pixel it projects to lies nearer the eye by more
// than a voxel's largest side. A ruler between two picked points is seen at
// its ends and hidden where it passes behind tissue.
// `pickAt` picks at a screen point of the width x height view (pickVolume
// with the picture's params, or the kiosk's picker); `toleranceMm` is the
// volume's largest voxel side.
using PickAt = std::function<Result<VolumePick>(glm::dvec2 point)>;
Result<std::vector<bool>> hiddenRulerPieces(const VolumeGeometry& geometry, const Camera& camera,
                                            const std::optional<FocusContext>& effects, int width, int height,
                                            glm::dvec3 fromLps, glm::dvec3 toLps, int segments, const PickAt& pickAt);

}  // namespace volfocus
