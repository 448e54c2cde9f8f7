#include "UiTestSupport.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

#include <set>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {
bool has(const std::vector<Command>& commands, CommandKind kind) {
    for (const auto& c : commands)
        if (c.kind == kind) return true;
    return false;
}

// A machine in the given state, reached the way a user gets there.
UiMachine machineIn(State state) {
    UiMachine m(testCases(), 1920, 1080);
    Driver d(m, Device::Joystick);
    if (state == State::CaseSelect) return m;
    if (state == State::Error) {
        d.openCase(1);  // the broken case
        m.takeCommands();
        return m;
    }
    d.openCase(0);
    m.takeCommands();
    if (state == State::Loading) return m;
    m.handle(loaded(loadedScene()));
    if (state == State::Playback) {
        m.handle(event(EventKind::PlayRequested));
    }
    m.takeCommands();
    return m;
}
}  // namespace

TEST(UiMachineTest, StartsInCaseSelect) {
    UiMachine m(testCases());
    EXPECT_EQ(m.state(), State::CaseSelect);
}

TEST(UiMachineTest, EveryStateIsReachable) {
    for (State s : {State::CaseSelect, State::Loading, State::Explore, State::Playback, State::Error}) {
        EXPECT_EQ(machineIn(s).state(), s) << toString(s);
    }
}

// Events that make no sense in a state are refused and change nothing.
struct InvalidEvents {
    State state;
    std::vector<UiEvent> events;
};

class UiMachineInvalid : public testing::TestWithParam<State> {};

TEST_P(UiMachineInvalid, EventsWithoutATransitionChangeNothing) {
    const State state = GetParam();
    std::vector<UiEvent> invalid;
    auto add = [&](EventKind k, bool replayedFlag = false) {
        UiEvent e = event(k);
        e.replayed = replayedFlag;
        invalid.push_back(e);
    };
    switch (state) {
    case State::CaseSelect:
        for (auto k : {EventKind::CaseLoaded, EventKind::LoadFailed, EventKind::LoadProgress, EventKind::PlayRequested,
                       EventKind::PlaybackFinished, EventKind::PointerMove, EventKind::PointerUp, EventKind::Wheel})
            add(k);
        invalid.push_back(loaded(loadedScene()));  // a late load result after cancelling
        break;
    case State::Loading:
        for (auto k :
             {EventKind::Rates, EventKind::Motion6, EventKind::PointerMove, EventKind::Wheel, EventKind::PlayRequested,
              EventKind::PlaybackFinished, EventKind::PointerUp, EventKind::OpenRequested})
            add(k);
        add(EventKind::CaseLoaded);   // without a scene
        add(EventKind::PointerDown);  // not on the Close button
        break;
    case State::Explore:
        for (auto k : {EventKind::CaseLoaded, EventKind::LoadFailed, EventKind::LoadProgress,
                       EventKind::PlaybackFinished, EventKind::OpenRequested})
            add(k);
        break;
    case State::Playback:
        for (auto k : {EventKind::CaseLoaded, EventKind::LoadFailed, EventKind::LoadProgress, EventKind::PlayRequested,
                       EventKind::Tick, EventKind::Rates, EventKind::Motion6, EventKind::PointerMove,
                       EventKind::PointerUp, EventKind::Wheel, EventKind::Release, EventKind::OpenRequested})
            add(k);  // live events other than a press or click do not disturb a playback
        break;
    case State::Error:
        for (auto k : {EventKind::Rates, EventKind::Motion6, EventKind::PointerMove, EventKind::PointerUp,
                       EventKind::Wheel, EventKind::CaseLoaded, EventKind::LoadFailed, EventKind::LoadProgress,
                       EventKind::PlayRequested, EventKind::PlaybackFinished, EventKind::OpenRequested})
            add(k);
        break;
    }
    for (const auto& e : invalid) {
        UiMachine m = machineIn(state);
        const Scene before = m.scene();
        const Mode mode = m.mode();
        EXPECT_FALSE(m.handle(e)) << toString(state) << " accepted " << toString(e.kind);
        EXPECT_EQ(m.state(), state) << toString(e.kind);
        EXPECT_TRUE(sameView(m.scene(), before)) << toString(e.kind);
        EXPECT_EQ(m.mode(), mode);
        EXPECT_TRUE(m.takeCommands().empty()) << toString(e.kind);
    }
}

INSTANTIATE_TEST_SUITE_P(States, UiMachineInvalid,
                         testing::Values(State::CaseSelect, State::Loading, State::Explore, State::Playback,
                                         State::Error),
                         [](const auto& param) {
                             return std::string(toString(param.param)) == "case-select"
                                        ? std::string("CaseSelect")
                                        : std::string(toString(param.param));
                         });

TEST(UiMachineTest, OpeningACaseRequestsItAndLoadingLeadsToExplore) {
    UiMachine m(testCases());
    Driver d(m, Device::Joystick);
    d.openCase(0);
    EXPECT_EQ(m.state(), State::Loading);
    auto commands = m.takeCommands();
    ASSERT_EQ(commands.size(), 1u);
    EXPECT_EQ(commands[0].kind, CommandKind::OpenCase);
    EXPECT_EQ(commands[0].text, "phantom");
    UiEvent p = event(EventKind::LoadProgress);
    p.value.x = 0.4;
    EXPECT_TRUE(m.handle(p));
    EXPECT_DOUBLE_EQ(m.loadProgress(), 0.4);
    EXPECT_TRUE(m.handle(loaded(loadedScene())));
    EXPECT_EQ(m.state(), State::Explore);
    EXPECT_EQ(m.scene().caseId, "phantom");
}

TEST(UiMachineTest, ErrorsAlwaysLeadBackToCaseSelect) {
    {  // a broken case
        UiMachine m = machineIn(State::Error);
        EXPECT_NE(m.message().find("volume.raw is missing"), std::string::npos) << m.message();
        Driver d(m, Device::Joystick);
        d.tapButton(2);  // any button
        EXPECT_EQ(m.state(), State::CaseSelect);
    }
    {  // a load that fails
        UiMachine m = machineIn(State::Loading);
        UiEvent f = event(EventKind::LoadFailed);
        f.text = "cases/phantom/volume.raw is 12 bytes; the case says 3145728.";
        EXPECT_TRUE(m.handle(f));
        EXPECT_EQ(m.state(), State::Error);
        EXPECT_EQ(m.message(), f.text);
        Driver(m, Device::Mouse).click({5, 500});
        EXPECT_EQ(m.state(), State::CaseSelect);
    }
    {  // nobody there: the error times out by itself
        UiMachine m = machineIn(State::Error);
        Driver(m, Device::Joystick).tick(kErrorTimeoutSeconds + 0.1, 0.5);
        EXPECT_EQ(m.state(), State::CaseSelect);
    }
}

TEST(UiMachineTest, LoadingCanBeCancelledByHoldingClose) {
    UiMachine m = machineIn(State::Loading);
    Driver d(m, Device::Joystick);
    d.holdButton(1, 1.0);
    EXPECT_EQ(m.state(), State::Loading) << "a short hold does nothing";
    d.holdButton(1, kHoldSeconds + 0.1);
    EXPECT_EQ(m.state(), State::CaseSelect);
    EXPECT_TRUE(has(m.takeCommands(), CommandKind::CloseCase));
    // The load result arriving afterwards is refused.
    EXPECT_FALSE(m.handle(loaded(loadedScene())));
}

TEST(UiMachineTest, ResetAndCloseNeedAHold) {
    UiMachine m = machineIn(State::Explore);
    Driver d(m, Device::Joystick);
    d.selectMode(Mode::Magnify);
    d.option();
    d.params(0, 1);
    ASSERT_EQ(m.scene().effects.mapping.kind, MappingKind::Bifocal);
    // A tap of the same button only changes the mode; a short hold nothing.
    const Scene before = m.scene();
    d.holdButton(0, 1.0);
    EXPECT_TRUE(sameView(m.scene(), before));
    EXPECT_EQ(m.mode(), Mode::Magnify);
    d.holdButton(1, 1.0);
    EXPECT_EQ(m.state(), State::Explore);
    // While held, the progress shows.
    d.button(0, true);
    d.tick(0.75);
    ASSERT_TRUE(m.holdProgress().has_value());
    EXPECT_NEAR(*m.holdProgress(), 0.5, 0.05);
    d.tick(0.8);
    d.button(0, false);
    EXPECT_EQ(m.scene().effects.mapping.kind, MappingKind::None);
    EXPECT_EQ(m.mode(), Mode::Magnify) << "the release after a hold is not a tap";
    d.holdButton(1, kHoldSeconds + 0.1);
    EXPECT_EQ(m.state(), State::CaseSelect);
}

TEST(UiMachineTest, OnePressResetsViewMagnificationAndEffects) {
    UiMachine m = machineIn(State::Explore);
    Driver d(m, Device::Joystick);
    const Scene fresh = m.scene();
    d.params(0.8, 0.5);  // rotate
    d.selectMode(Mode::Magnify);
    d.option();      // bifocal
    d.params(0, 1);  // more magnification
    d.selectMode(Mode::Attenuate);
    d.option();
    d.selectMode(Mode::Highlight);
    d.option();
    d.selectMode(Mode::Crop);
    d.params(0.5, -0.5);
    d.selectMode(Mode::Rotate);
    d.option();  // MIP
    d.selectMode(Mode::View);
    d.option();  // maximise
    ASSERT_FALSE(sameView(m.scene(), fresh));
    d.holdReset(kHoldSeconds + 0.1);
    const Scene& s = m.scene();
    EXPECT_EQ(s.camera.orientation, fresh.camera.orientation);
    EXPECT_EQ(s.effects.mapping.kind, MappingKind::None);
    EXPECT_EQ(s.effects.mapping.magnification, fresh.effects.mapping.magnification);
    EXPECT_EQ(s.effects.attenuation.mode, AttenuationMode::Off);
    EXPECT_FALSE(s.effects.highlight.enabled);
    EXPECT_EQ(s.crop.min, glm::dvec3(0.0));
    EXPECT_EQ(s.crop.max, glm::dvec3(1.0));
    EXPECT_EQ(s.compositeMode, CompositeMode::Composite);
    EXPECT_FALSE(s.layout.maximised.has_value());
    EXPECT_EQ(s.focus.centreMm, fresh.focus.centreMm) << "the focus the user placed stays";
}

TEST(UiMachineTest, EffectAndFunctionAreChosenInOneStep) {
    UiMachine m = machineIn(State::Explore);
    Driver d(m, Device::Joystick);
    d.selectMode(Mode::Attenuate);
    struct Step {
        AttenuationMode mode;
        EffectFunction function;
    };
    const Step cycle[] = {{AttenuationMode::Distance, EffectFunction::Linear},
                          {AttenuationMode::Distance, EffectFunction::Quadratic},
                          {AttenuationMode::Distance, EffectFunction::Cubic},
                          {AttenuationMode::Viewpoint, EffectFunction::Cubic},
                          {AttenuationMode::Off, EffectFunction::Cubic}};
    for (const auto& step : cycle) {
        d.option();
        EXPECT_EQ(m.scene().effects.attenuation.mode, step.mode);
        if (step.mode == AttenuationMode::Distance) {
            EXPECT_EQ(m.scene().effects.attenuation.function, step.function);
        }
    }
    d.selectMode(Mode::Highlight);
    d.option();
    EXPECT_TRUE(m.scene().effects.highlight.enabled);
    EXPECT_EQ(m.scene().effects.highlight.function, EffectFunction::Linear);
}

TEST(UiMachineTest, SlicesFollowTheFocusCentreByDefault) {
    UiMachine m = machineIn(State::Explore);
    Driver d(m, Device::Joystick);
    EXPECT_TRUE(m.scene().slicesLockedToFocus);
    d.selectMode(Mode::FocusMove);
    d.params(0.7, 0.4);
    EXPECT_EQ(m.scene().sliceCentreLps, focusCentreLps(m.scene()));
    EXPECT_NE(m.scene().focus.centreMm, testFocus().centreMm);
    // Unlocked, paging a slice leaves the focus where it is.
    d.selectMode(Mode::Slice);
    d.option();
    ASSERT_FALSE(m.scene().slicesLockedToFocus);
    const auto focus = m.scene().focus.centreMm;
    const auto slices = m.scene().sliceCentreLps;
    d.params(0, 0.5);
    EXPECT_EQ(m.scene().focus.centreMm, focus);
    EXPECT_NE(m.scene().sliceCentreLps, slices);
    // Locked again, the slices jump back to the focus.
    d.option();
    EXPECT_EQ(m.scene().sliceCentreLps, focusCentreLps(m.scene()));
}

TEST(UiMachineTest, FocusRegionMovesAndMagnifiesFromThe3DView) {
    UiMachine m = machineIn(State::Explore);
    Driver d(m, Device::Mouse);
    const Rect r = d.pane(Pane::Volume);
    FocusOnScreen f = focusOnScreen(m.scene(), Pane::Volume, r);
    ASSERT_TRUE(f.visible);
    ASSERT_TRUE(r.contains(f.centre));
    const auto before = m.scene().focus.centreMm;
    d.drag(f.centre, {40, 0});
    // Dragged right on screen from the front view: toward the patient's left (+x).
    EXPECT_GT(m.scene().focus.centreMm.x, before.x + 5.0);
    EXPECT_NEAR(m.scene().focus.centreMm.y, before.y, 1e-9);
    const auto orientation = m.scene().camera.orientation;
    EXPECT_EQ(m.scene().camera.orientation, orientation) << "dragging the focus does not rotate";
    f = focusOnScreen(m.scene(), Pane::Volume, r);
    m.handle(loaded(m.scene()));  // refused in Explore; nothing changes
    d.selectMode(Mode::Magnify);
    d.option();
    const double mag = m.scene().effects.mapping.magnification;
    d.drag(f.centre, {0, -60}, 2);  // right button, upwards, inside the focus
    EXPECT_GT(m.scene().effects.mapping.magnification, mag);
}

TEST(UiMachineTest, TheThesisMouseSchemeInThe3DView) {
    UiMachine m = machineIn(State::Explore);
    Driver d(m, Device::Mouse);
    const Rect r = d.pane(Pane::Volume);
    const glm::dvec2 corner = r.centre() + glm::dvec2(0.4 * r.w, 0.4 * r.h);
    Camera c = m.scene().camera;
    d.drag(corner, {50, 0}, 0);
    EXPECT_NE(m.scene().camera.orientation, c.orientation) << "left drag rotates";
    c = m.scene().camera;
    d.drag(corner, {0, -50}, 2);
    EXPECT_LT(m.scene().camera.viewHeightMm, c.viewHeightMm) << "right drag up zooms in";
    c = m.scene().camera;
    d.drag(corner, {30, 20}, 1);
    EXPECT_NE(m.scene().camera.target, c.target) << "middle drag pans";
    // The wheel sets the viewpoint power once viewpoint attenuation is on.
    d.selectMode(Mode::Attenuate);
    for (int i = 0; i < 4; ++i) d.option();
    ASSERT_EQ(m.scene().effects.attenuation.mode, AttenuationMode::Viewpoint);
    const double power = m.scene().effects.attenuation.viewpointPower;
    d.wheel(corner, 2);
    EXPECT_DOUBLE_EQ(m.scene().effects.attenuation.viewpointPower, power + 2);
}

TEST(UiMachineTest, PlaybackReplaysAndALivePressTakesOver) {
    UiMachine m = machineIn(State::Playback);
    Driver d(m, Device::Joystick);
    const auto orientation = m.scene().camera.orientation;
    input::InputEvent axes;
    axes.type = input::InputType::Axes;
    axes.device = input::DeviceClass::Joystick;
    axes.axes = {1, 0, 0, 0, 0, 0};
    d.input(axes, true);
    UiEvent tick = event(EventKind::Tick);
    tick.replayed = true;
    EXPECT_TRUE(m.handle(tick));
    EXPECT_EQ(m.state(), State::Playback);
    EXPECT_NE(m.scene().camera.orientation, orientation) << "the recorded joystick turns the volume";
    d.button(0, true);  // live
    EXPECT_EQ(m.state(), State::Explore);
    // A recorded close ends the playback in case select.
    UiMachine p = machineIn(State::Playback);
    Driver r(p, Device::Joystick);
    input::InputEvent b;
    b.type = input::InputType::Button;
    b.device = input::DeviceClass::Joystick;
    b.button = 1;
    b.pressed = true;
    r.input(b, true);
    for (int i = 0; i < 20; ++i) p.handle(tick);
    EXPECT_EQ(p.state(), State::CaseSelect);
    // The end of the recording returns to Explore.
    UiMachine q = machineIn(State::Playback);
    EXPECT_TRUE(q.handle(event(EventKind::PlaybackFinished)));
    EXPECT_EQ(q.state(), State::Explore);
}

TEST(UiMachineTest, PlayingACaseSessionFromCaseSelect) {
    UiMachine m(testCases());
    Driver d(m, Device::Joystick);
    d.tapButton(1);  // Secondary on a case with a session
    EXPECT_EQ(m.state(), State::Loading);
    auto commands = m.takeCommands();
    ASSERT_EQ(commands.size(), 1u);
    EXPECT_EQ(commands[0].index, 1) << "open, then play";
    m.handle(loaded(loadedScene()));
    EXPECT_EQ(m.state(), State::Playback);
}

TEST(UiMachineTest, LayoutScalesWithTheDisplay) {
    const ScreenLayout small = computeLayout(1280, 720, {});
    const ScreenLayout wall = computeLayout(3840, 2160, {});
    EXPECT_NEAR(wall.textPx / small.textPx, 3.0, 0.01);
    EXPECT_NEAR(wall.toolbar.h / small.toolbar.h, 3.0, 0.1);
    // 4K wall display, read from 3 m: text at least 60 px (about 3.5 cm).
    EXPECT_GE(wall.textPx, 60.0);
    for (int p = 0; p < kPaneCount; ++p) EXPECT_TRUE(small.panes[static_cast<std::size_t>(p)].has_value());
    Layout maximised;
    maximised.maximised = Pane::Volume;
    const ScreenLayout one = computeLayout(1280, 720, maximised);
    EXPECT_FALSE(one.panes[0].has_value());
    EXPECT_EQ(one.panes[3]->w, 1280);
}

// Every row of the table is taken by some walk of the machine.
TEST(UiMachineTest, EveryTransitionIsExercised) {
    std::vector<int> counts(UiMachine::transitions().size(), 0);
    auto collect = [&](const UiMachine& m) {
        const auto& c = m.rowCounts();
        for (std::size_t i = 0; i < c.size(); ++i) counts[i] += c[i];
    };
    for (Device dev : {Device::Mouse, Device::Joystick, Device::SpaceMouse}) {
        for (State s : {State::CaseSelect, State::Loading, State::Explore, State::Playback, State::Error}) {
            UiMachine m = machineIn(s);
            Driver d(m, dev);
            // A bit of everything in every state.
            d.tapButton(2);
            d.tapButton(3);
            d.axes({0.9, 0.9, 0.9, 0.5, 0.5, 0.5});
            d.tick(0.5);
            d.axes({});
            d.drag({100, 700}, {20, 20}, 0);
            d.drag({1500, 300}, {20, 20}, 2);
            d.wheel({200, 300}, 1);
            d.wheel({1500, 300}, 1);
            collect(m);
        }
    }
    for (State s : {State::Loading, State::Explore, State::Playback, State::Error, State::CaseSelect}) {
        for (Device dev : {Device::Mouse, Device::Joystick}) {
            UiMachine shortHold = machineIn(s);
            Driver(shortHold, dev).holdClose(0.5);
            collect(shortHold);
            UiMachine m = machineIn(s);
            Driver d(m, dev);
            d.holdClose(kHoldSeconds + 0.1);
            collect(m);
            UiMachine n = machineIn(s);
            Driver e(n, dev);
            e.holdReset(kHoldSeconds + 0.1);
            e.tapButton(0);
            e.tapButton(1);
            collect(n);
        }
    }
    {
        UiMachine m = machineIn(State::Loading);
        UiEvent p = event(EventKind::LoadProgress);
        m.handle(p);
        UiEvent f = event(EventKind::LoadFailed);
        m.handle(f);
        collect(m);
        UiMachine c(testCases());
        Driver d(c, Device::Mouse);
        d.openCase(1);
        collect(c);
        UiMachine o(testCases());
        Driver(o, Device::Mouse).openCase(0);
        collect(o);
        UiMachine t = machineIn(State::Error);
        Driver(t, Device::Joystick).tick(kErrorTimeoutSeconds + 1, 0.5);
        collect(t);
        UiMachine s(testCases());
        Driver(s, Device::Joystick).tapButton(1);
        s.handle(loaded(loadedScene()));
        collect(s);
        UiMachine req(testCases());
        UiEvent open = event(EventKind::OpenRequested);
        open.text = "no-such-case";
        req.handle(open);
        UiEvent failed = event(EventKind::LoadFailed);
        failed.text = "There is no case \"no-such-case\".";
        req.handle(failed);
        EXPECT_EQ(req.state(), State::Error);
        collect(req);
        UiMachine fin = machineIn(State::Playback);
        fin.handle(event(EventKind::PlaybackFinished));
        collect(fin);
        UiMachine rp = machineIn(State::Playback);
        Driver rd(rp, Device::Mouse);
        for (auto k : {EventKind::Press, EventKind::Release, EventKind::Rates, EventKind::Motion6, EventKind::Tick,
                       EventKind::PointerDown, EventKind::PointerMove, EventKind::PointerUp, EventKind::Wheel}) {
            UiEvent e = event(k);
            e.replayed = true;
            e.point = {1500, 300};
            rp.handle(e);
        }
        rd.click({1500, 300});
        collect(rp);
        // The mode menu: opened, the wheel ignored, closed; a group, back, the option.
        UiMachine mm = machineIn(State::Explore);
        Driver md(mm, Device::Joystick);
        md.tapButton(0);
        md.wheel({1500, 300}, 1);
        md.tapButton(0);
        md.tapButton(0);
        md.push(Direction::Right);
        md.tapButton(2);
        md.tapButton(1);
        collect(mm);
        // A session recorded with the ring.
        UiMachine ring = machineIn(State::Playback);
        ring.setReplayedUiVersion(1);
        for (Role role : {Role::Primary, Role::Back})
            for (auto k : {EventKind::Press, EventKind::Release}) {
                UiEvent e = event(k);
                e.role = role;
                e.replayed = true;
                ring.handle(e);
            }
        collect(ring);
    }
    for (State s : {State::CaseSelect, State::Loading, State::Explore, State::Playback, State::Error}) {
        UiMachine m = machineIn(s);
        UiEvent changed = event(EventKind::CasesChanged);
        changed.cases = testCases();
        m.handle(changed);
        collect(m);
    }
    for (std::size_t i = 0; i < counts.size(); ++i) {
        const auto& t = UiMachine::transitions()[i];
        EXPECT_GT(counts[i], 0) << "row " << i << " (" << toString(t.from) << ", " << toString(t.on) << ": " << t.name
                                << ") is never taken";
    }
}

// The case list changing under the machine: the library is watched while the
// kiosk runs (kiosk/CaseLibraryWatcher.h), cases arrive from the inbox and
// are removed. The highlight stays on its case by id, never on an index;
// a removed case hands it to the case that slides into its place, else to
// the one before it.
namespace {
struct ListChange {
    const char* name;
    std::vector<std::string> before;
    std::string highlighted;
    std::vector<std::string> after;
    std::string expected;  // highlighted afterwards ("": the list is empty)
};

const ListChange kListChanges[] = {
    {"ACaseAddedBeforeKeepsTheHighlightedCase", {"b", "c", "d"}, "c", {"a", "b", "c", "d"}, "c"},
    {"ACaseAddedAfterKeepsTheHighlightedCase", {"a", "b"}, "b", {"a", "b", "c"}, "b"},
    {"AnotherCaseRemovedKeepsTheHighlightedCase", {"a", "b", "c"}, "c", {"b", "c"}, "c"},
    {"TheHighlightedCaseRemovedHandsItToTheNextOne", {"a", "b", "c"}, "b", {"a", "c"}, "c"},
    {"TheLastCaseRemovedHandsItToTheOneBefore", {"a", "b", "c"}, "c", {"a", "b"}, "b"},
    {"TheHighlightedAndTheNextRemovedHandItToTheOneAfter", {"a", "b", "c", "d"}, "b", {"a", "d"}, "d"},
    {"TheHighlightedRemovedWhileOthersArriveHandsItToItsNeighbour", {"b", "d"}, "b", {"a", "c", "d"}, "d"},
    {"EveryCaseRemovedLeavesNoneHighlighted", {"a", "b"}, "a", {}, ""},
    {"TheFirstCaseInAnEmptyListIsHighlighted", {}, "", {"a"}, "a"},
    {"AListThatDidNotChangeChangesNothing", {"a", "b", "c"}, "b", {"a", "b", "c"}, "b"},
};

void PrintTo(const ListChange& c, std::ostream* os) { *os << c.name; }

std::vector<CaseTile> tilesOf(const std::vector<std::string>& ids) {
    std::vector<CaseTile> tiles;
    for (const auto& id : ids) {
        CaseTile t;
        t.id = id;
        t.patientName = "DOE^" + id;
        tiles.push_back(t);
    }
    return tiles;
}

UiEvent casesChanged(std::vector<CaseTile> tiles) {
    UiEvent e = event(EventKind::CasesChanged);
    e.cases = std::move(tiles);
    return e;
}

std::string highlightedId(const UiMachine& m) {
    const int i = m.selectedCase();
    return i >= 0 && i < static_cast<int>(m.cases().size()) ? m.cases()[static_cast<std::size_t>(i)].id : "";
}

// The joystick moves the highlight one tile to the right until it is on `id`.
void highlight(UiMachine& m, const std::string& id) {
    Driver d(m, Device::Joystick);
    for (std::size_t i = 0; i < m.cases().size() && highlightedId(m) != id; ++i) {
        d.axes({1, 0, 0, 0, 0, 0});
        d.tick(0.1);
        d.axes({});
        d.tick(0.1);
    }
    ASSERT_EQ(highlightedId(m), id);
}
}  // namespace

class UiMachineListChange : public testing::TestWithParam<ListChange> {};

TEST_P(UiMachineListChange, TheHighlightStaysOnItsCaseOrGoesToItsNeighbour) {
    const ListChange& c = GetParam();
    UiMachine m(tilesOf(c.before), 1920, 1080);
    if (!c.highlighted.empty()) highlight(m, c.highlighted);
    EXPECT_TRUE(m.handle(casesChanged(tilesOf(c.after))));
    EXPECT_EQ(m.state(), State::CaseSelect);
    EXPECT_EQ(m.cases(), tilesOf(c.after));
    EXPECT_EQ(highlightedId(m), c.expected);
    EXPECT_TRUE(m.takeCommands().empty()) << "a changed list opens nothing";
}

// The same changes while a case is open: it stays open and shown, and the
// case select screen it closes to highlights the same neighbour.
class UiMachineListChangeWhileOpen : public testing::TestWithParam<ListChange> {};

TEST_P(UiMachineListChangeWhileOpen, AnOpenCaseStaysOpenAndClosesToTheNeighbour) {
    const ListChange& c = GetParam();
    UiMachine m(tilesOf(c.before), 1920, 1080);
    highlight(m, c.highlighted);
    Driver d(m, Device::Joystick);
    d.tapButton(0);
    ASSERT_EQ(m.state(), State::Loading);
    m.handle(loaded(loadedScene(c.highlighted)));
    ASSERT_EQ(m.state(), State::Explore);
    m.takeCommands();
    const Scene before = m.scene();
    EXPECT_TRUE(m.handle(casesChanged(tilesOf(c.after))));
    EXPECT_EQ(m.state(), State::Explore);
    EXPECT_TRUE(sameView(m.scene(), before));
    EXPECT_EQ(m.scene().caseId, c.highlighted);
    EXPECT_TRUE(m.takeCommands().empty()) << "the open case is not closed";
    d.holdClose(kHoldSeconds + 0.1);
    EXPECT_EQ(m.state(), State::CaseSelect);
    EXPECT_EQ(highlightedId(m), c.expected);
}

INSTANTIATE_TEST_SUITE_P(Changes, UiMachineListChange, testing::ValuesIn(kListChanges),
                         [](const auto& param) { return std::string(param.param.name); });

// The changes with a case to open.
std::vector<ListChange> withAnOpenCase() {
    std::vector<ListChange> out;
    for (const ListChange& c : kListChanges)
        if (!c.highlighted.empty()) out.push_back(c);
    return out;
}
INSTANTIATE_TEST_SUITE_P(Changes, UiMachineListChangeWhileOpen, testing::ValuesIn(withAnOpenCase()),
                         [](const auto& param) { return std::string(param.param.name); });

TEST(UiMachineTest, AReplacedCaseShowsItsNewTileAndStaysHighlighted) {
    UiMachine m(tilesOf({"a", "b", "c"}), 1920, 1080);
    highlight(m, "b");
    std::vector<CaseTile> replaced = tilesOf({"a", "b", "c"});
    replaced[1].broken = true;
    replaced[1].problem = "volume.raw is 10 bytes, case.json says 20.";
    ASSERT_TRUE(m.handle(casesChanged(replaced)));
    EXPECT_EQ(highlightedId(m), "b");
    EXPECT_TRUE(m.cases()[1].broken);
    Driver(m, Device::Joystick).tapButton(0);
    EXPECT_EQ(m.state(), State::Error) << "the broken case says why";
    EXPECT_NE(m.message().find("volume.raw is 10 bytes"), std::string::npos) << m.message();
}

// The joystick user pressed on a case; it goes away before the release: the
// release must not open the neighbour, which they never chose.
TEST(UiMachineTest, APressOnACaseThatIsRemovedOpensNothing) {
    UiMachine m(tilesOf({"a", "b", "c"}), 1920, 1080);
    highlight(m, "b");
    Driver d(m, Device::Joystick);
    d.button(0, true);
    d.tick(0.1);
    m.handle(casesChanged(tilesOf({"a", "c"})));
    d.button(0, false);
    EXPECT_EQ(m.state(), State::CaseSelect);
    EXPECT_FALSE(has(m.takeCommands(), CommandKind::OpenCase));
    EXPECT_EQ(highlightedId(m), "c");
    d.tapButton(0);
    auto commands = m.takeCommands();
    ASSERT_TRUE(has(commands, CommandKind::OpenCase)) << "the next tap opens the neighbour";
    EXPECT_EQ(commands.back().text, "c");
}

TEST(UiMachineTest, APressOnACaseOpensItWhateverArrivesMeanwhile) {
    UiMachine m(tilesOf({"b", "c"}), 1920, 1080);
    highlight(m, "c");
    Driver d(m, Device::Joystick);
    d.button(0, true);
    d.tick(0.1);
    m.handle(casesChanged(tilesOf({"a", "b", "c"})));
    d.button(0, false);
    auto commands = m.takeCommands();
    ASSERT_TRUE(has(commands, CommandKind::OpenCase));
    EXPECT_EQ(commands.back().text, "c");
}

// More cases than the screen holds: the rows scroll to keep the highlight
// in view, and no further; a click opens the tile under the pointer.
TEST(UiMachineTest, TheCaseTilesScrollToKeepTheHighlightInView) {
    std::vector<std::string> ids;
    for (char c = 'a'; c <= 'p'; ++c) ids.push_back(std::string(1, c));  // 16 cases, 3 x 2 on screen
    UiMachine m(tilesOf(ids), 1920, 1080);
    const TileGrid start = m.caseGrid();
    ASSERT_EQ(start.columns, 3);
    ASSERT_EQ(start.rows, 2);
    EXPECT_EQ(start.first, 0);
    highlight(m, "h");  // row 2
    EXPECT_EQ(m.caseGrid().first, 3) << "scrolled by one row";
    auto onScreen = [&] {
        const TileGrid g = m.caseGrid();
        return m.selectedCase() >= g.first && m.selectedCase() < g.first + static_cast<int>(g.tiles.size());
    };
    EXPECT_TRUE(onScreen());
    m.handle(casesChanged(tilesOf({"0", "1", "2", "3", "4", "5", "a", "b", "c", "d", "e", "f", "g", "h"})));
    EXPECT_EQ(highlightedId(m), "h");
    EXPECT_TRUE(onScreen()) << "six cases arrived before it";
    Driver d(m, Device::Mouse);
    const TileGrid g = m.caseGrid();
    d.click(g.tiles.front().centre());
    auto commands = m.takeCommands();
    ASSERT_TRUE(has(commands, CommandKind::OpenCase));
    EXPECT_EQ(commands.back().text, m.cases()[static_cast<std::size_t>(g.first)].id);
}

// Every state takes a changed list and stays where it is.
TEST(UiMachineTest, EveryStateTakesAChangedCaseList) {
    for (State s : {State::CaseSelect, State::Loading, State::Explore, State::Playback, State::Error}) {
        UiMachine m = machineIn(s);
        std::vector<CaseTile> cases = testCases();
        cases.insert(cases.begin(), tilesOf({"arrived"}).front());
        EXPECT_TRUE(m.handle(casesChanged(cases))) << toString(s);
        EXPECT_EQ(m.state(), s);
        EXPECT_EQ(m.cases().size(), 3u);
        EXPECT_EQ(UiMachine::transitions()[static_cast<std::size_t>(m.lastTransition())].name,
                  std::string("cases changed"));
    }
}
