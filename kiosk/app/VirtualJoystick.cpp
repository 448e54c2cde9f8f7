#include "kiosk/app/VirtualJoystick.h"

#include "core/Format.h"

namespace volfocus::kiosk {

std::optional<std::int64_t> VirtualJoystick::drive(std::int64_t nowMs, std::vector<std::string>& log) {
    using Kind = ui::JoystickScriptStep::Kind;
    std::optional<std::int64_t> earliest;
    while (due(nowMs)) {
        const auto& s = script_[cursor_++];
        if (!earliest) earliest = s.timeMs;
        switch (s.kind) {
        case Kind::Attach:
            if (!stick_) {
                const int index = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_UNKNOWN, 2, 4, 0);
                stick_ = index >= 0 ? SDL_JoystickOpen(index) : nullptr;
                if (!stick_) log.push_back(volfocus::format("The virtual joystick fails: {}.", SDL_GetError()));
            }
            break;
        case Kind::Detach:
            if (stick_) {
                const SDL_JoystickID id = SDL_JoystickInstanceID(stick_);
                SDL_JoystickClose(stick_);
                stick_ = nullptr;
                for (int i = 0; i < SDL_NumJoysticks(); ++i)
                    if (SDL_JoystickGetDeviceInstanceID(i) == id) SDL_JoystickDetachVirtual(i);
            }
            break;
        case Kind::Axis:
            if (stick_) SDL_JoystickSetVirtualAxis(stick_, s.index, static_cast<Sint16>(s.value));
            break;
        case Kind::Button:
            if (stick_) SDL_JoystickSetVirtualButton(stick_, s.index, static_cast<Uint8>(s.value));
            break;
        }
    }
    return earliest;
}

}  // namespace volfocus::kiosk
