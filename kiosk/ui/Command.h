#pragma once
// Commands: plain data for every change of the Scene, and the requests the
// app carries out (opening a case, saving a snapshot). The state machine
// produces them; applyCommand is the only code that changes a Scene.

#include "kiosk/ui/Scene.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace volfocus::ui {

enum class CommandKind {
    // Scene changes.
    Orbit,              // value.x yaw about the patient's superior axis, value.y pitch (radians)
    Roll,               // value.x radians
    Zoom,               // value.x factor, > 1 magnifies
    Pan,                // pane, value.xy in normalized device units
    MoveFocus,          // value = LPS millimetres
    ScaleFocus,         // value.x factor for the half-size
    AdjustMapping,      // value.x added to the magnification (fisheye: distortion)
    CycleMapping,       // none -> bifocal -> fisheye -> lens -> none
    CycleAttenuation,   // off -> linear -> quadratic -> cubic -> viewpoint -> off: effect and function in one step
    AdjustAttenuation,  // value.x viewpoint power, value.y region fraction
    CycleHighlight,     // off -> linear -> quadratic -> cubic -> focus only -> off
    ToggleEffects,      // every effect off, their kinds set aside; again: back on (Scene::effectsSetAside)
    MoveSlice,          // pane, value.x millimetres along the pane's normal
    ToggleSliceLock,
    ZoomSlice,           // pane, value.x factor
    PanSlice,            // pane, value.xy millimetres
    AdjustWindow,        // index 0 colour ramp, 1 opacity ramp; value.x centre, value.y width (HU)
    NextPreset,          // value.x +1 next, -1 previous, of presetChoices (wraps; from none: the case's own)
    ToggleOutsideBody,   // hide or show what lies outside the body mask (no mask: nothing)
    AdjustCrop,          // index = axis; value.x added to the minimum, value.y to the maximum
    ToggleComposite,     // shaded -> as is (unshaded) -> MIP -> shaded
    SelectPane,          // pane
    ToggleMaximise,      // the active pane; value.x, value.y the 3D pane's aspect before and after
                         // (0: unknown): a camera framed for the one is framed again for the other
    Reset,               // value.x the 3D pane's aspect to frame the body for (0: none in particular)
    AddMeasurement,      // value, value2: its two ends, LPS millimetres; index = its MeasurementKind
    MoveMeasurementEnd,  // index = 2 x measurement + end (0 from, 1 to); value = LPS millimetres
    FocusHere,           // value = the point picked on the 3D view, LPS mm: the focus centre goes there, marked
    // Requests for the app.
    OpenCase,  // text = case id, index 1 = then play its session
    CloseCase,
    SaveSnapshot,
    RestoreSnapshot,
    ShowNotice,  // text = a sentence for the screen (a point Measure mode refused, and why)
    SendToPacs,  // text = case id: the view on screen and its measurements into the outbox (issue 27)
};

const char* toString(CommandKind kind);
bool isSceneCommand(CommandKind kind);

struct Command {
    Command(CommandKind k = CommandKind::Reset, Pane p = Pane::Volume, int i = 0, glm::dvec3 v = glm::dvec3(0.0),
            std::string t = {})
        : kind(k), pane(p), index(i), value(v), text(std::move(t)) {}

    CommandKind kind = CommandKind::Reset;
    Pane pane = Pane::Volume;
    int index = 0;
    glm::dvec3 value{0.0};
    std::string text;
    glm::dvec3 value2{0.0};  // a second point (AddMeasurement)
};

// Applies a scene command; requests for the app leave the scene alone.
// Every change keeps the scene valid: the focus centre stays inside the
// volume, sizes and magnifications inside their accepted ranges, the crop
// box non-empty, and locked slices on the focus centre.
void applyCommand(Scene& scene, const Command& command);

}  // namespace volfocus::ui
