#pragma once
// Device classes onto the UI's logical inputs, as tables: which button is
// which role, which axes are the two parameters. Every class reaches every
// action (UiMachine.h): the mouse through the thesis' scheme and the
// toolbar, a 2-axis joystick with 4 buttons, a 6-DOF 3D mouse with 2
// buttons, and on a desk the keyboard.

#include "input/InputEvent.h"
#include "kiosk/ui/UiMachine.h"

#include <vector>

namespace volfocus::ui {

struct ButtonBinding {
    input::DeviceClass device;
    int button;  // device button index, or SDL keycode for the keyboard
    Role role;
};

// The table (joystick buttons 0..3, 3D mouse buttons 0..1, keys).
const std::vector<ButtonBinding>& buttonBindings();

class DeviceBinding {
public:
    // Appends the UiEvents of one InputEvent (`replayed` marks playback).
    void translate(const input::InputEvent& event, bool replayed, std::vector<UiEvent>& out);

private:
    glm::dvec2 keyRates_{0.0};
    int arrows_[4] = {0, 0, 0, 0};  // left, right, up, down held
};

}  // namespace volfocus::ui
