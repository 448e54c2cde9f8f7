#include "kiosk/StatusFile.h"

#include "UiTestSupport.h"
#include "core/Format.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

TEST(StatusFileTest, CaseSelectShowsTheStateAndTheTilesAndExploreWhereTheFocusIs) {
    std::vector<CaseTile> cases = testCases();
    cases[0].resampled = true;
    cases[0].warnings = {"The gantry is tilted by 12 degrees.", "Slice 7 is missing."};
    UiMachine machine(cases);
    EXPECT_EQ(kiosk::statusText(7, machine),
              "frame 7\nstate case-select\nmode Rotate\ncases 2\ntile-0 phantom resampled warnings 2\n"
              "tile-1 broken broken\nselected 0 phantom\nselected-warning The gantry is tilted by 12 degrees.\n"
              "selected-warning Slice 7 is missing.\ntiles-on-screen 0 2\n");
    Driver d(machine, Device::Mouse);
    d.openCase(0);
    machine.handle(loaded(loadedScene()));
    ASSERT_EQ(machine.state(), State::Explore);
    const std::string text = kiosk::statusText(8, machine);
    EXPECT_EQ(text.rfind("frame 8\nstate explore\n", 0), 0u) << text;
    for (int p = 0; p < kPaneCount; ++p) {
        if (machine.layout().panes[static_cast<std::size_t>(p)]) {
            EXPECT_NE(text.find("focus-on-screen-" + std::to_string(p) + " "), std::string::npos) << text;
        }
    }
    EXPECT_NE(text.find(viewStateText(machine.scene())), std::string::npos);
}

// Measure mode: the cursor, the first point, each measurement with its
// distance, and why a point was refused.
TEST(StatusFileTest, MeasureModeShowsTheCursorThePointsAndTheRefusal) {
    UiMachine machine(testCases());
    Driver d(machine, Device::Mouse);
    d.openCase(0);
    machine.handle(loaded(loadedScene()));
    d.selectMode(Mode::Measure);
    const Rect axial = d.pane(Pane::Axial);
    d.click(axial.centre());
    std::string text = kiosk::statusText(9, machine);
    const glm::dvec2 c = machine.measureCursor();
    EXPECT_NE(text.find(volfocus::format("measure-cursor 0 {} {}\n", c.x, c.y)), std::string::npos) << text;
    const glm::dvec3 a = machine.measureStart().value();
    EXPECT_NE(text.find(volfocus::format("measure-start {} {} {}\n", a.x, a.y, a.z)), std::string::npos) << text;
    d.click(axial.centre() + glm::dvec2(20, 10));
    ASSERT_EQ(machine.scene().measurements.size(), 1u);
    const Measurement& m = machine.scene().measurements[0];
    text = kiosk::statusText(10, machine);
    EXPECT_NE(text.find(volfocus::format("measurement {} {} {} {} {} {} {} distance\n", m.distanceMm(), a.x, a.y, a.z,
                                         m.toLps.x, m.toLps.y, m.toLps.z)),
              std::string::npos)
        << text;
    EXPECT_EQ(text.find("measure-start"), std::string::npos) << text;
    EXPECT_EQ(text.find("measure-refused"), std::string::npos) << text;
    d.click({axial.x + 2, axial.y + 0.5 * axial.h});  // beside the volume
    text = kiosk::statusText(11, machine);
    EXPECT_NE(text.find("measure-refused " + machine.measureRefusal() + "\n"), std::string::npos) << text;
}

// Dome/neck mode: each width with its kind, and the neck's ratio.
TEST(StatusFileTest, DomeNeckModeShowsBothWidthsAndTheRatio) {
    UiMachine machine(testCases());
    Driver d(machine, Device::Mouse);
    d.openCase(0);
    machine.handle(loaded(loadedScene()));
    d.selectMode(Mode::DomeNeck);
    const glm::dvec2 c = d.pane(Pane::Axial).centre();
    for (glm::dvec2 at :
         {c + glm::dvec2(-40, 0), c + glm::dvec2(40, 0), c + glm::dvec2(-15, 20), c + glm::dvec2(15, 20)})
        d.click(at);
    ASSERT_EQ(machine.scene().measurements.size(), 2u) << machine.measureRefusal();
    const std::string text = kiosk::statusText(12, machine);
    EXPECT_NE(text.find(" dome\nmeasurement "), std::string::npos) << text;
    const auto r = domeNeckRatioOf(machine.scene().measurements, 1, machine.scene().geometry).value();
    EXPECT_NE(text.find(volfocus::format(" neck\ndome-neck {} {} {} {} {} {}\n", r.dome.mm, r.neck.mm, r.ratio,
                                         r.lowestRatio, r.highestRatio, toString(r.neckClass))),
              std::string::npos)
        << text;
}
