#include "kiosk/ui/FocusHereTool.h"

#include <glm/common.hpp>

#include <algorithm>

namespace volfocus::ui {

namespace {
constexpr double kCursorPanes = 0.5;  // the cursor at full deflection: pane heights per second, as Measure's

const std::optional<Rect>& volumePane(const ScreenLayout& layout) {
    return layout.panes[static_cast<std::size_t>(Pane::Volume)];
}
}  // namespace

std::optional<glm::dvec2> FocusHereTool::cursor(const ScreenLayout& layout) const {
    const auto& r = volumePane(layout);
    if (!r) return std::nullopt;
    const glm::dvec2 local = glm::clamp(cursor_.value_or(glm::dvec2(0.5 * r->w, 0.5 * r->h)), glm::dvec2(0.0),
                                        glm::dvec2(std::max(0.0, r->w - 1), std::max(0.0, r->h - 1)));
    return glm::dvec2(r->x, r->y) + local;
}

void FocusHereTool::moveCursor(const ScreenLayout& layout, glm::dvec2 amount) {
    const auto& r = volumePane(layout);
    const auto c = cursor(layout);
    if (!r || !c) return;
    cursor_ = *c - glm::dvec2(r->x, r->y) + glm::dvec2(amount.x, -amount.y) * (kCursorPanes * r->h);
    cursor_ = *cursor(layout) - glm::dvec2(r->x, r->y);  // kept on the pane
}

void FocusHereTool::pickAtCursor(const VolumePicker& picker, const Scene& scene, const ScreenLayout& layout,
                                 const Emit& emit) {
    const auto c = cursor(layout);
    if (!c) {
        refusal_ = "The 3D view is not on screen; focus here picks on the 3D view.";
        emit({CommandKind::ShowNotice, Pane::Volume, 0, {}, refusal_});
        return;
    }
    auto pick = pickOnVolumePane(picker, scene, *volumePane(layout), *c);
    if (!pick) {
        refusal_ = pick.error().message;
        emit({CommandKind::ShowNotice, Pane::Volume, 0, {}, refusal_});
        return;
    }
    refusal_.clear();
    emit({CommandKind::FocusHere, Pane::Volume, 0, *pick->lps});
}

void FocusHereTool::click(const VolumePicker& picker, const Scene& scene, const ScreenLayout& layout, glm::dvec2 point,
                          const Emit& emit) {
    if (const auto& r = volumePane(layout)) cursor_ = point - glm::dvec2(r->x, r->y);
    pickAtCursor(picker, scene, layout, emit);
}

}  // namespace volfocus::ui
