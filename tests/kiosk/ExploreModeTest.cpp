// The Explore modes' table (kiosk/ui/ExploreMode.h), row by row: every mode
// has its row, and what each row's option button and rates do shows on the
// screen, or the option's label says beforehand why it does nothing.
#include "kiosk/ui/ExploreMode.h"
#include "UiTestSupport.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

#include <map>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {

// A mode's row applied to a loaded case the way the machine applies it: the
// scene commands at once, the requests left for the app.
struct Exploring {
    ModeState state;
    Scene scene;
    ScreenLayout layout;
    std::vector<Command> requests;

    Exploring(Mode mode, Scene loaded) : scene(std::move(loaded)), layout(computeLayout(1920, 1080, scene.layout)) {
        state.mode = mode;
    }
    const ExploreMode& row() const { return exploreMode(state.mode); }
    ExploreMode::Emit emit() {
        return [this](Command c) {
            if (isSceneCommand(c.kind)) applyCommand(scene, c);
            else requests.push_back(c);
        };
    }
    // What the user sees: the views, the toolbar's option label and mode
    // line, the measure and focus here cursors and the first point, and the
    // requests' effects.
    std::string screen() const {
        const glm::dvec2 cursor = state.measure.cursor(scene, layout);
        const glm::dvec2 focusCursor = state.focusHere.cursor(layout).value_or(glm::dvec2(-1.0));
        std::string text = viewStateText(scene) + "\noption " + row().label(state, scene) + "\nvalues " +
                           row().values(state, scene, layout) + "\ncursor " + std::to_string(cursor.x) + " " +
                           std::to_string(cursor.y) + "\nfocus cursor " + std::to_string(focusCursor.x) + " " +
                           std::to_string(focusCursor.y) + "\nfirst point " +
                           (state.measure.start() ? "placed" : "none");
        for (const auto& r : requests) text += std::string("\nrequest ") + toString(r.kind);
        return text;
    }
};

struct CaseOnScreen {
    const char* name;
    Scene (*scene)();
};

Scene withoutABodyMask() {
    CaseLook look = testLook();
    look.bodyMask = false;
    return makeScene("phantom", testGeometry(), testFocus(), look, volumePaneAspect(1920, 1080, Layout{}));
}

const CaseOnScreen kCases[] = {
    {"ACtCaseWithItsBodyMask", [] { return loadedScene(); }},
    {"ACaseWithoutABodyMask", withoutABodyMask},
};

void PrintTo(const CaseOnScreen& c, std::ostream* os) { *os << c.name; }

// The options that can do nothing, and what their label says then.
const std::map<Mode, std::string> kOptionsSayingTheyDoNothing = {{Mode::Opacity, "No body mask"}};

// The modes whose rates do nothing (their option is all they do).
const Mode kModesWithoutRates[] = {Mode::Highlight, Mode::Send};

}  // namespace

TEST(ExploreModeTest, EveryModeHasItsRowInModesOrder) {
    const auto& rows = exploreModes();
    for (int i = 0; i < kModeCount; ++i) {
        const Mode mode = static_cast<Mode>(i);
        EXPECT_EQ(rows[static_cast<std::size_t>(i)].mode, mode) << toString(mode);
        EXPECT_EQ(exploreMode(mode).mode, mode) << toString(mode);
    }
}

class ExploreModeRows : public testing::TestWithParam<CaseOnScreen> {};

TEST_P(ExploreModeRows, EveryRowHasAnOptionLabelAndValues) {
    for (const ExploreMode& row : exploreModes()) {
        Exploring x(row.mode, GetParam().scene());
        ASSERT_TRUE(row.option && row.label && row.values) << toString(row.mode);
        EXPECT_FALSE(row.label(x.state, x.scene).empty()) << toString(row.mode);
        EXPECT_FALSE(row.values(x.state, x.scene, x.layout).empty()) << toString(row.mode);
    }
}

TEST_P(ExploreModeRows, EachOptionChangesTheScreenOrItsLabelSaysWhyNot) {
    for (const ExploreMode& row : exploreModes()) {
        Exploring x(row.mode, GetParam().scene());
        // Focus size's option returns to the case's own size: from another.
        if (row.params) row.params(x.state, x.scene, x.layout, glm::dvec2(0.5, 0.5), x.emit());
        const std::string before = x.screen();
        const std::string label = row.label(x.state, x.scene);
        row.option(x.state, x.scene, x.layout, x.emit());
        if (x.screen() != before) continue;
        const auto nothing = kOptionsSayingTheyDoNothing.find(row.mode);
        ASSERT_NE(nothing, kOptionsSayingTheyDoNothing.end()) << toString(row.mode) << "'s option did nothing";
        EXPECT_EQ(label, nothing->second) << toString(row.mode);
    }
}

TEST_P(ExploreModeRows, EachRowsRatesChangeTheScreen) {
    for (const ExploreMode& row : exploreModes()) {
        Exploring x(row.mode, GetParam().scene());
        const std::string before = x.screen();
        if (row.params) row.params(x.state, x.scene, x.layout, glm::dvec2(0.5, 0.5), x.emit());
        // Sideways to the next pane, pulled back to the snapshot.
        if (row.step) row.step(x.scene, glm::ivec2(1, -1), x.emit());
        if (!row.params && !row.step) {
            EXPECT_NE(std::find(std::begin(kModesWithoutRates), std::end(kModesWithoutRates), row.mode),
                      std::end(kModesWithoutRates))
                << toString(row.mode) << " has no rates";
            continue;
        }
        EXPECT_NE(x.screen(), before) << toString(row.mode) << "'s rates did nothing";
        EXPECT_FALSE(row.params && row.step) << toString(row.mode) << ": the rates either step or drive params";
    }
}

// Send to PACS: its option asks the app to queue the view of this case,
// and its values say what the app last read of the outbox.
TEST(ExploreModeTest, SendAsksTheAppToQueueTheViewAndShowsWhatBecameOfIt) {
    Exploring x(Mode::Send, loadedScene());
    EXPECT_EQ(x.row().label(x.state, x.scene), "Send view");
    const std::string before = x.row().values(x.state, x.scene, x.layout);
    EXPECT_NE(before.find("nothing sent yet"), std::string::npos) << before;
    x.row().option(x.state, x.scene, x.layout, x.emit());
    ASSERT_EQ(x.requests.size(), 1u);
    EXPECT_EQ(x.requests[0].kind, CommandKind::SendToPacs);
    EXPECT_EQ(x.requests[0].text, x.scene.caseId);
    EXPECT_FALSE(isSceneCommand(CommandKind::SendToPacs));
    x.state.sendState = "view sent, measurements waiting for the sender";
    EXPECT_EQ(x.row().values(x.state, x.scene, x.layout), x.state.sendState);
    x.scene.measurements.push_back({glm::dvec3(0.0), glm::dvec3(10.0, 0.0, 0.0), MeasurementKind::Distance});
    EXPECT_EQ(x.row().label(x.state, x.scene), "Send view and measurements");
}

INSTANTIATE_TEST_SUITE_P(Cases, ExploreModeRows, testing::ValuesIn(kCases),
                         [](const auto& param) { return std::string(param.param.name); });
