#pragma once
// The kiosk app: owns the window's GL resources, the devices, the UI state
// machine and the loaded case, and runs the frame loop.

#include "input/EvdevDevice.h"
#include "input/SdlInput.h"
#include "kiosk/CaseLibraryWatcher.h"
#include "kiosk/CaseLoader.h"
#include "kiosk/FrameTiming.h"
#include "kiosk/LogRedactor.h"
#include "kiosk/SessionPlayer.h"
#include "kiosk/SessionRecorder.h"
#include "kiosk/SystemdWatchdog.h"
#include "kiosk/ViewStateStore.h"
#include "kiosk/app/KioskOptions.h"
#include "kiosk/app/PaneRenderer.h"
#include "kiosk/app/UiPainter.h"
#include "kiosk/app/VirtualJoystick.h"
#include "kiosk/ui/DeviceBinding.h"
#include "kiosk/ui/UiMachine.h"
#include "render/GpuVolume.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <SDL.h>

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

using ui::CaseTile;
using ui::DeviceBinding;
using ui::ScreenLayout;
using ui::UiMachine;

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
    void readClock(long frame);
    void frameInputs(std::int64_t nowUs);
    void pollLoading();
    void pollLibrary();
    void advanceUi(long frame);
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
    void draw();
    void drawHeader(const ScreenLayout& l);
    void drawExplore(const ScreenLayout& l);
    void drawPane(const ScreenLayout& l, ui::Pane pane, const Rect& rect);
    void drawMeasurements(const ScreenLayout& l, ui::Pane pane, const Rect& rect);
    void drawMeasureCursor(const ScreenLayout& l, ui::Pane pane, const Rect& rect);
    void drawToolbar(const ScreenLayout& l);
    void drawColourEditor(const Rect& r);
    void drawCaseSelect(const ScreenLayout& l);
    void drawCaseTile(const ScreenLayout& l, const ui::Rect& r, const CaseTile& tile, bool selected);
    void drawCaseNotes(const ScreenLayout& l, const CaseTile& tile);
    std::pair<std::string, double> fitText(std::string text, double px, bool bold, double room);
    void drawCentred(const ScreenLayout& l, const std::string& title, const std::string& detail, double progress);
    Result<void> writeFrame(long frame);
    void logLine(const std::string& line) const;  // through redactor_
    void showNotice(std::string text);

    Options o_;
    SDL_Window* window_;
    int width_ = 0, height_ = 0;
    render::GlInfo gl_;
    std::optional<UiPainter> painter_;
    std::optional<render::VolumeRenderer> volumeRenderer_;
    std::optional<render::SliceRenderer> sliceRenderer_;
    std::vector<CaseEntry> cases_ = builtInCases();
    std::filesystem::path library_;
    std::optional<CaseLibraryWatcher> watcher_;  // the library, watched while the kiosk runs
    UiMachine machine_;
    DeviceBinding binding_;
    input::SdlInput sdlInput_;
    std::optional<input::SpaceMouseHub> hub_;
    std::optional<input::EvdevReplay> evdevReplay_;
    std::vector<std::string> log_;
    LogRedactor redactor_;

    // Loading runs on a worker thread; the GPU upload on this one.
    CaseLoader loader_;
    std::optional<LoadedVolume> loaded_;
    std::optional<render::GpuVolume> gpu_;
    std::optional<std::string> pendingView_;  // to apply when the case is loaded
    PaneRenderer panes_;

    SessionRecorder recorder_;
    std::optional<SessionPlayer> player_;

    VirtualJoystick joystick_;

    ViewStateStore store_;
    SystemdWatchdog watchdog_;
    std::string notice_;
    std::int64_t noticeUntilUs_ = 0;
    // The frame clock: fixed 30 Hz when frames are written (headless runs
    // are deterministic), else the steady clock since the start.
    bool fixedClock_ = false;
    std::int64_t startUs_ = 0;
    std::int64_t nowUs_ = 0;
    std::int64_t lastTickUs_ = 0;
    FrameTiming timing_;  // --timing
};

}  // namespace volfocus::kiosk
