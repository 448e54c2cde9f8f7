#pragma once
// --joystick-script: an SDL virtual joystick driven by a script of attach,
// detach, axis and button steps (kiosk/ui/JoystickScript.h), so that tests
// press real SDL joystick events without a device.

#include "kiosk/ui/JoystickScript.h"

#include <SDL.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

class VirtualJoystick {
public:
    void setScript(std::vector<ui::JoystickScriptStep> script) { script_ = std::move(script); }
    // Carries out the steps due at `nowMs`; SDL's refusals go to `log`.
    // Returns when the earliest of them was due (ms), none if none was.
    std::optional<std::int64_t> drive(std::int64_t nowMs, std::vector<std::string>& log);
    // Whether a step is due at `nowMs`.
    bool due(std::int64_t nowMs) const { return cursor_ < script_.size() && script_[cursor_].timeMs <= nowMs; }

private:
    std::vector<ui::JoystickScriptStep> script_;
    std::size_t cursor_ = 0;
    SDL_Joystick* stick_ = nullptr;
};

}  // namespace volfocus::kiosk
