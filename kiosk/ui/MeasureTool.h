#pragma once
// What Measure and Dome/neck modes hold between events: a cursor over a
// slice pane, the point placed first, the placed end a mouse drag moves, and
// why the last point was refused. The tool converts a confirmed pixel
// itself (kiosk/ui/PaneScreen.h is pure arithmetic on the Scene and the
// layout), so that a recorded session replays the same points without the
// app, and the tests need no GL.
//
// The rates (stick, puck) move the cursor; the mode's option places a point
// under it; a click places one where it is and a drag moves it, or grabs and
// moves a placed end. Two points make a measurement (Scene::measurements,
// LPS mm): in Measure mode a distance, in Dome/neck mode a dome width and
// then its neck (core/DomeNeckRatio.h). A point over no tissue, and a neck
// too narrow to read, are refused with the reason (ShowNotice).

#include "core/Result.h"
#include "kiosk/ui/Command.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <functional>
#include <optional>
#include <string>

namespace volfocus::ui {

class MeasureTool {
public:
    // Takes the tool's commands and applies them to the Scene at once.
    using Emit = std::function<void(Command)>;

    // The slice pane the cursor is on: the active pane, else the first
    // slice pane on screen; none when only the 3D view is.
    static std::optional<Pane> pane(const Scene& scene, const ScreenLayout& layout);
    glm::dvec2 cursor(const Scene& scene, const ScreenLayout& layout) const;  // window pixels
    // `amount`: the rates' deflection times the seconds it was held.
    void moveCursor(const Scene& scene, const ScreenLayout& layout, glm::dvec2 amount);

    // The mode's option: a point under the cursor.
    void place(const Scene& scene, const ScreenLayout& layout, Mode mode, const Emit& emit);
    // The left button down at `point` on `pane`: grabs a placed end within
    // reach, else places a point there and holds it for the drag.
    void press(const Scene& scene, const ScreenLayout& layout, Mode mode, Pane pane, glm::dvec2 point,
               const Emit& emit);
    // The held end follows the pointer over tissue, and stays over none.
    void drag(const Scene& scene, const ScreenLayout& layout, Pane pane, glm::dvec2 point, const Emit& emit);
    void release() { grabbed_ = -1; }
    void dropStart() { start_.reset(); }
    void forget() { *this = MeasureTool{}; }

    const std::optional<glm::dvec3>& start() const { return start_; }
    const std::string& refusal() const { return refusal_; }
    // What the option does now, and the mode line's values.
    std::string optionLabel(const Scene& scene, Mode mode) const;
    std::string values(const Scene& scene, const ScreenLayout& layout, Mode mode) const;

private:
    MeasurementKind nextKind(const Scene& scene, Mode mode) const;
    Result<glm::dvec3> pointUnderCursor(const Scene& scene, const ScreenLayout& layout) const;
    void refuse(const std::string& why, Pane pane, const Emit& emit);
    std::string domeNeckValues(const Scene& scene) const;

    std::optional<glm::dvec2> cursor_;  // in the pane's pixels; none: its centre
    std::optional<glm::dvec3> start_;
    std::string refusal_;
    // 2 x measurement + end (0 from, 1 to); kGrabStart the first point; -1 none.
    static constexpr int kGrabStart = -2;
    int grabbed_ = -1;
};

}  // namespace volfocus::ui
