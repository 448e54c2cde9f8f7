#pragma once
// The Explore modes as one table: per mode, what its option button does (one
// step), how the two rate axes drive its two parameters, or step through
// panes and snapshots, and the option's label and the mode's values on the
// toolbar. The rows change the Scene only through commands (Emit applies
// them at once, as for MeasureTool), so that a recorded session replays the
// same steps and the tests need no GL.
//
// The rates come from every device class (rate control): the stick,
// the 3D mouse's translation outside the rotate and focus modes, and a drag
// outside the slice modes (kiosk/ui/PointerGesture.h).

#include "kiosk/ui/Command.h"
#include "kiosk/ui/FocusHereTool.h"
#include "kiosk/ui/MeasureTool.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <string>

namespace volfocus::ui {

// What the Explore modes hold between events, beside the Scene.
struct ModeState {
    Mode mode = Mode::Rotate;
    int cropAxis = 0;         // Crop: the axis whose faces the rates move
    bool focusDepth = false;  // Focus move: the vertical rate moves the focus in depth
    MeasureTool measure;      // Measure and Dome/neck
    FocusHereTool focusHere;  // Focus here
    // The case's picker (kiosk/ui/PaneScreen.h), set by the app; the
    // measure tool holds the same one.
    VolumePicker picker;
    // Send to PACS: what the app last read of its outbox about the objects
    // it queued (waiting, sent, refused and why); empty before a send.
    std::string sendState;
};

struct ExploreMode {
    using Emit = MeasureTool::Emit;
    Mode mode = Mode::Rotate;
    void (*option)(ModeState&, const Scene&, const ScreenLayout&, const Emit&) = nullptr;
    // `amount`: the two rates times the seconds they were held (a drag: its
    // pixels over half the pane's height); nullptr: the mode has no
    // parameters (or steps).
    void (*params)(ModeState&, const Scene&, const ScreenLayout&, glm::dvec2 amount, const Emit&) = nullptr;
    // `steps`: -1, 0 or 1 per rate, as the machine steps a held axis (once
    // when pushed, again while it stays pushed); nullptr: the rates drive
    // `params`.
    void (*step)(const Scene&, glm::ivec2 steps, const Emit&) = nullptr;
    std::string (*label)(const ModeState&, const Scene&) = nullptr;  // what the option does now
    std::string (*values)(const ModeState&, const Scene&, const ScreenLayout&) = nullptr;
};

// One row per Mode, in Mode's order.
const std::array<ExploreMode, kModeCount>& exploreModes();
const ExploreMode& exploreMode(Mode mode);

// The row's params, if it has any.
void applyParams(ModeState& state, const Scene& scene, const ScreenLayout& layout, glm::dvec2 amount,
                 const ExploreMode::Emit& emit);
// The 3D mouse's six axes held for `dt` seconds, each in [-1, 1]: its
// rotation turns the volume in every mode, its translation moves the focus
// in 3D (rotate and focus move modes) or drives the mode's two parameters.
void applyMotion(ModeState& state, const Scene& scene, const ScreenLayout& layout, glm::dvec3 translation,
                 glm::dvec3 rotation, double dt, const ExploreMode::Emit& emit);

// The transfer function ramp the window rates edit: 0 colour, 1 opacity.
inline int windowRamp(Mode mode) { return mode == Mode::Opacity ? 1 : 0; }
// Maximise the active pane or go back to four panes, with the 3D pane's
// aspects before and after (View's option, the toolbar's Maximise).
Command maximiseCommand(const Scene& scene, const ScreenLayout& layout);

}  // namespace volfocus::ui
