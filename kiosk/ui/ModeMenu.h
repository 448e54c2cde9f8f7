#pragma once
// The Explore modes in four groups, and the menu that reaches every mode in
// three presses with every device: a tap of Primary opens it over the
// panes, a direction of the stick, the puck (pushed sideways or lifted) or
// the arrow keys chooses a group, a second direction a mode of the group.
// A surgeon's gloved hand through a sterile bag presses a button or pushes
// a stick where it can feel no keys; a ring of 15 modes cost up to 13
// presses with the 3D mouse's two buttons. The option button inside the
// menu does the one step written at its centre: the effects off and on
// (the thesis' F+C toggle, 7.2.2 and 7.2.3) at the top, "focus here" at the
// cursor in the Focus group.
//
// The groups are data (modeGroups); the layout on screen is arithmetic on
// the ScreenLayout, so that what is drawn is what a click reaches.

#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>

#include <array>
#include <optional>
#include <string>

namespace volfocus::ui {

enum class Direction { Up, Right, Down, Left };
inline constexpr int kDirectionCount = 4;
const char* toString(Direction direction);

// What the option button does inside the menu.
enum class MenuAction { None, ToggleEffects, FocusHere };

struct ModeGroup {
    const char* name = "";
    std::array<std::optional<Mode>, kDirectionCount> modes;  // by Direction
    MenuAction action = MenuAction::None;                    // the option inside the group
};

// The groups by Direction. Every Mode sits in exactly one slot.
const std::array<ModeGroup, kDirectionCount>& modeGroups();
// The option at the menu's top level.
inline constexpr MenuAction kTopMenuAction = MenuAction::ToggleEffects;

// Where a mode sits: its group's direction, then its own.
struct MenuPlace {
    Direction group = Direction::Up;
    Direction slot = Direction::Up;
};
MenuPlace menuPlace(Mode mode);

struct ModeMenu {
    bool open = false;
    std::optional<Direction> group;  // none: choosing the group
    // A choice needs the axes at rest first: the menu may open while the
    // stick is pushed, and a push held after a choice must not make the next.
    bool armed = false;
};

// Deflection past which an axis points the menu at a direction, and below
// which every axis is at rest.
inline constexpr double kMenuChoiceDeflection = 0.5;
inline constexpr double kRestDeflection = 0.25;
// The direction `axes` (x right, y up) point at, the larger wins; none
// below kMenuChoiceDeflection.
std::optional<Direction> pointedDirection(glm::dvec2 axes);

// The menu on screen: a cross of four items around its centre, over the
// panes, its text read from 3 m (ScreenLayout::modeLinePx).
struct MenuItem {
    Rect rect;
    Direction direction = Direction::Up;
    std::string title;                 // the group's or the mode's name; empty: a free slot
    std::array<std::string, 4> modes;  // a group's modes, top level only
    bool current = false;              // holds the current mode
};
struct MenuLayout {
    Rect area;    // everything the menu covers
    Rect centre;  // what the option does, and how to go back
    double px = 0;
    std::string heading;      // "Modes" or the group's name
    std::string optionLabel;  // the option's one step; empty: none
    std::string backLabel;    // what a tap of Primary does
    std::array<MenuItem, kDirectionCount> items;
};
MenuLayout menuLayout(const ScreenLayout& layout, const ModeMenu& menu, Mode current, const Scene& scene);
// The label of a menu action in this scene ("Effects off", "Effects on").
std::string menuActionLabel(MenuAction action, const Scene& scene);
// The item under a window pixel, if any.
std::optional<Direction> menuItemAt(const MenuLayout& menu, glm::dvec2 point);

}  // namespace volfocus::ui
