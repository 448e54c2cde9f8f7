#include "kiosk/app/KioskInputs.h"

#include "kiosk/FrameTiming.h"
#include "kiosk/app/FrameClock.h"

namespace volfocus::kiosk {

Result<void> KioskInputs::open(const Options& options, std::int64_t nowUs) {
    liveClock_ = options.framesOut.empty();
    if (options.evdev) hub_.emplace("/dev/input", true);
    if (!options.evdevReplay.empty()) {
        auto rec = input::readEvdevRecording(options.evdevReplay);
        if (!rec) return rec.error();
        evdevReplay_.emplace(std::move(rec.value()), 100, nowUs);
    }
    if (!options.joystickScript.empty()) {
        auto script = ui::readJoystickScript(options.joystickScript);
        if (!script) return script.error();
        joystick_.setScript(std::move(script.value()));
    }
    return success();
}

FrameInputs KioskInputs::poll(std::int64_t nowUs, FrameTiming& timing, std::vector<std::string>& log) {
    const std::optional<std::int64_t> scriptDueMs = joystick_.drive(nowUs / 1000, log);
    FrameInputs in;
    std::vector<input::InputEvent>& events = in.events;
    const std::int64_t pollUs = steadyUs();
    // A step of the script arrives when it was due, though SDL sees it only
    // now: the frame it waited behind counts in its latency. (nowUs is the
    // frame clock at this frame's start, about pollUs on the steady clock.)
    if (scriptDueMs && liveClock_) timing.inputArrived(pollUs - (nowUs - *scriptDueMs * 1000));
    SDL_PumpEvents();
    SDL_Event ev;
    while (SDL_PollEvent(&ev)) {
        if (ev.type == SDL_QUIT) in.quit = true;
        if (ev.type == SDL_WINDOWEVENT && ev.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) in.resized = true;
        sdl_.translate(ev, nowUs, events, log);
    }
    // SDL events are stamped when they are taken from the queue (a lower
    // bound of their latency); evdev events carry the kernel's
    // CLOCK_MONOTONIC time, which the hub's axis timeouts are measured on.
    if (!events.empty()) timing.inputArrived(pollUs);
    const std::size_t sdlCount = events.size();
    if (hub_) hub_->poll(steadyUs(), events, log);
    for (std::size_t i = sdlCount; i < events.size(); ++i) timing.inputArrived(events[i].timeUs);
    if (evdevReplay_) {
        const std::size_t before = events.size();
        evdevReplay_->poll(nowUs, events);
        if (events.size() > before) timing.inputArrived(pollUs);
    }
    return in;
}

bool KioskInputs::waiting(std::int64_t nowUs) {
    if (joystick_.due(nowUs / 1000) || (evdevReplay_ && evdevReplay_->due(nowUs)) || (hub_ && hub_->hasEvents()))
        return true;
    SDL_PumpEvents();
    return SDL_HasEvents(SDL_FIRSTEVENT, SDL_LASTEVENT) == SDL_TRUE;
}

}  // namespace volfocus::kiosk
