#include "input/EvdevRecording.h"

#include <gtest/gtest.h>

#include <linux/input-event-codes.h>

using namespace volfocus::input;

namespace {
const std::string kDataDir = VOLFOCUS_SOURCE_DIR "/tests/input/data";
}

TEST(EvdevRecordingTest, ReadsTheOldSpaceNavigatorRecording) {
    auto recording = readEvdevRecording(kDataDir + "/spacenavigator-rel.evdev");
    ASSERT_TRUE(recording.ok()) << recording.error().message;
    EXPECT_EQ(recording->device.name, "3Dconnexion SpaceNavigator");
    EXPECT_EQ(recording->device.vendor, 0x046d);
    EXPECT_EQ(recording->device.product, 0xc626);
    ASSERT_EQ(recording->device.axes.size(), 6u);
    EXPECT_EQ(recording->device.axes[5], (EvdevAxis{EV_REL, REL_RZ, 0, 0}));
    EXPECT_EQ(recording->device.buttons, (std::vector<std::uint16_t>{BTN_0, BTN_1}));
    ASSERT_FALSE(recording->lines.empty());
    EXPECT_EQ(recording->lines[0].event, (RawEvent{0, EV_REL, REL_X, 175}));
}

TEST(EvdevRecordingTest, TextRoundTrips) {
    EvdevRecording recording;
    recording.device = {"SpaceMouse Compact", 0x256f, 0xc635, {}, {BTN_0, BTN_1}};
    for (std::uint16_t code = ABS_X; code <= ABS_RZ; ++code) recording.device.axes.push_back({EV_ABS, code, -350, 350});
    recording.lines.push_back({EvdevRecordLine::Kind::Event, {10, EV_ABS, ABS_RY, -12}});
    recording.lines.push_back({EvdevRecordLine::Kind::Event, {10, EV_SYN, SYN_REPORT, 0}});
    recording.lines.push_back({EvdevRecordLine::Kind::Unplug, {20, 0, 0, 0}});
    recording.lines.push_back({EvdevRecordLine::Kind::Plug, {30, 0, 0, 0}});
    auto parsed = parseEvdevRecording(toText(recording), "round trip");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    EXPECT_EQ(parsed->device, recording.device);
    ASSERT_EQ(parsed->lines.size(), recording.lines.size());
    for (std::size_t i = 0; i < recording.lines.size(); ++i) {
        EXPECT_EQ(parsed->lines[i].kind, recording.lines[i].kind);
        EXPECT_EQ(parsed->lines[i].event.timeUs, recording.lines[i].event.timeUs);
    }
    EXPECT_EQ(parsed->lines[0].event, recording.lines[0].event);
}

struct BadRecording {
    const char* name;
    const char* text;
    const char* expected;  // part of the message
};

class EvdevRecordingErrors : public testing::TestWithParam<BadRecording> {};

TEST_P(EvdevRecordingErrors, NameTheSourceLineAndProblem) {
    auto parsed = parseEvdevRecording(GetParam().text, "bad.evdev");
    ASSERT_FALSE(parsed.ok());
    EXPECT_NE(parsed.error().message.find("bad.evdev"), std::string::npos) << parsed.error().message;
    EXPECT_NE(parsed.error().message.find(GetParam().expected), std::string::npos) << parsed.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, EvdevRecordingErrors,
    testing::Values(BadRecording{"NoMagic", "name x\n", "starts with"}, BadRecording{"Empty", "", "is empty"},
                    BadRecording{"UnknownType", "volfocus-evdev 1\nevent 0 EV_FOO REL_X 1\n",
                                 "line 2: unknown event type"},
                    BadRecording{"UnknownCode", "volfocus-evdev 1\nevent 0 EV_REL BOGUS 1\n", "unknown event code"},
                    BadRecording{"TimeBackwards", "volfocus-evdev 1\nevent 5 EV_REL REL_X 1\nevent 4 EV_REL REL_X 1\n",
                                 "line 3: times must not decrease"},
                    BadRecording{"AbsWithoutRange", "volfocus-evdev 1\naxis ABS_X\n", "range"},
                    BadRecording{"EmptyRange", "volfocus-evdev 1\naxis ABS_X 5 5\n", "range"},
                    BadRecording{"NegativeVendor", "volfocus-evdev 1\nid 04 -350\n", "hexadecimal vendor"},
                    BadRecording{"VendorOver16Bits", "volfocus-evdev 1\nid 1046d c626\n", "hexadecimal vendor"},
                    BadRecording{"Keyword", "volfocus-evdev 1\nwobble 3\n", "unknown keyword"}),
    [](const auto& param) { return std::string(param.param.name); });
