#include "kiosk/StatusFile.h"

#include "UiTestSupport.h"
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
