#pragma once
// Records the session of the opened case (--record): the view it started
// from, then what the user did in Explore, frame by frame, to be played back
// exactly (kiosk/ui/SessionFile.h).

#include "core/Result.h"
#include "input/InputEvent.h"
#include "kiosk/ui/SessionFile.h"
#include "kiosk/ui/UiMachine.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace volfocus::kiosk {

class SessionRecorder {
public:
    // Records to `path`; an empty path records nothing.
    explicit SessionRecorder(std::filesystem::path path = {}) : path_(std::move(path)) {}

    bool enabled() const { return !path_.empty(); }
    bool recording() const { return session_.has_value(); }
    // A case was opened with `initialView`: a new session starts.
    void begin(const std::string& caseId, const std::string& initialView);
    // Only what happens in Explore is the user's session; the case select,
    // loading and playback are not recorded.
    void input(const input::InputEvent& e, ui::State state);
    void tick(std::int64_t dtUs, ui::State state);
    // Writes the session (atomically) and ends it; nothing when none runs.
    Result<void> finish();

private:
    std::filesystem::path path_;
    std::optional<ui::Session> session_;
};

}  // namespace volfocus::kiosk
