// Points on the 3D view (issue 25) through the machine, with the small
// phantom's own voxels picked (kiosk/ui/PaneScreen.h, volumePicker): "focus
// here" by every device class puts the focus centre on the aneurysm's dome,
// the slices follow and the point is marked; Measure and Dome/neck modes
// take points picked on the 3D view.
#include "SmallPhantomCase.h"
#include "UiTestSupport.h"

#include "core/CtaPhantom.h"
#include "core/DisplayedPoint.h"
#include "kiosk/ui/PaneScreen.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {

// The largest voxel side of the small phantom: 1.8 mm.
double voxelMm() {
    const glm::dvec3 s = smallPhantom().phantom.volume.geometry().spacingMm;
    return std::max({s.x, s.y, s.z});
}

// The small phantom open with its body mask, viewpoint attenuation on (the
// skull in front fades, so the 3D view shows the dome), in `mode`; for
// focus here, the focus first moved off the aneurysm.
struct Pointing {
    UiMachine m{testCases(), 1920, 1080};
    Driver d;

    explicit Pointing(Device device, Mode mode = Mode::FocusHere) : d(m, device) {
        const bool away = mode == Mode::FocusHere;
        openSmallPhantom(m, d);
        m.scene().effects.attenuation.mode = AttenuationMode::Viewpoint;
        // The focus elsewhere, for focus here to bring it back.
        if (away) m.scene().focus.centreMm += glm::dvec3(30.0, 20.0, 10.0);
        applyCommand(m.scene(), Command{CommandKind::MoveFocus, Pane::Volume, 0, glm::dvec3(0.0)});
        d.selectMode(mode);
        m.takeCommands();
    }
    Rect volume() const { return d.pane(Pane::Volume); }
    // The window pixel's centre where the 3D view shows a patient point.
    glm::dvec2 shown(glm::dvec3 lps) const {
        auto effects = sceneEffects(m.scene());
        EXPECT_TRUE(effects.ok());
        auto displayed = displayedPatientPoint(m.scene().geometry, *effects, lps);
        EXPECT_TRUE(displayed.ok());
        const Rect r = volume();
        const auto p = projectToScreen(m.scene().camera, static_cast<int>(r.w), static_cast<int>(r.h), *displayed);
        EXPECT_TRUE(p.has_value());
        return glm::floor(glm::dvec2(r.x, r.y) + p.value_or(glm::dvec2(0.0))) + 0.5;
    }
};

void focusHereAt(Pointing& s, glm::dvec2 target) {
    s.d.pointAt([&] { return s.m.focusCursor().value(); }, target);
}

class FocusHereDevices : public testing::TestWithParam<Device> {};

}  // namespace

TEST_P(FocusHereDevices, PutsTheFocusOnTheAneurysmInOneActionAndTheSlicesFollow) {
    Pointing s(GetParam());
    const CtaPhantom& p = smallPhantom().phantom;
    EXPECT_EQ(s.m.optionLabel(), "Focus here");
    EXPECT_GT(glm::distance(focusCentreLps(s.m.scene()), p.aneurysmCentreLps), 20.0);
    focusHereAt(s, s.shown(p.aneurysmCentreLps));
    const Scene& scene = s.m.scene();
    ASSERT_TRUE(scene.focusPickLps.has_value()) << s.m.modeValues();
    const glm::dvec3 centre = focusCentreLps(scene);
    // On the aneurysm, centre within 2 mm: with the focus elsewhere the
    // viewpoint attenuation fades the dome too, so the opacity reaches the
    // pick's level deep in it, not on its face (the picture shows it so).
    EXPECT_NEAR(glm::distance(centre, *scene.focusPickLps), 0.0, 1e-6);
    EXPECT_LT(glm::distance(centre, p.aneurysmCentreLps), 2.0);
    EXPECT_EQ(scene.sliceCentreLps, centre) << "the slices are locked to the focus";
    EXPECT_NE(s.m.modeValues().find("focus at ("), std::string::npos) << s.m.modeValues();
    EXPECT_EQ(s.m.state(), State::Explore);
    EXPECT_EQ(s.m.mode(), Mode::FocusHere);
}

INSTANTIATE_TEST_SUITE_P(EveryDeviceClass, FocusHereDevices,
                         testing::Values(Device::Mouse, Device::Joystick, Device::SpaceMouse),
                         [](const auto& param) { return std::string(toString(param.param)); });

TEST(FocusHereTest, BackgroundPicksNothingTheFocusStaysAndTheScreenSaysWhy) {
    Pointing s(Device::Mouse);
    const FocusRegion before = s.m.scene().focus;
    const Rect r = s.volume();
    s.d.click({r.x + 3.5, r.y + 3.5});
    EXPECT_EQ(s.m.scene().focus.centreMm, before.centreMm);
    EXPECT_FALSE(s.m.scene().focusPickLps.has_value());
    EXPECT_NE(s.m.modeValues().find("to pick"), std::string::npos) << s.m.modeValues();
    bool shown = false;
    for (const auto& c : s.m.takeCommands()) shown = shown || c.kind == CommandKind::ShowNotice;
    EXPECT_TRUE(shown);
}

TEST(FocusHereTest, TheResetClearsTheMark) {
    Pointing s(Device::Joystick);
    focusHereAt(s, s.shown(smallPhantom().phantom.aneurysmCentreLps));
    ASSERT_TRUE(s.m.scene().focusPickLps.has_value());
    s.d.holdReset(kHoldSeconds + 0.2);
    EXPECT_FALSE(s.m.scene().focusPickLps.has_value());
}

TEST(PickedMeasureTest, AClickOnTheThreeDViewPlacesThePointItPicks) {
    Pointing s(Device::Mouse, Mode::Measure);
    const CtaPhantom& p = smallPhantom().phantom;
    const glm::dvec2 dome = s.shown(p.aneurysmCentreLps);
    const Rect r = s.volume();
    const glm::dvec2 top = glm::floor(glm::dvec2(r.centre().x, r.y + 0.2 * r.h)) + 0.5;
    s.d.click(dome);
    ASSERT_TRUE(s.m.measureStart().has_value()) << s.m.measureRefusal();
    s.d.click(top);
    ASSERT_EQ(s.m.scene().measurements.size(), 1u) << s.m.measureRefusal();
    const Measurement& m = s.m.scene().measurements[0];
    EXPECT_NEAR(glm::distance(m.fromLps, p.aneurysmCentreLps), p.aneurysmRadiusMm, voxelMm());
    // Each end is the pick under its pixel.
    const VolumePicker picker = volumePicker(p.volume, &smallPhantom().bodyMask);
    for (const auto& [pixel, end] : {std::pair{dome, m.fromLps}, std::pair{top, m.toLps}}) {
        auto pick = pickOnVolumePane(picker, s.m.scene(), r, pixel);
        ASSERT_TRUE(pick.ok()) << pick.error().message;
        EXPECT_NEAR(glm::distance(*pick->lps, end), 0.0, 1e-9);
    }
    EXPECT_GT(m.distanceMm(), 30.0) << "the top of the head is far from the dome";
}

TEST(PickedMeasureTest, TheMaximisedThreeDViewTakesTheSticksPoints) {
    Pointing s(Device::Joystick, Mode::View);
    s.d.option();  // maximise the active pane, the 3D view
    s.d.selectMode(Mode::Measure);
    s.m.takeCommands();
    ASSERT_EQ(s.m.measurePane(), Pane::Volume);
    const CtaPhantom& p = smallPhantom().phantom;
    const glm::dvec2 dome = s.shown(p.aneurysmCentreLps);
    for (int frame = 0; frame < 600; ++frame) {
        const glm::dvec2 off = dome - s.m.measureCursor();
        if (std::abs(off.x) < 0.5 && std::abs(off.y) < 0.5) break;
        s.d.axes({std::clamp(off.x / 20.0, -1.0, 1.0), std::clamp(off.y / 20.0, -1.0, 1.0), 0, 0, 0, 0});
        s.d.tick(1.0 / 30.0);
    }
    s.d.axes({});
    s.d.tapButton(1);
    ASSERT_TRUE(s.m.measureStart().has_value()) << s.m.measureRefusal();
    EXPECT_NEAR(glm::distance(*s.m.measureStart(), p.aneurysmCentreLps), p.aneurysmRadiusMm, voxelMm());
}

TEST(PickedMeasureTest, TheDomesHeightIsPickedOnTheThreeDViewFromTheNecksCentre) {
    Pointing s(Device::Mouse, Mode::DomeNeck);
    const CtaPhantom& p = smallPhantom().phantom;
    // The dome and the neck: clicked on the axial slice through the focus
    // centre (put on the dome's centre), where it shows the phantom's points.
    // Zoomed in, so that the points lie further apart than a grab's reach.
    applyCommand(s.m.scene(),
                 Command{CommandKind::MoveFocus, Pane::Volume, 0, p.aneurysmCentreLps - focusCentreLps(s.m.scene())});
    applyCommand(s.m.scene(), Command{CommandKind::ZoomSlice, Pane::Axial, 0, glm::dvec3(8.0, 0, 0)});
    const Rect a = s.d.pane(Pane::Axial);
    auto screen = paneSliceScreen(s.m.scene(), Pane::Axial, a);
    ASSERT_TRUE(screen.ok()) << screen.error().message;
    const auto onAxial = [&](glm::dvec3 lps) {
        auto pixel = pixelShowing(*screen, lps);
        EXPECT_TRUE(pixel.ok()) << pixel.error().message;
        return glm::floor(glm::dvec2(a.x, a.y) + (pixel ? *pixel : glm::dvec2(0.0))) + 0.5;
    };
    // Across the dome diagonally: its ends clear of the neck's corners.
    const glm::dvec3 across = p.aneurysmRadiusMm * glm::normalize(glm::dvec3(1.0, 1.0, 0.0));
    for (const glm::dvec3& lps :
         {p.aneurysmCentreLps - across, p.aneurysmCentreLps + across, p.aneurysmNeckLps[0], p.aneurysmNeckLps[1]})
        s.d.click(onAxial(lps));
    ASSERT_EQ(s.m.scene().measurements.size(), 2u) << s.m.measureRefusal();
    EXPECT_EQ(s.m.optionLabel(), "Place dome's far wall");
    s.d.click(s.shown(p.aneurysmCentreLps));
    const auto& ms = s.m.scene().measurements;
    ASSERT_EQ(ms.size(), 3u) << s.m.measureRefusal();
    EXPECT_EQ(ms[2].kind, MeasurementKind::DomeHeight);
    EXPECT_NEAR(glm::distance(ms[2].fromLps, 0.5 * (ms[1].fromLps + ms[1].toLps)), 0.0, 1e-9);
    EXPECT_NEAR(glm::distance(ms[2].toLps, p.aneurysmCentreLps), p.aneurysmRadiusMm, voxelMm());
    auto ratio = aspectRatioOf(ms, 2, s.m.scene().geometry);
    ASSERT_TRUE(ratio.ok()) << ratio.error().message;
    EXPECT_NE(s.m.modeValues().find(aspectRatioText(*ratio)), std::string::npos) << s.m.modeValues();
    EXPECT_NE(s.m.modeValues().find(kAspectRatioSource), std::string::npos) << s.m.modeValues();
}
