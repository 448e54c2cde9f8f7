#pragma once
// What the mouse does between a button's press and its release: the thesis'
// mouse scheme (7.2.2, 7.2.3). The press picks the drag from the button, the
// pane under it, whether it is on the focus region and the mode:
//   left on the focus: move it             right on the focus: magnify
//   middle: pan                            right elsewhere: zoom (3D: and roll)
//   left elsewhere: rotate (3D view) or page the slice, in the rotate, focus
//   move and slice modes; else the mode's two parameters (ExploreMode.h)
//   left in Measure and Dome/neck modes: place or move a point (MeasureTool.h)
//   left on the 3D view in Focus here mode: the focus onto the point (FocusHereTool.h)
// A press on the toolbar drags nothing; the toolbar's Reset and Close
// buttons are held like the devices' buttons, until the pointer's release.
// Like the measure tool, the gesture changes the Scene only through
// commands (Emit), so that a recorded session replays the same drags.

#include "kiosk/ui/ExploreMode.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>

#include <optional>

namespace volfocus::ui {

class PointerGesture {
public:
    using Emit = MeasureTool::Emit;

    // `button` 0 left, 1 middle, 2 right went down at `point`. Returns the
    // toolbar button the left button pressed, for the machine to carry out
    // (they are its actions: a mode, the option, the holds); none when the
    // press was on a pane or nowhere.
    std::optional<ScreenButton> press(const Scene& scene, const ScreenLayout& layout, ModeState& modes, int button,
                                      glm::dvec2 point, const Emit& emit);
    // The pointer moved by `delta` pixels to `point`.
    void move(const Scene& scene, const ScreenLayout& layout, ModeState& modes, glm::dvec2 point, glm::dvec2 delta,
              const Emit& emit) const;
    void release(ModeState& modes);
    // `notches` of the wheel at `point`; 7.2.1: on the 3D view it sets the
    // viewpoint attenuation's power while that is on, else it zooms; on a
    // slice it pages by the finest voxel spacing.
    static void wheel(const Scene& scene, const ScreenLayout& layout, glm::dvec2 point, double notches,
                      const Emit& emit);

    // A toolbar button held down with the pointer: its release ends the hold.
    void holdButton() { holdsButton_ = true; }
    bool holdsButton() const { return holdsButton_; }
    void releaseButton() {
        holdsButton_ = false;
        drag_ = Drag::None;
    }
    // Playback starts or ends: the drag under way drags no further.
    void stop() { drag_ = Drag::None; }
    // The drag moves the view: the renderer may draw coarser until it stops.
    bool movesView() const { return drag_ != Drag::None && drag_ != Drag::Toolbar && drag_ != Drag::Measure; }

private:
    enum class Drag { None, Rotate, Pan, ZoomRoll, Focus, Magnify, Slice, Params, Toolbar, Measure };
    Drag drag_ = Drag::None;
    Pane pane_ = Pane::Volume;  // the drag's, where it started
    bool holdsButton_ = false;
};

}  // namespace volfocus::ui
