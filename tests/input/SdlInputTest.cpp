// Real SDL: the joystick subsystem with a virtual joystick
// (SDL_JoystickAttachVirtual), no window needed.
#include "input/SdlInput.h"

#include <gtest/gtest.h>

using namespace volfocus::input;

namespace {
class SdlJoystick : public testing::Test {
protected:
    void SetUp() override { ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError(); }
    void TearDown() override { SDL_Quit(); }

    std::vector<InputEvent> pump(SdlInput& input) {
        std::vector<InputEvent> out;
        std::vector<std::string> log;
        SDL_PumpEvents();
        SDL_Event event;
        while (SDL_PollEvent(&event)) input.translate(event, 42, out, log);
        return out;
    }
};

std::vector<InputEvent> only(const std::vector<InputEvent>& events, InputType type) {
    std::vector<InputEvent> out;
    for (const auto& e : events)
        if (e.type == type) out.push_back(e);
    return out;
}
}  // namespace

TEST_F(SdlJoystick, VirtualJoystickAxesButtonsAndUnplug) {
    SdlInput input(AxisResponse{0.2, 1.0});
    const int index = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_UNKNOWN, 2, 4, 0);
    ASSERT_GE(index, 0) << SDL_GetError();
    auto added = only(pump(input), InputType::DeviceAdded);
    ASSERT_EQ(added.size(), 1u);
    EXPECT_EQ(added[0].device, DeviceClass::Joystick);
    EXPECT_EQ(input.joystickCount(), 1u);

    SDL_Joystick* stick = SDL_JoystickFromInstanceID(added[0].deviceId);
    ASSERT_NE(stick, nullptr);
    // Inside the dead zone: nothing moves.
    SDL_JoystickSetVirtualAxis(stick, 0, 3000);
    EXPECT_TRUE(only(pump(input), InputType::Axes).empty());
    SDL_JoystickSetVirtualAxis(stick, 0, 32767);
    auto axes = only(pump(input), InputType::Axes);
    ASSERT_EQ(axes.size(), 1u);
    EXPECT_DOUBLE_EQ(axes[0].axes[0], 1.0);
    EXPECT_EQ(axes[0].timeUs, 42);

    SDL_JoystickSetVirtualButton(stick, 3, SDL_PRESSED);
    auto buttons = only(pump(input), InputType::Button);
    ASSERT_EQ(buttons.size(), 1u);
    EXPECT_EQ(buttons[0].button, 3);
    EXPECT_TRUE(buttons[0].pressed);

    // Unplugged while deflected and held: everything is released.
    ASSERT_EQ(SDL_JoystickDetachVirtual(index), 0) << SDL_GetError();
    auto events = pump(input);
    auto released = only(events, InputType::Button);
    ASSERT_EQ(released.size(), 1u);
    EXPECT_FALSE(released[0].pressed);
    auto rest = only(events, InputType::Axes);
    ASSERT_EQ(rest.size(), 1u);
    EXPECT_EQ(rest[0].axes[0], 0.0);
    EXPECT_EQ(only(events, InputType::DeviceRemoved).size(), 1u);
    EXPECT_EQ(input.joystickCount(), 0u);

    // Plugged back: a new device that works.
    const int again = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_UNKNOWN, 2, 4, 0);
    ASSERT_GE(again, 0);
    auto readded = only(pump(input), InputType::DeviceAdded);
    ASSERT_EQ(readded.size(), 1u);
    SDL_JoystickSetVirtualAxis(SDL_JoystickFromInstanceID(readded[0].deviceId), 1, -32768);
    axes = only(pump(input), InputType::Axes);
    ASSERT_EQ(axes.size(), 1u);
    EXPECT_DOUBLE_EQ(axes[0].axes[1], -1.0);
}

TEST(SdlInputTest, MouseEventsKeepPositionMotionAndButtons) {
    SdlInput input;
    std::vector<InputEvent> out;
    std::vector<std::string> log;
    SDL_Event e{};
    e.type = SDL_MOUSEMOTION;
    e.motion.x = 100;
    e.motion.y = 50;
    e.motion.xrel = -3;
    e.motion.yrel = 4;
    input.translate(e, 1, out, log);
    e = {};
    e.type = SDL_MOUSEBUTTONDOWN;
    e.button.button = SDL_BUTTON_RIGHT;
    e.button.x = 10;
    e.button.y = 20;
    input.translate(e, 2, out, log);
    e = {};
    e.type = SDL_MOUSEWHEEL;
    e.wheel.y = -2;
    e.wheel.direction = SDL_MOUSEWHEEL_FLIPPED;
    input.translate(e, 3, out, log);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].type, InputType::PointerMove);
    EXPECT_EQ(out[0].x, 100.0);
    EXPECT_EQ(out[0].dx, -3.0);
    EXPECT_EQ(out[0].dy, 4.0);
    EXPECT_EQ(out[1].type, InputType::PointerButton);
    EXPECT_EQ(out[1].button, 2);
    EXPECT_TRUE(out[1].pressed);
    EXPECT_EQ(out[1].y, 20.0);
    EXPECT_EQ(out[2].type, InputType::Wheel);
    EXPECT_EQ(out[2].dy, 2.0);  // flipped: natural scrolling reads the same
}
