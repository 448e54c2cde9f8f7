#include "kiosk/ui/ModeMenu.h"

#include <algorithm>
#include <cmath>

namespace volfocus::ui {

namespace {
using D = Direction;

// Chosen from how a surgeon works: the view turned and laid out, the focus
// put on the aneurysm and magnified, the picture's look around it, and the
// tools that measure and keep what was seen.
constexpr std::array<ModeGroup, kDirectionCount> kGroups = {{
    {"View", {Mode::Rotate, Mode::View, Mode::Slice, Mode::Crop}, MenuAction::None},
    {"Focus", {Mode::FocusMove, Mode::FocusHere, Mode::FocusSize, Mode::Magnify}, MenuAction::FocusHere},
    {"Tools", {Mode::Measure, Mode::DomeNeck, Mode::Snapshot, Mode::Send}, MenuAction::None},
    {"Image", {Mode::Window, Mode::Opacity, Mode::Highlight, Mode::Attenuate}, MenuAction::None},
}};

// Sizes in units of the menu's font size.
constexpr double kItemWidthEm = 9.5;
constexpr double kLineEm = 1.25;
constexpr double kItemHeightEm = 5 * kLineEm + 0.5;  // a group's name over its four modes
constexpr double kGapEm = 0.4;
constexpr double kCrossWidthEm = 3 * kItemWidthEm + 2 * kGapEm;
constexpr double kCrossHeightEm = 3 * kItemHeightEm + 2 * kGapEm;
}  // namespace

const char* toString(Direction direction) {
    constexpr const char* names[] = {"up", "right", "down", "left"};
    return names[static_cast<int>(direction)];
}

const std::array<ModeGroup, kDirectionCount>& modeGroups() { return kGroups; }

MenuPlace menuPlace(Mode mode) {
    for (int g = 0; g < kDirectionCount; ++g)
        for (int s = 0; s < kDirectionCount; ++s)
            if (kGroups[static_cast<std::size_t>(g)].modes[static_cast<std::size_t>(s)] == mode)
                return {static_cast<D>(g), static_cast<D>(s)};
    return {};
}

std::optional<Direction> pointedDirection(glm::dvec2 axes) {
    if (std::max(std::abs(axes.x), std::abs(axes.y)) <= kMenuChoiceDeflection) return std::nullopt;
    if (std::abs(axes.x) > std::abs(axes.y)) return axes.x > 0 ? D::Right : D::Left;
    return axes.y > 0 ? D::Up : D::Down;
}

std::string menuActionLabel(MenuAction action, const Scene& scene) {
    switch (action) {
    case MenuAction::None: return "";
    case MenuAction::ToggleEffects:
        if (scene.effectsSetAside) return "Effects on";
        return effectsOn(scene) ? "Effects off" : "No effects on";
    case MenuAction::FocusHere: return "Focus here";
    }
    return "";
}

MenuLayout menuLayout(const ScreenLayout& layout, const ModeMenu& menu, Mode current, const Scene& scene) {
    MenuLayout out;
    const Rect panes{0, layout.header.h, double(layout.width), layout.toolbar.y - layout.header.h};
    out.px = std::min({layout.modeLinePx, panes.h / kCrossHeightEm, panes.w / kCrossWidthEm});
    const double em = out.px, w = kItemWidthEm * em, h = kItemHeightEm * em, gap = kGapEm * em;
    const glm::dvec2 c = panes.centre();
    out.area = {c.x - 0.5 * kCrossWidthEm * em, c.y - 0.5 * kCrossHeightEm * em, kCrossWidthEm * em,
                kCrossHeightEm * em};
    out.centre = {c.x - 0.5 * w, c.y - 0.5 * h, w, h};
    const std::array<glm::dvec2, kDirectionCount> offsets = {glm::dvec2(0, -(h + gap)), glm::dvec2(w + gap, 0),
                                                             glm::dvec2(0, h + gap), glm::dvec2(-(w + gap), 0)};
    const MenuPlace place = menuPlace(current);
    const ModeGroup* group = menu.group ? &kGroups[static_cast<std::size_t>(*menu.group)] : nullptr;
    out.heading = group ? group->name : "Modes";
    out.optionLabel = menuActionLabel(group ? group->action : kTopMenuAction, scene);
    out.backLabel = group ? "All groups" : "Close menu";
    for (int d = 0; d < kDirectionCount; ++d) {
        MenuItem& item = out.items[static_cast<std::size_t>(d)];
        item.direction = static_cast<D>(d);
        item.rect = {out.centre.x + offsets[static_cast<std::size_t>(d)].x,
                     out.centre.y + offsets[static_cast<std::size_t>(d)].y, w, h};
        if (group) {
            const auto mode = group->modes[static_cast<std::size_t>(d)];
            if (mode) item.title = toString(*mode);
            item.current = mode == current;
        } else {
            const ModeGroup& g = kGroups[static_cast<std::size_t>(d)];
            item.title = g.name;
            for (int s = 0; s < kDirectionCount; ++s)
                if (const auto mode = g.modes[static_cast<std::size_t>(s)])
                    item.modes[static_cast<std::size_t>(s)] = toString(*mode);
            item.current = place.group == item.direction;
        }
    }
    return out;
}

std::optional<Direction> menuItemAt(const MenuLayout& menu, glm::dvec2 point) {
    for (const MenuItem& item : menu.items)
        if (!item.title.empty() && item.rect.contains(point)) return item.direction;
    return std::nullopt;
}

}  // namespace volfocus::ui
