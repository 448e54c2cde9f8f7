#pragma once
// One vocabulary for every input device of the kiosk: the SDL mouse and
// keyboard, SDL joysticks and game controllers (a joystick in a sterile bag),
// and 3D mice (SpaceNavigator-class) read with libevdev. Devices are
// translated into InputEvents at the edge; everything above (the UI state
// machine, session recordings) sees only this plain data.

#include "core/Result.h"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace volfocus::input {

enum class DeviceClass : std::uint8_t { Mouse, Keyboard, Joystick, SpaceMouse };

enum class InputType : std::uint8_t {
    PointerMove,    // point = window pixels, delta = motion since the last event
    PointerButton,  // button 0 left, 1 middle, 2 right; pressed; point
    Wheel,          // delta.y = notches, > 0 away from the user
    Button,         // joystick 0..3, 3D mouse 0..1 (more where the device has them)
    Axes,           // the device's deflection after dead zone: joystick axes[0..1],
                    // 3D mouse tx ty tz rx ry rz; held until the next Axes event
    Key,            // button = SDL keycode, pressed
    DeviceAdded,
    DeviceRemoved,
};

const char* toString(DeviceClass device);
const char* toString(InputType type);

inline constexpr int kMaxAxes = 6;

struct InputEvent {
    InputType type = InputType::PointerMove;
    DeviceClass device = DeviceClass::Mouse;
    int deviceId = 0;         // stable while plugged in; SDL instance id or evdev slot
    std::int64_t timeUs = 0;  // monotonic microseconds
    int button = 0;
    bool pressed = false;
    double x = 0.0, y = 0.0;              // pointer position, window pixels
    double dx = 0.0, dy = 0.0;            // pointer motion or wheel notches
    std::array<double, kMaxAxes> axes{};  // [-1, 1], 0 = at rest

    bool operator==(const InputEvent&) const = default;
};

// One event per line, for session recordings:
//   "<timeUs> <type> <device> <id> <button> <pressed> <x> <y> <dx> <dy> <a0> .. <a5>"
// Numbers are written so that parsing gives the same doubles back.
std::string toText(const InputEvent& event);
Result<InputEvent> parseInputEvent(std::string_view line);

}  // namespace volfocus::input
