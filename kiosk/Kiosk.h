#pragma once
// The kiosk app: owns the window's GL resources, the devices, the UI state
// machine and the loaded case, and runs the frame loop.

#include "core/BodyMask.h"
#include "core/CtaPhantom.h"
#include "core/EmptySpaceMap.h"
#include "core/FocusRegion.h"
#include "core/Volume.h"
#include "input/EvdevDevice.h"
#include "input/SdlInput.h"
#include "kiosk/KioskOptions.h"
#include "kiosk/Overlay.h"
#include "kiosk/ui/DeviceBinding.h"
#include "kiosk/ui/JoystickScript.h"
#include "kiosk/ui/SessionFile.h"
#include "kiosk/ui/UiMachine.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <SDL.h>

#include <atomic>
#include <filesystem>
#include <future>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

using ui::CaseTile;
using ui::DeviceBinding;
using ui::JoystickScriptStep;
using ui::ScreenLayout;
using ui::Session;
using ui::UiMachine;

// Set by SIGTERM / SIGINT: the loop ends after the frame, cleanly.
std::atomic<bool>& stopRequested();

// A case the kiosk can open: from the case library (src/io), or one of the
// built-in CTA phantoms (generated on demand, always there).
struct CaseEntry {
    CaseTile tile;
    std::optional<CtaPhantomSize> phantom;   // built in
    std::filesystem::path dir;               // library case folder
};

// What the loading thread hands the render thread: the volume, where to
// look first, and what takes a pass over the volume (its empty space ranges,
// the body mask, the value range the preset is chosen by), computed there
// too so the render thread (which only uploads them) keeps drawing the
// loading screen.
struct LoadedVolume {
    Volume volume;
    FocusRegion defaultFocus;
    EmptySpaceRanges emptySpace;
    // CT only (the mask's threshold is in HU); it stays here, beside the
    // volume, for as long as the case is open: the 3D view's renderer keeps
    // its texture by this address.
    std::optional<BodyMask> bodyMask;
    EmptySpaceRanges maskedEmptySpace;  // emptySpace less what bodyMask hides
    std::string preset;  // the case's (its importer's choice), else defaultPreset of modality and values
};

// The body mask, the default preset and the empty space (with and without
// what the mask hides) of a loaded volume
// of `modality` (phantoms: "CT"); on the loading thread.
Result<LoadedVolume> prepareVolume(Volume volume, const FocusRegion& focus, const std::string& modality,
                                   const std::string& casePreset = {});

std::vector<CaseEntry> builtInCases();

// How the log names a library case: "case #" and 8 hex digits of a hash of
// its folder name, the same in every run. The log (stderr, the journal)
// never carries patient names or IDs in clear text, nor library case names,
// which the radiographer who imports a case chooses and which are often a
// patient's name or number; the screen shows them, the log does not.
std::string caseAlias(const std::string& caseId);

// Durations counted in 1 % bins from 1 us to 100 s: the median of a run
// without keeping every frame's time (8 bytes a frame grew the kiosk by
// 20 MB a day of --timing).
class DurationHistogram {
public:
    void add(double ms);
    long count() const { return count_; }
    // The element floor(q n) of the sorted times, ms, within 1 %; 0 when empty.
    double quantile(double q) const;
    double median() const { return quantile(0.5); }
    double max() const { return maxMs_; }

private:
    static constexpr double kMinMs = 1e-3, kStep = 1.01;
    static constexpr int kBins = 1852;  // log(1e8) / log(1.01)
    std::vector<long> bins_ = std::vector<long>(kBins, 0);
    long count_ = 0;
    double maxMs_ = 0.0;
};

class Kiosk {
public:
    Kiosk(Options options, SDL_Window* window) : o_(std::move(options)), window_(window) {}
    int run();

private:
    Result<void> setUp();
    void startLoading(const std::string& id, bool forPlayback);
    void pollLoading();
    void handleCommands();
    void feed(const input::InputEvent& e, bool replayed);
    void frameInputs(std::int64_t nowUs);
    void driveJoystick(std::int64_t nowMs);
    void persist(std::int64_t nowUs, bool force);
    Result<void> renderPanes();
    void draw();
    void drawHeader(const ScreenLayout& l);
    void drawExplore(const ScreenLayout& l);
    void drawColourEditor(const Rect& r);
    void drawCaseSelect(const ScreenLayout& l);
    void drawCentred(const ScreenLayout& l, const std::string& title, const std::string& detail, double progress);
    Result<void> writeFrame(long frame);
    void writeStatus(long frame);
    std::string resourceLine(long frame);
    // Every line for the log goes through these two (see caseAlias).
    void logLine(const std::string& line) const;
    std::string redacted(std::string line) const;
    std::string logName(const std::string& caseId);  // an alias unless a built-in phantom; remembered for redacted()
    std::filesystem::path snapshotPath(const std::string& caseId) const { return o_.stateDir / "snapshots" / (caseId + ".view"); }

    Options o_;
    SDL_Window* window_;
    int width_ = 0, height_ = 0;
    render::GlInfo gl_;
    std::optional<Overlay> overlay_;
    std::optional<render::VolumeRenderer> volumeRenderer_;
    std::optional<render::SliceRenderer> sliceRenderer_;
    std::vector<CaseEntry> cases_ = builtInCases();
    UiMachine machine_;
    DeviceBinding binding_;
    input::SdlInput sdlInput_;
    std::optional<input::SpaceMouseHub> hub_;
    std::optional<input::EvdevReplay> evdevReplay_;
    std::vector<std::string> log_;
    std::vector<std::string> caseNamesSeen_;  // case ids met outside the library (resume, command line, sessions)

    // Loading runs on a worker thread; the GPU upload on this one.
    std::future<Result<LoadedVolume>> loading_;
    std::string loadingId_;
    bool loadingForPlayback_ = false;
    std::int64_t loadStartUs_ = 0;
    std::optional<LoadedVolume> loaded_;
    std::optional<render::GpuVolume> gpu_;
    std::optional<std::string> pendingView_;  // to apply when the case is loaded

    std::map<int, render::RenderTarget> targets_;
    std::map<int, std::string> renderedKey_;

    std::optional<Session> recording_;
    std::optional<Session> playing_;
    std::size_t playCursor_ = 0;
    bool playStarted_ = false;

    std::vector<JoystickScriptStep> script_;
    std::size_t scriptCursor_ = 0;
    int virtualIndex_ = -1;
    SDL_Joystick* virtualStick_ = nullptr;

    std::string persistedText_;
    std::string persistError_;  // the last failed write, logged once
    std::int64_t lastPersistUs_ = 0;
    std::string notice_;
    std::int64_t noticeUntilUs_ = 0;
    std::int64_t nowUs_ = 0;
    // --timing: per frame the work time, and for frames that consumed
    // input the time from the input's arrival to the end of the swap.
    std::optional<std::int64_t> inputArrivalUs_;  // steady clock
    // --timing: every frame showing the case, the frames with new input
    // (the frame pacing a moving user sees) and their input-to-swap latency.
    DurationHistogram frameMs_, inputFrameMs_, latencyMs_;
};

} // namespace volfocus::kiosk
