#pragma once
// The devices that drive the kiosk, read once a frame: SDL's queue (mouse,
// keyboard, joysticks, the window), the 3D mice through evdev, a recorded
// 3D-mouse stream (--evdev-replay) and the virtual joystick
// (--joystick-script); and what their events mean to the UI machine
// (kiosk/ui/DeviceBinding.h).

#include "core/Result.h"
#include "input/EvdevDevice.h"
#include "input/SdlInput.h"
#include "kiosk/app/KioskOptions.h"
#include "kiosk/app/VirtualJoystick.h"
#include "kiosk/ui/DeviceBinding.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

class FrameTiming;

// One frame's input.
struct FrameInputs {
    std::vector<input::InputEvent> events;  // SDL's first, then the 3D mice's, then the replayed stream's
    bool quit = false;                      // the window was closed
    bool resized = false;                   // its drawable changed size
};

class KioskInputs {
public:
    // The devices `options` asks for; a recording or script that cannot be
    // read is an Error.
    Result<void> open(const Options& options, std::int64_t nowUs);
    // What arrived since the frame before, stamped `nowUs` (the frame clock);
    // when it arrived (steady clock) goes to `timing`, devices plugged or
    // refused to `log`.
    FrameInputs poll(std::int64_t nowUs, FrameTiming& timing, std::vector<std::string>& log);
    // Whether any device has input that poll() would take at `nowUs` (the
    // frame clock), without taking it: the 3D view's refinement ends its
    // frame for it (render/ProgressiveView.h). Any SDL event counts.
    bool waiting(std::int64_t nowUs);
    // The UI events a device event means (`replayed`: from a played session).
    void bind(const input::InputEvent& e, bool replayed, std::vector<ui::UiEvent>& out) {
        binding_.translate(e, replayed, out);
    }

private:
    input::SdlInput sdl_;
    std::optional<input::SpaceMouseHub> hub_;
    std::optional<input::EvdevReplay> evdevReplay_;
    VirtualJoystick joystick_;
    // The frame clock is the steady clock since the start (not the fixed
    // clock of headless runs): a script step arrives when it was due.
    bool liveClock_ = true;
    ui::DeviceBinding binding_;
};

}  // namespace volfocus::kiosk
