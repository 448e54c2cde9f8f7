#include "input/SdlInput.h"

#include "core/Format.h"

namespace volfocus::input {

namespace {
InputEvent make(InputType type, DeviceClass device, int id, std::int64_t nowUs) {
    InputEvent e;
    e.type = type;
    e.device = device;
    e.deviceId = id;
    e.timeUs = nowUs;
    return e;
}

int mouseButton(Uint8 sdlButton) {
    switch (sdlButton) {
    case SDL_BUTTON_LEFT: return 0;
    case SDL_BUTTON_MIDDLE: return 1;
    case SDL_BUTTON_RIGHT: return 2;
    default: return -1;
    }
}

int controllerButton(Uint8 button) {
    switch (button) {
    case SDL_CONTROLLER_BUTTON_A: return 0;
    case SDL_CONTROLLER_BUTTON_B: return 1;
    case SDL_CONTROLLER_BUTTON_X: return 2;
    case SDL_CONTROLLER_BUTTON_Y: return 3;
    default: return -1;
    }
}
}  // namespace

SdlInput::SdlInput(AxisResponse stick) : stick_(stick) {}

SdlInput::~SdlInput() {
    for (auto& [id, stick] : sticks_) {
        if (stick.controller) SDL_GameControllerClose(stick.controller);
        else SDL_JoystickClose(stick.joystick);
    }
}

void SdlInput::open(int index, std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log) {
    Stick stick;
    if (SDL_IsGameController(index)) {
        stick.controller = SDL_GameControllerOpen(index);
        if (stick.controller) stick.joystick = SDL_GameControllerGetJoystick(stick.controller);
    } else {
        stick.joystick = SDL_JoystickOpen(index);
    }
    if (!stick.joystick) {
        log.push_back(volfocus::format("Cannot open joystick {}: {}.", index, SDL_GetError()));
        return;
    }
    const SDL_JoystickID id = SDL_JoystickInstanceID(stick.joystick);
    if (sticks_.count(id)) {  // both ADDED events of a controller arrive
        if (stick.controller) SDL_GameControllerClose(stick.controller);
        else SDL_JoystickClose(stick.joystick);
        return;
    }
    const char* name = SDL_JoystickName(stick.joystick);
    log.push_back(volfocus::format("Joystick \"{}\" is device {} ({} axes, {} buttons{}).", name ? name : "?", id,
                                   SDL_JoystickNumAxes(stick.joystick), SDL_JoystickNumButtons(stick.joystick),
                                   stick.controller ? ", game controller" : ""));
    sticks_.emplace(id, stick);
    out.push_back(make(InputType::DeviceAdded, DeviceClass::Joystick, id, nowUs));
}

void SdlInput::close(SDL_JoystickID id, std::int64_t nowUs, std::vector<InputEvent>& out,
                     std::vector<std::string>& log) {
    auto it = sticks_.find(id);
    if (it == sticks_.end()) return;
    // Nothing stays deflected or held when the cable comes out.
    axis(id, 0, 0, nowUs, out);
    axis(id, 1, 0, nowUs, out);
    for (int b = 0; b < 4; ++b) button(id, b, false, nowUs, out);
    if (it->second.controller) SDL_GameControllerClose(it->second.controller);
    else SDL_JoystickClose(it->second.joystick);
    sticks_.erase(it);
    log.push_back(volfocus::format("Joystick device {} was unplugged.", id));
    out.push_back(make(InputType::DeviceRemoved, DeviceClass::Joystick, id, nowUs));
}

void SdlInput::axis(SDL_JoystickID id, int axisIndex, int value, std::int64_t nowUs, std::vector<InputEvent>& out) {
    auto it = sticks_.find(id);
    if (it == sticks_.end() || axisIndex < 0 || axisIndex > 1) return;
    Stick& stick = it->second;
    stick.raw[static_cast<std::size_t>(axisIndex)] = normalizeSdlAxis(value);
    const glm::dvec2 shaped = shapeStick({stick.raw[0], stick.raw[1]}, stick_);
    if (shaped.x == stick.sent[0] && shaped.y == stick.sent[1]) return;
    stick.sent = {shaped.x, shaped.y};
    InputEvent e = make(InputType::Axes, DeviceClass::Joystick, id, nowUs);
    e.axes[0] = shaped.x;
    e.axes[1] = shaped.y;
    out.push_back(e);
}

void SdlInput::button(SDL_JoystickID id, int index, bool pressed, std::int64_t nowUs, std::vector<InputEvent>& out) {
    auto it = sticks_.find(id);
    if (it == sticks_.end() || index < 0 || index > 3) return;
    bool& held = it->second.held[static_cast<std::size_t>(index)];
    if (held == pressed) return;
    held = pressed;
    InputEvent e = make(InputType::Button, DeviceClass::Joystick, id, nowUs);
    e.button = index;
    e.pressed = pressed;
    out.push_back(e);
}

void SdlInput::translate(const SDL_Event& event, std::int64_t nowUs, std::vector<InputEvent>& out,
                         std::vector<std::string>& log) {
    auto isController = [&](SDL_JoystickID id) {
        auto it = sticks_.find(id);
        return it != sticks_.end() && it->second.controller != nullptr;
    };
    switch (event.type) {
    case SDL_MOUSEMOTION: {
        InputEvent e = make(InputType::PointerMove, DeviceClass::Mouse, 0, nowUs);
        e.x = event.motion.x;
        e.y = event.motion.y;
        e.dx = event.motion.xrel;
        e.dy = event.motion.yrel;
        out.push_back(e);
        break;
    }
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP: {
        const int b = mouseButton(event.button.button);
        if (b < 0) break;
        InputEvent e = make(InputType::PointerButton, DeviceClass::Mouse, 0, nowUs);
        e.button = b;
        e.pressed = event.type == SDL_MOUSEBUTTONDOWN;
        e.x = event.button.x;
        e.y = event.button.y;
        out.push_back(e);
        break;
    }
    case SDL_MOUSEWHEEL: {
        InputEvent e = make(InputType::Wheel, DeviceClass::Mouse, 0, nowUs);
        const double sign = event.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -1.0 : 1.0;
        e.dx = sign * event.wheel.x;
        e.dy = sign * event.wheel.y;
        out.push_back(e);
        break;
    }
    case SDL_KEYDOWN:
    case SDL_KEYUP: {
        if (event.key.repeat) break;
        InputEvent e = make(InputType::Key, DeviceClass::Keyboard, 0, nowUs);
        e.button = event.key.keysym.sym;
        e.pressed = event.type == SDL_KEYDOWN;
        out.push_back(e);
        break;
    }
    case SDL_JOYDEVICEADDED: open(event.jdevice.which, nowUs, out, log); break;
    case SDL_JOYDEVICEREMOVED: close(event.jdevice.which, nowUs, out, log); break;
    case SDL_JOYAXISMOTION:
        if (!isController(event.jaxis.which)) axis(event.jaxis.which, event.jaxis.axis, event.jaxis.value, nowUs, out);
        break;
    case SDL_JOYBUTTONDOWN:
    case SDL_JOYBUTTONUP:
        if (!isController(event.jbutton.which))
            button(event.jbutton.which, event.jbutton.button, event.type == SDL_JOYBUTTONDOWN, nowUs, out);
        break;
    case SDL_CONTROLLERAXISMOTION:
        if (event.caxis.axis == SDL_CONTROLLER_AXIS_LEFTX || event.caxis.axis == SDL_CONTROLLER_AXIS_LEFTY)
            axis(event.caxis.which, event.caxis.axis == SDL_CONTROLLER_AXIS_LEFTX ? 0 : 1, event.caxis.value, nowUs,
                 out);
        break;
    case SDL_CONTROLLERBUTTONDOWN:
    case SDL_CONTROLLERBUTTONUP:
        button(event.cbutton.which, controllerButton(event.cbutton.button), event.type == SDL_CONTROLLERBUTTONDOWN,
               nowUs, out);
        break;
    default: break;
    }
}

}  // namespace volfocus::input
