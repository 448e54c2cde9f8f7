// volfocus-kiosk: the fullscreen viewer. Thin: SDL2 window and GLES 3
// context, the main loop, and the glue between input/, kiosk/ui (the state
// machine and the Scene), src/render (the panes) and the overlays.
//
// Usage: volfocus-kiosk [options]
//   --windowed WxH         a window of that size instead of fullscreen
//   --case ID              open this case at start (phantom-tiny, phantom-small, phantom-full)
//   --state-dir DIR        persist the view (resume after a crash) and snapshots here
//   --record FILE          record the session of the opened case
//   --play FILE            play a recorded session
//   --frames-out DIR       write every frame as PNG (headless; fixed 30 Hz clock)
//   --frames N             stop after N frames
//   --joystick-script FILE drive a virtual SDL joystick (tests)
//   --evdev-replay FILE    replay a recorded 3D-mouse stream (tests, demos)
//   --no-evdev             do not look for 3D mice in /dev/input
//   --kiosk                production mode: refuses to run as root
//   --allow-root           ... unless this is given (desks, tests)
//   --status FILE          write the machine state and scene after every frame (tests)
//   --timing               print frame time and input-to-swap latency medians at exit

#include "core/AtomicFile.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "input/EvdevDevice.h"
#include "input/SdlInput.h"
#include "io/PngImage.h"
#include "kiosk/Overlay.h"
#include "kiosk/SystemdNotify.h"
#include "kiosk/ui/DeviceBinding.h"
#include "kiosk/ui/JoystickScript.h"
#include "kiosk/ui/SceneText.h"
#include "kiosk/ui/SessionFile.h"
#include "kiosk/ui/UiMachine.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/SceneSetup.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <SDL.h>
#include <SDL_ttf.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <future>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace volfocus;
using namespace volfocus::ui;
using kiosk::Align;
using kiosk::Overlay;

namespace {

std::atomic<bool> gStop{false};
void onSignal(int) { gStop = true; }

struct Options {
    bool fullscreen = true;
    int width = 1280, height = 720;
    std::string openCase;
    fs::path stateDir;
    fs::path record, play, framesOut, joystickScript, evdevReplay, status;
    bool evdev = true;
    bool kioskMode = false, allowRoot = false, timing = false;
    long frames = -1;
};

std::optional<Options> parseOptions(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::optional<std::string> {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "volfocus-kiosk: %s needs a value.\n", a.c_str());
                return std::nullopt;
            }
            return std::string(argv[++i]);
        };
        std::optional<std::string> v;
        if (a == "--windowed") {
            if (!(v = value())) return std::nullopt;
            if (std::sscanf(v->c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 64 || o.height < 64 ||
                o.width > 16384 || o.height > 16384) {
                std::fprintf(stderr, "volfocus-kiosk: --windowed takes WIDTHxHEIGHT (64 to 16384), not \"%s\".\n",
                             v->c_str());
                return std::nullopt;
            }
            o.fullscreen = false;
        } else if (a == "--case") { if (!(v = value())) return std::nullopt; o.openCase = *v; }
        else if (a == "--state-dir") { if (!(v = value())) return std::nullopt; o.stateDir = *v; }
        else if (a == "--record") { if (!(v = value())) return std::nullopt; o.record = *v; }
        else if (a == "--play") { if (!(v = value())) return std::nullopt; o.play = *v; }
        else if (a == "--frames-out") { if (!(v = value())) return std::nullopt; o.framesOut = *v; }
        else if (a == "--joystick-script") { if (!(v = value())) return std::nullopt; o.joystickScript = *v; }
        else if (a == "--evdev-replay") { if (!(v = value())) return std::nullopt; o.evdevReplay = *v; }
        else if (a == "--status") { if (!(v = value())) return std::nullopt; o.status = *v; }
        else if (a == "--frames") {
            if (!(v = value())) return std::nullopt;
            o.frames = std::strtol(v->c_str(), nullptr, 10);
            if (o.frames <= 0) {
                std::fprintf(stderr, "volfocus-kiosk: --frames takes a positive count, not \"%s\".\n", v->c_str());
                return std::nullopt;
            }
        } else if (a == "--no-evdev") o.evdev = false;
        else if (a == "--kiosk") o.kioskMode = true;
        else if (a == "--timing") o.timing = true;
        else if (a == "--allow-root") o.allowRoot = true;
        else {
            std::fprintf(stderr, "volfocus-kiosk: unknown option \"%s\" (see the comment at the top of KioskMain.cpp).\n",
                         a.c_str());
            return std::nullopt;
        }
    }
    return o;
}

// The built-in cases until the case library (src/io) lands: the CTA phantom.
struct CaseEntry {
    CaseTile tile;
    CtaPhantomSize size;
};

std::vector<CaseEntry> builtInCases() {
    std::vector<CaseEntry> cases;
    for (auto [id, size, description] :
         {std::tuple{"phantom-small", CtaPhantomSize::Small, "CTA head phantom 128x128x96"},
          std::tuple{"phantom-full", CtaPhantomSize::Full, "CTA head phantom 512x512x183"},
          std::tuple{"phantom-tiny", CtaPhantomSize::Tiny, "CTA head phantom 64x64x48"}}) {
        CaseTile t{id, "PHANTOM^CTA", "VF-PH-0001", "20260101", description, false, "", false};
        cases.push_back({t, size});
    }
    return cases;
}

std::string prettyDate(const std::string& d) {
    return d.size() == 8 ? d.substr(0, 4) + "-" + d.substr(4, 2) + "-" + d.substr(6, 2) : d;
}

std::int64_t steadyUs() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

const glm::vec4 kWhite{1, 1, 1, 1}, kGrey{0.7f, 0.7f, 0.7f, 1}, kYellow{1, 0.85f, 0.1f, 1}, kRed{1, 0.2f, 0.15f, 1},
    kCyan{0.2f, 0.8f, 1, 0.8f}, kBar{0.08f, 0.09f, 0.11f, 0.92f}, kButton{0.2f, 0.22f, 0.26f, 1},
    kActive{0.1f, 0.45f, 0.85f, 1};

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
    fs::path snapshotPath(const std::string& caseId) const { return o_.stateDir / "snapshots" / (caseId + ".view"); }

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

    // Loading runs on a worker thread; the GPU upload on this one.
    std::future<Result<CtaPhantom>> loading_;
    std::string loadingId_;
    bool loadingForPlayback_ = false;
    std::int64_t loadStartUs_ = 0;
    std::optional<CtaPhantom> phantom_;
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
    std::int64_t lastPersistUs_ = 0;
    std::string notice_;
    std::int64_t noticeUntilUs_ = 0;
    std::int64_t nowUs_ = 0;
    // --timing: per frame the work time, and for frames that consumed
    // input the time from the input's arrival to the end of the swap.
    std::optional<std::int64_t> inputArrivalUs_;  // steady clock
    std::vector<double> frameMs_, latencyMs_;
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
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
    auto overlay = Overlay::create(kiosk::kDefaultFont, kiosk::kDefaultBoldFont);
    if (!overlay) return overlay.error();
    overlay_.emplace(std::move(overlay.value()));
    auto vr = render::VolumeRenderer::create();
    if (!vr) return vr.error();
    volumeRenderer_.emplace(std::move(vr.value()));
    auto sr = render::SliceRenderer::create();
    if (!sr) return sr.error();
    sliceRenderer_.emplace(std::move(sr.value()));
    std::vector<CaseTile> tiles;
    for (const auto& c : cases_) tiles.push_back(c.tile);
    machine_ = UiMachine(tiles, width_, height_);
    if (o_.evdev) hub_.emplace("/dev/input", true);
    if (!o_.evdevReplay.empty()) {
        auto rec = input::readEvdevRecording(o_.evdevReplay);
        if (!rec) return rec.error();
        evdevReplay_.emplace(std::move(rec.value()), 100, nowUs_);
    }
    if (!o_.joystickScript.empty()) {
        auto script = readJoystickScript(o_.joystickScript);
        if (!script) return script.error();
        script_ = std::move(script.value());
    }
    if (!o_.play.empty()) {
        auto session = readSession(o_.play);
        if (!session) return session.error();
        playing_ = std::move(session.value());
        pendingView_ = playing_->initialView;
        startLoading(playing_->caseId, true);
    } else if (!o_.openCase.empty()) {
        startLoading(o_.openCase, false);
    } else if (!o_.stateDir.empty()) {
        // Resume where the kiosk was (crash, power cut).
        auto text = readFile(o_.stateDir / "view-state.txt", 1 << 20);
        if (text) {
            const auto start = text->find("case ");
            const auto end = text->find('\n', start);
            if (start != std::string::npos && end != std::string::npos) {
                const std::string id = text->substr(start + 5, end - start - 5);
                pendingView_ = *text;
                startLoading(id, false);
                log_.push_back(volfocus::format("Resuming case {} from {}.", id, (o_.stateDir / "view-state.txt").string()));
            }
        }
    }
    return success();
}

void Kiosk::startLoading(const std::string& id, bool forPlayback) {
    const CaseEntry* entry = nullptr;
    for (const auto& c : cases_)
        if (c.tile.id == id) entry = &c;
    // The machine goes to Loading through its own transitions (OpenCase);
    // a case asked for on the command line is opened the same way.
    if (machine_.state() == State::CaseSelect) {
        for (std::size_t i = 0; i < cases_.size(); ++i) {
            if (cases_[i].tile.id != id) continue;
            UiEvent press, release;
            press.kind = EventKind::Press;
            press.role = Role::Primary;
            release.kind = EventKind::Release;
            release.role = Role::Primary;
            while (machine_.selectedCase() != static_cast<int>(i)) {
                UiEvent r;
                r.kind = EventKind::Rates;
                r.value.x = machine_.selectedCase() < static_cast<int>(i) ? 1.0 : -1.0;
                machine_.handle(r);
                UiEvent t;
                t.kind = EventKind::Tick;
                t.dt = 0.01;
                machine_.handle(t);
                r.value.x = 0;
                machine_.handle(r);
                machine_.handle(t);
            }
            machine_.handle(press);
            machine_.handle(release);
            machine_.takeCommands();
        }
    }
    loadingId_ = id;
    loadingForPlayback_ = forPlayback;
    loadStartUs_ = nowUs_;
    if (!entry) {
        std::promise<Result<CtaPhantom>> p;
        p.set_value(Error{volfocus::format("There is no case \"{}\"; the cases are phantom-small, phantom-full and "
                                           "phantom-tiny.",
                                           id)});
        loading_ = p.get_future();
        return;
    }
    const CtaPhantomParams params = ctaPhantomParams(entry->size);
    loading_ = std::async(std::launch::async, [params] { return makeCtaPhantom(params); });
}

void Kiosk::pollLoading() {
    if (!loading_.valid()) return;
    // Headless runs are deterministic: they wait for the load in one frame.
    if (o_.framesOut.empty() && loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    auto result = loading_.get();
    if (machine_.state() != State::Loading) return;  // cancelled meanwhile
    UiEvent e;
    if (!result) {
        e.kind = EventKind::LoadFailed;
        e.text = result.error().message;
        machine_.handle(e);
        return;
    }
    phantom_.emplace(std::move(result.value()));
    gpu_.reset();
    auto gpu = render::GpuVolume::create(gl_, phantom_->volume);
    if (!gpu) {
        e.kind = EventKind::LoadFailed;
        e.text = volfocus::format("Case {} cannot be shown: {}", loadingId_, gpu.error().message);
        machine_.handle(e);
        return;
    }
    gpu_.emplace(std::move(gpu.value()));
    Scene scene = makeScene(loadingId_, phantom_->volume.geometry(), phantom_->defaultFocus);
    if (pendingView_) {
        // A persisted or recorded view: the body after its first line(s).
        std::string text = *pendingView_;
        const auto at = text.find("volfocus-view 1");
        if (at != std::string::npos) text = text.substr(at);
        if (auto r = applyViewState(scene, text, "the saved view"); !r) log_.push_back(r.error().message);
        pendingView_.reset();
    }
    targets_.clear();
    renderedKey_.clear();
    e.kind = EventKind::CaseLoaded;
    e.scene = scene;
    machine_.handle(e);
    if (loadingForPlayback_ && playing_) {
        UiEvent play;
        play.kind = EventKind::PlayRequested;
        machine_.handle(play);
        playStarted_ = true;
    }
    if (!o_.record.empty() && !playing_) {
        recording_ = Session{loadingId_, viewStateText(machine_.scene()), {}};
    }
}

void Kiosk::handleCommands() {
    for (const auto& c : machine_.takeCommands()) {
        switch (c.kind) {
        case CommandKind::OpenCase: startLoading(c.text, c.index == 1); break;
        case CommandKind::CloseCase:
            if (recording_) (void)writeFileAtomically(o_.record, toText(*recording_));
            recording_.reset();
            gpu_.reset();
            phantom_.reset();
            loading_ = {};
            if (!o_.stateDir.empty()) {
                std::error_code ec;
                fs::remove(o_.stateDir / "view-state.txt", ec);
                persistedText_.clear();
            }
            break;
        case CommandKind::SaveSnapshot:
            if (o_.stateDir.empty()) {
                notice_ = "No state directory: the snapshot cannot be saved.";
            } else {
                std::error_code ec;
                fs::create_directories(snapshotPath(c.text).parent_path(), ec);
                auto w = writeFileAtomically(snapshotPath(c.text), viewStateText(machine_.scene()));
                notice_ = w ? "Snapshot saved." : w.error().message;
            }
            noticeUntilUs_ = nowUs_ + 3'000'000;
            break;
        case CommandKind::RestoreSnapshot: {
            auto text = readFile(snapshotPath(c.text), 1 << 20);
            Scene s = machine_.scene();
            if (!text) notice_ = "No snapshot saved for this case yet.";
            else if (auto r = applyViewState(s, *text, snapshotPath(c.text).string()); !r) notice_ = r.error().message;
            else {
                machine_.scene() = s;
                machine_.resize(width_, height_);
                notice_ = "Snapshot restored.";
            }
            noticeUntilUs_ = nowUs_ + 3'000'000;
            break;
        }
        default: break;
        }
    }
}

void Kiosk::feed(const input::InputEvent& e, bool replayed) {
    if (recording_ && !replayed && machine_.state() == State::Explore) {
        SessionLine l;
        l.event = e;
        recording_->lines.push_back(l);
    }
    std::vector<UiEvent> events;
    binding_.translate(e, replayed, events);
    for (const auto& u : events) {
        machine_.handle(u);
        handleCommands();
    }
}

void Kiosk::driveJoystick(std::int64_t nowMs) {
    while (scriptCursor_ < script_.size() && script_[scriptCursor_].timeMs <= nowMs) {
        const auto& s = script_[scriptCursor_++];
        switch (s.kind) {
        case JoystickScriptStep::Kind::Attach:
            if (!virtualStick_) {
                virtualIndex_ = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_UNKNOWN, 2, 4, 0);
                virtualStick_ = virtualIndex_ >= 0 ? SDL_JoystickOpen(virtualIndex_) : nullptr;
                if (!virtualStick_) log_.push_back(volfocus::format("The virtual joystick fails: {}.", SDL_GetError()));
            }
            break;
        case JoystickScriptStep::Kind::Detach:
            if (virtualStick_) {
                const SDL_JoystickID id = SDL_JoystickInstanceID(virtualStick_);
                SDL_JoystickClose(virtualStick_);
                virtualStick_ = nullptr;
                for (int i = 0; i < SDL_NumJoysticks(); ++i)
                    if (SDL_JoystickGetDeviceInstanceID(i) == id) SDL_JoystickDetachVirtual(i);
            }
            break;
        case JoystickScriptStep::Kind::Axis:
            if (virtualStick_) SDL_JoystickSetVirtualAxis(virtualStick_, s.index, static_cast<Sint16>(s.value));
            break;
        case JoystickScriptStep::Kind::Button:
            if (virtualStick_) SDL_JoystickSetVirtualButton(virtualStick_, s.index, static_cast<Uint8>(s.value));
            break;
        }
    }
}

void Kiosk::frameInputs(std::int64_t nowUs) {
    std::vector<input::InputEvent> events;
    const std::int64_t pollUs = steadyUs();
    SDL_PumpEvents();
    SDL_Event ev;
    while (SDL_PollEvent(&ev)) {
        if (ev.type == SDL_QUIT) gStop = true;
        if (ev.type == SDL_WINDOWEVENT && ev.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
            SDL_GL_GetDrawableSize(window_, &width_, &height_);
            machine_.resize(width_, height_);
        }
        sdlInput_.translate(ev, nowUs, events, log_);
    }
    // SDL events are stamped when they are taken from the queue (a lower
    // bound of their latency); evdev events carry the kernel's
    // CLOCK_MONOTONIC time, which the hub's axis timeouts are measured on.
    if (!events.empty()) inputArrivalUs_ = pollUs;
    const std::size_t sdlCount = events.size();
    if (hub_) hub_->poll(steadyUs(), events, log_);
    for (std::size_t i = sdlCount; i < events.size(); ++i)
        inputArrivalUs_ = std::min(inputArrivalUs_.value_or(events[i].timeUs), events[i].timeUs);
    if (evdevReplay_) {
        const std::size_t before = events.size();
        evdevReplay_->poll(nowUs, events);
        if (events.size() > before) inputArrivalUs_ = std::min(inputArrivalUs_.value_or(pollUs), pollUs);
    }
    for (const auto& e : events) {
        if (e.type == input::InputType::DeviceAdded || e.type == input::InputType::DeviceRemoved) {
            notice_ = volfocus::format("{} {} {}.", input::toString(e.device), e.deviceId,
                                       e.type == input::InputType::DeviceAdded ? "connected" : "disconnected");
            noticeUntilUs_ = nowUs + 3'000'000;
        }
        feed(e, false);
    }
}

void Kiosk::persist(std::int64_t nowUs, bool force) {
    if (o_.stateDir.empty() || (machine_.state() != State::Explore && machine_.state() != State::Playback)) return;
    // Debounced: written when it changed and the last write is a second old,
    // so the file is at most a second behind the screen.
    if (!force && nowUs - lastPersistUs_ < 1'000'000) return;
    const std::string text = "volfocus-kiosk-state 1\ncase " + machine_.scene().caseId + "\n" +
                             viewStateText(machine_.scene());
    if (text == persistedText_) return;
    std::error_code ec;
    fs::create_directories(o_.stateDir, ec);
    if (auto w = writeFileAtomically(o_.stateDir / "view-state.txt", text); !w) {
        log_.push_back(w.error().message);
        return;
    }
    persistedText_ = text;
    lastPersistUs_ = nowUs;
}

bool anyEffect(const Scene& s) {
    return s.effects.mapping.kind != MappingKind::None || s.effects.attenuation.mode != AttenuationMode::Off ||
           s.effects.highlight.enabled;
}

Result<void> Kiosk::renderPanes() {
    if (!gpu_) return success();
    const Scene& scene = machine_.scene();
    const ScreenLayout& l = machine_.layout();
    const std::string sceneKey = viewStateText(scene);
    std::string sliceKey;
    {
        std::istringstream lines(sceneKey);
        for (std::string line; std::getline(lines, line);)
            if (line.rfind("camera ", 0) != 0 && line.rfind("attenuation ", 0) != 0 && line.rfind("render ", 0) != 0 &&
                line.rfind("crop ", 0) != 0)
                sliceKey += line + "\n";
    }
    std::optional<FocusContext> effects;
    if (anyEffect(scene)) {
        auto fc = render::focusContextForCamera(scene.geometry, scene.focus, scene.effects, scene.camera);
        if (!fc) return fc.error();
        effects = fc.value();
    }
    for (int p = 0; p < kPaneCount; ++p) {
        const auto& rect = l.panes[static_cast<std::size_t>(p)];
        if (!rect) continue;
        // While the user moves, the 3D view drops to the interactive level
        // (fewer pixels, larger step) and refines when input stops.
        const bool coarse = static_cast<Pane>(p) == Pane::Volume && machine_.moving();
        const render::QualityLevel quality =
            render::qualityLevel(coarse ? render::Quality::Interactive : render::Quality::Full);
        const int w = std::max(1, static_cast<int>(rect->w) / quality.pixelDivisor);
        const int h = std::max(1, static_cast<int>(rect->h) / quality.pixelDivisor);
        auto it = targets_.find(p);
        if (it == targets_.end() || it->second.width() != w || it->second.height() != h) {
            auto t = render::RenderTarget::create(w, h);
            if (!t) return t.error();
            targets_.erase(p);
            it = targets_.emplace(p, std::move(t.value())).first;
            renderedKey_.erase(p);
        }
        // Panes are re-rendered only when what they show changed; slices do
        // not depend on the camera (nor on attenuation, which follows it).
        const std::string key = volfocus::format("{}x{}\n", w, h) +
                                (static_cast<Pane>(p) == Pane::Volume ? sceneKey : sliceKey);
        if (renderedKey_[p] == key) continue;
        if (auto r = gpu_->setTransferFunction(scene.transfer); !r) return r;
        if (auto r = gpu_->setEffects(effects); !r) return r;
        if (static_cast<Pane>(p) == Pane::Volume) {
            VolumeRenderParams params;
            params.camera = scene.camera;
            params.transfer = scene.transfer;
            params.effects = effects;
            params.raycast.mode = scene.compositeMode;
            params.raycast.crop = scene.crop;
            params.raycast.stepVoxels = quality.stepVoxels;
            if (auto r = volumeRenderer_->render(*gpu_, params, it->second); !r) return r;
        } else {
            SliceRenderParams params;
            params.view = sliceView(scene, static_cast<Pane>(p));
            params.transfer = scene.transfer;
            params.effects = effects;
            if (auto r = sliceRenderer_->render(*gpu_, params, it->second); !r) return r;
        }
        renderedKey_[p] = key;
    }
    return success();
}

void Kiosk::drawHeader(const ScreenLayout& l) {
    Overlay& o = *overlay_;
    o.fill(l.header, kBar);
    const double px = l.textPx * 0.8, y = l.header.y + 0.5 * (l.header.h - px * 1.2);
    const State s = machine_.state();
    if (s == State::Explore || s == State::Playback) {
        const CaseTile* tile = nullptr;
        for (const auto& c : cases_)
            if (c.tile.id == machine_.scene().caseId) tile = &c.tile;
        if (tile) {
            o.text(volfocus::format("{}   ID {}   {}   {}", tile->patientName, tile->patientId, prettyDate(tile->studyDate),
                                    tile->description),
                   l.scale * 16, y, px, kWhite, Align::Left, true);
        }
        if (isDistorted(machine_.scene()))
            o.text("DISTORTED - NOT TO SCALE", l.width - l.scale * 16, y, px, kRed, Align::Right, true);
        else if (s == State::Playback)
            o.text("PLAYBACK", l.width - l.scale * 16, y, px, kYellow, Align::Right, true);
    } else {
        o.text("VolFocus", l.scale * 16, y, px, kWhite, Align::Left, true);
    }
}

void Kiosk::drawColourEditor(const Rect& pane) {
    // 7.2.5: separate colour (top) and opacity (bottom) ramps, each set by
    // window centre and width, shown over the volume view.
    Overlay& o = *overlay_;
    const ScreenLayout& l = machine_.layout();
    const Rect box{pane.x + 0.05 * pane.w, pane.y + pane.h - 0.3 * pane.h, 0.9 * pane.w, 0.28 * pane.h};
    o.fill(box, glm::vec4(0, 0, 0, 0.55f));
    const double huMin = -1024, huMax = 3071;
    const TransferFunction& tf = machine_.scene().transfer;
    for (int ramp = 0; ramp < 2; ++ramp) {
        const WindowRamp& r = ramp == 0 ? tf.colour : tf.opacity;
        const Rect bar{box.x + 0.04 * box.w, box.y + box.h * (0.12 + 0.45 * ramp), 0.92 * box.w, box.h * 0.25};
        const int n = 96;
        for (int i = 0; i < n; ++i) {
            const double hu = huMin + (huMax - huMin) * (i + 0.5) / n;
            const float v = static_cast<float>(rampValue(r, hu));
            const glm::vec4 c = ramp == 0 ? glm::vec4(v, v, v, 1) : glm::vec4(1, 1, 1, v);
            const Rect cell{bar.x + bar.w * i / n, bar.y, bar.w / n + 1, bar.h};
            if (ramp == 1) {
                // The usual checkerboard under transparency (fig. 7.15).
                const glm::vec4 light(0.45f, 0.45f, 0.45f, 1), dark(0.2f, 0.2f, 0.2f, 1);
                o.fill({cell.x, cell.y, cell.w, 0.5 * cell.h}, (i / 2) % 2 ? light : dark);
                o.fill({cell.x, cell.y + 0.5 * cell.h, cell.w, 0.5 * cell.h}, (i / 2) % 2 ? dark : light);
            }
            o.fill(cell, c);
        }
        auto xOf = [&](double hu) { return bar.x + bar.w * (hu - huMin) / (huMax - huMin); };
        const bool editing = machine_.windowRamp() == ramp;
        const glm::vec4 mark = editing ? kYellow : kGrey;
        o.line({xOf(r.centre), bar.y - 4}, {xOf(r.centre), bar.y + bar.h + 4}, mark, 3 * l.scale + 1);
        o.line({xOf(r.centre - 0.5 * r.width), bar.y}, {xOf(r.centre - 0.5 * r.width), bar.y + bar.h}, mark, l.scale + 1);
        o.line({xOf(r.centre + 0.5 * r.width), bar.y}, {xOf(r.centre + 0.5 * r.width), bar.y + bar.h}, mark, l.scale + 1);
        o.text(volfocus::format("{}  C {}  W {}", ramp == 0 ? "colour" : "opacity", std::round(r.centre),
                                std::round(r.width)),
               bar.x, bar.y + bar.h + 1, l.textPx * 0.55, mark);
    }
}

void Kiosk::drawExplore(const ScreenLayout& l) {
    Overlay& o = *overlay_;
    const Scene& scene = machine_.scene();
    const double px = l.textPx * 0.7;
    for (int p = 0; p < kPaneCount; ++p) {
        const auto& rect = l.panes[static_cast<std::size_t>(p)];
        if (!rect) continue;
        const Pane pane = static_cast<Pane>(p);
        auto it = targets_.find(p);
        if (it != targets_.end()) {
            // The pane's framebuffer, blitted into the window (GL's rows run bottom up).
            it->second.bind();
            GLint fbo = 0;
            glGetIntegerv(GL_FRAMEBUFFER_BINDING, &fbo);
            glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(fbo));
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
            const GLint x0 = static_cast<GLint>(rect->x), y0 = static_cast<GLint>(height_ - rect->y - rect->h);
            const GLint w = static_cast<GLint>(rect->w), h = static_cast<GLint>(rect->h);
            const bool scaled = it->second.width() != w || it->second.height() != h;
            glBlitFramebuffer(0, 0, it->second.width(), it->second.height(), x0, y0, x0 + w, y0 + h,
                              GL_COLOR_BUFFER_BIT, scaled ? GL_LINEAR : GL_NEAREST);
            o.begin(width_, height_);
        }
        // Slice axes: where the other views cut this one.
        if (pane != Pane::Volume) {
            const glm::dvec2 c = sliceScreenPoint(scene, pane, *rect, scene.sliceCentreLps);
            if (rect->contains({c.x, rect->y + 1})) o.line({c.x, rect->y}, {c.x, rect->y + rect->h}, kCyan, 1);
            if (rect->contains({rect->x + 1, c.y})) o.line({rect->x, c.y}, {rect->x + rect->w, c.y}, kCyan, 1);
        }
        // The focus region, in every view including 3D (9.6.3).
        const FocusOnScreen f = focusOnScreen(scene, pane, *rect);
        if (f.visible) {
            Rect fr{f.centre.x - f.halfSize.x, f.centre.y - f.halfSize.y, 2 * f.halfSize.x, 2 * f.halfSize.y};
            const double x0 = std::max(fr.x, rect->x), y0 = std::max(fr.y, rect->y);
            const double x1 = std::min(fr.x + fr.w, rect->x + rect->w), y1 = std::min(fr.y + fr.h, rect->y + rect->h);
            if (x1 > x0 && y1 > y0) o.outline({x0, y0, x1 - x0, y1 - y0}, kYellow, std::max(1.0, 2 * l.scale));
        }
        // Orientation letters on every view.
        EdgeLetters letters;
        if (pane == Pane::Volume) {
            const CameraFrame frame = cameraFrame(scene.camera);
            letters = edgeLetters(frame.right, frame.up);
        } else {
            letters = sliceEdgeLetters(sliceOrientation(pane));
        }
        const double lp = l.textPx * 0.75;
        o.text(letters.left, rect->x + 4, rect->y + 0.5 * rect->h - 0.6 * lp, lp, kYellow, Align::Left, true, true);
        o.text(letters.right, rect->x + rect->w - 4, rect->y + 0.5 * rect->h - 0.6 * lp, lp, kYellow, Align::Right, true, true);
        o.text(letters.top, rect->x + 0.5 * rect->w, rect->y + 2, lp, kYellow, Align::Centre, true, true);
        o.text(letters.bottom, rect->x + 0.5 * rect->w, rect->y + rect->h - 1.25 * lp, lp, kYellow, Align::Centre, true, true);
        o.text(toString(pane), rect->x + 4, rect->y + 2, px, kWhite, Align::Left, false, true);
        if (isDistorted(scene))
            o.text("DISTORTED", rect->x + rect->w - 4, rect->y + 2, px * 0.8, kRed, Align::Right, true, true);
        o.outline(*rect, scene.layout.active == pane ? kActive : glm::vec4(0.25f, 0.25f, 0.25f, 1),
                  scene.layout.active == pane ? std::max(2.0, 3 * l.scale) : 1.0);
        if (pane == Pane::Volume && machine_.mode() == Mode::Window) drawColourEditor(*rect);
    }
    // Toolbar: the mode and its values above, buttons below.
    o.fill(l.toolbar, kBar);
    const double ty = l.toolbar.y + 0.04 * l.toolbar.h;
    o.text(volfocus::format("{}:  {}", toString(machine_.mode()), machine_.modeValues()), l.scale * 16, ty, l.textPx * 0.8,
           kWhite, Align::Left, true);
    if (nowUs_ < noticeUntilUs_)
        o.text(notice_, l.width - l.scale * 16, ty, l.textPx * 0.7, kYellow, Align::Right);
    for (const auto& b : l.buttons) {
        const bool current = b.kind == ButtonKind::Mode && b.mode == machine_.mode();
        const Rect r{b.rect.x + 1, b.rect.y + 1, b.rect.w - 2, b.rect.h - 2};
        o.fill(r, current ? kActive : kButton);
        std::string label;
        switch (b.kind) {
        case ButtonKind::Mode: label = toString(b.mode); break;
        case ButtonKind::Option: label = machine_.optionLabel(); break;
        case ButtonKind::Maximise: label = scene.layout.maximised ? "Four panes" : "Maximise"; break;
        case ButtonKind::Reset: label = "Hold: Reset"; break;
        case ButtonKind::Close: label = "Hold: Close"; break;
        }
        double lpx = l.textPx * 0.55;
        const double w = o.textWidth(label, lpx);
        if (w > r.w - 4 && w > 0) lpx *= (r.w - 4) / w;
        o.text(label, r.x + 0.5 * r.w, r.y + 0.5 * r.h - 0.6 * lpx, lpx, kWhite, Align::Centre);
    }
    if (auto progress = machine_.holdProgress()) {
        const Rect bar{0, l.toolbar.y - 10 * l.scale - 2, l.width * *progress, 10 * l.scale + 2};
        o.fill(bar, kRed);
        const bool close = machine_.hold()->role == Role::Secondary || machine_.hold()->role == Role::CloseButton;
        o.text(close ? "Keep holding to close the case" : "Keep holding to reset view and effects", l.width * 0.5,
               bar.y - l.textPx * 1.3, l.textPx, kWhite, Align::Centre, true, true);
    }
}

void Kiosk::drawCaseSelect(const ScreenLayout& l) {
    Overlay& o = *overlay_;
    const TileGrid grid = caseTiles(l, static_cast<int>(machine_.cases().size()));
    for (std::size_t i = 0; i < grid.tiles.size(); ++i) {
        const Rect& r = grid.tiles[i];
        const CaseTile& t = machine_.cases()[i];
        const bool selected = static_cast<int>(i) == machine_.selectedCase();
        o.fill(r, selected ? glm::vec4(0.12f, 0.25f, 0.45f, 1) : kButton);
        o.outline(r, selected ? kYellow : glm::vec4(0.4f, 0.4f, 0.4f, 1), selected ? std::max(2.0, 4 * l.scale) : 1.0);
        const double px = l.textPx * 0.8;
        double y = r.y + 0.08 * r.h;
        o.text(t.patientName, r.x + 0.05 * r.w, y, px, kWhite, Align::Left, true);
        y += px * 1.4;
        o.text("ID " + t.patientId + "   " + prettyDate(t.studyDate), r.x + 0.05 * r.w, y, px * 0.8, kGrey);
        y += px * 1.2;
        o.text(t.description, r.x + 0.05 * r.w, y, px * 0.8, kGrey);
        y += px * 1.2;
        if (t.broken) o.text("BROKEN: " + t.problem, r.x + 0.05 * r.w, y, px * 0.7, kRed, Align::Left, true);
        else if (t.hasSession) o.text("session recorded", r.x + 0.05 * r.w, y, px * 0.7, kCyan);
    }
    o.fill(l.toolbar, kBar);
    o.text("Choose a case: joystick or 3D mouse left/right, button 1 (or click) opens it", l.width * 0.5,
           l.toolbar.y + 0.25 * l.toolbar.h, l.textPx * 0.7, kWhite, Align::Centre);
}

void Kiosk::drawCentred(const ScreenLayout& l, const std::string& title, const std::string& detail, double progress) {
    Overlay& o = *overlay_;
    o.text(title, l.width * 0.5, l.height * 0.35, l.textPx * 1.3, kWhite, Align::Centre, true);
    if (!detail.empty()) o.text(detail, l.width * 0.5, l.height * 0.35 + l.textPx * 2.0, l.textPx * 0.7, kGrey, Align::Centre);
    if (progress >= 0) {
        const Rect bar{l.width * 0.2, l.height * 0.6, l.width * 0.6, l.textPx * 0.6};
        o.outline(bar, kGrey, 2);
        o.fill({bar.x + 2, bar.y + 2, (bar.w - 4) * std::clamp(progress, 0.0, 1.0), bar.h - 4}, kActive);
    }
}

void Kiosk::draw() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width_, height_);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    Overlay& o = *overlay_;
    o.begin(width_, height_);
    const ScreenLayout& l = machine_.layout();
    switch (machine_.state()) {
    case State::CaseSelect: drawCaseSelect(l); break;
    case State::Loading: {
        // No progress from the generator: an estimate that never claims done.
        const double seconds = static_cast<double>(nowUs_ - loadStartUs_) * 1e-6;
        drawCentred(l, "Loading " + loadingId_, "Hold button 2 (or Close) to cancel", 1.0 - std::exp(-seconds / 3.0));
        o.fill(l.toolbar, kBar);
        for (const auto& b : l.buttons)
            if (b.kind == ButtonKind::Close) {
                o.fill(b.rect, kButton);
                o.text("Hold: Close", b.rect.x + 0.5 * b.rect.w, b.rect.y + 0.2 * b.rect.h, l.textPx * 0.5, kWhite, Align::Centre);
            }
        break;
    }
    case State::Error: drawCentred(l, "This case cannot be opened", machine_.message(), -1); break;
    case State::Explore:
    case State::Playback: drawExplore(l); break;
    }
    drawHeader(l);
    o.endFrame();
}

Result<void> Kiosk::writeFrame(long frame) {
    Image image = Image::blank(width_, height_, 4);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    Image flipped = Image::blank(width_, height_, 4);
    for (int y = 0; y < height_; ++y)
        std::copy(image.row(height_ - 1 - y), image.row(height_ - 1 - y) + image.rowBytes(), flipped.row(y));
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05ld.png", frame);
    return writePng(o_.framesOut / name, flipped);
}

void Kiosk::writeStatus(long frame) {
    std::string text = volfocus::format("frame {}\nstate {}\nmode {}\n", frame, toString(machine_.state()),
                                        toString(machine_.mode()));
    if (machine_.state() == State::Explore || machine_.state() == State::Playback) {
        // Where the focus region is drawn in each pane, for pixel checks.
        for (int p = 0; p < kPaneCount; ++p) {
            const auto& rect = machine_.layout().panes[static_cast<std::size_t>(p)];
            if (!rect) continue;
            const FocusOnScreen f = focusOnScreen(machine_.scene(), static_cast<Pane>(p), *rect);
            text += volfocus::format("focus-on-screen-{} {} {} {} {}\n", p, f.centre.x, f.centre.y, f.halfSize.x,
                                     f.halfSize.y);
        }
        text += viewStateText(machine_.scene());
    }
    (void)writeFileAtomically(o_.status, text);
}

int Kiosk::run() {
    nowUs_ = 0;
    const bool fixedClock = !o_.framesOut.empty();
    const std::int64_t startUs = steadyUs();
    if (auto r = setUp(); !r) {
        std::fprintf(stderr, "volfocus-kiosk: %s\n", r.error().message.c_str());
        return 1;
    }
    if (fixedClock) {
        std::error_code ec;
        fs::create_directories(o_.framesOut, ec);
        if (ec) {
            std::fprintf(stderr, "volfocus-kiosk: cannot create %s: %s.\n", o_.framesOut.string().c_str(),
                         ec.message().c_str());
            return 1;
        }
    }
    constexpr std::int64_t kFrameUs = 33'333;
    std::int64_t lastUs = 0;
    bool ready = false;
    std::int64_t lastWatchdogUs = -10'000'000;
    for (long frame = 0; !gStop; ++frame) {
        const std::int64_t frameStartUs = steadyUs();
        inputArrivalUs_.reset();
        nowUs_ = fixedClock ? frame * kFrameUs : steadyUs() - startUs;
        driveJoystick(nowUs_ / 1000);
        frameInputs(nowUs_);
        pollLoading();
        handleCommands();
        // A live press or click took over from the playback.
        if (playStarted_ && machine_.state() != State::Playback) playStarted_ = false;
        // The frame clock: live, or the recorded ticks when playing.
        if (playing_ && playStarted_) {
            bool ticked = false;
            while (playCursor_ < playing_->lines.size() && !ticked) {
                const SessionLine& l = playing_->lines[playCursor_++];
                if (l.tick) {
                    UiEvent t;
                    t.kind = EventKind::Tick;
                    t.dt = static_cast<double>(l.dtUs) * 1e-6;
                    t.replayed = true;
                    machine_.handle(t);
                    ticked = true;
                } else {
                    feed(l.event, true);
                }
                handleCommands();
            }
            if (playCursor_ >= playing_->lines.size()) {
                UiEvent finished;
                finished.kind = EventKind::PlaybackFinished;
                machine_.handle(finished);
                playStarted_ = false;
                if (fixedClock && o_.frames < 0) gStop = true;  // headless playback ends with the session
            }
        } else {
            const std::int64_t dtUs = frame == 0 ? 0 : nowUs_ - lastUs;
            UiEvent t;
            t.kind = EventKind::Tick;
            t.dt = static_cast<double>(dtUs) * 1e-6;
            machine_.handle(t);
            handleCommands();
            if (recording_ && machine_.state() == State::Explore) recording_->lines.push_back({true, dtUs, {}});
        }
        lastUs = nowUs_;
        if (auto r = renderPanes(); !r) {
            std::fprintf(stderr, "volfocus-kiosk: %s\n", r.error().message.c_str());
            return 1;
        }
        draw();
        SDL_GL_SwapWindow(window_);
        if (o_.timing && (machine_.state() == State::Explore || machine_.state() == State::Playback)) {
            glFinish();
            const std::int64_t doneUs = steadyUs();
            frameMs_.push_back(static_cast<double>(doneUs - frameStartUs) * 1e-3);
            if (inputArrivalUs_) latencyMs_.push_back(static_cast<double>(doneUs - *inputArrivalUs_) * 1e-3);
        }
        if (fixedClock) {
            if (auto r = writeFrame(frame); !r) {
                std::fprintf(stderr, "volfocus-kiosk: %s\n", r.error().message.c_str());
                return 1;
            }
        }
        if (!o_.status.empty()) writeStatus(frame);
        persist(nowUs_, false);
        if (!ready) {
            kiosk::notifySystemd("READY=1\nSTATUS=Showing the case selection");
            ready = true;
        }
        const std::int64_t wallUs = steadyUs();
        if (wallUs - lastWatchdogUs >= 1'000'000) {
            kiosk::notifySystemd("WATCHDOG=1");
            lastWatchdogUs = wallUs;
        }
        for (const auto& line : log_) std::fprintf(stderr, "volfocus-kiosk: %s\n", line.c_str());
        log_.clear();
        if (o_.frames > 0 && frame + 1 >= o_.frames) break;
    }
    kiosk::notifySystemd("STOPPING=1");
    persist(nowUs_, true);
    if (recording_) {
        if (auto w = writeFileAtomically(o_.record, toText(*recording_)); !w)
            std::fprintf(stderr, "volfocus-kiosk: %s\n", w.error().message.c_str());
    }
    if (!o_.framesOut.empty()) std::printf("Frames written to %s\n", o_.framesOut.string().c_str());
    if (o_.timing) {
        std::printf("%zu frames showing the case at %dx%d on %s: median frame %.1f ms; %zu frames with new input: "
                    "median input-to-swap %.1f ms\n",
                    frameMs_.size(), width_, height_, gl_.renderer.c_str(), median(frameMs_), latencyMs_.size(),
                    median(latencyMs_));
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    auto options = parseOptions(argc, argv);
    if (!options) return 2;
    if (options->kioskMode && geteuid() == 0 && !options->allowRoot) {
        std::fprintf(stderr, "volfocus-kiosk: refusing to run as root in kiosk mode; run it as the volfocus user "
                             "(systemd/volfocus-kiosk.service) or pass --allow-root on a desk.\n");
        return 2;
    }
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    // A kiosk takes the joystick whether or not its window has the focus
    // (on KMS there is no window manager to give it).
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) != 0) {
        std::fprintf(stderr, "volfocus-kiosk: SDL does not start: %s.\n", SDL_GetError());
        return 1;
    }
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_ES);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 0);
    SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
    Uint32 flags = SDL_WINDOW_OPENGL | SDL_WINDOW_ALLOW_HIGHDPI;
    if (options->fullscreen) flags |= SDL_WINDOW_FULLSCREEN_DESKTOP;
    SDL_Window* window = SDL_CreateWindow("VolFocus", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options->width,
                                          options->height, flags);
    if (!window) {
        std::fprintf(stderr, "volfocus-kiosk: no window (video driver %s): %s.\n", SDL_GetCurrentVideoDriver(),
                     SDL_GetError());
        SDL_Quit();
        return 1;
    }
    SDL_GLContext context = SDL_GL_CreateContext(window);
    if (!context) {
        std::fprintf(stderr, "volfocus-kiosk: no OpenGL ES 3.0 context (video driver %s): %s.\n",
                     SDL_GetCurrentVideoDriver(), SDL_GetError());
        SDL_DestroyWindow(window);
        SDL_Quit();
        return 1;
    }
    SDL_GL_SetSwapInterval(options->framesOut.empty() ? 1 : 0);
    SDL_ShowCursor(options->fullscreen ? SDL_DISABLE : SDL_ENABLE);
    int rc = 0;
    {
        Kiosk kiosk(*options, window);
        rc = kiosk.run();
    }
    TTF_Quit();
    SDL_GL_DeleteContext(context);
    SDL_DestroyWindow(window);
    SDL_Quit();
    return rc;
}
