#include "kiosk/SessionPlayer.h"

namespace volfocus::kiosk {

std::span<const ui::SessionLine> SessionPlayer::nextFrame() {
    const std::size_t first = cursor_;
    while (cursor_ < session_.lines.size())
        if (session_.lines[cursor_++].tick) break;
    return std::span<const ui::SessionLine>(session_.lines).subspan(first, cursor_ - first);
}

ui::UiEvent SessionPlayer::tickEvent(const ui::SessionLine& tick) {
    ui::UiEvent t;
    t.kind = ui::EventKind::Tick;
    t.dt = static_cast<double>(tick.dtUs) * 1e-6;
    t.replayed = true;
    return t;
}

}  // namespace volfocus::kiosk
