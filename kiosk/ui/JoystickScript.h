#pragma once
// A script for a virtual SDL joystick (SDL_JoystickAttachVirtual) inside
// the kiosk, so that end-to-end tests drive the real SDL joystick path
// (device added, axis and button events, unplugged, plugged back) on a
// machine without a joystick. Times are milliseconds of the kiosk's clock.
//
//   250 attach               a 2-axis, 4-button joystick appears
//   300 axis 0 32767         axis 0 fully right (SDL range -32768..32767)
//   900 button 1 1           button 1 down
//   1000 button 1 0
//   2000 detach              unplugged

#include "core/Result.h"

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace volfocus::ui {

struct JoystickScriptStep {
    enum class Kind { Attach, Detach, Axis, Button } kind = Kind::Attach;
    std::int64_t timeMs = 0;
    int index = 0;
    int value = 0;
};

Result<std::vector<JoystickScriptStep>> parseJoystickScript(std::string_view text, std::string_view source);
Result<std::vector<JoystickScriptStep>> readJoystickScript(const std::filesystem::path& path);

}  // namespace volfocus::ui
