#pragma once
// A recorded session: the case, the view it started from and, frame by
// frame, the input events and the frame clock (9.6.3 asks to "save the
// entire sequence of operations ... to replay a saved session"). Playing
// the same lines through the same state machine gives the same scenes, so
// a replay is exact frame for frame.
//
//   volfocus-session 2        the UI version it was recorded with (UiMachine.h):
//                             1 before the mode menu, replayed with the ring
//   case phantom-small
//   view                      the view state (SceneText.h) follows, up to "end"
//   ...
//   end
//   input <InputEvent text>   (input/InputEvent.h)
//   tick <dtUs>               one frame: the time it advanced

#include "core/Result.h"
#include "input/InputEvent.h"
#include "kiosk/ui/UiMachine.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus::ui {

struct SessionLine {
    bool tick = false;
    std::int64_t dtUs = 0;    // tick
    input::InputEvent event;  // input
};

struct Session {
    std::string caseId;
    std::string initialView;  // SceneText
    std::vector<SessionLine> lines;
    int uiVersion = kUiVersion;  // the one it was recorded with

    int frameCount() const;
};

std::string toText(const Session& session);
Result<Session> parseSession(std::string_view text, std::string_view source);
Result<Session> readSession(const std::filesystem::path& path);

}  // namespace volfocus::ui
