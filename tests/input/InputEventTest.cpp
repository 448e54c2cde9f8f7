#include "input/InputEvent.h"

#include <gtest/gtest.h>

using namespace volfocus::input;

TEST(InputEventTest, TextRoundTripsEveryField) {
    InputEvent e;
    e.type = InputType::Axes;
    e.device = DeviceClass::SpaceMouse;
    e.deviceId = 7;
    e.timeUs = 1234567890123;
    e.button = 3;
    e.pressed = true;
    e.x = 0.1;
    e.y = 1.0 / 3.0;
    e.dx = -2.5;
    e.dy = 1e-300;
    e.axes = {0.1, -0.2, 0.3, 1.0 / 7.0, -1.0, 0.0};
    auto parsed = parseInputEvent(toText(e));
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    EXPECT_EQ(*parsed, e);
}

TEST(InputEventTest, MalformedLinesAreRefusedWithTheLine) {
    for (const char* line : {"", "12 axes joystick 1 0 0 0 0 0 0", "x move mouse 0 0 0 0 0 0 0 0 0 0 0 0 0",
                             "1 fly mouse 0 0 0 0 0 0 0 0 0 0 0 0 0", "1 move mouse 0 0 2 0 0 0 0 0 0 0 0 0 0"}) {
        auto parsed = parseInputEvent(line);
        ASSERT_FALSE(parsed.ok()) << line;
        EXPECT_NE(parsed.error().message.find(line), std::string::npos) << parsed.error().message;
    }
}
