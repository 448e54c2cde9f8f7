#pragma once
// "Focus here": one action puts the focus centre on what the 3D view shows
// under a point (core/VolumePick.h, through the view's own mapping,
// attenuation, crop and body mask), where the surgeon used to steer the
// focus box across and then in depth. In Focus here mode the rates (stick,
// puck) move a cursor over the 3D view and the option picks under it; a
// click on the 3D view picks under the pointer. The picked point becomes
// the focus centre (the slices follow it when locked) and is marked
// (Scene::focusPickLps). A point that picks nothing is refused with the
// sentence saying why (ShowNotice), and the focus stays.

#include "kiosk/ui/Command.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>

#include <functional>
#include <optional>
#include <string>

namespace volfocus::ui {

class FocusHereTool {
public:
    using Emit = std::function<void(Command)>;

    // The cursor in window pixels, on the 3D pane (its centre until moved);
    // none when the 3D view is not on screen.
    std::optional<glm::dvec2> cursor(const ScreenLayout& layout) const;
    // `amount`: the rates' deflection times the seconds held (x right, y up).
    void moveCursor(const ScreenLayout& layout, glm::dvec2 amount);
    // The option: the focus onto the point under the cursor.
    void pickAtCursor(const VolumePicker& picker, const Scene& scene, const ScreenLayout& layout, const Emit& emit);
    // A click at window pixel `point` on the 3D pane: the cursor goes there, then picks.
    void click(const VolumePicker& picker, const Scene& scene, const ScreenLayout& layout, glm::dvec2 point,
               const Emit& emit);

    const std::string& refusal() const { return refusal_; }
    void forget() { *this = FocusHereTool{}; }

private:
    std::optional<glm::dvec2> cursor_;  // in the 3D pane's pixels; none: its centre
    std::string refusal_;
};

}  // namespace volfocus::ui
