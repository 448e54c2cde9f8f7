#pragma once
// SDL's mouse, keyboard, joysticks and game controllers as InputEvents.
// Joysticks come and go (SDL_JOYDEVICEADDED / REMOVED) and are opened and
// closed here; a device that SDL knows as a game controller is read through
// the controller API so that its buttons and stick have the standard layout
// (A B X Y = buttons 0..3, left stick = axes 0 and 1), any other joystick by
// raw index (buttons 0..3, axes 0 and 1). Two axes and four buttons reach
// every action of the kiosk.

#include "input/AxisResponse.h"
#include "input/InputEvent.h"

#include <SDL.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace volfocus::input {

class SdlInput {
public:
    explicit SdlInput(AxisResponse stick = {});
    ~SdlInput();
    SdlInput(const SdlInput&) = delete;
    SdlInput& operator=(const SdlInput&) = delete;

    // Appends the InputEvents of one SDL event, stamped `nowUs`; `log` gets a
    // sentence for every joystick plugged or unplugged.
    void translate(const SDL_Event& event, std::int64_t nowUs, std::vector<InputEvent>& out,
                   std::vector<std::string>& log);

    std::size_t joystickCount() const { return sticks_.size(); }

private:
    struct Stick {
        SDL_Joystick* joystick = nullptr;
        SDL_GameController* controller = nullptr;
        std::array<double, 2> raw{};
        std::array<double, 2> sent{};
        std::array<bool, 4> held{};
    };
    void open(int index, std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log);
    void close(SDL_JoystickID id, std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log);
    void axis(SDL_JoystickID id, int axis, int value, std::int64_t nowUs, std::vector<InputEvent>& out);
    void button(SDL_JoystickID id, int button, bool pressed, std::int64_t nowUs, std::vector<InputEvent>& out);

    AxisResponse stick_;
    std::map<SDL_JoystickID, Stick> sticks_;
};

}  // namespace volfocus::input
