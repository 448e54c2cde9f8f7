#include "kiosk/StatusFile.h"

#include "core/Format.h"
#include "kiosk/ui/SceneText.h"

namespace volfocus::kiosk {

using namespace volfocus::ui;

std::string statusText(long frame, const UiMachine& machine) {
    std::string text =
        volfocus::format("frame {}\nstate {}\nmode {}\n", frame, toString(machine.state()), toString(machine.mode()));
    if (machine.state() == State::Explore || machine.state() == State::Playback) {
        // Where the focus region is drawn in each pane, for pixel checks.
        for (int p = 0; p < kPaneCount; ++p) {
            const auto& rect = machine.layout().panes[static_cast<std::size_t>(p)];
            if (!rect) continue;
            const FocusOnScreen f = focusOnScreen(machine.scene(), static_cast<Pane>(p), *rect);
            text += volfocus::format("focus-on-screen-{} {} {} {} {}\n", p, f.centre.x, f.centre.y, f.halfSize.x,
                                     f.halfSize.y);
        }
        text += viewStateText(machine.scene());
    }
    return text;
}

}  // namespace volfocus::kiosk
