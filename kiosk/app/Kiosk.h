#pragma once
// The kiosk app: runs the frame loop of the UI state machine between the
// devices (KioskInputs), the case it shows (ShownCase) and the screens
// drawn of it (KioskScreens), with the case library, sessions, the state
// directory and systemd's watchdog.

#include "kiosk/LogRedactor.h"
#include "kiosk/PacsSend.h"
#include "kiosk/SessionPlayer.h"
#include "kiosk/SessionRecorder.h"
#include "kiosk/SystemdWatchdog.h"
#include "kiosk/ViewStateStore.h"
#include "kiosk/app/FrameClock.h"
#include "kiosk/app/KioskInputs.h"
#include "kiosk/app/KioskLibrary.h"
#include "kiosk/app/KioskOptions.h"
#include "kiosk/app/KioskScreens.h"
#include "kiosk/app/ShownCase.h"
#include "kiosk/ui/UiMachine.h"

#include <SDL.h>

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

// Set by SIGTERM / SIGINT: the loop ends after the frame, cleanly.
std::atomic<bool>& stopRequested();

class Kiosk {
public:
    Kiosk(Options options, SDL_Window* window);
    int run();

private:
    // run()'s phases, in the frame's order; start() and housekeeping()
    // return false when the kiosk must stop (after logging why).
    bool start();
    void frameInputs();
    void pollLoading();
    void pollLibrary();
    void advanceUi();
    void hangIfAsked(long frame);
    void present();
    bool housekeeping(long frame);
    void finish(long framesRun);

    Result<void> setUp();
    // The library's cases before the built-in phantoms; the machine told
    // when they differ from what it shows.
    void refreshCases();
    void startLoading(const std::string& id, bool forPlayback);
    Result<void> showLoaded(LoadedVolume volume);
    void handleCommands();
    void feed(const input::InputEvent& e, bool replayed);
    void logLine(const std::string& line) const;  // through redactor_
    void showNotice(std::string text);
    // Send to PACS: refused at once for a case without a study, else the
    // frame drawn next is read back before its swap and queued.
    void requestSend();
    void sendDrawnView();
    void pollSendState();

    Options o_;
    SDL_Window* window_;
    int width_ = 0, height_ = 0;
    std::optional<KioskScreens> screens_;
    std::optional<ShownCase> shown_;
    KioskLibrary library_;
    ui::UiMachine machine_;
    KioskInputs inputs_;
    // This frame took input: it is answered by its swap, so the 3D view's
    // refinement draws one piece in it, not its whole budget.
    bool frameTookInput_ = false;
    std::vector<std::string> log_;
    LogRedactor redactor_;
    std::optional<std::string> pendingView_;  // to apply when the case is loaded

    SessionRecorder recorder_;
    std::optional<SessionPlayer> player_;

    ViewStateStore store_;
    SystemdWatchdog watchdog_;
    Notice notice_;
    bool sendPending_ = false;
    std::optional<QueuedSend> queued_;  // the last send of the shown case
    FrameClock clock_;
};

}  // namespace volfocus::kiosk
