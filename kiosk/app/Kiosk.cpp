#include "kiosk/app/Kiosk.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"
#include "kiosk/StatusFile.h"
#include "kiosk/SystemdNotify.h"
#include "kiosk/app/ResourceReport.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/SceneText.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <malloc.h>

namespace volfocus::kiosk {

namespace fs = std::filesystem;
using namespace volfocus::ui;

std::atomic<bool>& stopRequested() {
    static std::atomic<bool> flag{false};
    return flag;
}

Kiosk::Kiosk(Options options, SDL_Window* window)
    : o_(std::move(options)), window_(window), redactor_(builtInCaseIds()), recorder_(o_.record), store_(o_.stateDir),
      watchdog_(std::getenv("WATCHDOG_USEC"), notifySystemd) {}

void Kiosk::logLine(const std::string& line) const {
    std::fprintf(stderr, "volfocus-kiosk: %s\n", redactor_.redact(line).c_str());
}

void Kiosk::showNotice(std::string text) { notice_.show(std::move(text), clock_.nowUs()); }

Result<void> Kiosk::setUp() {
    SDL_GL_GetDrawableSize(window_, &width_, &height_);
    auto painter = UiPainter::create(kiosk::kDefaultFont, kiosk::kDefaultBoldFont);
    if (!painter) return painter.error();
    screens_.emplace(std::move(painter.value()));
    auto shown = ShownCase::create();
    if (!shown) return shown.error();
    shown_.emplace(std::move(shown.value()));
    library_.watch(io::caseLibraryPath(o_.cases), clock_.nowUs(), log_);
    machine_ = UiMachine({}, width_, height_);
    refreshCases();
    if (auto r = inputs_.open(o_, clock_.nowUs()); !r) return r;
    if (!o_.play.empty()) {
        auto session = readSession(o_.play);
        if (!session) return session.error();
        player_.emplace(std::move(session.value()));
        machine_.setReplayedUiVersion(player_->session().uiVersion);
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

void Kiosk::refreshCases() {
    auto tiles = library_.refresh(machine_.cases(), redactor_, log_);
    if (!tiles) return;
    UiEvent changed;
    changed.kind = EventKind::CasesChanged;
    changed.cases = std::move(*tiles);
    machine_.handle(changed);
}

void Kiosk::pollLibrary() {
    if (library_.poll(clock_.nowUs())) refreshCases();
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
    shown_->loader().start(library_.cases(), id, io::caseLibraryPath(o_.cases), forPlayback, clock_.nowUs());
}

void Kiosk::pollLoading() {
    // Headless runs are deterministic: they wait for the load in one frame.
    CaseLoader& loader = shown_->loader();
    auto result = loader.take(!o_.framesOut.empty());
    if (!result) return;
    if (machine_.state() != State::Loading) return;  // cancelled meanwhile
    if (auto shown = *result ? showLoaded(std::move(result->value())) : Result<void>(result->error()); !shown) {
        UiEvent failed;
        failed.kind = EventKind::LoadFailed;
        failed.text = shown.error().message;
        machine_.handle(failed);
        return;
    }
    if (loader.forPlayback() && player_) {
        UiEvent play;
        play.kind = EventKind::PlayRequested;
        machine_.handle(play);
        player_->start();
    }
    if (!player_) recorder_.begin(loader.caseId(), viewStateText(machine_.scene()));
}

// The upload to the GPU, the scene of the case's default look with the
// pending view applied, and the machine told.
Result<void> Kiosk::showLoaded(LoadedVolume volume) {
    if (auto r = shown_->upload(std::move(volume)); !r) return r;
    const LoadedVolume& opened = *shown_->loaded();
    const std::string& caseId = shown_->loader().caseId();
    Scene scene = makeScene(caseId, opened.volume.geometry(), opened.defaultFocus, caseLook(opened),
                            volumePaneAspect(width_, height_, Layout{}));
    if (pendingView_) {
        const std::string text = viewStateBody(*pendingView_);  // persisted or recorded
        // The view names its case; a wrong one goes to the log by alias too.
        if (const auto c = text.find("\ncase "); c != std::string::npos)
            (void)redactor_.nameOf(text.substr(c + 6, text.find('\n', c + 6) - c - 6));
        if (auto r = applyViewState(scene, text, "the saved view of " + redactor_.nameOf(caseId)); !r)
            log_.push_back(r.error().message);
        pendingView_.reset();
    }
    // Points on the 3D view are picked in these voxels, kept in place while shown.
    machine_.setVolumePicker(volumePicker(opened.volume, opened.bodyMask ? &*opened.bodyMask : nullptr));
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
            machine_.setVolumePicker({});
            sendPending_ = false;
            queued_.reset();
            machine_.setSendState({});
            shown_->close();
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
        case CommandKind::SendToPacs: requestSend(); break;
        default: break;
        }
    }
}

void Kiosk::requestSend() {
    const LoadedVolume* loaded = shown_->loaded();
    if (!loaded) return;
    const std::string alias = redactor_.nameOf(shown_->loader().caseId());
    auto refused = [&](const std::string& why, const std::string& logged) {
        showNotice(why);
        machine_.setSendState(why);
        log_.push_back(volfocus::format("Send to PACS: nothing written for {}: {}", alias, logged));
    };
    if (machine_.state() == State::Playback) {
        // A session played for teaching must not store the case's results
        // in the PACS again, under new UIDs.
        const std::string why = "A session played back sends nothing to the PACS.";
        refused(why, why);
    } else if (o_.outbox.empty()) {
        const std::string why = "No outbox: the kiosk was started without --outbox, so nothing is sent.";
        refused(why, why);
    } else if (auto ok = checkSendable(loaded->source ? &*loaded->source : nullptr); !ok) {
        // The sentence names the source (a .vol's path): the log says less.
        refused(ok.error().message, "its case comes from no DICOM study.");
    } else {
        sendPending_ = true;
        showNotice("Queuing the view for the PACS once it is at full quality.");
    }
}

// The frame just drawn, before its swap (after it the back buffer's content
// is undefined): what the surgeon sees, less the toolbar below it.
void Kiosk::sendDrawnView() {
    sendPending_ = false;
    const LoadedVolume* loaded = shown_->loaded();
    if (!loaded || !loaded->source) return;
    const int shownRows = std::clamp(static_cast<int>(machine_.layout().toolbar.y), 1, height_);
    Image image = Image::blank(width_, shownRows, 4);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    // GL's rows go bottom up: the toolbar's are the first height - shownRows.
    glReadPixels(0, height_ - shownRows, width_, shownRows, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    Image picture = Image::blank(width_, shownRows, 4);
    for (int y = 0; y < shownRows; ++y)
        std::copy(image.row(shownRows - 1 - y), image.row(shownRows - 1 - y) + image.rowBytes(), picture.row(y));
    auto queued = sendView(o_.outbox, &*loaded->source, std::move(picture), machine_.scene());
    if (!queued) {
        showNotice(queued.error().message);
        machine_.setSendState(queued.error().message);
        log_.push_back("Send to PACS: " + queued.error().message);
        return;
    }
    queued_ = std::move(*queued);
    showNotice(queuedNotice(*queued_));
    std::string names;
    for (const auto* list : {&queued_->captures, &queued_->reports})
        for (const std::string& name : *list) names += " " + name;
    log_.push_back(volfocus::format("Send to PACS: queued{} in {}.", names, o_.outbox.string()));
    pollSendState();
}

void Kiosk::pollSendState() {
    if (queued_) machine_.setSendState(sendState(*queued_));
}

void Kiosk::feed(const input::InputEvent& e, bool replayed) {
    if (!replayed) recorder_.input(e, machine_.state());
    std::vector<UiEvent> events;
    inputs_.bind(e, replayed, events);
    for (const auto& u : events) {
        machine_.handle(u);
        handleCommands();
    }
}

void Kiosk::frameInputs() {
    const FrameInputs in = inputs_.poll(clock_.nowUs(), clock_.timing(), log_);
    frameTookInput_ = !in.events.empty();
    if (in.quit) stopRequested() = true;
    if (in.resized) {
        SDL_GL_GetDrawableSize(window_, &width_, &height_);
        machine_.resize(width_, height_);
    }
    for (const auto& e : in.events) {
        if (e.type == input::InputType::DeviceAdded || e.type == input::InputType::DeviceRemoved)
            showNotice(volfocus::format("{} {} {}.", input::toString(e.device), e.deviceId,
                                        e.type == input::InputType::DeviceAdded ? "connected" : "disconnected"));
        feed(e, false);
    }
}

bool Kiosk::start() {
    clock_.start(!o_.framesOut.empty());
    if (auto r = setUp(); !r) {
        logLine(r.error().message);
        return false;
    }
    // Headless frames are the same on any machine: the fixed interactive
    // level, and the full-quality picture in the frame after the motion.
    if (clock_.fixed() || o_.oneShot) {
        const int rows = clock_.fixed() && o_.refineRows > 0 ? o_.refineRows : std::numeric_limits<int>::max();
        shown_->panes().setPacing({.adaptive = false, .budget = {.rowsPerFrame = rows}, .inputWaiting = {}});
    } else {
        shown_->panes().setPacing({.adaptive = true, .budget = {}, .inputWaiting = [this] {
                                       return frameTookInput_ || inputs_.waiting(clock_.runningUs());
                                   }});
    }
    if (clock_.fixed()) {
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

// The frame clock: live, or the recorded ticks when playing.
void Kiosk::advanceUi() {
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
            if (clock_.fixed() && o_.frames < 0) stopRequested() = true;  // headless playback ends with the session
        }
    } else {
        const std::int64_t dtUs = clock_.dtUs();
        UiEvent t;
        t.kind = EventKind::Tick;
        t.dt = static_cast<double>(dtUs) * 1e-6;
        machine_.handle(t);
        handleCommands();
        recorder_.tick(dtUs, machine_.state());
    }
}

void Kiosk::hangIfAsked(long frame) {
    if (o_.debugHangAfterSeconds < 0.0 || static_cast<double>(clock_.runningUs()) * 1e-6 < o_.debugHangAfterSeconds)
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
    const LoadedVolume* loaded = shown_->loaded();
    const CaseLoader& loader = shown_->loader();
    // The capture is the finished full-quality picture: the press itself
    // restarted the refinement (any input does), so the send waits for it.
    // Its frame has no notice over the panes: the record shows the view.
    const bool capture = sendPending_ && !shown_->panes().refining();
    const ScreenFrame frame{.width = width_,
                            .height = height_,
                            .notice = capture ? nullptr : notice_.showing(clock_.nowUs()),
                            .shownCase = loaded ? &loaded->tile : nullptr,
                            .loadingCase = loader.caseId(),
                            .loadingSeconds = static_cast<double>(clock_.nowUs() - loader.startUs()) * 1e-6};
    screens_->draw(machine_, shown_->panes(), frame);
    if (capture) sendDrawnView();
    SDL_GL_SwapWindow(window_);
}

bool Kiosk::housekeeping(long frame) {
    if (clock_.fixed()) {
        if (auto r = writeFrame(o_.framesOut, frame, width_, height_); !r) {
            logLine(r.error().message);
            return false;
        }
    }
    if (!o_.status.empty()) (void)writeFileAtomically(o_.status, statusText(frame, machine_));
    if (machine_.state() == State::Explore || machine_.state() == State::Playback)
        if (auto failed = store_.persist(machine_.scene(), clock_.nowUs(), false)) log_.push_back(*failed);
    watchdog_.frameDone(steadyUs());
    // Every 30 s at 30 Hz the pages malloc holds free go back to the
    // system. Mesa's llvmpipe allocates and frees in the main heap from its
    // rasterizer threads; its top then only rises, in rare steps (in the
    // soak: +2.4 MB over 235,000 frames with the bytes in use flat,
    // --resource-report's "in use of ... held"). The walk costs a few
    // milliseconds; a leak (bytes in use) still shows.
    if ((frame + 1) % 900 == 0) malloc_trim(0);
    if (o_.resourceReport > 0 && (frame + 1) % o_.resourceReport == 0)
        log_.push_back(resourceReport(frame + 1, screens_ ? screens_->cachedTexts() : 0));
    for (const auto& line : log_) logLine(line);
    log_.clear();
    return true;
}

void Kiosk::finish(long framesRun) {
    watchdog_.stopping();
    if (o_.resourceReport > 0 && framesRun % o_.resourceReport != 0)
        logLine(resourceReport(framesRun, screens_ ? screens_->cachedTexts() : 0));
    if (machine_.state() == State::Explore || machine_.state() == State::Playback)
        if (auto failed = store_.persist(machine_.scene(), clock_.nowUs(), true)) log_.push_back(*failed);
    if (auto w = recorder_.finish(); !w) logLine(w.error().message);
    if (!o_.framesOut.empty()) std::printf("Frames written to %s\n", o_.framesOut.string().c_str());
    if (o_.timing) std::printf("%s", clock_.timing().summary(width_, height_, shown_->gl().renderer).c_str());
}

int Kiosk::run() {
    if (!start()) return 1;
    long framesRun = 0;
    for (long frame = 0; !stopRequested(); ++frame) {
        framesRun = frame + 1;
        const std::int64_t frameStartUs = steadyUs();
        const bool refining = shown_->panes().refining().has_value();
        clock_.beginFrame(frame);
        frameInputs();
        pollLoading();
        pollLibrary();
        handleCommands();
        advanceUi();
        // The sender's progress, read off the outbox while its mode shows it.
        if (machine_.mode() == Mode::Send) pollSendState();
        hangIfAsked(frame);
        if (auto r = shown_->uploadGradientSlab(); !r) log_.push_back(r.error().message);
        if (auto r = shown_->renderPanes(machine_); !r) {
            logLine(r.error().message);
            return 1;
        }
        present();
        if (o_.timing && (machine_.state() == State::Explore || machine_.state() == State::Playback)) {
            glFinish();
            clock_.timing().frameShown(frameStartUs, steadyUs(), refining);
            if (const auto ms = shown_->panes().takeRefinedMs()) clock_.timing().refined(*ms);
        }
        if (!housekeeping(frame)) return 1;
        if (o_.frames > 0 && frame + 1 >= o_.frames) break;
    }
    finish(framesRun);
    return 0;
}

}  // namespace volfocus::kiosk
