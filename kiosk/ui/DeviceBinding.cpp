#include "kiosk/ui/DeviceBinding.h"

namespace volfocus::ui {

namespace {
using input::DeviceClass;
using input::InputType;

// SDL keycodes (SDL_keycode.h) of the desk keyboard: Return, Tab, Backspace,
// 'p' and the arrows. Written as numbers so that this library needs no SDL.
constexpr int kKeyReturn = '\r', kKeySpace = ' ', kKeyTab = '\t', kKeyBackspace = '\b', kKeyP = 'p';
constexpr int kKeyRight = 0x4000004F, kKeyLeft = 0x40000050, kKeyDown = 0x40000051, kKeyUp = 0x40000052;
}  // namespace

const std::vector<ButtonBinding>& buttonBindings() {
    static const std::vector<ButtonBinding> table = {
        {DeviceClass::Joystick, 0, Role::Primary},
        {DeviceClass::Joystick, 1, Role::Secondary},
        {DeviceClass::Joystick, 2, Role::Back},
        {DeviceClass::Joystick, 3, Role::Pane},
        {DeviceClass::SpaceMouse, 0, Role::Primary},
        {DeviceClass::SpaceMouse, 1, Role::Secondary},
        {DeviceClass::Keyboard, kKeyReturn, Role::Primary},
        {DeviceClass::Keyboard, kKeySpace, Role::Primary},
        {DeviceClass::Keyboard, kKeyTab, Role::Secondary},
        {DeviceClass::Keyboard, kKeyBackspace, Role::Back},
        {DeviceClass::Keyboard, kKeyP, Role::Pane},
    };
    return table;
}

void DeviceBinding::translate(const input::InputEvent& e, bool replayed, std::vector<UiEvent>& out) {
    UiEvent u;
    u.replayed = replayed;
    switch (e.type) {
    case InputType::Button:
    case InputType::Key: {
        if (e.type == InputType::Key) {
            const int arrow = e.button == kKeyLeft    ? 0
                              : e.button == kKeyRight ? 1
                              : e.button == kKeyUp    ? 2
                              : e.button == kKeyDown  ? 3
                                                      : -1;
            if (arrow >= 0) {
                arrows_[arrow] = e.pressed ? 1 : 0;
                u.kind = EventKind::Rates;
                u.value = glm::dvec3(arrows_[1] - arrows_[0], arrows_[2] - arrows_[3], 0);
                out.push_back(u);
                return;
            }
        }
        for (const auto& b : buttonBindings()) {
            if (b.device == e.device && b.button == e.button) {
                u.kind = e.pressed ? EventKind::Press : EventKind::Release;
                u.role = b.role;
                out.push_back(u);
                return;
            }
        }
        return;
    }
    case InputType::Axes:
        if (e.device == DeviceClass::SpaceMouse) {
            u.kind = EventKind::Motion6;
            u.value = glm::dvec3(e.axes[0], e.axes[1], e.axes[2]);
            u.value2 = glm::dvec3(e.axes[3], e.axes[4], e.axes[5]);
        } else {
            // SDL's stick y grows downwards; pushing forward is +.
            u.kind = EventKind::Rates;
            u.value = glm::dvec3(e.axes[0], -e.axes[1], 0);
        }
        out.push_back(u);
        return;
    case InputType::PointerButton:
        u.kind = e.pressed ? EventKind::PointerDown : EventKind::PointerUp;
        u.button = e.button;
        u.point = {e.x, e.y};
        out.push_back(u);
        return;
    case InputType::PointerMove:
        u.kind = EventKind::PointerMove;
        u.point = {e.x, e.y};
        u.delta = {e.dx, e.dy};
        out.push_back(u);
        return;
    case InputType::Wheel:
        u.kind = EventKind::Wheel;
        u.point = {e.x, e.y};
        u.delta = {e.dx, e.dy};
        out.push_back(u);
        return;
    case InputType::DeviceAdded:
    case InputType::DeviceRemoved: return;
    }
}

}  // namespace volfocus::ui
