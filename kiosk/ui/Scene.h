#pragma once
// The Scene: the single source of truth for what is on screen. Everything a
// frame shows (and a snapshot or the persisted view state saves) is here;
// the renderer and the overlays only read it, and it changes only through
// applyCommand.

#include "core/Camera.h"
#include "core/CaseDefaults.h"
#include "core/CompositeMode.h"
#include "core/CropBox.h"
#include "core/FocusContext.h"
#include "core/FocusRegion.h"
#include "core/RenderPreset.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"
#include "kiosk/ui/Measurement.h"

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace volfocus::ui {

// The four panes of the thesis' interface (7.2.1).
enum class Pane { Axial, Coronal, Sagittal, Volume };
inline constexpr int kPaneCount = 4;
const char* toString(Pane pane);
SliceOrientation sliceOrientation(Pane pane);  // Volume reads as Axial

struct Layout {
    Pane active = Pane::Volume;     // the pane the joystick and 3D mouse act on
    std::optional<Pane> maximised;  // one pane over the whole screen, or the quad view
    bool operator==(const Layout&) const = default;
};

// What a case brings besides its geometry, found when it loads; like the
// default focus it is the case's own, and reset returns to it.
struct CaseLook {
    // The preset it starts with (core/CaseDefaults.h, startingPreset);
    // empty: none, the grey ramps of the window alone.
    std::string preset;
    // A body mask was computed (CT only: its threshold is in HU), so the
    // 3D view can hide the table and head holder.
    bool bodyMask = false;
    // The inclusive voxel box the 3D view frames: the body's where the mask
    // found one; none: the whole volume.
    std::optional<VoxelBox> bodyBox;
};

// Which effects were on when the focus and context effects were switched
// off in one step (the F+C toggle of 7.2.2 and 7.2.3); their parameters
// stay in the scene, so switching back on gives the same picture.
struct EffectsSetAside {
    MappingKind mapping = MappingKind::None;
    AttenuationMode attenuation = AttenuationMode::Off;
    bool highlight = false;
    bool operator==(const EffectsSetAside&) const = default;
};

struct Scene {
    std::string caseId;
    VolumeGeometry geometry;
    FocusRegion defaultFocus;  // the case's own, restored by nothing but reopening
    CaseLook look;             // the case's own, as the default focus

    Camera camera;
    FocusRegion focus;
    FocusContextParams effects;
    // Set while the effects are switched off (ToggleEffects); any effect
    // switched on by hand, and the reset, drop it.
    std::optional<EffectsSetAside> effectsSetAside;
    TransferFunction transfer;
    CompositeMode compositeMode = CompositeMode::Composite;
    // Composite only: lit (core/Shading.h, the default) or the thesis'
    // unshaded "as is" rendering, one press of Rotate's option away.
    bool shaded = true;
    // The render preset (core/RenderPreset.h) by name: its colour and
    // opacity curves, read through `transfer`'s windows; empty: none, the
    // grey ramps (every view state written before presets).
    std::string preset;
    // Samples outside the body mask are hidden in the 3D view (the table,
    // the head holder); the slices always show everything. Without a mask
    // (not CT) it changes nothing.
    bool hideOutsideBody = true;
    CropBox crop;  // normalized texture coordinates
    // The slice views cross at this point; locked to the focus centre by
    // default (the "lock slice to focus region" of 7.2.1, asked for in 8.5.2).
    glm::dvec3 sliceCentreLps{0.0};
    bool slicesLockedToFocus = true;
    std::array<double, 3> sliceViewHeightMm{250.0, 250.0, 250.0};
    std::array<glm::dvec2, 3> slicePanMm{};  // screen right/up offset of each slice view
    Layout layout;
    // Measure mode's distances and Dome/neck mode's widths, in the order
    // they were placed; the reset clears them.
    std::vector<Measurement> measurements;
    // The point "focus here" last picked on the 3D view (LPS mm), marked
    // in the views; the reset clears it.
    std::optional<glm::dvec3> focusPickLps;
};

// The margin, as a fraction of the 3D pane's width and height on each side,
// that the body keeps from the pane's edges when framed: room for the
// orientation letters at the middle of each edge.
inline constexpr double kFrameMargin = 0.1;

// A scene for a freshly opened case: seen from the front, the body (or the
// whole volume) framed to fill a 3D pane of width / height `volumeAspect`
// (0: the volume's own framing, for no pane in particular), slices through
// the focus centre, no effects (7.3.2: effects start off), the case's
// preset with its windows, lighting and mode.
Scene makeScene(const std::string& caseId, const VolumeGeometry& geometry, const FocusRegion& defaultFocus,
                const CaseLook& look = {}, double volumeAspect = 0.0);

// The one-press reset the evaluation asked for: view (framed for a 3D pane
// of `volumeAspect`, as makeScene), magnification and effects back to the
// start, the case's preset, the table hidden again, the measurements
// cleared. The focus region and the
// windows, which the user set up on purpose, stay, unless the preset
// changes back: its curves come with its own windows.
void resetView(Scene& scene, double volumeAspect = 0.0);

// The camera a reset gives for a 3D pane of width / height `aspect`: core's
// framedCamera of CaseLook::bodyBox, in perspective, up to kFrameMargin.
// Aspect 0: frameVolume's camera.
Camera framedCamera(const Scene& scene, double aspect);
// The camera is exactly the framed one for `aspect`: untouched since a reset.
bool cameraIsFramed(const Scene& scene, double aspect);

// The preset, or nullptr for none (or a name no built-in has).
const RenderPreset* currentPreset(const Scene& scene);
// The presets Window mode steps through, in file name order: the built-ins
// for the case's kind of values (HU or 8-bit, as its own preset's), so
// that a CT never steps into a preset for 0-255 values. All of them when the
// case has no preset.
std::vector<const RenderPreset*> presetChoices(const Scene& scene);
// The preset's curves with its own windows, lighting and render mode.
void applyPreset(Scene& scene, const RenderPreset& preset);
// "CT angiography", or "no preset".
std::string presetTitle(const Scene& scene);

// The focus centre in patient LPS millimetres (core/FocusRegion.h).
glm::dvec3 focusCentreLps(const Scene& scene);
// A direction in LPS as millimetres along the volume's own axes.
glm::dvec3 lpsToVolumeDirection(const VolumeGeometry& geometry, glm::dvec3 lps);

// The slice view a pane shows (Volume has none).
SliceView sliceView(const Scene& scene, Pane pane);

// A mapping, an attenuation or the highlight is on.
bool effectsOn(const Scene& scene);

// True when a mapping distorts the picture ("DISTORTED - NOT TO SCALE").
bool isDistorted(const Scene& scene);

// The 3D view's rendering as the view state writes it (shaded, composite,
// mip) and as the mode line shows it (shaded, as is, MIP).
const char* renderModeName(const Scene& scene);
const char* renderModeTitle(const Scene& scene);

}  // namespace volfocus::ui
