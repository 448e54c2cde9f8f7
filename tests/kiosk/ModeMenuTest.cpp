// The mode menu through the machine: what the stick, the puck, the keys and
// the mouse choose in it, that nothing else moves while it is open or with
// the push that chose, its option's one step, and the sessions recorded
// with the ring before it.
#include "UiTestSupport.h"

#include <gtest/gtest.h>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {

UiMachine exploring() {
    UiMachine m(testCases(), 1920, 1080);
    Driver(m, Device::Joystick).openCase(0);
    m.handle(loaded(loadedScene()));
    EXPECT_EQ(m.state(), State::Explore);
    return m;
}

class ModeMenuDevices : public testing::TestWithParam<Device> {};

}  // namespace

TEST_P(ModeMenuDevices, ATapOpensTheGroupsTwoDirectionsTakeAMode) {
    UiMachine m = exploring();
    Driver d(m, GetParam());
    if (GetParam() == Device::Mouse) d.key('\r', true), d.key('\r', false);  // the mouse's menu opens from the desk
    else d.tapButton(0);
    ASSERT_TRUE(m.modeMenu().open);
    EXPECT_FALSE(m.modeMenu().group);
    EXPECT_EQ(m.modeMenuLayout().heading, "Modes");
    d.push(Direction::Down);  // Tools
    ASSERT_TRUE(m.modeMenu().group);
    EXPECT_EQ(*m.modeMenu().group, Direction::Down);
    EXPECT_EQ(m.modeMenuLayout().heading, "Tools");
    EXPECT_EQ(m.mode(), Mode::Rotate) << "a group is not a mode";
    d.push(Direction::Right);  // Dome/neck
    EXPECT_FALSE(m.modeMenu().open);
    EXPECT_EQ(m.mode(), Mode::DomeNeck);
}

INSTANTIATE_TEST_SUITE_P(EveryDeviceClass, ModeMenuDevices,
                         testing::Values(Device::Mouse, Device::Joystick, Device::SpaceMouse, Device::Keyboard),
                         [](const auto& param) { return std::string(toString(param.param)); });

TEST(ModeMenuTest, NothingMovesWhileChoosingNorWithThePushThatChose) {
    UiMachine m = exploring();
    Driver d(m, Device::SpaceMouse);
    const Scene before = m.scene();
    d.tapButton(0);
    // The puck turned and pushed while the menu is open: it chooses, it does not turn the volume.
    d.axes({0, 0, 0, 0.8, 0.0, 0.8});
    d.tick(1.0);
    EXPECT_EQ(m.scene().camera.orientation, before.camera.orientation);
    EXPECT_FALSE(m.moving());
    d.axes({});
    d.tick(0.1);
    d.axes({0, 0, -1, 0, 0, 0});  // lifted: View
    d.tick(0.1);
    ASSERT_EQ(m.modeMenu().group, Direction::Up);
    d.axes({});
    d.tick(0.1);
    // Lifted again, and held: Rotate is chosen; the held lift then does not move the focus.
    d.axes({0, 0, -1, 0, 0, 0});
    d.tick(1.0);
    EXPECT_EQ(m.mode(), Mode::Rotate);
    EXPECT_FALSE(m.modeMenu().open);
    EXPECT_EQ(m.scene().focus.centreMm, before.focus.centreMm) << "the push that chose drives nothing";
    EXPECT_EQ(m.scene().camera.orientation, before.camera.orientation);
    d.axes({});
    d.tick(0.1);
    d.axes({0, 0, -1, 0, 0, 0});
    d.tick(0.5);
    d.axes({});
    EXPECT_NE(m.scene().focus.centreMm, before.focus.centreMm) << "back at rest, the puck moves the focus again";
}

TEST(ModeMenuTest, AStickHeldWhenTheMenuOpensChoosesNothingUntilAtRest) {
    UiMachine m = exploring();
    Driver d(m, Device::Joystick);
    d.axes({0.9, 0, 0, 0, 0, 0});
    d.tick(0.2);
    d.tapButton(0);
    d.tick(1.0);
    EXPECT_TRUE(m.modeMenu().open);
    EXPECT_FALSE(m.modeMenu().group) << "the held stick was not a choice";
    d.axes({});
    d.tick(0.1);
    d.push(Direction::Right);
    EXPECT_EQ(m.modeMenu().group, Direction::Right);
}

TEST(ModeMenuTest, PrimaryAndBackGoUpALevel) {
    UiMachine m = exploring();
    Driver d(m, Device::Joystick);
    d.tapButton(0);
    d.push(Direction::Left);
    d.tapButton(0);
    EXPECT_TRUE(m.modeMenu().open);
    EXPECT_FALSE(m.modeMenu().group);
    d.tapButton(0);
    EXPECT_FALSE(m.modeMenu().open);
    d.tapButton(0);
    d.push(Direction::Down);
    d.tapButton(2);  // Back
    EXPECT_FALSE(m.modeMenu().group);
    d.tapButton(2);
    EXPECT_FALSE(m.modeMenu().open);
    EXPECT_EQ(m.mode(), Mode::Rotate);
}

TEST(ModeMenuTest, TheOptionInTheMenuSwitchesTheEffectsOffAndBackAsTheyWere) {
    UiMachine m = exploring();
    Driver d(m, Device::SpaceMouse);
    d.selectMode(Mode::Magnify);
    d.option();  // bifocal
    d.params(0, 0.5);
    d.selectMode(Mode::Attenuate);
    for (int i = 0; i < 4; ++i) d.option();  // viewpoint
    const FocusContextParams on = m.scene().effects;
    ASSERT_EQ(on.attenuation.mode, AttenuationMode::Viewpoint);
    d.tapButton(0);
    EXPECT_EQ(m.modeMenuLayout().optionLabel, "Effects off");
    d.option();
    EXPECT_FALSE(m.modeMenu().open);
    EXPECT_FALSE(effectsOn(m.scene()));
    EXPECT_FALSE(isDistorted(m.scene()));
    EXPECT_EQ(m.mode(), Mode::Attenuate) << "the mode stays";
    d.tapButton(0);
    EXPECT_EQ(m.modeMenuLayout().optionLabel, "Effects on");
    d.option();
    EXPECT_EQ(m.scene().effects, on) << "back on as they were, magnification and power kept";
    // The joystick's Back does it in one press.
    Driver j(m, Device::Joystick);
    j.tapButton(2);
    EXPECT_FALSE(effectsOn(m.scene()));
    j.tapButton(2);
    EXPECT_EQ(m.scene().effects, on);
}

TEST(ModeMenuTest, AClickOnAnItemChoosesItAndOneElsewhereOnlyClosesTheMenu) {
    UiMachine m = exploring();
    Driver d(m, Device::Mouse);
    d.key('\r', true);
    d.key('\r', false);
    const Scene before = m.scene();
    d.click({5, 200});  // off the menu, on the axial pane
    EXPECT_FALSE(m.modeMenu().open);
    EXPECT_EQ(m.scene().layout, before.layout) << "the click did not select the pane";
    d.key('\r', true);
    d.key('\r', false);
    d.push(Direction::Left);
    d.push(Direction::Up);
    EXPECT_EQ(m.mode(), Mode::Window);
}

TEST(ModeMenuTest, TheHeldResetAndCloseWorkWithTheMenuOpen) {
    UiMachine m = exploring();
    Driver d(m, Device::SpaceMouse);
    d.tapButton(0);
    d.holdReset(kHoldSeconds + 0.1);
    EXPECT_FALSE(m.modeMenu().open);
    bool reset = false;
    for (const Command& c : m.takeCommands()) reset = reset || c.kind == CommandKind::Reset;
    EXPECT_TRUE(reset);
    d.tapButton(0);
    d.holdClose(kHoldSeconds + 0.1);
    EXPECT_EQ(m.state(), State::CaseSelect);
    EXPECT_FALSE(m.modeMenu().open);
}

// A session recorded before the menu steps through the ring it was
// recorded with: Primary the next mode, Back the previous one.
TEST(ModeMenuTest, ASessionOfUiVersionOneReplaysWithTheRing) {
    for (const int version : {1, 2}) {
        UiMachine m = exploring();
        m.setReplayedUiVersion(version);
        m.handle(event(EventKind::PlayRequested));
        ASSERT_EQ(m.state(), State::Playback);
        auto replayed = [&](EventKind kind, Role role) {
            UiEvent e = event(kind);
            e.role = role;
            e.replayed = true;
            m.handle(e);
        };
        auto tap = [&](Role role) {
            replayed(EventKind::Press, role);
            replayed(EventKind::Release, role);
        };
        tap(Role::Primary);
        tap(Role::Primary);
        if (version == 1) {
            EXPECT_EQ(m.mode(), Mode::FocusSize);
            tap(Role::Back);
            EXPECT_EQ(m.mode(), Mode::FocusMove);
            EXPECT_FALSE(m.modeMenu().open);
        } else {
            EXPECT_EQ(m.mode(), Mode::Rotate);
            EXPECT_FALSE(m.modeMenu().open) << "opened and closed again";
        }
    }
}

TEST(ModeMenuTest, TheCrossFitsThePanesAndIsReadFromThreeMetres) {
    for (const auto& [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}, std::pair{1280, 1024}}) {
        const ScreenLayout l = computeLayout(w, h, Layout{});
        const MenuLayout menu =
            menuLayout(l, ModeMenu{.open = true, .group = std::nullopt, .armed = true}, Mode::Rotate, loadedScene());
        const Rect panes{0, l.header.h, double(w), l.toolbar.y - l.header.h};
        EXPECT_GE(menu.area.x, panes.x);
        EXPECT_GE(menu.area.y, panes.y);
        EXPECT_LE(menu.area.x + menu.area.w, panes.x + panes.w);
        EXPECT_LE(menu.area.y + menu.area.h, panes.y + panes.h);
        if (h >= 1080) {
            EXPECT_EQ(menu.px, l.modeLinePx) << w << "x" << h << ": the mode line's size";
        }
        for (const MenuItem& a : menu.items) {
            EXPECT_FALSE(a.rect.contains(menu.centre.centre()));
            for (const MenuItem& b : menu.items)
                if (&a != &b) {
                    EXPECT_FALSE(a.rect.contains(b.rect.centre()));
                }
        }
    }
}
