#include "kiosk/ui/UiMachine.h"

#include "core/Format.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::ui {

namespace {
constexpr double kStepThreshold = 0.5;  // deflection that makes a stepped axis step
constexpr double kStepRepeatSeconds = 0.4;
}  // namespace

const char* toString(State state) {
    constexpr const char* names[] = {"case-select", "loading", "explore", "playback", "error"};
    return names[static_cast<int>(state)];
}

const char* toString(Role role) {
    constexpr const char* names[] = {"primary", "secondary", "back", "pane", "reset-button", "close-button"};
    return names[static_cast<int>(role)];
}

const char* toString(EventKind kind) {
    constexpr const char* names[] = {"tick",           "press",
                                     "release",        "rates",
                                     "motion6",        "pointer-down",
                                     "pointer-move",   "pointer-up",
                                     "wheel",          "case-loaded",
                                     "load-failed",    "load-progress",
                                     "play-requested", "playback-finished",
                                     "open-requested", "cases-changed"};
    return names[static_cast<int>(kind)];
}

// The guards and actions the table names.
struct UiMachine::Impl {
    using M = UiMachine;
    using E = UiEvent;

    // What a held role does when the hold completes, per state.
    enum class HoldAction { None, Reset, Close };
    static HoldAction holdAction(const M& m, Role role) {
        if (m.state_ == State::Explore || m.state_ == State::Playback) {
            if (role == Role::Primary || role == Role::ResetButton) return HoldAction::Reset;
            if (role == Role::Secondary || role == Role::CloseButton) return HoldAction::Close;
        }
        if (m.state_ == State::Loading && (role == Role::Secondary || role == Role::CloseButton))
            return HoldAction::Close;
        return HoldAction::None;
    }

    // Guards.
    static bool tapOf(const M& m, const E& e, Role role) {
        return e.role == role && m.hold_ && m.hold_->role == role && !m.hold_->fired && m.hold_->seconds < kTapSeconds;
    }
    static bool tapPrimary(const M& m, const E& e) { return tapOf(m, e, Role::Primary); }
    static bool tapSecondary(const M& m, const E& e) { return tapOf(m, e, Role::Secondary); }
    static bool tapBack(const M& m, const E& e) { return tapOf(m, e, Role::Back); }
    static bool tapPane(const M& m, const E& e) { return tapOf(m, e, Role::Pane); }
    static bool menuOpen(const M& m, const E&) { return m.menu_.open; }
    static bool ringPrimary(const M& m, const E& e) { return m.ringModes_ && tapPrimary(m, e); }
    static bool ringBack(const M& m, const E& e) { return m.ringModes_ && tapBack(m, e); }
    static bool menuPrimary(const M& m, const E& e) { return m.menu_.open && tapPrimary(m, e); }
    static bool menuSecondary(const M& m, const E& e) { return m.menu_.open && tapSecondary(m, e); }
    static bool menuBack(const M& m, const E& e) { return m.menu_.open && tapBack(m, e); }
    static bool anyTap(const M& m, const E& e) {
        return m.hold_ && m.hold_->role == e.role && !m.hold_->fired && m.hold_->seconds < kTapSeconds;
    }
    static bool holdDue(const M& m, const E& e, HoldAction action) {
        return m.hold_ && !m.hold_->fired && holdAction(m, m.hold_->role) == action &&
               m.hold_->seconds + e.dt >= kHoldSeconds;
    }
    static bool resetDue(const M& m, const E& e) { return holdDue(m, e, HoldAction::Reset); }
    static bool closeDue(const M& m, const E& e) { return holdDue(m, e, HoldAction::Close); }
    static const CaseTile* selected(const M& m) { return m.selection_.selectedTile(); }
    static bool selectedOpenable(const M& m, const E& e) {
        return tapPrimary(m, e) && selected(m) && !selected(m)->broken;
    }
    static bool selectedBroken(const M& m, const E& e) {
        return tapPrimary(m, e) && selected(m) && selected(m)->broken;
    }
    static bool selectedPlayable(const M& m, const E& e) {
        return tapSecondary(m, e) && selected(m) && !selected(m)->broken && selected(m)->hasSession;
    }
    static bool clickOn(const M& m, const E& e, bool broken) {
        const auto c = m.selection_.caseAt(m.layout_, e.point);
        return e.button == 0 && c && m.selection_.cases()[static_cast<std::size_t>(*c)].broken == broken;
    }
    static bool clickOpenable(const M& m, const E& e) { return clickOn(m, e, false); }
    static bool clickBroken(const M& m, const E& e) { return clickOn(m, e, true); }
    static bool hasScene(const M&, const E& e) { return e.scene.has_value(); }
    static bool loadedForPlayback(const M& m, const E& e) { return e.scene.has_value() && m.opening_.thenPlay; }
    static bool onCloseButton(const M& m, const E& e) {
        const ScreenButton* b = buttonAt(m.layout_, e.point);
        return e.button == 0 && b && b->kind == ButtonKind::Close;
    }
    static bool pointerHoldReleased(const M& m, const E&) { return m.pointer_.holdsButton(); }
    static bool replayed(const M&, const E& e) { return e.replayed; }
    static bool live(const M&, const E& e) { return !e.replayed; }
    static bool errorTimedOut(const M& m, const E& e) { return m.errorSeconds_ + e.dt >= kErrorTimeoutSeconds; }

    // Actions.
    static void press(M& m, const E& e) { m.hold_ = Hold{e.role, 0.0, false}; }
    static void release(M& m, const E& e) {
        if (m.hold_ && m.hold_->role == e.role) m.hold_.reset();
    }
    static void advanceHold(M& m, const E& e) {
        if (m.hold_) m.hold_->seconds += e.dt;
    }
    // The ring of UI version 1: the modes up to Focus here, as they were
    // when sessions of that version were recorded.
    static constexpr int kRingModeCount = static_cast<int>(Mode::FocusHere) + 1;
    static void nextMode(M& m, const E& e) {
        m.modes_.mode = static_cast<Mode>((static_cast<int>(m.modes_.mode) + 1) % kRingModeCount);
        release(m, e);
    }
    static void previousMode(M& m, const E& e) {
        const int at = std::min(static_cast<int>(m.modes_.mode), kRingModeCount);
        m.modes_.mode = static_cast<Mode>((at + kRingModeCount - 1) % kRingModeCount);
        release(m, e);
    }
    // The mode menu (kiosk/ui/ModeMenu.h).
    static void openMenu(M& m, const E& e) {
        release(m, e);
        m.menu_ = {.open = true, .group = std::nullopt, .armed = steppedAtRest(m)};
    }
    static void menuUp(M& m, const E& e) {
        release(m, e);
        if (m.menu_.group) m.menu_.group.reset();
        else m.menu_ = {};
    }
    static void menuOption(M& m, const E& e) {
        release(m, e);
        const MenuAction action =
            m.menu_.group ? modeGroups()[static_cast<std::size_t>(*m.menu_.group)].action : kTopMenuAction;
        switch (action) {
        case MenuAction::None: return;
        case MenuAction::ToggleEffects: m.emit({CommandKind::ToggleEffects}); break;
        case MenuAction::FocusHere:
            // Where the cursor is, and the mode stays for another point.
            m.modes_.mode = Mode::FocusHere;
            m.modes_.focusHere.pickAtCursor(m.modes_.picker, m.scene_, m.layout_, m.emitter());
            break;
        }
        closeMenu(m);
    }
    static void closeMenu(M& m) {
        m.menu_ = {};
        m.axesWaitForRest_ = true;
    }
    static void chooseInMenu(M& m, Direction d) {
        if (!m.menu_.group) {
            m.menu_.group = d;
            m.menu_.armed = false;
            return;
        }
        if (const auto mode =
                modeGroups()[static_cast<std::size_t>(*m.menu_.group)].modes[static_cast<std::size_t>(d)]) {
            m.modes_.mode = *mode;
            closeMenu(m);
        }
        m.menu_.armed = false;
    }
    static bool steppedAtRest(const M& m) {
        const glm::dvec2 stepped = m.axes_.stepped();
        return std::max(std::abs(stepped.x), std::abs(stepped.y)) < kRestDeflection;
    }
    static bool axesAtRest(const M& m) {
        const Axes& a = m.axes_;
        const double most = std::max({std::abs(a.rates.x), std::abs(a.rates.y), std::abs(a.translation.x),
                                      std::abs(a.translation.y), std::abs(a.translation.z), std::abs(a.rotation.x),
                                      std::abs(a.rotation.y), std::abs(a.rotation.z)});
        return most < kRestDeflection;
    }
    // The stick or the puck chooses once it has been at rest; nothing else moves.
    static void menuTick(M& m, const E& e) {
        advanceHold(m, e);
        if (!m.menu_.armed) {
            m.menu_.armed = steppedAtRest(m);
            return;
        }
        if (const auto d = pointedDirection(m.axes_.stepped())) chooseInMenu(m, *d);
    }
    static void menuClick(M& m, const E& e) {
        if (const auto d = menuItemAt(m.modeMenuLayout(), e.point)) {
            chooseInMenu(m, *d);
            return;
        }
        m.menu_ = {};
    }
    static void toggleEffects(M& m, const E& e) {
        release(m, e);
        m.emit({CommandKind::ToggleEffects});
    }
    static void nextPane(M& m, const E& e) {
        m.emit(
            {CommandKind::SelectPane, static_cast<Pane>((static_cast<int>(m.scene_.layout.active) + 1) % kPaneCount)});
        release(m, e);
    }
    static void option(M& m, const E& e) {
        release(m, e);
        exploreMode(m.modes_.mode).option(m.modes_, m.scene_, m.layout_, m.emitter());
    }
    static void reset(M& m, const E& e) {
        advanceHold(m, e);
        m.hold_->fired = true;
        m.menu_ = {};
        m.modes_.measure.dropStart();
        // Framed for the four panes a reset returns to.
        m.emit({CommandKind::Reset, Pane::Volume, 0,
                glm::dvec3(volumePaneAspect(m.layout_.width, m.layout_.height, Layout{}), 0, 0)});
    }
    static void closeCase(M& m, const E& e) {
        advanceHold(m, e);
        m.hold_.reset();
        m.pointer_.releaseButton();
        m.emit({CommandKind::CloseCase, Pane::Volume, 0, {}, m.scene_.caseId});
        m.modes_.mode = Mode::Rotate;
        m.menu_ = {};
        m.axes_ = {};
        m.modes_.measure.forget();
        m.modes_.focusHere.forget();
    }
    static void setRates(M& m, const E& e) { m.axes_.rates = glm::clamp(glm::dvec2(e.value), -1.0, 1.0); }
    static void setMotion(M& m, const E& e) {
        m.axes_.translation = glm::clamp(e.value, -1.0, 1.0);
        m.axes_.rotation = glm::clamp(e.value2, -1.0, 1.0);
    }
    // Stepped axes: one step when the deflection passes the threshold, then
    // one more every kStepRepeatSeconds while it is held.
    static glm::ivec2 steps(M& m, const E& e) {
        const glm::dvec2 axes = m.axes_.stepped();
        Stepping& held = m.stepping_;
        glm::ivec2 out(0);
        for (int a = 0; a < 2; ++a) {
            const int sign = axes[a] > kStepThreshold ? 1 : axes[a] < -kStepThreshold ? -1 : 0;
            if (sign == 0) {
                held.sign[a] = 0;
                held.charge[a] = 0.0;
                continue;
            }
            if (sign != held.sign[a]) {
                held.sign[a] = sign;
                held.charge[a] = 0.0;
                out[a] = sign;
                continue;
            }
            held.charge[a] += e.dt;
            if (held.charge[a] >= kStepRepeatSeconds) {
                held.charge[a] -= kStepRepeatSeconds;
                out[a] = sign;
            }
        }
        return out;
    }
    static void caseSelectTick(M& m, const E& e) {
        advanceHold(m, e);
        m.selection_.step(steps(m, e), m.layout_);
    }
    static void exploreTick(M& m, const E& e) {
        advanceHold(m, e);
        if (m.axesWaitForRest_) {
            if (!axesAtRest(m)) return;
            m.axesWaitForRest_ = false;
        }
        const ExploreMode& mode = exploreMode(m.modes_.mode);
        const Axes& a = m.axes_;
        if (mode.step) mode.step(m.scene_, steps(m, e), m.emitter());
        else if (a.rates != glm::dvec2(0.0)) applyParams(m.modes_, m.scene_, m.layout_, a.rates * e.dt, m.emitter());
        if (a.translation != glm::dvec3(0.0) || a.rotation != glm::dvec3(0.0))
            applyMotion(m.modes_, m.scene_, m.layout_, a.translation, a.rotation, e.dt, m.emitter());
    }
    static void openSelected(M& m, const E& e) {
        release(m, e);
        open(m);
    }
    static void open(M& m) {
        m.opening_ = {};
        m.emit({CommandKind::OpenCase, Pane::Volume, 0, {}, selected(m)->id});
    }
    static void playSelected(M& m, const E& e) {
        openSelected(m, e);
        m.opening_.thenPlay = true;
        m.out_.back().index = 1;
    }
    static void showBroken(M& m, const E& e) {
        release(m, e);
        m.message_ = volfocus::format("Case {} cannot be opened: {}", selected(m)->id, selected(m)->problem);
        m.errorSeconds_ = 0.0;
    }
    static void clickTile(M& m, const E& e) {
        m.selection_.select(*m.selection_.caseAt(m.layout_, e.point));
        open(m);
    }
    static void clickBrokenTile(M& m, const E& e) {
        m.selection_.select(*m.selection_.caseAt(m.layout_, e.point));
        showBroken(m, e);
    }
    static void adopt(M& m, const E& e) {
        m.scene_ = *e.scene;
        m.modes_.mode = Mode::Rotate;
        m.menu_ = {};
        m.hold_.reset();
        m.modes_.measure.forget();
        m.modes_.focusHere.forget();
        m.layout_ = computeLayout(m.layout_.width, m.layout_.height, m.scene_.layout);
    }
    static void openRequested(M& m, const E& e) {
        m.selection_.select(e.text, m.layout_);
        m.opening_ = {};
        m.hold_.reset();
    }
    // A press held on a removed case no longer counts: its release must not
    // open the neighbour, which the user did not choose. The open case
    // (Loading, Explore, Playback) is not touched: its voxels are a verified
    // copy.
    static void casesChanged(M& m, const E& e) {
        const bool removed = m.selection_.change(e.cases, m.layout_);
        if (removed && m.state_ == State::CaseSelect) {
            m.hold_.reset();
            m.stepping_.charge = glm::dvec2(0.0);  // a held stick waits a whole repeat before it moves on
        }
    }
    static void progress(M& m, const E& e) { m.opening_.progress = std::clamp(e.value.x, 0.0, 1.0); }
    static void loadFailed(M& m, const E& e) {
        m.message_ = e.text;
        m.errorSeconds_ = 0.0;
        m.hold_.reset();
    }
    static void cancelLoad(M& m, const E& e) {
        closeCase(m, e);
        m.message_ = "Loading was cancelled.";
    }
    static void leaveError(M& m, const E& e) {
        release(m, e);
        m.hold_.reset();
    }
    static void errorTick(M& m, const E& e) {
        m.errorSeconds_ += e.dt;
        advanceHold(m, e);
    }
    static void pressCloseButton(M& m, const E&) { pressButton(m, Role::CloseButton); }
    static void pressButton(M& m, Role role) {
        m.pointer_.holdButton();
        m.hold_ = Hold{role, 0.0, false};
    }
    static void releasePointerHold(M& m, const E&) {
        m.pointer_.releaseButton();
        m.hold_.reset();
    }
    // The toolbar's buttons do what the devices' taps and holds do.
    static void pointerDown(M& m, const E& e) {
        const auto b = m.pointer_.press(m.scene_, m.layout_, m.modes_, e.button, e.point, m.emitter());
        if (!b) return;
        switch (b->kind) {
        case ButtonKind::Mode: m.modes_.mode = b->mode; break;
        case ButtonKind::Option: option(m, e); break;
        case ButtonKind::Effects: m.emit({CommandKind::ToggleEffects}); break;
        case ButtonKind::Maximise: m.emit(maximiseCommand(m.scene_, m.layout_)); break;
        case ButtonKind::Reset: pressButton(m, Role::ResetButton); break;
        case ButtonKind::Close: pressButton(m, Role::CloseButton); break;
        }
    }
    static void pointerMove(M& m, const E& e) {
        m.pointer_.move(m.scene_, m.layout_, m.modes_, e.point, e.delta, m.emitter());
    }
    static void pointerUp(M& m, const E&) { m.pointer_.release(m.modes_); }
    static void wheel(M& m, const E& e) { PointerGesture::wheel(m.scene_, m.layout_, e.point, e.delta.y, m.emitter()); }
    static void startPlayback(M& m, const E&) {
        m.hold_.reset();
        m.menu_ = {};
        m.axes_ = {};
        m.pointer_.stop();
    }
    static void stopPlayback(M& m, const E& e) {
        startPlayback(m, e);
        m.message_ = "Playback stopped.";
    }
    // A recorded event replays through the Explore rows; where they lead
    // elsewhere (the recording closed the case), the machine follows.
    static void replay(M& m, const E& e) {
        m.state_ = State::Explore;
        E inner = e;
        inner.replayed = false;
        m.ringModes_ = m.replayedUiVersion_ == 1;
        m.handle(inner);
        m.ringModes_ = false;
        if (m.state_ == State::Explore) m.state_ = State::Playback;
    }
};

const std::vector<UiMachine::Transition>& UiMachine::transitions() {
    using I = UiMachine::Impl;
    using S = State;
    using K = EventKind;
    static const std::vector<Transition> table = {
        // Case select: tiles chosen with the axes or a click; open, or play the case's session.
        {S::CaseSelect, K::Press, nullptr, I::press, S::CaseSelect, "press"},
        {S::CaseSelect, K::Release, I::selectedOpenable, I::openSelected, S::Loading, "open case"},
        {S::CaseSelect, K::Release, I::selectedBroken, I::showBroken, S::Error, "broken case"},
        {S::CaseSelect, K::Release, I::selectedPlayable, I::playSelected, S::Loading, "play session"},
        {S::CaseSelect, K::Release, nullptr, I::release, S::CaseSelect, "release"},
        {S::CaseSelect, K::Rates, nullptr, I::setRates, S::CaseSelect, "choose tile"},
        {S::CaseSelect, K::Motion6, nullptr, I::setMotion, S::CaseSelect, "choose tile"},
        {S::CaseSelect, K::Tick, nullptr, I::caseSelectTick, S::CaseSelect, "step tiles"},
        {S::CaseSelect, K::PointerDown, I::clickOpenable, I::clickTile, S::Loading, "open clicked case"},
        {S::CaseSelect, K::PointerDown, I::clickBroken, I::clickBrokenTile, S::Error, "broken clicked case"},
        {S::CaseSelect, K::OpenRequested, nullptr, I::openRequested, S::Loading, "open by the app"},
        {S::CaseSelect, K::CasesChanged, nullptr, I::casesChanged, S::CaseSelect, "cases changed"},
        // Loading never blocks: progress arrives, a hold on Close cancels.
        {S::Loading, K::LoadProgress, nullptr, I::progress, S::Loading, "progress"},
        {S::Loading, K::CaseLoaded, I::loadedForPlayback, I::adopt, S::Playback, "loaded for playback"},
        {S::Loading, K::CaseLoaded, I::hasScene, I::adopt, S::Explore, "loaded"},
        {S::Loading, K::LoadFailed, nullptr, I::loadFailed, S::Error, "load failed"},
        {S::Loading, K::Press, nullptr, I::press, S::Loading, "press"},
        {S::Loading, K::Release, nullptr, I::release, S::Loading, "release"},
        {S::Loading, K::PointerDown, I::onCloseButton, I::pressCloseButton, S::Loading, "press close"},
        {S::Loading, K::PointerUp, I::pointerHoldReleased, I::releasePointerHold, S::Loading, "release close"},
        {S::Loading, K::Tick, I::closeDue, I::cancelLoad, S::CaseSelect, "cancel loading"},
        {S::Loading, K::Tick, nullptr, I::advanceHold, S::Loading, "wait"},
        {S::Loading, K::CasesChanged, nullptr, I::casesChanged, S::Loading, "cases changed"},
        // Explore.
        {S::Explore, K::Press, nullptr, I::press, S::Explore, "press"},
        {S::Explore, K::Release, I::ringPrimary, I::nextMode, S::Explore, "next mode (UI 1)"},
        {S::Explore, K::Release, I::ringBack, I::previousMode, S::Explore, "previous mode (UI 1)"},
        {S::Explore, K::Release, I::menuPrimary, I::menuUp, S::Explore, "menu back"},
        {S::Explore, K::Release, I::tapPrimary, I::openMenu, S::Explore, "open mode menu"},
        {S::Explore, K::Release, I::menuSecondary, I::menuOption, S::Explore, "menu option"},
        {S::Explore, K::Release, I::tapSecondary, I::option, S::Explore, "mode option"},
        {S::Explore, K::Release, I::menuBack, I::menuUp, S::Explore, "menu back"},
        {S::Explore, K::Release, I::tapBack, I::toggleEffects, S::Explore, "effects on/off"},
        {S::Explore, K::Release, I::tapPane, I::nextPane, S::Explore, "next pane"},
        {S::Explore, K::Release, nullptr, I::release, S::Explore, "release"},
        {S::Explore, K::Tick, I::resetDue, I::reset, S::Explore, "reset (held)"},
        {S::Explore, K::Tick, I::closeDue, I::closeCase, S::CaseSelect, "close case (held)"},
        {S::Explore, K::Tick, I::menuOpen, I::menuTick, S::Explore, "choose in menu"},
        {S::Explore, K::Tick, nullptr, I::exploreTick, S::Explore, "rates"},
        {S::Explore, K::Rates, nullptr, I::setRates, S::Explore, "set rates"},
        {S::Explore, K::Motion6, nullptr, I::setMotion, S::Explore, "set motion"},
        {S::Explore, K::PointerUp, I::pointerHoldReleased, I::releasePointerHold, S::Explore, "release button"},
        {S::Explore, K::PointerDown, I::menuOpen, I::menuClick, S::Explore, "click in menu"},
        {S::Explore, K::PointerDown, nullptr, I::pointerDown, S::Explore, "click or drag"},
        {S::Explore, K::PointerMove, nullptr, I::pointerMove, S::Explore, "drag"},
        {S::Explore, K::PointerUp, nullptr, I::pointerUp, S::Explore, "end drag"},
        {S::Explore, K::Wheel, I::menuOpen, nullptr, S::Explore, "wheel (menu open)"},
        {S::Explore, K::Wheel, nullptr, I::wheel, S::Explore, "wheel"},
        {S::Explore, K::PlayRequested, nullptr, I::startPlayback, S::Playback, "play"},
        {S::Explore, K::CasesChanged, nullptr, I::casesChanged, S::Explore, "cases changed"},
        // Playback: recorded events drive the scene; a live press or click takes over.
        {S::Playback, K::PlaybackFinished, nullptr, I::startPlayback, S::Explore, "playback finished"},
        {S::Playback, K::CasesChanged, nullptr, I::casesChanged, S::Playback, "cases changed"},
        {S::Playback, K::Press, I::live, I::stopPlayback, S::Explore, "take over"},
        {S::Playback, K::PointerDown, I::live, I::stopPlayback, S::Explore, "take over"},
        {S::Playback, K::Press, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::Release, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::Rates, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::Motion6, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::Tick, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::PointerDown, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::PointerMove, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::PointerUp, I::replayed, I::replay, S::Playback, "replay"},
        {S::Playback, K::Wheel, I::replayed, I::replay, S::Playback, "replay"},
        // Errors always lead back to case select.
        {S::Error, K::Press, nullptr, I::press, S::Error, "press"},
        {S::Error, K::Release, I::anyTap, I::leaveError, S::CaseSelect, "acknowledge"},
        {S::Error, K::Release, nullptr, I::release, S::Error, "release"},
        {S::Error, K::PointerDown, nullptr, I::leaveError, S::CaseSelect, "acknowledge"},
        {S::Error, K::Tick, I::errorTimedOut, I::leaveError, S::CaseSelect, "time out"},
        {S::Error, K::Tick, nullptr, I::errorTick, S::Error, "wait"},
        {S::Error, K::CasesChanged, nullptr, I::casesChanged, S::Error, "cases changed"},
    };
    return table;
}

UiMachine::UiMachine(std::vector<CaseTile> cases, int width, int height) : selection_(std::move(cases)) {
    layout_ = computeLayout(width, height, scene_.layout);
}

void UiMachine::resize(int width, int height) {
    layout_ = computeLayout(width, height, scene_.layout);
    selection_.scroll(layout_);
}

bool UiMachine::handle(const UiEvent& event) {
    const auto& table = transitions();
    for (std::size_t i = 0; i < table.size(); ++i) {
        const Transition& t = table[i];
        if (t.from != state_ || t.on != event.kind) continue;
        if (t.guard && !t.guard(*this, event)) continue;
        lastTransition_ = static_cast<int>(i);
        rowCounts_.resize(table.size());
        ++rowCounts_[i];
        // Before the action, which may lead elsewhere (replay).
        state_ = t.to;
        if (t.action) t.action(*this, event);
        return true;
    }
    return false;
}

std::vector<Command> UiMachine::takeCommands() { return std::exchange(out_, {}); }

void UiMachine::emit(Command command) {
    if (isSceneCommand(command.kind)) {
        applyCommand(scene_, command);
        if (command.kind == CommandKind::ToggleMaximise || command.kind == CommandKind::Reset)
            layout_ = computeLayout(layout_.width, layout_.height, scene_.layout);
    }
    out_.push_back(std::move(command));
}

std::optional<double> UiMachine::holdProgress() const {
    if (!hold_ || hold_->fired || Impl::holdAction(*this, hold_->role) == Impl::HoldAction::None) return std::nullopt;
    return std::min(hold_->seconds / kHoldSeconds, 1.0);
}

bool UiMachine::moving() const {
    // In Measure mode the stick, the puck's translation and the left drag
    // move the cursor or a point, drawn over the views: the 3D view stays as it is.
    const bool measuring = placesPoints(modes_.mode);
    if (menu_.open || axesWaitForRest_) return false;
    return (state_ == State::Explore || state_ == State::Playback) &&
           (((axes_.rates != glm::dvec2(0.0) || axes_.translation != glm::dvec3(0.0)) && !measuring) ||
            axes_.rotation != glm::dvec3(0.0) || pointer_.movesView());
}

std::string UiMachine::optionLabel() const { return exploreMode(modes_.mode).label(modes_, scene_); }

std::string UiMachine::modeValues() const { return exploreMode(modes_.mode).values(modes_, scene_, layout_); }

MeasureTool::Emit UiMachine::emitter() {
    return [this](Command command) { emit(std::move(command)); };
}

}  // namespace volfocus::ui
