#include "kiosk/Kiosk.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "io/PngImage.h"
#include "io/CaseLibrary.h"
#include "kiosk/SystemdNotify.h"
#include "kiosk/ui/SceneText.h"
#include "render/SceneSetup.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <malloc.h>
#include <sstream>
#include <unistd.h>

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


// Open descriptors and resident memory of this process, from /proc/self.
long openDescriptors() {
    std::error_code ec;
    long n = 0;
    for (fs::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
    return ec ? -1 : n - 1;  // less the one the listing itself holds open
}

long residentKb() {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    return -1;
}

} // namespace

void DurationHistogram::add(double ms) {
    const double bin = std::floor(std::log(std::max(ms, kMinMs) / kMinMs) / std::log(kStep));
    ++bins_[static_cast<std::size_t>(std::min(bin, double(kBins - 1)))];
    ++count_;
    maxMs_ = std::max(maxMs_, ms);
}

double DurationHistogram::quantile(double q) const {
    if (count_ == 0) return 0.0;
    // For q = 0.5 the upper median, the element n / 2 of the sorted times.
    const long rank = std::min(count_ - 1, static_cast<long>(q * static_cast<double>(count_)));
    long seen = 0;
    for (int i = 0; i < kBins; ++i) {
        seen += bins_[static_cast<std::size_t>(i)];
        if (seen > rank) return kMinMs * std::pow(kStep, i + 0.5);
    }
    return kMinMs * std::pow(kStep, kBins);
}

std::string Kiosk::resourceLine(long frame) {
    const render::GlObjectCounts gl = render::liveGlObjects();
    std::string objects;
    for (int k = 0; k < render::kGlKindCount; ++k)
        objects += volfocus::format("{}{} {}", k == 0 ? "" : ", ", gl.live[k], render::toString(static_cast<render::GlKind>(k)));
    // glibc's view of the heap: bytes in use against bytes held (sbrk
    // arenas and mmapped blocks); held growing while in use does not is
    // fragmentation, not a leak.
    const struct mallinfo2 heap = mallinfo2();
    return volfocus::format("Frame {}: live GL objects {} ({} cached text textures); {} open file descriptors; {} kB "
                            "resident; malloc {} kB in use of {} kB held.",
                            frame, objects, overlay_ ? overlay_->cachedTexts() : 0, openDescriptors(), residentKb(),
                            (heap.uordblks + heap.hblkhd) / 1024, (heap.arena + heap.hblkhd) / 1024);
}

std::string caseAlias(const std::string& caseId) {
    std::uint32_t h = 2166136261u;  // FNV-1a
    for (unsigned char c : caseId) h = (h ^ c) * 16777619u;
    char text[16];
    std::snprintf(text, sizeof text, "case #%08x", h);
    return text;
}

std::string Kiosk::logName(const std::string& caseId) {
    for (const auto& c : builtInCases())
        if (c.tile.id == caseId) return caseId;
    if (std::find(caseNamesSeen_.begin(), caseNamesSeen_.end(), caseId) == caseNamesSeen_.end())
        caseNamesSeen_.push_back(caseId);
    return caseAlias(caseId);
}

std::string Kiosk::redacted(std::string line) const {
    // What must not show, and what shows instead; the longest first, so
    // that a name holding an ID is replaced whole. Matched without regard
    // to ASCII case (a folder "doe_john" for "DOE^JOHN").
    std::vector<std::pair<std::string, std::string>> hidden;
    auto hide = [&](const std::string& what, const std::string& instead) {
        if (what.size() >= 3) hidden.emplace_back(what, instead);  // shorter ones would hide ordinary words
    };
    for (const auto& c : cases_) {
        if (c.phantom) continue;
        hide(c.tile.id, caseAlias(c.tile.id));
        for (const auto& [name, instead] : {std::pair{c.tile.patientName, "[patient name]"},
                                            std::pair{c.tile.patientId, "[patient ID]"}}) {
            hide(name, instead);
            // DICOM's person name "FAMILY^GIVEN" as folder and file names spell it.
            for (char separator : {' ', '_', '-', '.'}) {
                std::string variant = name;
                std::replace(variant.begin(), variant.end(), '^', separator);
                if (variant != name) hide(variant, instead);
            }
        }
    }
    for (const auto& id : caseNamesSeen_) hide(id, caseAlias(id));
    std::sort(hidden.begin(), hidden.end(), [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
    auto lower = [](std::string t) {
        for (char& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return t;
    };
    for (const auto& [what, instead] : hidden) {
        const std::string needle = lower(what);
        std::string haystack = lower(line);
        for (auto at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + instead.size())) {
            line.replace(at, what.size(), instead);
            haystack.replace(at, what.size(), lower(instead));
        }
    }
    return line;
}

void Kiosk::logLine(const std::string& line) const {
    std::fprintf(stderr, "volfocus-kiosk: %s\n", redacted(line).c_str());
}

std::vector<CaseEntry> builtInCases() {
    std::vector<CaseEntry> cases;
    for (auto [id, size, description] :
         {std::tuple{"phantom-small", CtaPhantomSize::Small, "CTA head phantom 128x128x96"},
          std::tuple{"phantom-full", CtaPhantomSize::Full, "CTA head phantom 512x512x183"},
          std::tuple{"phantom-tiny", CtaPhantomSize::Tiny, "CTA head phantom 64x64x48"}}) {
        CaseTile t{id, "PHANTOM^CTA", "VF-PH-0001", "20260101", description, false, "", false, ""};
        cases.push_back({t, size, {}});
    }
    return cases;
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
    // The case library first, the built-in phantoms after it.
    const std::filesystem::path library = caseLibraryPath(o_.cases);
    if (auto listed = listCases(library)) {
        std::vector<CaseEntry> entries;
        for (const auto& c : *listed) {
            CaseTile t{c.id, c.info.patientName, c.info.patientId, c.info.studyDate,
                       c.info.studyDescription.empty() ? c.info.seriesDescription : c.info.studyDescription,
                       c.broken, c.problem, false, c.thumbnail.string()};
            entries.push_back({t, std::nullopt, c.dir});
        }
        cases_.insert(cases_.begin(), entries.begin(), entries.end());
        log_.push_back(volfocus::format("{} cases in the library {}.", listed->size(), library.string()));
    } else {
        log_.push_back(listed.error().message);
    }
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
                log_.push_back(volfocus::format("Resuming {} from {}.", logName(id),
                                                (o_.stateDir / "view-state.txt").string()));
            }
        }
    }
    return success();
}

void Kiosk::startLoading(const std::string& id, bool forPlayback) {
    (void)logName(id);  // hidden from the log from now on
    const CaseEntry* entry = nullptr;
    for (const auto& c : cases_)
        if (c.tile.id == id) entry = &c;
    // A case asked for by the app (command line, resume) enters Loading
    // through the machine's own transition; a case it cannot find then
    // fails there and shows the error screen, which leads back.
    if (machine_.state() == State::CaseSelect) {
        UiEvent open;
        open.kind = EventKind::OpenRequested;
        open.text = id;
        machine_.handle(open);
    }
    loadingId_ = id;
    loadingForPlayback_ = forPlayback;
    loadStartUs_ = nowUs_;
    if (!entry) {
        std::promise<Result<LoadedVolume>> p;
        p.set_value(Error{volfocus::format("There is no case \"{}\" in the case library {} nor among the built-in "
                                           "phantoms (phantom-small, phantom-full, phantom-tiny).",
                                           id, caseLibraryPath(o_.cases).string())});
        loading_ = p.get_future();
        return;
    }
    if (entry->phantom) {
        const CtaPhantomParams params = ctaPhantomParams(*entry->phantom);
        loading_ = std::async(std::launch::async, [params]() -> Result<LoadedVolume> {
            auto phantom = makeCtaPhantom(params);
            if (!phantom) return phantom.error();
            return prepareVolume(std::move(phantom->volume), phantom->defaultFocus, "CT");  // a CT phantom, in HU
        });
        return;
    }
    const std::filesystem::path dir = entry->dir;
    loading_ = std::async(std::launch::async, [dir]() -> Result<LoadedVolume> {
        auto loaded = loadCase(dir);
        if (!loaded) return loaded.error();
        const VolumeGeometry& g = loaded->volume.geometry();
        // The case's own focus if its importer knew one, else the middle.
        const FocusRegion focus = loaded->summary.info.defaultFocus.value_or(
            focusAroundVoxel(g, (glm::dvec3(g.dimensions) - 1.0) * 0.5, 20.0));
        return prepareVolume(std::move(loaded->volume), focus, loaded->summary.info.modality,
                             loaded->summary.info.preset);
    });
}

Result<LoadedVolume> prepareVolume(Volume volume, const FocusRegion& focus, const std::string& modality,
                                   const std::string& casePreset) {
    LoadedVolume out{std::move(volume), focus, {}, std::nullopt, {}, {}};
    out.emptySpace = computeEmptySpaceRanges(out.volume);
    const HuRange range = out.volume.huRange();
    // The importer's choice; a case from before presets chooses the same way.
    out.preset = findPreset(casePreset) ? casePreset : defaultPreset(modality, range.min, range.max).name;
    if (modality == "CT") {
        auto mask = computeBodyMask(out.volume);
        if (!mask) return mask.error();
        out.bodyMask = std::move(mask.value());
        out.maskedEmptySpace = hideOutsideBody(out.emptySpace, *out.bodyMask);
    }
    return out;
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
    loaded_.emplace(std::move(result.value()));
    gpu_.reset();
    auto gpu = render::GpuVolume::create(gl_, loaded_->volume, std::move(loaded_->emptySpace));
    if (!gpu) {
        e.kind = EventKind::LoadFailed;
        e.text = volfocus::format("Case {} cannot be shown: {}", loadingId_, gpu.error().message);
        machine_.handle(e);
        return;
    }
    if (loaded_->bodyMask) {
        if (auto r = gpu->prepareBodyMask(*loaded_->bodyMask, std::move(loaded_->maskedEmptySpace)); !r) {
            e.kind = EventKind::LoadFailed;
            e.text = volfocus::format("Case {} cannot be shown: {}", loadingId_, r.error().message);
            machine_.handle(e);
            return;
        }
    }
    gpu_.emplace(std::move(gpu.value()));
    CaseLook look;
    // A preset that is not built in (defaultPreset's fallback) is none.
    if (findPreset(loaded_->preset)) look.preset = loaded_->preset;
    if (loaded_->bodyMask) {
        look.bodyMask = true;
        if (loaded_->bodyMask->bodyFound)
            look.bodyBox = std::pair{loaded_->bodyMask->boundsMin, loaded_->bodyMask->boundsMax};
    }
    Scene scene = makeScene(loadingId_, loaded_->volume.geometry(), loaded_->defaultFocus, look,
                            volumePaneAspect(width_, height_, Layout{}));
    if (pendingView_) {
        // A persisted or recorded view: the body after its first line(s).
        std::string text = *pendingView_;
        const auto at = text.find("volfocus-view 1");
        if (at != std::string::npos) text = text.substr(at);
        // The view names its case; a wrong one goes to the log by alias too.
        if (const auto c = text.find("\ncase "); c != std::string::npos)
            (void)logName(text.substr(c + 6, text.find('\n', c + 6) - c - 6));
        if (auto r = applyViewState(scene, text, "the saved view of " + logName(loadingId_)); !r)
            log_.push_back(r.error().message);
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
            loaded_.reset();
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
    // A failing write (disk full, read-only) is retried a second later, not
    // every frame, and logged once until it succeeds or fails differently.
    lastPersistUs_ = nowUs;
    if (auto w = writeFileAtomically(o_.stateDir / "view-state.txt", text); !w) {
        if (w.error().message != persistError_) log_.push_back(w.error().message);
        persistError_ = w.error().message;
        return;
    }
    persistError_.clear();
    persistedText_ = text;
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
            // The crop box is the effects' domain, so it moves the slices' mapping.
            // Nor on the preset and the body mask, which are the 3D view's.
            if (line.rfind("camera ", 0) != 0 && line.rfind("attenuation ", 0) != 0 && line.rfind("render ", 0) != 0 &&
                line.rfind("preset ", 0) != 0 && line.rfind("outside-body ", 0) != 0 &&
                (line.rfind("crop ", 0) != 0 || anyEffect(scene)))
                sliceKey += line + "\n";
    }
    std::optional<FocusContext> effects;
    if (anyEffect(scene)) {
        auto fc = render::focusContextForCamera(scene.geometry, scene.focus, scene.effects, scene.camera, scene.crop);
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
            params.preset = currentPreset(scene);
            // The preset's lighting; "shaded" asked for on a preset without
            // any (the user's choice in Rotate mode) gets the default one.
            if (scene.shaded)
                params.lighting = params.preset && params.preset->lighting ? *params.preset->lighting : Lighting{};
            // The 3D view only: the slices always show everything.
            params.bodyMask = scene.hideOutsideBody && loaded_ && loaded_->bodyMask ? &*loaded_->bodyMask : nullptr;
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
        logLine(r.error().message);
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
    // A ping a second, or twice per WatchdogSec= where systemd asks for a
    // shorter one (sd_watchdog_enabled(3): WATCHDOG_USEC).
    std::int64_t watchdogEveryUs = 1'000'000;
    if (const char* w = std::getenv("WATCHDOG_USEC"); w && std::strtoll(w, nullptr, 10) > 0)
        watchdogEveryUs = std::min<std::int64_t>(watchdogEveryUs, std::strtoll(w, nullptr, 10) / 2);
    long framesRun = 0;
    for (long frame = 0; !stopRequested(); ++frame) {
        framesRun = frame + 1;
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
                if (fixedClock && o_.frames < 0) stopRequested() = true;  // headless playback ends with the session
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
        if (o_.debugHangAfterSeconds >= 0.0 &&
            static_cast<double>(steadyUs() - startUs) * 1e-6 >= o_.debugHangAfterSeconds) {
            // A frame that never ends, in the middle of the loop: no swap,
            // no watchdog ping, no reaction to SIGTERM (a driver stuck in
            // the kernel would not react either); only SIGKILL ends it.
            std::fprintf(stderr, "volfocus-kiosk: --debug-hang-after %g: frame %ld hangs now, on purpose.\n",
                         o_.debugHangAfterSeconds, frame);
            std::fflush(stderr);
            for (;;) pause();
        }
        if (auto r = renderPanes(); !r) {
            logLine(r.error().message);
            return 1;
        }
        draw();
        SDL_GL_SwapWindow(window_);
        if (o_.timing && (machine_.state() == State::Explore || machine_.state() == State::Playback)) {
            glFinish();
            const std::int64_t doneUs = steadyUs();
            const double frameMs = static_cast<double>(doneUs - frameStartUs) * 1e-3;
            frameMs_.add(frameMs);
            if (inputArrivalUs_) {
                inputFrameMs_.add(frameMs);
                latencyMs_.add(static_cast<double>(doneUs - *inputArrivalUs_) * 1e-3);
            }
        }
        if (fixedClock) {
            if (auto r = writeFrame(frame); !r) {
                logLine(r.error().message);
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
        if (wallUs - lastWatchdogUs >= watchdogEveryUs) {
            kiosk::notifySystemd("WATCHDOG=1");
            lastWatchdogUs = wallUs;
        }
        // Every 30 s at 30 Hz the pages malloc holds free go back to the
        // system. Mesa's llvmpipe allocates and frees in the main heap
        // from its rasterizer threads; its top then only rises, in rare
        // steps (in the soak: +2.4 MB over 235,000 frames with the bytes
        // in use flat, --resource-report's "in use of ... held"). The
        // walk costs a few milliseconds; a leak (bytes in use) still shows.
        if ((frame + 1) % 900 == 0) malloc_trim(0);
        if (o_.resourceReport > 0 && (frame + 1) % o_.resourceReport == 0) log_.push_back(resourceLine(frame + 1));
        for (const auto& line : log_) logLine(line);
        log_.clear();
        if (o_.frames > 0 && frame + 1 >= o_.frames) break;
    }
    kiosk::notifySystemd("STOPPING=1");
    if (o_.resourceReport > 0 && framesRun % o_.resourceReport != 0)
        logLine(resourceLine(framesRun));
    persist(nowUs_, true);
    if (recording_) {
        if (auto w = writeFileAtomically(o_.record, toText(*recording_)); !w)
            logLine(w.error().message);
    }
    if (!o_.framesOut.empty()) std::printf("Frames written to %s\n", o_.framesOut.string().c_str());
    if (o_.timing) {
        std::printf("%ld frames showing the case at %dx%d on %s: median frame %.1f ms; %ld frames with new input: "
                    "median input-to-swap %.1f ms, p95 %.1f ms, max %.1f ms\n",
                    frameMs_.count(), width_, height_, gl_.renderer.c_str(), frameMs_.median(), latencyMs_.count(),
                    latencyMs_.median(), latencyMs_.quantile(0.95), latencyMs_.max());
        std::printf("Frame pacing with new input: median frame %.1f ms, p95 %.1f ms, max %.1f ms\n",
                    inputFrameMs_.median(), inputFrameMs_.quantile(0.95), inputFrameMs_.max());
    }
    return 0;
}

} // namespace volfocus::kiosk
