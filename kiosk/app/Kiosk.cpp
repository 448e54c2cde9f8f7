#include "kiosk/app/Kiosk.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"
#include "kiosk/StatusFile.h"
#include "kiosk/SystemdNotify.h"
#include "kiosk/app/ResourceReport.h"
#include "kiosk/ui/SceneText.h"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <malloc.h>

namespace volfocus::kiosk {

namespace fs = std::filesystem;
using namespace volfocus::ui;

std::atomic<bool>& stopRequested() {
    static std::atomic<bool> flag{false};
    return flag;
}

namespace {
std::int64_t steadyUs() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

Kiosk::Kiosk(Options options, SDL_Window* window)
    : o_(std::move(options)), window_(window), redactor_(builtInCaseIds()), recorder_(o_.record), store_(o_.stateDir),
      watchdog_(std::getenv("WATCHDOG_USEC"), notifySystemd) {}

void Kiosk::logLine(const std::string& line) const {
    std::fprintf(stderr, "volfocus-kiosk: %s\n", redactor_.redact(line).c_str());
}

void Kiosk::showNotice(std::string text) {
    notice_ = std::move(text);
    noticeUntilUs_ = nowUs_ + 3'000'000;
}

Result<void> Kiosk::setUp() {
    SDL_GL_GetDrawableSize(window_, &width_, &height_);
    auto str = [](GLenum e) {
        const auto* s = glGetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();  // GL returns GLubyte*
    };
    gl_.vendor = str(GL_VENDOR);
    gl_.renderer = str(GL_RENDERER);
    gl_.version = str(GL_VERSION);
    gl_.extensions = str(GL_EXTENSIONS);
    auto painter = UiPainter::create(kiosk::kDefaultFont, kiosk::kDefaultBoldFont);
    if (!painter) return painter.error();
    painter_.emplace(std::move(painter.value()));
    auto vr = render::VolumeRenderer::create();
    if (!vr) return vr.error();
    volumeRenderer_.emplace(std::move(vr.value()));
    auto sr = render::SliceRenderer::create();
    if (!sr) return sr.error();
    sliceRenderer_.emplace(std::move(sr.value()));
    library_ = caseLibraryPath(o_.cases);
    // Watched before it is listed: a case renamed in meanwhile is listed again.
    watcher_.emplace(library_, nowUs_);
    if (!watcher_->problem().empty()) log_.push_back(watcher_->problem());
    machine_ = UiMachine({}, width_, height_);
    refreshCases();
    if (o_.evdev) hub_.emplace("/dev/input", true);
    if (!o_.evdevReplay.empty()) {
        auto rec = input::readEvdevRecording(o_.evdevReplay);
        if (!rec) return rec.error();
        evdevReplay_.emplace(std::move(rec.value()), 100, nowUs_);
    }
    if (!o_.joystickScript.empty()) {
        auto script = readJoystickScript(o_.joystickScript);
        if (!script) return script.error();
        joystick_.setScript(std::move(script.value()));
    }
    if (!o_.play.empty()) {
        auto session = readSession(o_.play);
        if (!session) return session.error();
        player_.emplace(std::move(session.value()));
        pendingView_ = player_->session().initialView;
        startLoading(player_->session().caseId, true);
    } else if (!o_.openCase.empty()) {
        startLoading(o_.openCase, false);
    } else if (auto resume = store_.resumePoint()) {
        // Resume where the kiosk was (crash, power cut).
        pendingView_ = resume->text;
        startLoading(resume->caseId, false);
        log_.push_back(volfocus::format("Resuming {} from {}.", redactor_.nameOf(resume->caseId),
                                        store_.viewStateFile().string()));
    }
    return success();
}

void Kiosk::startLoading(const std::string& id, bool forPlayback) {
    (void)redactor_.nameOf(id);  // hidden from the log from now on
    // A case asked for by the app (command line, resume) enters Loading
    // through the machine's own transition; a case it cannot find then
    // fails there and shows the error screen, which leads back.
    if (machine_.state() == State::CaseSelect) {
        UiEvent open;
        open.kind = EventKind::OpenRequested;
        open.text = id;
        machine_.handle(open);
    }
    loader_.start(cases_, id, caseLibraryPath(o_.cases), forPlayback, nowUs_);
}

void Kiosk::pollLoading() {
    // Headless runs are deterministic: they wait for the load in one frame.
    auto result = loader_.take(!o_.framesOut.empty());
    if (!result) return;
    if (machine_.state() != State::Loading) return;  // cancelled meanwhile
    if (auto shown = *result ? showLoaded(std::move(result->value())) : Result<void>(result->error()); !shown) {
        UiEvent failed;
        failed.kind = EventKind::LoadFailed;
        failed.text = shown.error().message;
        machine_.handle(failed);
        return;
    }
    if (loader_.forPlayback() && player_) {
        UiEvent play;
        play.kind = EventKind::PlayRequested;
        machine_.handle(play);
        player_->start();
    }
    if (!player_) recorder_.begin(loader_.caseId(), viewStateText(machine_.scene()));
}

// The upload to the GPU, the scene of the case's default look with the
// pending view applied, and the machine told.
Result<void> Kiosk::showLoaded(LoadedVolume volume) {
    loaded_.emplace(std::move(volume));
    gpu_.reset();
    auto gpu = render::GpuVolume::create(gl_, loaded_->volume, std::move(loaded_->emptySpace));
    if (!gpu) return Error{volfocus::format("Case {} cannot be shown: {}", loader_.caseId(), gpu.error().message)};
    if (loaded_->bodyMask) {
        if (auto r = gpu->prepareBodyMask(*loaded_->bodyMask, std::move(loaded_->maskedEmptySpace)); !r)
            return Error{volfocus::format("Case {} cannot be shown: {}", loader_.caseId(), r.error().message)};
    }
    gpu_.emplace(std::move(gpu.value()));
    Scene scene = makeScene(loader_.caseId(), loaded_->volume.geometry(), loaded_->defaultFocus, caseLook(*loaded_),
                            volumePaneAspect(width_, height_, Layout{}));
    if (pendingView_) {
        const std::string text = viewStateBody(*pendingView_);  // persisted or recorded
        // The view names its case; a wrong one goes to the log by alias too.
        if (const auto c = text.find("\ncase "); c != std::string::npos)
            (void)redactor_.nameOf(text.substr(c + 6, text.find('\n', c + 6) - c - 6));
        if (auto r = applyViewState(scene, text, "the saved view of " + redactor_.nameOf(loader_.caseId())); !r)
            log_.push_back(r.error().message);
        pendingView_.reset();
    }
    panes_.clear();
    UiEvent loaded;
    loaded.kind = EventKind::CaseLoaded;
    loaded.scene = scene;
    machine_.handle(loaded);
    return success();
}

void Kiosk::handleCommands() {
    for (const auto& c : machine_.takeCommands()) {
        switch (c.kind) {
        case CommandKind::OpenCase: startLoading(c.text, c.index == 1); break;
        case CommandKind::CloseCase:
            (void)recorder_.finish();
            gpu_.reset();
            loaded_.reset();
            loader_.cancel();
            store_.forget();
            break;
        case CommandKind::SaveSnapshot:
            if (!store_.enabled()) {
                showNotice("No state directory: the snapshot cannot be saved.");
            } else {
                auto w = store_.saveSnapshot(c.text, machine_.scene());
                showNotice(w ? "Snapshot saved." : w.error().message);
            }
            break;
        case CommandKind::RestoreSnapshot: {
            auto text = store_.readSnapshot(c.text);
            Scene s = machine_.scene();
            if (!text) showNotice("No snapshot saved for this case yet.");
            else if (auto r = applyViewState(s, *text, store_.snapshotFile(c.text).string()); !r)
                showNotice(r.error().message);
            else {
                machine_.scene() = s;
                machine_.resize(width_, height_);
                showNotice("Snapshot restored.");
            }
            break;
        }
        case CommandKind::ShowNotice: showNotice(c.text); break;
        default: break;
        }
    }
}

void Kiosk::feed(const input::InputEvent& e, bool replayed) {
    if (!replayed) recorder_.input(e, machine_.state());
    std::vector<UiEvent> events;
    binding_.translate(e, replayed, events);
    for (const auto& u : events) {
        machine_.handle(u);
        handleCommands();
    }
}

void Kiosk::frameInputs(std::int64_t nowUs) {
    std::vector<input::InputEvent> events;
    const std::int64_t pollUs = steadyUs();
    SDL_PumpEvents();
    SDL_Event ev;
    while (SDL_PollEvent(&ev)) {
        if (ev.type == SDL_QUIT) stopRequested() = true;
        if (ev.type == SDL_WINDOWEVENT && ev.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
            SDL_GL_GetDrawableSize(window_, &width_, &height_);
            machine_.resize(width_, height_);
        }
        sdlInput_.translate(ev, nowUs, events, log_);
    }
    // SDL events are stamped when they are taken from the queue (a lower
    // bound of their latency); evdev events carry the kernel's
    // CLOCK_MONOTONIC time, which the hub's axis timeouts are measured on.
    if (!events.empty()) timing_.inputArrived(pollUs);
    const std::size_t sdlCount = events.size();
    if (hub_) hub_->poll(steadyUs(), events, log_);
    for (std::size_t i = sdlCount; i < events.size(); ++i) timing_.inputArrived(events[i].timeUs);
    if (evdevReplay_) {
        const std::size_t before = events.size();
        evdevReplay_->poll(nowUs, events);
        if (events.size() > before) timing_.inputArrived(pollUs);
    }
    for (const auto& e : events) {
        if (e.type == input::InputType::DeviceAdded || e.type == input::InputType::DeviceRemoved)
            showNotice(volfocus::format("{} {} {}.", input::toString(e.device), e.deviceId,
                                        e.type == input::InputType::DeviceAdded ? "connected" : "disconnected"));
        feed(e, false);
    }
}

bool Kiosk::start() {
    fixedClock_ = !o_.framesOut.empty();
    startUs_ = steadyUs();
    nowUs_ = 0;
    if (auto r = setUp(); !r) {
        logLine(r.error().message);
        return false;
    }
    if (fixedClock_) {
        std::error_code ec;
        fs::create_directories(o_.framesOut, ec);
        if (ec) {
            std::fprintf(stderr, "volfocus-kiosk: cannot create %s: %s.\n", o_.framesOut.string().c_str(),
                         ec.message().c_str());
            return false;
        }
    }
    return true;
}

void Kiosk::readClock(long frame) {
    constexpr std::int64_t kFrameUs = 33'333;
    timing_.beginFrame();
    nowUs_ = fixedClock_ ? frame * kFrameUs : steadyUs() - startUs_;
}

// The frame clock: live, or the recorded ticks when playing.
void Kiosk::advanceUi(long frame) {
    // A live press or click took over from the playback.
    if (player_ && player_->started() && machine_.state() != State::Playback) player_->stop();
    if (player_ && player_->started()) {
        for (const SessionLine& l : player_->nextFrame()) {
            if (l.tick) machine_.handle(SessionPlayer::tickEvent(l));
            else feed(l.event, true);
            handleCommands();
        }
        if (player_->finished()) {
            UiEvent finished;
            finished.kind = EventKind::PlaybackFinished;
            machine_.handle(finished);
            player_->stop();
            if (fixedClock_ && o_.frames < 0) stopRequested() = true;  // headless playback ends with the session
        }
    } else {
        const std::int64_t dtUs = frame == 0 ? 0 : nowUs_ - lastTickUs_;
        UiEvent t;
        t.kind = EventKind::Tick;
        t.dt = static_cast<double>(dtUs) * 1e-6;
        machine_.handle(t);
        handleCommands();
        recorder_.tick(dtUs, machine_.state());
    }
    lastTickUs_ = nowUs_;
}

void Kiosk::hangIfAsked(long frame) {
    if (o_.debugHangAfterSeconds < 0.0 || static_cast<double>(steadyUs() - startUs_) * 1e-6 < o_.debugHangAfterSeconds)
        return;
    // A frame that never ends, in the middle of the loop: no swap, no
    // watchdog ping, no reaction to SIGTERM (a driver stuck in the kernel
    // would not react either); only SIGKILL ends it.
    std::fprintf(stderr, "volfocus-kiosk: --debug-hang-after %g: frame %ld hangs now, on purpose.\n",
                 o_.debugHangAfterSeconds, frame);
    std::fflush(stderr);
    for (;;) pause();
}

void Kiosk::present() {
    draw();
    SDL_GL_SwapWindow(window_);
}

bool Kiosk::housekeeping(long frame) {
    if (fixedClock_) {
        if (auto r = writeFrame(frame); !r) {
            logLine(r.error().message);
            return false;
        }
    }
    if (!o_.status.empty()) (void)writeFileAtomically(o_.status, statusText(frame, machine_));
    if (machine_.state() == State::Explore || machine_.state() == State::Playback)
        if (auto failed = store_.persist(machine_.scene(), nowUs_, false)) log_.push_back(*failed);
    watchdog_.frameDone(steadyUs());
    // Every 30 s at 30 Hz the pages malloc holds free go back to the
    // system. Mesa's llvmpipe allocates and frees in the main heap from its
    // rasterizer threads; its top then only rises, in rare steps (in the
    // soak: +2.4 MB over 235,000 frames with the bytes in use flat,
    // --resource-report's "in use of ... held"). The walk costs a few
    // milliseconds; a leak (bytes in use) still shows.
    if ((frame + 1) % 900 == 0) malloc_trim(0);
    if (o_.resourceReport > 0 && (frame + 1) % o_.resourceReport == 0)
        log_.push_back(resourceReport(frame + 1, painter_ ? painter_->cachedTexts() : 0));
    for (const auto& line : log_) logLine(line);
    log_.clear();
    return true;
}

void Kiosk::finish(long framesRun) {
    watchdog_.stopping();
    if (o_.resourceReport > 0 && framesRun % o_.resourceReport != 0)
        logLine(resourceReport(framesRun, painter_ ? painter_->cachedTexts() : 0));
    if (machine_.state() == State::Explore || machine_.state() == State::Playback)
        if (auto failed = store_.persist(machine_.scene(), nowUs_, true)) log_.push_back(*failed);
    if (auto w = recorder_.finish(); !w) logLine(w.error().message);
    if (!o_.framesOut.empty()) std::printf("Frames written to %s\n", o_.framesOut.string().c_str());
    if (o_.timing) std::printf("%s", timing_.summary(width_, height_, gl_.renderer).c_str());
}

int Kiosk::run() {
    if (!start()) return 1;
    long framesRun = 0;
    for (long frame = 0; !stopRequested(); ++frame) {
        framesRun = frame + 1;
        const std::int64_t frameStartUs = steadyUs();
        readClock(frame);
        joystick_.drive(nowUs_ / 1000, log_);
        frameInputs(nowUs_);
        pollLoading();
        pollLibrary();
        handleCommands();
        advanceUi(frame);
        hangIfAsked(frame);
        if (gpu_) {
            if (auto r = panes_.render(*gpu_, *volumeRenderer_, *sliceRenderer_, machine_.scene(), machine_.layout(),
                                       machine_.moving(), loaded_->bodyMask ? &*loaded_->bodyMask : nullptr);
                !r) {
                logLine(r.error().message);
                return 1;
            }
        }
        present();
        if (o_.timing && (machine_.state() == State::Explore || machine_.state() == State::Playback)) {
            glFinish();
            timing_.frameShown(frameStartUs, steadyUs());
        }
        if (!housekeeping(frame)) return 1;
        if (o_.frames > 0 && frame + 1 >= o_.frames) break;
    }
    finish(framesRun);
    return 0;
}

}  // namespace volfocus::kiosk
