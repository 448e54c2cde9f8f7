#include "kiosk/ui/SessionFile.h"
#include "UiTestSupport.h"
#include "kiosk/ui/JoystickScript.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

TEST(SessionFileTest, RoundTripsAndReplaysToTheSameScene) {
    // Drive a machine, recording what it got, then replay the recording.
    UiMachine live(testCases());
    live.handle(loaded(loadedScene()));  // refused: not loading
    Driver d(live, Device::Joystick);
    d.openCase(0);
    live.handle(loaded(loadedScene()));
    Session session{"phantom", viewStateText(live.scene()), {}};
    DeviceBinding binding;
    auto step = [&](const input::InputEvent& e) {
        session.lines.push_back({false, 0, e});
        std::vector<UiEvent> events;
        binding.translate(e, false, events);
        for (const auto& u : events) live.handle(u);
    };
    auto tick = [&](double dt) {
        session.lines.push_back({true, static_cast<std::int64_t>(dt * 1e6), {}});
        UiEvent t;
        t.kind = EventKind::Tick;
        t.dt = static_cast<double>(static_cast<std::int64_t>(dt * 1e6)) * 1e-6;
        live.handle(t);
    };
    input::InputEvent axes;
    axes.type = input::InputType::Axes;
    axes.device = input::DeviceClass::Joystick;
    axes.axes = {0.7, -0.3, 0, 0, 0, 0};
    step(axes);
    for (int i = 0; i < 20; ++i) tick(1.0 / 30);
    axes.axes = {};
    step(axes);
    tick(1.0 / 30);

    auto parsed = parseSession(toText(session), "session.txt");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    EXPECT_EQ(parsed->caseId, "phantom");
    EXPECT_EQ(parsed->frameCount(), 21);
    EXPECT_EQ(toText(*parsed), toText(session));
    EXPECT_EQ(parsed->uiVersion, kUiVersion);
    EXPECT_EQ(toText(*parsed).rfind("volfocus-session 2\n", 0), 0u)
        << "new sessions say the UI they were recorded with";

    UiMachine replay(testCases());
    Driver(replay, Device::Joystick).openCase(0);
    Scene start = loadedScene();
    ASSERT_TRUE(applyViewState(start, parsed->initialView, "session.txt").ok());
    replay.handle(loaded(start));
    DeviceBinding replayBinding;
    for (const auto& line : parsed->lines) {
        if (line.tick) {
            UiEvent t;
            t.kind = EventKind::Tick;
            t.dt = static_cast<double>(line.dtUs) * 1e-6;
            replay.handle(t);
        } else {
            std::vector<UiEvent> events;
            replayBinding.translate(line.event, false, events);
            for (const auto& u : events) replay.handle(u);
        }
    }
    EXPECT_EQ(viewStateText(replay.scene()), viewStateText(live.scene()));
    EXPECT_FALSE(sameView(replay.scene(), loadedScene())) << "the session did change the view";
}

struct BadText {
    const char* name;
    const char* text;
    const char* expected;
};

class SessionFileErrors : public testing::TestWithParam<BadText> {};

TEST_P(SessionFileErrors, NameTheFileAndLine) {
    auto parsed = parseSession(GetParam().text, "s.session");
    ASSERT_FALSE(parsed.ok());
    EXPECT_NE(parsed.error().message.find("s.session"), std::string::npos);
    EXPECT_NE(parsed.error().message.find(GetParam().expected), std::string::npos) << parsed.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SessionFileErrors,
    testing::Values(BadText{"Magic", "volfocus-sessio 1\n", "line 1"}, BadText{"Empty", "", "is empty"},
                    BadText{"FutureUi", "volfocus-session 3\ncase x\nview\nend\n", "the UI version"},
                    BadText{"NoCase", "volfocus-session 1\nview\nend\n", "names no case"},
                    BadText{"NoView", "volfocus-session 1\ncase x\n", "no starting view"},
                    BadText{"OpenView", "volfocus-session 1\ncase x\nview\nfocus 1\n", "no \"end\""},
                    BadText{"Tick", "volfocus-session 1\ncase x\nview\nend\ntick 1e9\n", "line 5"},
                    BadText{"Input", "volfocus-session 1\ncase x\nview\nend\ninput 1 2 3\n", "line 5"},
                    BadText{"Junk", "volfocus-session 1\ncase x\nview\nend\nwobble\n", "not a session line"}),
    [](const auto& param) { return std::string(param.param.name); });

TEST(JoystickScriptTest, ParsesStepsInTimeOrder) {
    auto steps = parseJoystickScript("0 attach\n# comment\n\n100 axis 1 -32768\n200 button 3 1\n300 detach\n", "j");
    ASSERT_TRUE(steps.ok()) << steps.error().message;
    ASSERT_EQ(steps->size(), 4u);
    EXPECT_EQ((*steps)[1].kind, JoystickScriptStep::Kind::Axis);
    EXPECT_EQ((*steps)[1].value, -32768);
    EXPECT_EQ((*steps)[2].index, 3);
    for (const char* bad : {"10 axis 2 0\n", "10 axis 0 40000\n", "10 button 4 1\n", "10 button 0 2\n",
                            "20 attach\n10 detach\n", "x attach\n", "10 wiggle\n"}) {
        auto r = parseJoystickScript(bad, "j.script");
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().message.find("j.script line"), std::string::npos) << r.error().message;
    }
}
