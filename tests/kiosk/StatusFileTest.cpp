#include "kiosk/StatusFile.h"

#include "UiTestSupport.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

TEST(StatusFileTest, CaseSelectShowsOnlyTheStateAndExploreWhereTheFocusIs) {
    UiMachine machine(testCases());
    EXPECT_EQ(kiosk::statusText(7, machine), "frame 7\nstate case-select\nmode Rotate\n");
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
