#include "kiosk/SessionRecorder.h"

#include "core/AtomicFile.h"

namespace volfocus::kiosk {

void SessionRecorder::begin(const std::string& caseId, const std::string& initialView) {
    if (enabled()) session_ = ui::Session{caseId, initialView, {}};
}

void SessionRecorder::input(const input::InputEvent& e, ui::State state) {
    if (!session_ || state != ui::State::Explore) return;
    ui::SessionLine l;
    l.event = e;
    session_->lines.push_back(l);
}

void SessionRecorder::tick(std::int64_t dtUs, ui::State state) {
    if (session_ && state == ui::State::Explore) session_->lines.push_back({true, dtUs, {}});
}

Result<void> SessionRecorder::finish() {
    if (!session_) return success();
    const std::string text = toText(*session_);
    session_.reset();
    return writeFileAtomically(path_, text);
}

}  // namespace volfocus::kiosk
