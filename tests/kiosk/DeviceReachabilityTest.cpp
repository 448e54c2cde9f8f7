// Every action of the kiosk is reachable from each device class: a mouse,
// a 2-axis joystick with 4 buttons, a 6-DOF 3D mouse with 2 buttons, the
// desk keyboard. The walk goes through real InputEvents of that class only.
#include "UiTestSupport.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

class DeviceReachability : public testing::TestWithParam<Device> {};

TEST_P(DeviceReachability, EveryActionFromThisDeviceAlone) {
    UiMachine m(testCases(), 1920, 1080);
    Driver d(m, GetParam());
    std::vector<Command> all;
    auto take = [&] {
        auto c = m.takeCommands();
        all.insert(all.end(), c.begin(), c.end());
        return c;
    };
    auto requested = [&](CommandKind kind) {
        take();
        for (const auto& c : all)
            if (c.kind == kind) return true;
        return false;
    };

    // Case select: choose and open.
    d.openCase(0);
    ASSERT_EQ(m.state(), State::Loading);
    ASSERT_TRUE(requested(CommandKind::OpenCase));
    m.handle(loaded(loadedScene()));
    ASSERT_EQ(m.state(), State::Explore);
    const Scene fresh = m.scene();

    // Rotate, and the rendering: shaded -> as is -> MIP -> shaded.
    d.selectMode(Mode::Rotate);
    d.params(0.8, 0.0);
    EXPECT_NE(m.scene().camera.orientation, fresh.camera.orientation) << "rotate";
    EXPECT_TRUE(m.scene().shaded) << "shaded is the default";
    d.option();
    EXPECT_FALSE(m.scene().shaded) << "as is, one step away";
    EXPECT_EQ(m.scene().compositeMode, CompositeMode::Composite);
    d.option();
    EXPECT_EQ(m.scene().compositeMode, CompositeMode::Mip) << "MIP";
    d.option();
    EXPECT_EQ(m.scene().compositeMode, CompositeMode::Composite);
    EXPECT_TRUE(m.scene().shaded);

    // Focus move in the plane, and (not for the mouse, which drags in other panes) in depth.
    d.selectMode(Mode::FocusMove);
    auto focus = m.scene().focus.centreMm;
    d.params(0.6, 0.6);
    EXPECT_GT(glm::distance(m.scene().focus.centreMm, focus), 3.0) << "focus move";
    EXPECT_EQ(m.scene().sliceCentreLps, focusCentreLps(m.scene())) << "slices follow";

    d.selectMode(Mode::FocusSize);
    const double size = m.scene().focus.halfSizeMm.x;
    d.params(0, 0.8);
    EXPECT_GT(m.scene().focus.halfSizeMm.x, size * 1.2) << "focus size";
    d.option();
    EXPECT_NEAR(m.scene().focus.halfSizeMm.x, fresh.focus.halfSizeMm.x, 1e-9) << "default size";

    d.selectMode(Mode::Magnify);
    for (MappingKind kind : {MappingKind::Bifocal, MappingKind::Fisheye, MappingKind::VolumeLens}) {
        d.option();
        EXPECT_EQ(m.scene().effects.mapping.kind, kind);
    }
    const double mag = m.scene().effects.mapping.magnification;
    d.params(0, 0.8);
    EXPECT_GT(m.scene().effects.mapping.magnification, mag) << "magnification";
    EXPECT_TRUE(isDistorted(m.scene()));

    d.selectMode(Mode::Attenuate);
    d.option();
    EXPECT_EQ(m.scene().effects.attenuation.mode, AttenuationMode::Distance);
    const double region = m.scene().effects.attenuation.regionFraction;
    d.params(0.8, 0);
    EXPECT_GT(m.scene().effects.attenuation.regionFraction, region) << "attenuation region";
    for (int i = 0; i < 3; ++i) d.option();
    EXPECT_EQ(m.scene().effects.attenuation.mode, AttenuationMode::Viewpoint);
    const double power = m.scene().effects.attenuation.viewpointPower;
    d.params(0, 0.8);
    EXPECT_GT(m.scene().effects.attenuation.viewpointPower, power) << "viewpoint power";

    d.selectMode(Mode::Highlight);
    d.option();
    EXPECT_TRUE(m.scene().effects.highlight.enabled) << "highlight";

    d.selectMode(Mode::Slice);
    d.option();
    EXPECT_FALSE(m.scene().slicesLockedToFocus) << "unlock slices";
    const auto slices = m.scene().sliceCentreLps;
    d.params(0, 0.6);
    EXPECT_GT(glm::distance(m.scene().sliceCentreLps, slices), 3.0) << "page slices";
    d.option();
    EXPECT_TRUE(m.scene().slicesLockedToFocus);

    d.selectMode(Mode::Window);
    const TransferFunction tf = m.scene().transfer;
    EXPECT_EQ(m.windowRamp(), 0);
    d.params(0.6, 0.6);
    EXPECT_NE(m.scene().transfer.colour.centre, tf.colour.centre) << "colour window";
    // Every preset for CT values, one press each, and round to the first.
    const auto choices = presetChoices(m.scene());
    ASSERT_GE(choices.size(), 3u);
    EXPECT_EQ(m.scene().preset, "ct-angio");
    std::vector<std::string> seen;
    for (std::size_t i = 0; i < choices.size(); ++i) {
        d.option();
        seen.push_back(m.scene().preset);
        EXPECT_EQ(m.scene().transfer, findPreset(m.scene().preset)->window) << "a preset starts at its own windows";
    }
    EXPECT_EQ(seen.back(), "ct-angio") << "the presets wrap around";
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), choices.size()) << "next preset";
    EXPECT_EQ(std::find(seen.begin(), seen.end(), "angio-8bit"), seen.end()) << "no 8-bit preset for HU";

    d.selectMode(Mode::Opacity);
    EXPECT_EQ(m.windowRamp(), 1);
    d.params(0.6, -0.6);
    EXPECT_NE(m.scene().transfer.opacity.width, tf.opacity.width) << "opacity window";
    EXPECT_TRUE(m.scene().hideOutsideBody) << "the table starts hidden";
    d.option();
    EXPECT_FALSE(m.scene().hideOutsideBody) << "table shown";
    EXPECT_NE(m.modeValues().find("table shown"), std::string::npos) << m.modeValues();
    d.option();
    EXPECT_TRUE(m.scene().hideOutsideBody) << "table hidden";
    d.option();
    EXPECT_FALSE(m.scene().hideOutsideBody);
    d.selectMode(Mode::Window);
    d.option();
    EXPECT_NE(m.scene().preset, "ct-angio") << "a preset the reset must undo";

    d.selectMode(Mode::Crop);
    d.params(0.6, -0.6);
    EXPECT_GT(m.scene().crop.min.x, 0.0) << "crop";
    EXPECT_LT(m.scene().crop.max.x, 1.0);
    d.option();
    EXPECT_EQ(m.cropAxis(), 1);

    d.selectPane(Pane::Sagittal);
    EXPECT_EQ(m.scene().layout.active, Pane::Sagittal) << "select pane";
    d.selectMode(Mode::View);
    d.option();
    EXPECT_EQ(m.scene().layout.maximised, Pane::Sagittal) << "maximise";
    d.option();
    EXPECT_FALSE(m.scene().layout.maximised.has_value());
    d.selectPane(Pane::Volume);

    d.selectMode(Mode::Snapshot);
    d.option();
    EXPECT_TRUE(requested(CommandKind::SaveSnapshot)) << "snapshot";

    // Send to PACS (issue 27): the app writes the view and its measurements.
    d.selectMode(Mode::Send);
    EXPECT_EQ(m.mode(), Mode::Send);
    d.option();
    EXPECT_TRUE(requested(CommandKind::SendToPacs)) << "send to PACS";

    d.holdReset(kHoldSeconds + 0.1);
    EXPECT_EQ(m.scene().effects.mapping.kind, MappingKind::None) << "reset";
    EXPECT_EQ(m.scene().effects.attenuation.mode, AttenuationMode::Off);
    EXPECT_EQ(m.scene().camera.orientation, fresh.camera.orientation);
    EXPECT_TRUE(cameraIsFramed(m.scene(), volumePaneAspect(1920, 1080, Layout{}))) << "the body framed again";
    EXPECT_EQ(m.scene().preset, "ct-angio") << "the case's own preset";
    EXPECT_EQ(m.scene().transfer, findPreset("ct-angio")->window);
    EXPECT_TRUE(m.scene().hideOutsideBody) << "the table hidden again";

    d.holdClose(kHoldSeconds + 0.1);
    EXPECT_EQ(m.state(), State::CaseSelect) << "close case";
    EXPECT_TRUE(requested(CommandKind::CloseCase));
}

INSTANTIATE_TEST_SUITE_P(Devices, DeviceReachability,
                         testing::Values(Device::Mouse, Device::Joystick, Device::SpaceMouse, Device::Keyboard),
                         [](const auto& param) { return std::string(toString(param.param)); });

TEST(DeviceReachabilityTest, SpaceMouseTranslationMovesTheFocusAndRotationTurnsTheVolume) {
    UiMachine m(testCases());
    m.handle(loaded(loadedScene()));  // refused in case select
    Driver d(m, Device::SpaceMouse);
    d.openCase(0);
    m.handle(loaded(loadedScene()));
    const Scene fresh = m.scene();
    d.axes({0.5, 0.0, 0.0, 0.0, 0.0, 0.0});
    d.tick(1.0);
    d.axes({});
    // Push right, seen from the front: toward the patient's left (+x volume axis).
    EXPECT_GT(m.scene().focus.centreMm.x, fresh.focus.centreMm.x + 5.0);
    EXPECT_EQ(m.scene().camera.orientation, fresh.camera.orientation);
    d.axes({0.0, 0.0, 0.0, 0.0, 0.0, 0.6});
    d.tick(0.5);
    d.axes({});
    EXPECT_NE(m.scene().camera.orientation, fresh.camera.orientation);
}
