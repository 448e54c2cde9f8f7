// Measure mode (issue 16): every device class places the two points of a
// distance on a magnified slice, and the distance is the true one; the mouse
// drags an end; a point over no tissue is refused and says why; the reset
// clears; the view state keeps the measurements. Dome/neck mode: every
// device class places a dome width and then its neck, and the ratio shown is
// the patient's; a neck too narrow to read is refused.
#include "UiTestSupport.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/SceneText.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cstdio>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {

constexpr double kMagnification = 3.0;

// Explore with the bifocal mapping at x3 (set the way a user sets it), in
// Measure mode: the cursor on the axial pane, the focus magnified there.
struct Measuring {
    UiMachine m{testCases(), 1920, 1080};
    Driver d;

    explicit Measuring(Device device, Mode mode = Mode::Measure) : d(m, device) {
        d.openCase(0);
        m.handle(loaded(loadedScene()));
        d.selectMode(Mode::Magnify);
        d.option();  // none -> bifocal
        Command more(CommandKind::AdjustMapping, Pane::Volume, 0,
                     glm::dvec3(kMagnification - m.scene().effects.mapping.magnification, 0, 0));
        applyCommand(m.scene(), more);
        d.selectPane(Pane::Axial);
        d.selectMode(mode);
        m.takeCommands();
    }
    Rect axial() const { return d.pane(Pane::Axial); }
    // Two window positions inside the displayed (magnified) focus on the
    // axial pane, where the bifocal mapping is linear with slope x3.
    std::pair<glm::dvec2, glm::dvec2> targets() const { return {at({-0.5, -0.3}), at({0.6, 0.4})}; }
    // The pixel centre at a fraction of the displayed focus' half-size.
    glm::dvec2 at(glm::dvec2 fraction) const {
        const FocusOnScreen f = focusOnScreen(m.scene(), Pane::Axial, axial());
        return glm::floor(f.centre + fraction * f.halfSize) + 0.5;
    }
    // The patient distance between two pixels inside the magnified focus.
    double trueMm(glm::dvec2 a, glm::dvec2 b) const {
        return glm::distance(a, b) * sliceMmPerPixel(m.scene(), Pane::Axial, axial()) / kMagnification;
    }
};

// One point placed at `target` the device's way.
void place(Measuring& s, glm::dvec2 target) {
    s.d.pointAt([&] { return s.m.measureCursor(); }, target);
}

class MeasureModeDevices : public testing::TestWithParam<Device> {};

}  // namespace

TEST_P(MeasureModeDevices, PlacesBothPointsAndTheDistanceIsTheTrueOne) {
    Measuring s(GetParam());
    const auto [a, b] = s.targets();
    place(s, a);
    ASSERT_TRUE(s.m.measureStart().has_value()) << s.m.measureRefusal();
    EXPECT_TRUE(s.m.scene().measurements.empty());
    place(s, b);
    ASSERT_EQ(s.m.scene().measurements.size(), 1u) << s.m.measureRefusal();
    EXPECT_FALSE(s.m.measureStart().has_value());
    EXPECT_EQ(s.m.state(), State::Explore);
    EXPECT_EQ(s.m.mode(), Mode::Measure);
    // On screen the points are x3 as far apart as in the patient: the
    // distance is the on-screen one over the magnification, to a pixel.
    const double mmPerPixel = sliceMmPerPixel(s.m.scene(), Pane::Axial, s.axial());
    const double onScreenMm = glm::distance(a, b) * mmPerPixel;
    const Measurement& measured = s.m.scene().measurements[0];
    EXPECT_NEAR(measured.distanceMm(), onScreenMm / kMagnification, 2.0 * mmPerPixel / kMagnification);
    // Both ends are on the axial slice, at the tissue the pixels showed.
    const SliceScreen screen = paneSliceScreen(s.m.scene(), Pane::Axial, s.axial()).value();
    for (const glm::dvec3& end : {measured.fromLps, measured.toLps}) {
        auto pixel = pixelShowing(screen, end);
        ASSERT_TRUE(pixel.ok()) << pixel.error().message;
    }
    EXPECT_NEAR(glm::distance(*pixelShowing(screen, measured.fromLps) + glm::dvec2(s.axial().x, s.axial().y), a), 0.0,
                0.75);
    EXPECT_NEAR(glm::distance(*pixelShowing(screen, measured.toLps) + glm::dvec2(s.axial().x, s.axial().y), b), 0.0,
                0.75);
    EXPECT_NE(s.m.modeValues().find("true mm"), std::string::npos) << s.m.modeValues();
}

INSTANTIATE_TEST_SUITE_P(EveryDeviceClass, MeasureModeDevices,
                         testing::Values(Device::Mouse, Device::Joystick, Device::SpaceMouse),
                         [](const auto& param) { return std::string(toString(param.param)); });

TEST(MeasureModeTest, TheMouseDragsAPlacedEndAndTheDistanceFollows) {
    Measuring s(Device::Mouse);
    const auto [a, b] = s.targets();
    s.d.click(a);
    s.d.click(b);
    ASSERT_EQ(s.m.scene().measurements.size(), 1u);
    const glm::dvec3 from = s.m.scene().measurements[0].fromLps;
    const double before = s.m.scene().measurements[0].distanceMm();
    // Grab the second end (a few pixels off it) and pull it 30 pixels further right.
    s.d.drag(b + glm::dvec2(2, 1), glm::dvec2(30, 0));
    ASSERT_EQ(s.m.scene().measurements.size(), 1u);
    const Measurement& after = s.m.scene().measurements[0];
    EXPECT_EQ(after.fromLps, from);
    const double mmPerPixel = sliceMmPerPixel(s.m.scene(), Pane::Axial, s.axial());
    EXPECT_GT(after.distanceMm(), before + 0.5 * 30 * mmPerPixel / kMagnification);
    EXPECT_FALSE(s.m.measureStart().has_value());
}

TEST(MeasureModeTest, APointOverNoTissueIsRefusedWithTheReasonOnScreen) {
    Measuring s(Device::Mouse);
    // The axial pane is wider than the volume it frames: its left edge shows none.
    const Rect r = s.axial();
    s.d.click({r.x + 3, r.y + 0.5 * r.h});
    EXPECT_FALSE(s.m.measureStart().has_value());
    EXPECT_TRUE(s.m.scene().measurements.empty());
    ASSERT_FALSE(s.m.measureRefusal().empty());
    const auto commands = s.m.takeCommands();
    bool shown = false;
    for (const auto& c : commands)
        shown = shown || (c.kind == CommandKind::ShowNotice && c.text == s.m.measureRefusal());
    EXPECT_TRUE(shown) << s.m.measureRefusal();
    // With no voxels to pick in (this machine has no picker), the 3D view refuses.
    s.d.click(s.d.pane(Pane::Volume).centre() + glm::dvec2(0.4 * s.d.pane(Pane::Volume).w, 0));
    EXPECT_NE(s.m.measureRefusal().find("3D view"), std::string::npos) << s.m.measureRefusal();
    EXPECT_FALSE(s.m.measureStart().has_value());
    // A point over tissue is taken and the refusal goes.
    s.d.click(s.targets().first);
    EXPECT_TRUE(s.m.measureStart().has_value());
    EXPECT_TRUE(s.m.measureRefusal().empty());
}

TEST(MeasureModeTest, TheResetClearsTheMeasurementsAndThePointBeingPlaced) {
    Measuring s(Device::Joystick);
    const auto [a, b] = s.targets();
    place(s, a);
    place(s, b);
    place(s, a);
    ASSERT_EQ(s.m.scene().measurements.size(), 1u);
    ASSERT_TRUE(s.m.measureStart().has_value());
    s.d.holdReset(kHoldSeconds + 0.2);
    EXPECT_TRUE(s.m.scene().measurements.empty());
    EXPECT_FALSE(s.m.measureStart().has_value());
    EXPECT_FALSE(isDistorted(s.m.scene()));
}

TEST(MeasureModeTest, MeasurementsSurviveZoomPanAndTheMappingSwitchedOff) {
    Measuring s(Device::Mouse);
    const auto [a, b] = s.targets();
    s.d.click(a);
    s.d.click(b);
    ASSERT_EQ(s.m.scene().measurements.size(), 1u);
    const Measurement kept = s.m.scene().measurements[0];
    applyCommand(s.m.scene(), Command(CommandKind::ZoomSlice, Pane::Axial, 0, glm::dvec3(1.5, 0, 0)));
    applyCommand(s.m.scene(), Command(CommandKind::PanSlice, Pane::Axial, 0, glm::dvec3(4, -3, 0)));
    applyCommand(s.m.scene(), Command(CommandKind::CycleMapping));  // bifocal -> fisheye
    EXPECT_EQ(s.m.scene().measurements[0], kept);
}

TEST(MeasureModeTest, ViewStateKeepsTheMeasurementsAndOlderStatesHaveNone) {
    Scene s = loadedScene();
    applyCommand(s, Command(CommandKind::CycleMapping));
    Command add(CommandKind::AddMeasurement, Pane::Axial, 0, glm::dvec3(1.0 / 3.0, -20.25, 4.5));
    add.value2 = glm::dvec3(12.125, -7.0, 4.5);
    applyCommand(s, add);
    applyCommand(s, add);
    applyCommand(s, Command(CommandKind::MoveMeasurementEnd, Pane::Axial, 3, glm::dvec3(2, 3, 4)));
    ASSERT_EQ(s.measurements.size(), 2u);
    EXPECT_EQ(s.measurements[1].toLps, glm::dvec3(2, 3, 4));
    const std::string text = viewStateText(s);
    ASSERT_NE(text.find("\nmeasurements 2 "), std::string::npos) << text;
    Scene restored = loadedScene();
    ASSERT_TRUE(applyViewState(restored, text, "view.txt").ok());
    EXPECT_EQ(restored.measurements, s.measurements);
    EXPECT_EQ(viewStateText(restored), text);
    // A view state written before Measure mode: none, and the same text back.
    const std::string old = viewStateText(loadedScene());
    EXPECT_EQ(old.find("measurements"), std::string::npos);
    ASSERT_TRUE(applyViewState(restored, old, "old.txt").ok());
    EXPECT_TRUE(restored.measurements.empty());
    EXPECT_EQ(viewStateText(restored), old);
    // A count that does not match the numbers is refused, naming the file.
    std::string bad = text;
    bad.replace(bad.find("measurements 2 "), 15, "measurements 3 ");
    auto r = applyViewState(restored, bad, "state/view.txt");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("state/view.txt line"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("six numbers per measurement"), std::string::npos) << r.error().message;
}

TEST(MeasureModeTest, DistanceTextSaysTrueMmOnlyWhileAMappingDistorts) {
    Scene s = loadedScene();
    const Measurement m{{0, 0, 0}, {3, 4, 12}};
    EXPECT_EQ(distanceText(s, m), "13.0 mm");
    applyCommand(s, Command(CommandKind::CycleMapping));
    applyCommand(s, Command(CommandKind::AdjustMapping, Pane::Volume, 0, glm::dvec3(1.0, 0, 0)));
    ASSERT_TRUE(isDistorted(s));
    EXPECT_EQ(distanceText(s, m), "13.0 mm, true mm");
}

// The stick moves the cursor over the views, not the views: the 3D view is
// not dropped to its interactive quality meanwhile.
TEST(MeasureModeTest, MovingTheCursorIsNotMovingTheView) {
    Measuring s(Device::Joystick);
    const glm::dvec2 start = s.m.measureCursor();
    s.d.axes({1, 0, 0, 0, 0, 0});
    s.d.tick(0.2);
    EXPECT_GT(s.m.measureCursor().x, start.x);
    EXPECT_FALSE(s.m.moving());
    s.d.axes({});
    s.d.selectMode(Mode::Rotate);
    s.d.axes({1, 0, 0, 0, 0, 0});
    EXPECT_TRUE(s.m.moving());
}

namespace {

// A dome across the magnified focus and a neck half as wide below it.
struct DomeNeckTargets {
    glm::dvec2 dome[2], neck[2];
};
DomeNeckTargets domeNeckTargets(const Measuring& s) {
    return {{s.at({-0.7, -0.2}), s.at({0.7, -0.2})}, {s.at({-0.35, 0.5}), s.at({0.35, 0.5})}};
}

class DomeNeckModeDevices : public testing::TestWithParam<Device> {};

}  // namespace

TEST_P(DomeNeckModeDevices, PlacesTheDomeThenTheNeckThenTheHeightAndShowsTheirTrueRatios) {
    Measuring s(GetParam(), Mode::DomeNeck);
    const DomeNeckTargets t = domeNeckTargets(s);
    const std::vector<std::string> labels{"Place dome edge", "Place dome's other edge", "Place neck edge",
                                          "Place neck's other edge"};
    const glm::dvec2 order[] = {t.dome[0], t.dome[1], t.neck[0], t.neck[1]};
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(s.m.optionLabel(), labels[static_cast<std::size_t>(i)]);
        place(s, order[i]);
        EXPECT_TRUE(s.m.measureRefusal().empty()) << s.m.measureRefusal();
    }
    EXPECT_EQ(s.m.optionLabel(), "Place dome's far wall") << "the height follows the neck";
    const auto& ms = s.m.scene().measurements;
    ASSERT_EQ(ms.size(), 2u);
    EXPECT_EQ(ms[0].kind, MeasurementKind::DomeWidth);
    EXPECT_EQ(ms[1].kind, MeasurementKind::NeckWidth);
    const double pixelMm = sliceMmPerPixel(s.m.scene(), Pane::Axial, s.axial()) / kMagnification;
    EXPECT_NEAR(ms[0].distanceMm(), s.trueMm(t.dome[0], t.dome[1]), 2.0 * pixelMm);
    EXPECT_NEAR(ms[1].distanceMm(), s.trueMm(t.neck[0], t.neck[1]), 2.0 * pixelMm);
    const auto ratio = domeNeckRatioOf(s.m.scene().measurements, 1, s.m.scene().geometry);
    ASSERT_TRUE(ratio.ok()) << ratio.error().message;
    EXPECT_NEAR(ratio->ratio, 2.0, 4.0 * pixelMm / ms[1].distanceMm()) << "the widths as placed, 1.4 against 0.7";
    // The screen says both widths, that they are true mm, and the ratio.
    const std::string values = s.m.modeValues();
    char widths[64];
    std::snprintf(widths, sizeof widths, "dome %.1f mm, neck %.1f mm (true mm): ", ms[0].distanceMm(),
                  ms[1].distanceMm());
    EXPECT_EQ(values, widths + domeNeckText(*ratio) + "; now the dome's far wall");
    // One point on the far wall: the height runs from the neck's centre.
    const glm::dvec2 wall = s.at({0.0, -0.8});
    place(s, wall);
    EXPECT_TRUE(s.m.measureRefusal().empty()) << s.m.measureRefusal();
    ASSERT_EQ(ms.size(), 3u);
    EXPECT_EQ(ms[2].kind, MeasurementKind::DomeHeight);
    EXPECT_NEAR(glm::distance(ms[2].fromLps, 0.5 * (ms[1].fromLps + ms[1].toLps)), 0.0, 1e-9);
    EXPECT_NEAR(ms[2].distanceMm(), s.trueMm(0.5 * (t.neck[0] + t.neck[1]), wall), 2.0 * pixelMm);
    const auto aspect = aspectRatioOf(ms, 2, s.m.scene().geometry);
    ASSERT_TRUE(aspect.ok()) << aspect.error().message;
    EXPECT_NEAR(aspect->ratio, ms[2].distanceMm() / ms[1].distanceMm(), 1e-12);
    const std::string shown = s.m.modeValues();
    EXPECT_NE(shown.find(aspectRatioText(*aspect)), std::string::npos) << shown;
    EXPECT_NE(shown.find(kAspectRatioSource), std::string::npos) << shown;
    EXPECT_EQ(s.m.optionLabel(), "Place dome edge") << "a second aneurysm starts with its dome";
}

INSTANTIATE_TEST_SUITE_P(EveryDeviceClass, DomeNeckModeDevices,
                         testing::Values(Device::Mouse, Device::Joystick, Device::SpaceMouse),
                         [](const auto& param) { return std::string(toString(param.param)); });

// The test volume's 1.8 mm voxels: a neck narrower than one voxel along it
// gives no ratio. Its first edge stays for the other to be placed again.
TEST(DomeNeckModeTest, ANeckTooNarrowToReadIsRefusedAndItsFirstEdgeKept) {
    Measuring s(Device::Mouse, Mode::DomeNeck);
    const DomeNeckTargets t = domeNeckTargets(s);
    s.d.click(t.dome[0]);
    s.d.click(t.dome[1]);
    s.d.click(t.neck[0]);
    s.d.click(t.neck[0] + glm::dvec2(1, 0));
    EXPECT_EQ(s.m.scene().measurements.size(), 1u);
    EXPECT_NE(s.m.measureRefusal().find("The neck's two points are"), std::string::npos) << s.m.measureRefusal();
    ASSERT_TRUE(s.m.measureStart().has_value());
    EXPECT_EQ(s.m.optionLabel(), "Place neck's other edge");
    s.d.click(t.neck[1]);
    ASSERT_EQ(s.m.scene().measurements.size(), 2u);
    EXPECT_TRUE(s.m.measureRefusal().empty());
    EXPECT_EQ(s.m.scene().measurements[1].kind, MeasurementKind::NeckWidth);
}

// Measure mode's distances stay distances between the widths.
TEST(DomeNeckModeTest, ADistanceBetweenDomeAndNeckLeavesTheNeckWithoutARatio) {
    Scene s = loadedScene();
    auto add = [&](MeasurementKind kind, glm::dvec3 a, glm::dvec3 b) {
        Command c(CommandKind::AddMeasurement, Pane::Axial, static_cast<int>(kind), a);
        c.value2 = b;
        applyCommand(s, c);
    };
    add(MeasurementKind::DomeWidth, {0, 0, 0}, {10, 0, 0});
    add(MeasurementKind::NeckWidth, {0, 5, 0}, {4, 5, 0});
    add(MeasurementKind::Distance, {0, 0, 0}, {0, 0, 9});
    add(MeasurementKind::NeckWidth, {0, 5, 0}, {5, 5, 0});
    EXPECT_EQ(domeOfNeck(s.measurements, 1), std::optional<std::size_t>(0));
    EXPECT_EQ(domeOfNeck(s.measurements, 3), std::nullopt);
    EXPECT_EQ(domeOfNeck(s.measurements, 0), std::nullopt);
    EXPECT_NEAR(domeNeckRatioOf(s.measurements, 1, s.geometry)->ratio, 2.5, 1e-12);
    EXPECT_EQ(domeNeckRatioOf(s.measurements, 3, s.geometry).error().message,
              "Measurement 4 is no neck placed after a dome.");
    EXPECT_EQ(distanceText(s, s.measurements[0]), "dome 10.0 mm");
    EXPECT_EQ(distanceText(s, s.measurements[2]), "9.0 mm");
    // An index beyond the kinds adds nothing.
    Command bad(CommandKind::AddMeasurement, Pane::Axial, kMeasurementKindCount, glm::dvec3(0));
    applyCommand(s, bad);
    EXPECT_EQ(s.measurements.size(), 4u);
}

TEST(DomeNeckModeTest, ViewStateKeepsTheKindsAndRefusesAnUnknownOne) {
    Scene s = loadedScene();
    for (int kind : {1, 2, 0}) {
        Command c(CommandKind::AddMeasurement, Pane::Axial, kind, glm::dvec3(1.0 / 3.0, -20.25, 4.5));
        c.value2 = glm::dvec3(12.125, -7.0 + kind, 4.5);
        applyCommand(s, c);
    }
    const std::string text = viewStateText(s);
    ASSERT_NE(text.find("\nmeasurement-kinds dome neck distance\n"), std::string::npos) << text;
    Scene restored = loadedScene();
    ASSERT_TRUE(applyViewState(restored, text, "view.txt").ok());
    EXPECT_EQ(restored.measurements, s.measurements);
    EXPECT_EQ(viewStateText(restored), text);
    // Distances alone are written as before dome/neck mode.
    Scene distances = loadedScene();
    distances.measurements = {s.measurements[2]};
    EXPECT_EQ(viewStateText(distances).find("measurement-kinds"), std::string::npos);

    struct Bad {
        const char* name;
        std::string from, to, messagePart;
    };
    const Bad bad[] = {
        {"UnknownKind", "dome neck distance", "dome sac distance",
         "\"sac\" is no measurement kind; it is distance, dome, neck or height."},
        {"TooFewKinds", "dome neck distance", "dome neck", "names 2 kinds for 3 measurements"},
    };
    for (const Bad& b : bad) {
        SCOPED_TRACE(b.name);
        std::string t = text;
        t.replace(t.find(b.from), b.from.size(), b.to);
        const auto r = applyViewState(restored, t, "state/view.txt");
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.error().message.find("state/view.txt line"), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(b.messagePart), std::string::npos) << r.error().message;
    }
}
