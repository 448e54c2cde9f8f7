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
// then its neck (core/DomeNeckRatio.h); then one point on the dome's far
// wall makes its height from the neck's centre (the aspect ratio). A point
// over no tissue, and a neck too narrow to read, are refused with the
// reason (ShowNotice).
//
// On the 3D view a point is the pick under it (core/VolumePick.h, through
// the app's VolumePicker): a click there places one, and the cursor of the
// rates is on the 3D view when it is the only pane on screen (maximised).

#include "core/Result.h"
#include "kiosk/ui/Command.h"
#include "kiosk/ui/PaneScreen.h"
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

    // The pane the cursor is on: the active slice pane, else the first
    // slice pane on screen, else the 3D view; none when nothing is shown.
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
    void forget() {
        VolumePicker picker = std::move(picker_);
        *this = MeasureTool{};
        picker_ = std::move(picker);
    }
    // The case's picker, for points on the 3D view; kept through forget.
    void setPicker(VolumePicker picker) { picker_ = std::move(picker); }

    const std::optional<glm::dvec3>& start() const { return start_; }
    const std::string& refusal() const { return refusal_; }
    // What the option does now, and the mode line's values.
    std::string optionLabel(const Scene& scene, Mode mode) const;
    std::string values(const Scene& scene, const ScreenLayout& layout, Mode mode) const;

private:
    MeasurementKind nextKind(const Scene& scene, Mode mode) const;
    Result<glm::dvec3> pointUnderCursor(const Scene& scene, const ScreenLayout& layout) const;
    // The point a pane shows at window pixel `point`: a slice's, or the 3D view's pick.
    Result<glm::dvec3> pointAt(const Scene& scene, const ScreenLayout& layout, Pane pane, glm::dvec2 point) const;
    void placePoint(const Scene& scene, Mode mode, Pane on, const Result<glm::dvec3>& lps, const Emit& emit);
    void refuse(const std::string& why, Pane pane, const Emit& emit);
    std::string domeNeckValues(const Scene& scene) const;

    std::optional<glm::dvec2> cursor_;  // in the pane's pixels; none: its centre
    std::optional<glm::dvec3> start_;
    std::string refusal_;
    // 2 x measurement + end (0 from, 1 to); kGrabStart the first point; -1 none.
    static constexpr int kGrabStart = -2;
    int grabbed_ = -1;
    VolumePicker picker_;
};

}  // namespace volfocus::ui
