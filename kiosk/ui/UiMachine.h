#pragma once
// The kiosk's UI as a state machine written as data: a table of
// transitions (state, event, guard, action, next state), looked up in order;
// an event with no row in the current state is refused and changes nothing.
//
//   CaseSelect --open--> Loading --loaded--> Explore <--> Playback
//        ^                  |  \--failed--> Error --any press / 30 s--> CaseSelect
//        |                  \--hold Close (cancel)--> CaseSelect
//        \--------- hold Close (close case) ---------/
//
// Explore has modes (one table in kiosk/ui/ExploreMode.h: each mode's
// option, what its rates drive, its option's label and its values), in four
// groups (kiosk/ui/ModeMenu.h). Every device class reaches every action
// with the same few logical inputs (DeviceBinding.h), every mode within
// three presses (tests/kiosk/ModeReachTest.cpp):
//   Primary   tap: the mode menu (case select: open)  hold 1.5 s: reset view, magnification, effects
//             in the menu, tap: back a level
//   Secondary tap: the mode's option (one step)      hold 1.5 s: close the case
//             in the menu, tap: the step at its centre (effects off and on; focus here)
//   Back      tap: effects off and on; in the menu, back a level (joystick button 3)
//   Pane      tap: next pane                         (joystick button 4)
//   Rates     two axes drive the mode's two parameters (rate control);
//             in the menu a direction chooses a group, then a mode
//   Motion6   3D mouse: rotation turns the volume, translation moves the
//             focus (rotate / focus modes) or drives the two parameters;
//             in the menu the puck pushed sideways or lifted chooses
//   Pointer   the thesis' mouse scheme (7.2.2, 7.2.3; kiosk/ui/PointerGesture.h)
//             and the toolbar, a button per mode
// While the menu is open the axes choose and move nothing else; once it
// closes they act again only after coming back to rest, so that the push
// that chose a mode does not also drive it. Sessions recorded before the
// menu (UI version 1) replay with the ring they were recorded with: Primary
// the next mode, Back the previous one.
// Measure and Dome/neck modes place points with kiosk/ui/MeasureTool.h.
// The case list changes under the machine in every state (CasesChanged: the
// library is watched while the kiosk runs); the state stays as it is, and
// the highlight on its case (kiosk/ui/CaseSelection.h).
// Destructive or disorienting actions (reset, close case) need the hold:
// a tap never triggers them, and the toolbar's Reset and Close buttons must
// be held as well.

#include "core/Result.h"
#include "kiosk/ui/CaseSelection.h"
#include "kiosk/ui/Command.h"
#include "kiosk/ui/ExploreMode.h"
#include "kiosk/ui/MeasureTool.h"
#include "kiosk/ui/ModeMenu.h"
#include "kiosk/ui/PointerGesture.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace volfocus::ui {

enum class State { CaseSelect, Loading, Explore, Playback, Error };
inline constexpr int kStateCount = 5;
const char* toString(State state);

enum class Role { Primary, Secondary, Back, Pane, ResetButton, CloseButton };
const char* toString(Role role);

enum class EventKind {
    Tick,           // dt seconds of time passed (the frame clock)
    Press,          // role
    Release,        // role
    Rates,          // value.xy in [-1, 1]: the two parameter axes, held
    Motion6,        // value = translation, value2 = rotation, [-1, 1], held
    PointerDown,    // button 0 left, 1 middle, 2 right; point
    PointerMove,    // point, delta
    PointerUp,      // button, point
    Wheel,          // delta.y notches
    CaseLoaded,     // scene
    LoadFailed,     // text
    LoadProgress,   // value.x in [0, 1]
    PlayRequested,  // the app starts playing a session of the open case
    PlaybackFinished,
    OpenRequested,  // the app opens case `text` by itself (command line, resume after a crash)
    CasesChanged,   // cases: the case library changed while the kiosk runs (a case added, removed, replaced)
};
inline constexpr int kEventKindCount = 16;
const char* toString(EventKind kind);

struct UiEvent {
    EventKind kind = EventKind::Tick;
    Role role = Role::Primary;
    int button = 0;
    double dt = 0.0;
    glm::dvec2 point{0.0};
    glm::dvec2 delta{0.0};
    glm::dvec3 value{0.0};
    glm::dvec3 value2{0.0};
    std::string text;
    std::optional<Scene> scene;
    std::vector<CaseTile> cases;
    // Played back from a session: drives the scene during Playback, while a
    // live press or click stops the playback.
    bool replayed = false;
};

// The UI's version as sessions record it (kiosk/ui/SessionFile.h): 1 the
// ring of modes, 2 the mode menu.
inline constexpr int kUiVersion = 2;

inline constexpr double kHoldSeconds = 1.5;
inline constexpr double kTapSeconds = 0.6;  // a longer press is not a tap
inline constexpr double kErrorTimeoutSeconds = 30.0;

class UiMachine {
public:
    explicit UiMachine(std::vector<CaseTile> cases = {}, int width = 1920, int height = 1080);

    // Handles one event; returns false (and changes nothing) when the current
    // state has no transition for it.
    bool handle(const UiEvent& event);

    // Scene commands already applied, requests for the app (OpenCase,
    // CloseCase, SaveSnapshot, RestoreSnapshot) to carry out: taken once.
    std::vector<Command> takeCommands();

    State state() const { return state_; }
    Mode mode() const { return modes_.mode; }
    const Scene& scene() const { return scene_; }
    Scene& scene() { return scene_; }
    const std::vector<CaseTile>& cases() const { return selection_.cases(); }
    // The highlighted case. It is the same case (by id) when the list
    // changes; when it is removed, the one that takes its place (else the
    // one before it). An open case stays open whatever the list does.
    int selectedCase() const { return selection_.selected(); }
    // The case tiles on screen: the rows that hold the highlighted case,
    // scrolled only as far as needed to keep it in view.
    TileGrid caseGrid() const { return selection_.grid(layout_); }
    const ScreenLayout& layout() const { return layout_; }
    void resize(int width, int height);

    // For the overlays.
    struct Hold {
        Role role = Role::Primary;
        double seconds = 0.0;
        bool fired = false;
    };
    const std::optional<Hold>& hold() const { return hold_; }
    // 0..1 towards the hold's action, if the held role has one in this state.
    std::optional<double> holdProgress() const;
    const std::string& message() const { return message_; }  // error or last notice
    double loadProgress() const { return opening_.progress; }
    int windowRamp() const { return ui::windowRamp(modes_.mode); }  // 0 colour, 1 opacity
    int cropAxis() const { return modes_.cropAxis; }
    bool focusDepth() const { return modes_.focusDepth; }
    // What the Option button does in the current mode, and the mode's values.
    std::string optionLabel() const;
    // Something is being moved right now (stick deflected, puck pushed,
    // mouse dragging): the renderer may draw coarser until it stops.
    bool moving() const;
    std::string modeValues() const;
    // The mode menu, and where it is on screen.
    const ModeMenu& modeMenu() const { return menu_; }
    MenuLayout modeMenuLayout() const { return menuLayout(layout_, menu_, modes_.mode, scene_); }
    // The UI version replayed events were recorded with (the session's).
    void setReplayedUiVersion(int version) { replayedUiVersion_ = version; }

    // Measure and Dome/neck modes (MeasureTool): the slice pane the cursor
    // is on, the cursor in window pixels, the first point of the
    // measurement being placed, and why the last point was refused (empty
    // once one is taken).
    std::optional<Pane> measurePane() const { return MeasureTool::pane(scene_, layout_); }
    glm::dvec2 measureCursor() const { return modes_.measure.cursor(scene_, layout_); }
    const std::optional<glm::dvec3>& measureStart() const { return modes_.measure.start(); }
    const std::string& measureRefusal() const { return modes_.measure.refusal(); }
    // Focus here mode's cursor over the 3D view (window pixels); none when
    // the 3D view is not on screen.
    std::optional<glm::dvec2> focusCursor() const { return modes_.focusHere.cursor(layout_); }

    // The shown case's picker (kiosk/ui/PaneScreen.h, volumePicker), for
    // points on the 3D view; the app sets it when a case is shown and
    // clears it when it closes.
    const VolumePicker& volumePicker() const { return modes_.picker; }
    void setVolumePicker(VolumePicker picker) {
        modes_.measure.setPicker(picker);
        modes_.picker = std::move(picker);
    }
    // Send to PACS mode's values: the app's reading of its outbox.
    void setSendState(std::string state) { modes_.sendState = std::move(state); }

    // Index in transitions() of the row the last accepted event took.
    int lastTransition() const { return lastTransition_; }
    // How often each row was taken (replayed events count their Playback
    // row and the Explore row they replay through).
    const std::vector<int>& rowCounts() const { return rowCounts_; }

    // The transition table, for tests and documentation.
    struct Transition;
    static const std::vector<Transition>& transitions();

    // Implementation of the actions (public so that the table can name them).
    struct Impl;

private:
    friend struct Impl;
    void emit(Command command);
    MeasureTool::Emit emitter();

    State state_ = State::CaseSelect;
    int lastTransition_ = -1;
    std::vector<int> rowCounts_;
    Scene scene_;
    CaseSelection selection_;
    ScreenLayout layout_;
    std::vector<Command> out_;
    std::optional<Hold> hold_;
    // The devices' axes as held (rate control): they act on every Tick.
    struct Axes {
        glm::dvec2 rates{0.0};
        glm::dvec3 translation{0.0}, rotation{0.0};  // the 3D mouse
        // What steps through tiles, panes and snapshots: the stick, and the
        // puck pushed sideways or lifted.
        glm::dvec2 stepped() const { return rates + glm::dvec2(translation.x, -translation.z); }
    } axes_;
    // The stepped axes' direction, and the time held since their last step.
    struct Stepping {
        glm::ivec2 sign{0};
        glm::dvec2 charge{0.0};
    } stepping_;
    std::string message_;
    double errorSeconds_ = 0.0;
    // The case being opened: how far it has loaded, and whether its session
    // plays once it has.
    struct Opening {
        double progress = 0.0;
        bool thenPlay = false;
    } opening_;
    ModeState modes_;
    ModeMenu menu_;
    // The axes were held when the menu closed: they drive nothing until at rest.
    bool axesWaitForRest_ = false;
    int replayedUiVersion_ = kUiVersion;
    bool ringModes_ = false;  // replaying a UI version 1 session
    PointerGesture pointer_;
};

struct UiMachine::Transition {
    State from;
    EventKind on;
    bool (*guard)(const UiMachine&, const UiEvent&);  // nullptr: always
    void (*action)(UiMachine&, const UiEvent&);       // nullptr: nothing
    State to;
    const char* name;
};

}  // namespace volfocus::ui
