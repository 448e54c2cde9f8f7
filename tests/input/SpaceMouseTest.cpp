#include "input/SpaceMouse.h"
#include "input/EvdevDevice.h"

#include <gtest/gtest.h>

#include <linux/input-event-codes.h>

#include <filesystem>
#include <fstream>

using namespace volfocus::input;

namespace {
const std::string kDataDir = VOLFOCUS_SOURCE_DIR "/tests/input/data";

EvdevDeviceInfo relativeDevice() {
    EvdevDeviceInfo info{"3Dconnexion SpaceNavigator", 0x046d, 0xc626, {}, {BTN_1, BTN_0}};
    for (std::uint16_t code = REL_X; code <= REL_RZ; ++code) info.axes.push_back({EV_REL, code, 0, 0});
    return info;
}

EvdevDeviceInfo absoluteDevice(int minimum, int maximum) {
    EvdevDeviceInfo info{"3Dconnexion SpaceMouse Compact", 0x256f, 0xc635, {}, {BTN_0, BTN_1}};
    for (std::uint16_t code = ABS_X; code <= ABS_RZ; ++code) info.axes.push_back({EV_ABS, code, minimum, maximum});
    return info;
}

SpaceMouseSettings linearSettings() {
    SpaceMouseSettings s;
    s.response = {0.1, 1.0};
    return s;
}

std::vector<InputEvent> feed(SpaceMouseTranslator& t, std::initializer_list<RawEvent> events) {
    std::vector<InputEvent> out;
    for (const auto& e : events) t.feed(e, out);
    return out;
}

RawEvent syn(std::int64_t t) { return {t, EV_SYN, SYN_REPORT, 0}; }
}  // namespace

TEST(SpaceMouseTest, RelativeAxesCarryDisplacementsNormalisedByFullScale) {
    SpaceMouseTranslator t(relativeDevice(), 4, linearSettings());
    auto out = feed(t, {{0, EV_REL, REL_X, 350}, {0, EV_REL, REL_RZ, -175}, syn(0)});
    ASSERT_EQ(out.size(), 1u);  // one event per report, not per axis
    EXPECT_EQ(out[0].type, InputType::Axes);
    EXPECT_EQ(out[0].device, DeviceClass::SpaceMouse);
    EXPECT_EQ(out[0].deviceId, 4);
    EXPECT_DOUBLE_EQ(out[0].axes[0], 1.0);
    // -0.5 raw, dead zone 0.1 rescaled: -(0.5 - 0.1) / 0.9
    EXPECT_NEAR(out[0].axes[5], -0.4 / 0.9, 1e-12);
    // A value repeated by the device is no news.
    EXPECT_TRUE(feed(t, {{8000, EV_REL, REL_X, 350}, {8000, EV_REL, REL_RZ, -175}, syn(8000)}).empty());
}

TEST(SpaceMouseTest, RelativeAxisThatStopsReportingReturnsToRest) {
    // The kernel drops REL events of value 0: releasing the puck is silent.
    SpaceMouseTranslator t(relativeDevice(), 1, linearSettings());
    feed(t, {{0, EV_REL, REL_Y, 200}, syn(0)});
    std::vector<InputEvent> out;
    t.poll(100'000, out);
    EXPECT_TRUE(out.empty()) << "still inside the timeout";
    t.poll(120'000, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].axes, (std::array<double, 6>{}));
    EXPECT_EQ(out[0].timeUs, 120'000);
}

TEST(SpaceMouseTest, AbsoluteAxesAreNormalisedByTheirDeclaredRangeAndHeld) {
    SpaceMouseTranslator t(absoluteDevice(0, 1000), 2, linearSettings());
    auto out = feed(t, {{0, EV_ABS, ABS_Z, 1000}, {0, EV_ABS, ABS_RX, 0}, {0, EV_ABS, ABS_X, 500}, syn(0)});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_DOUBLE_EQ(out[0].axes[2], 1.0);
    EXPECT_DOUBLE_EQ(out[0].axes[3], -1.0);
    EXPECT_DOUBLE_EQ(out[0].axes[0], 0.0);  // the centre of the range is rest
    // The kernel does not repeat an unchanged ABS value: it is held.
    std::vector<InputEvent> polled;
    t.poll(1'000'000, polled);
    EXPECT_TRUE(polled.empty());
    // ... but not for ever, should the device fall silent while deflected.
    t.poll(2'000'000, polled);
    ASSERT_EQ(polled.size(), 1u);
    EXPECT_DOUBLE_EQ(polled[0].axes[2], 0.0);
}

TEST(SpaceMouseTest, ValuesInsideTheDeadZoneAreRest) {
    SpaceMouseTranslator t(absoluteDevice(-350, 350), 2, linearSettings());
    EXPECT_TRUE(feed(t, {{0, EV_ABS, ABS_X, 30}, {0, EV_ABS, ABS_RY, -34}, syn(0)}).empty());
}

TEST(SpaceMouseTest, EventsOfTheOtherKindOrUnknownAxesAreIgnored) {
    SpaceMouseTranslator t(relativeDevice(), 1, linearSettings());
    EXPECT_TRUE(feed(t, {{0, EV_ABS, ABS_X, 1000}, {0, EV_REL, REL_WHEEL, 5}, syn(0)}).empty());
}

TEST(SpaceMouseTest, ButtonsAreNumberedByAscendingCodeAndAutorepeatIsIgnored) {
    SpaceMouseTranslator t(relativeDevice(), 1, linearSettings());
    auto out = feed(t, {{5, EV_KEY, BTN_1, 1},
                        {6, EV_KEY, BTN_1, 2},
                        {7, EV_KEY, BTN_0, 1},
                        {8, EV_KEY, BTN_1, 0},
                        {9, EV_KEY, BTN_9, 1}});
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].button, 1);
    EXPECT_TRUE(out[0].pressed);
    EXPECT_EQ(out[1].button, 0);
    EXPECT_EQ(out[2].button, 1);
    EXPECT_FALSE(out[2].pressed);
}

TEST(SpaceMouseTest, ReleaseBringsEverythingToRest) {
    SpaceMouseTranslator t(relativeDevice(), 1, linearSettings());
    feed(t, {{0, EV_REL, REL_RX, 300}, syn(0), {0, EV_KEY, BTN_0, 1}});
    std::vector<InputEvent> out;
    t.release(10, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].type, InputType::Axes);
    EXPECT_EQ(out[0].axes, (std::array<double, 6>{}));
    EXPECT_EQ(out[1].type, InputType::Button);
    EXPECT_FALSE(out[1].pressed);
}

struct DeviceKind {
    const char* name;
    EvdevDeviceInfo info;
    bool spaceMouse;
};

class SpaceMouseDetection : public testing::TestWithParam<DeviceKind> {};

TEST_P(SpaceMouseDetection, SixAxesWithoutGamepadButtons) {
    EXPECT_EQ(isSpaceMouse(GetParam().info), GetParam().spaceMouse);
}

INSTANTIATE_TEST_SUITE_P(
    Devices, SpaceMouseDetection,
    testing::Values(DeviceKind{"OldSpaceNavigator", relativeDevice(), true},
                    DeviceKind{"NewSpaceMouse", absoluteDevice(-350, 350), true},
                    DeviceKind{"Gamepad",
                               [] {
                                   auto pad = absoluteDevice(-32768, 32767);
                                   pad.buttons = {BTN_SOUTH, BTN_EAST};
                                   return pad;
                               }(),
                               false},
                    DeviceKind{
                        "Mouse", {"mouse", 1, 2, {{EV_REL, REL_X, 0, 0}, {EV_REL, REL_Y, 0, 0}}, {BTN_LEFT}}, false}),
    [](const auto& param) { return std::string(param.param.name); });

TEST(SpaceMouseTest, ReplayOfARecordedOldSpaceNavigator) {
    auto recording = readEvdevRecording(kDataDir + "/spacenavigator-rel.evdev");
    ASSERT_TRUE(recording.ok()) << recording.error().message;
    const std::int64_t start = 1'000'000;
    EvdevReplay replay(*recording, 9, start, linearSettings());
    std::vector<InputEvent> out;
    replay.poll(start, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].type, InputType::DeviceAdded);
    EXPECT_NEAR(out[1].axes[0], (0.5 - 0.1) / 0.9, 1e-12);

    out.clear();
    replay.poll(start + 40'000, out);  // 350 counts; RZ -20 of 350 is inside the dead zone
    ASSERT_EQ(out.size(), 1u);
    EXPECT_DOUBLE_EQ(out[0].axes[0], 1.0);
    EXPECT_EQ(out[0].axes[5], 0.0);

    out.clear();
    replay.poll(start + 200'000, out);  // the puck was let go at 32 ms
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].axes[0], 0.0);

    out.clear();
    replay.poll(start + 600'000, out);  // button press and release, unplug
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].type, InputType::Button);
    EXPECT_EQ(out[1].type, InputType::Button);
    EXPECT_EQ(out[2].type, InputType::DeviceRemoved);
    EXPECT_FALSE(replay.plugged());

    out.clear();
    replay.poll(start + 730'000, out);  // plugged back in: works again
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].type, InputType::DeviceAdded);
    EXPECT_DOUBLE_EQ(out[1].axes[1], -1.0);
    EXPECT_TRUE(replay.finished());
}

TEST(SpaceMouseTest, HubSkipsNodesThatAreNotInputDevices) {
    const auto dir = std::filesystem::temp_directory_path() / "volfocus-hub-test";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "event0") << "not a device";
    std::ofstream(dir / "mouse0") << "ignored by name";
    SpaceMouseHub hub(dir, true);
    std::vector<InputEvent> out;
    std::vector<std::string> log;
    hub.poll(0, out, log);
    hub.poll(2'000'000, out, log);
    EXPECT_EQ(hub.deviceCount(), 0u);
    EXPECT_TRUE(out.empty());
    std::filesystem::remove_all(dir);

    SpaceMouseHub missing(dir / "absent");
    missing.poll(0, out, log);
    EXPECT_EQ(missing.deviceCount(), 0u);
}

TEST(SpaceMouseTest, OpeningAMissingNodeNamesIt) {
    auto device = EvdevDevice::open("/nonexistent/event7", false);
    ASSERT_FALSE(device.ok());
    EXPECT_NE(device.error().message.find("/nonexistent/event7"), std::string::npos);
}
