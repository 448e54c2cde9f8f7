#pragma once
// Plays a recorded session (kiosk/ui/SessionFile.h) back on the recorded
// frame clock: each frame replays the input lines up to the next tick, and
// the tick itself, so that a replay is exact frame for frame.

#include "kiosk/ui/SessionFile.h"
#include "kiosk/ui/UiMachine.h"

#include <cstddef>
#include <span>

namespace volfocus::kiosk {

class SessionPlayer {
public:
    explicit SessionPlayer(ui::Session session) : session_(std::move(session)) {}

    const ui::Session& session() const { return session_; }
    // Once the case is loaded and Playback entered; a live press or click
    // that leaves Playback stops it (stop()), and nothing restarts it.
    void start() { started_ = true; }
    void stop() { started_ = false; }
    bool started() const { return started_; }

    // The lines of the next frame: inputs, then the tick that ends the
    // frame (none on a session cut short); empty once finished.
    std::span<const ui::SessionLine> nextFrame();
    bool finished() const { return cursor_ >= session_.lines.size(); }

    // A recorded tick as the state machine takes it.
    static ui::UiEvent tickEvent(const ui::SessionLine& tick);

private:
    ui::Session session_;
    std::size_t cursor_ = 0;
    bool started_ = false;
};

}  // namespace volfocus::kiosk
