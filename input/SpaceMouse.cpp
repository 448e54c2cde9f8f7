#include "input/SpaceMouse.h"

#include <linux/input-event-codes.h>

#include <algorithm>
#include <cmath>

namespace volfocus::input {

bool isSpaceMouse(const EvdevDeviceInfo& info) {
    int rel = 0, abs = 0;
    for (const auto& axis : info.axes) {
        if (axis.code >= kMaxAxes) continue;
        (axis.type == EV_REL ? rel : abs) += 1;
    }
    const bool gamepad = std::any_of(info.buttons.begin(), info.buttons.end(), [](std::uint16_t code) {
        return (code >= BTN_JOYSTICK && code < BTN_DIGI) || code == BTN_LEFT || code == BTN_TOUCH;
    });
    return (rel == kMaxAxes || abs == kMaxAxes) && !gamepad;
}

SpaceMouseTranslator::SpaceMouseTranslator(const EvdevDeviceInfo& info, int deviceId, SpaceMouseSettings settings)
    : settings_(settings), deviceId_(deviceId), buttons_(info.buttons), held_(info.buttons.size(), false) {
    std::sort(buttons_.begin(), buttons_.end());
    for (const auto& axis : info.axes) {
        if (axis.code >= kMaxAxes) continue;
        Axis& state = axes_[axis.code];
        state.present = true;
        state.absolute = axis.type == EV_ABS;
        state.minimum = axis.minimum;
        state.maximum = axis.maximum;
    }
}

int SpaceMouseTranslator::buttonIndex(std::uint16_t code) const {
    const auto it = std::lower_bound(buttons_.begin(), buttons_.end(), code);
    if (it == buttons_.end() || *it != code) return -1;
    return static_cast<int>(it - buttons_.begin());
}

void SpaceMouseTranslator::feed(const RawEvent& event, std::vector<InputEvent>& out) {
    if ((event.type == EV_REL || event.type == EV_ABS) && event.code < kMaxAxes) {
        Axis& axis = axes_[event.code];
        if (!axis.present || axis.absolute != (event.type == EV_ABS)) return;
        if (axis.absolute) {
            const double span = axis.maximum - axis.minimum;
            axis.raw = span > 0.0 ? 2.0 * (event.value - axis.minimum) / span - 1.0 : 0.0;
        } else {
            axis.raw = event.value / settings_.relativeFullScale;
        }
        axis.raw = std::clamp(axis.raw, -1.0, 1.0);
        axis.lastUs = event.timeUs;
    } else if (event.type == EV_KEY) {
        const int index = buttonIndex(event.code);
        if (index < 0 || event.value == 2) return;  // 2 = autorepeat
        const bool pressed = event.value != 0;
        if (held_[static_cast<std::size_t>(index)] == pressed) return;
        held_[static_cast<std::size_t>(index)] = pressed;
        InputEvent e;
        e.type = InputType::Button;
        e.device = DeviceClass::SpaceMouse;
        e.deviceId = deviceId_;
        e.timeUs = event.timeUs;
        e.button = index;
        e.pressed = pressed;
        out.push_back(e);
    } else if (event.type == EV_SYN && event.code == SYN_REPORT) {
        emitAxes(event.timeUs, out);
    }
}

void SpaceMouseTranslator::emitAxes(std::int64_t timeUs, std::vector<InputEvent>& out) {
    std::array<double, kMaxAxes> shaped{};
    for (std::size_t a = 0; a < kMaxAxes; ++a) shaped[a] = shapeAxis(axes_[a].raw, settings_.response);
    if (shaped == sent_) return;
    sent_ = shaped;
    InputEvent e;
    e.type = InputType::Axes;
    e.device = DeviceClass::SpaceMouse;
    e.deviceId = deviceId_;
    e.timeUs = timeUs;
    e.axes = shaped;
    out.push_back(e);
}

void SpaceMouseTranslator::poll(std::int64_t nowUs, std::vector<InputEvent>& out) {
    bool changed = false;
    for (auto& axis : axes_) {
        if (!axis.present || axis.raw == 0.0) continue;
        const std::int64_t timeout = axis.absolute ? settings_.absoluteTimeoutUs : settings_.relativeTimeoutUs;
        if (nowUs - axis.lastUs >= timeout) {
            axis.raw = 0.0;
            changed = true;
        }
    }
    if (changed) emitAxes(nowUs, out);
}

void SpaceMouseTranslator::release(std::int64_t nowUs, std::vector<InputEvent>& out) {
    for (auto& axis : axes_) axis.raw = 0.0;
    emitAxes(nowUs, out);
    for (std::size_t i = 0; i < held_.size(); ++i) {
        if (!held_[i]) continue;
        held_[i] = false;
        InputEvent e;
        e.type = InputType::Button;
        e.device = DeviceClass::SpaceMouse;
        e.deviceId = deviceId_;
        e.timeUs = nowUs;
        e.button = static_cast<int>(i);
        out.push_back(e);
    }
}

}  // namespace volfocus::input
