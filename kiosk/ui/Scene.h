#pragma once
// The Scene: the single source of truth for what is on screen. Everything a
// frame shows (and a snapshot or the persisted view state saves) is here;
// the renderer and the overlays only read it, and it changes only through
// applyCommand.

#include "core/Camera.h"
#include "core/FocusContext.h"
#include "core/FocusRegion.h"
#include "core/ReferenceRenderer.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"

#include <array>
#include <optional>
#include <string>

namespace volfocus::ui {

// The four panes of the thesis' interface (7.2.1).
enum class Pane { Axial, Coronal, Sagittal, Volume };
inline constexpr int kPaneCount = 4;
const char* toString(Pane pane);
SliceOrientation sliceOrientation(Pane pane);  // Volume reads as Axial

struct Layout {
    Pane active = Pane::Volume;       // the pane the joystick and 3D mouse act on
    std::optional<Pane> maximised;    // one pane over the whole screen, or the quad view
    bool operator==(const Layout&) const = default;
};

struct Scene {
    std::string caseId;
    VolumeGeometry geometry;
    FocusRegion defaultFocus;          // the case's own, restored by nothing but reopening

    Camera camera;
    FocusRegion focus;
    FocusContextParams effects;
    TransferFunction transfer;
    CompositeMode compositeMode = CompositeMode::Composite;
    // Composite only: lit (core/Shading.h, the default) or the thesis'
    // unshaded "as is" rendering, one press of Rotate's option away.
    bool shaded = true;
    CropBox crop;                      // normalized texture coordinates
    // The slice views cross at this point; locked to the focus centre by
    // default (the "lock slice to focus region" of 7.2.1, asked for in 8.5.2).
    glm::dvec3 sliceCentreLps{0.0};
    bool slicesLockedToFocus = true;
    std::array<double, 3> sliceViewHeightMm{250.0, 250.0, 250.0};
    std::array<glm::dvec2, 3> slicePanMm{};  // screen right/up offset of each slice view
    Layout layout;
};

// A scene for a freshly opened case: whole volume in view from the front,
// slices through the focus centre, no effects (7.3.2: effects start off).
Scene makeScene(const std::string& caseId, const VolumeGeometry& geometry, const FocusRegion& defaultFocus);

// The one-press reset the evaluation asked for: view, magnification and
// effects back to the start; the focus region and the colour map, which the
// user set up on purpose, stay.
void resetView(Scene& scene);

// The focus centre in patient LPS millimetres.
glm::dvec3 focusCentreLps(const Scene& scene);
// A direction in LPS as millimetres along the volume's own axes.
glm::dvec3 lpsToVolumeDirection(const VolumeGeometry& geometry, glm::dvec3 lps);

// The slice view a pane shows (Volume has none).
SliceView sliceView(const Scene& scene, Pane pane);

// True when a mapping distorts the picture ("DISTORTED - NOT TO SCALE").
bool isDistorted(const Scene& scene);

// The 3D view's rendering as the view state writes it (shaded, composite,
// mip) and as the mode line shows it (shaded, as is, MIP).
const char* renderModeName(const Scene& scene);
const char* renderModeTitle(const Scene& scene);

} // namespace volfocus::ui
