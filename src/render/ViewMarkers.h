#pragma once
// The view markers, lines drawn over a view to mark places in it: the focus
// region in the 3D view (the edges of the displayed, i.e. magnified, focus
// box), and in the slice views the focus outline where the slice cuts that
// box plus the slice axes (where the other two slice planes cross this one);
// in every view, the rulers of distance measurements.
// Geometry is computed on the CPU in pixels and drawn as GL lines.

#include "core/Camera.h"
#include "core/FocusContext.h"
#include "core/Result.h"
#include "core/SliceScreen.h"
#include "render/GlObjects.h"
#include "render/RenderTarget.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <optional>
#include <vector>

namespace volfocus::render {

struct ViewMarkerLine {
    glm::dvec2 from{0.0};  // pixels, (0, 0) top-left
    glm::dvec2 to{0.0};
    glm::vec4 colour{1.0f};
};

inline constexpr glm::vec4 kFocusColour{1.0f, 0.85f, 0.0f, 1.0f};
inline constexpr glm::vec4 kRulerColour{0.25f, 0.9f, 1.0f, 1.0f};

// The displayed focus box: per axis the forward image of the focus interval
// (AxisMapping::displayedMin/Max), in the volume's texture coordinates.
void displayedFocusBox(const FocusContext& context, glm::dvec3& min, glm::dvec3& max);

// The 12 edges of the displayed focus box seen by `camera` (edges with an
// end behind the eye are left out).
std::vector<ViewMarkerLine> focusBoxLines(const Camera& camera, const VolumeGeometry& geometry,
                                          const FocusContext& context, int width, int height,
                                          glm::vec4 colour = kFocusColour);

// The outline where the slice plane cuts the displayed focus box (empty when
// it does not), and the two slice axes through `axesCentreLps`.
std::vector<ViewMarkerLine> sliceMarkerLines(const SliceView& view, const VolumeGeometry& geometry,
                                             const std::optional<FocusContext>& context, glm::dvec3 axesCentreLps,
                                             int width, int height);

// A measurement between two patient points as a slice view shows it: the
// segment through the mapping (a curve where the view is distorted) and a
// tick across each end. Empty when the slice shows neither point.
std::vector<ViewMarkerLine> sliceRulerLines(const SliceScreen& screen, glm::dvec3 fromLps, glm::dvec3 toLps);

// The same in the 3D view: the displayed segment, projected, in
// kRulerSegments pieces. With `hidden` (core/VolumePick.h,
// hiddenRulerPieces, for kRulerSegments): a piece behind a surface the
// picture shows is dashed and dimmed, not drawn over it.
inline constexpr int kRulerSegments = 64;
inline constexpr glm::vec4 kHiddenRulerColour{0.25f, 0.9f, 1.0f, 0.45f};
std::vector<ViewMarkerLine> volumeRulerLines(const Camera& camera, const VolumeGeometry& geometry,
                                             const std::optional<FocusContext>& context, glm::dvec3 fromLps,
                                             glm::dvec3 toLps, int width, int height,
                                             const std::vector<bool>* hidden = nullptr);

class ViewMarkerRenderer {
public:
    static Result<ViewMarkerRenderer> create();
    // Draws over what the target holds.
    Result<void> draw(const std::vector<ViewMarkerLine>& lines, const RenderTarget& target);

private:
    ViewMarkerRenderer() = default;
    Program program_;
    VertexArray vertexArray_;
    Buffer vertices_;
};

}  // namespace volfocus::render
