#pragma once
// A 3D mouse (SpaceNavigator-class: six axes and buttons) as the kernel's
// evdev driver presents it, turned into InputEvents. This part is pure: it
// takes raw events (from a device or a recording) and keeps the state the
// kernel does not repeat.
//
// The habits of these devices:
//  * Older SpaceNavigators (046d:c626 and kin) declare RELATIVE axes
//    (REL_X..REL_RZ) but send the puck's absolute displacement, about +-350
//    counts at the stop. The kernel drops REL events of value 0, so a puck
//    returning to rest is often never reported: an axis that stops reporting
//    for relativeTimeoutUs is taken to be at rest (the device resends a held
//    deflection every few milliseconds).
//  * Newer devices declare ABSOLUTE axes (ABS_X..ABS_RZ) with a range; values
//    are normalised by that range, centre to 0. The kernel drops repeated ABS
//    values, so the last value is held per axis; absoluteTimeoutUs is only a
//    safety net against a device that stops talking while deflected.
//  * Values arrive one axis at a time and belong together up to SYN_REPORT;
//    one Axes event is emitted per report that changes the shaped state.
//    SYN_DROPPED means events were lost: the state is rebuilt by the reader
//    (EvdevDevice) in libevdev's sync mode and arrives as ordinary events.
//
// Axes are the device's own: tx, ty, tz, rx, ry, rz in that order (evdev
// codes 0..5 of REL or ABS). The kiosk maps them to screen directions.

#include "input/AxisResponse.h"
#include "input/EvdevRecording.h"
#include "input/InputEvent.h"

#include <array>
#include <vector>

namespace volfocus::input {

struct SpaceMouseSettings {
    AxisResponse response{0.1, 1.5};
    double relativeFullScale = 350.0;  // counts at the stop of an old SpaceNavigator
    std::int64_t relativeTimeoutUs = 120'000;
    std::int64_t absoluteTimeoutUs = 2'000'000;
};

// Six axes (0..5 of one kind, REL or ABS) and no joystick or gamepad buttons
// (a gamepad also has ABS_X..ABS_RZ: sticks and triggers).
bool isSpaceMouse(const EvdevDeviceInfo& info);

class SpaceMouseTranslator {
public:
    SpaceMouseTranslator(const EvdevDeviceInfo& info, int deviceId, SpaceMouseSettings settings = {});

    // Appends what the event produces (Button on EV_KEY, Axes on SYN_REPORT).
    void feed(const RawEvent& event, std::vector<InputEvent>& out);
    // Puts axes that stopped reporting back to rest; call every frame.
    void poll(std::int64_t nowUs, std::vector<InputEvent>& out);
    // The device went away: everything returns to rest and buttons are
    // released, so nothing keeps moving or stays held.
    void release(std::int64_t nowUs, std::vector<InputEvent>& out);

    // Shaped axes as last sent.
    const std::array<double, kMaxAxes>& axes() const { return sent_; }
    int deviceId() const { return deviceId_; }

private:
    struct Axis {
        bool present = false;
        bool absolute = false;
        double minimum = 0.0, maximum = 0.0;
        double raw = 0.0;  // normalised, before the dead zone
        std::int64_t lastUs = 0;
    };
    void emitAxes(std::int64_t timeUs, std::vector<InputEvent>& out);
    int buttonIndex(std::uint16_t code) const;

    SpaceMouseSettings settings_;
    int deviceId_ = 0;
    std::array<Axis, kMaxAxes> axes_{};
    std::vector<std::uint16_t> buttons_;
    std::vector<bool> held_;
    std::array<double, kMaxAxes> sent_{};
};

}  // namespace volfocus::input
