#include "kiosk/StatusFile.h"

#include "core/Format.h"
#include "kiosk/ui/SceneText.h"

namespace volfocus::kiosk {

using namespace volfocus::ui;

std::string statusText(long frame, const UiMachine& machine) {
    std::string text =
        volfocus::format("frame {}\nstate {}\nmode {}\n", frame, toString(machine.state()), toString(machine.mode()));
    const auto& cases = machine.cases();
    text += volfocus::format("cases {}\n", cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const CaseTile& t = cases[i];
        text += volfocus::format("tile-{} {}{}{}", i, t.id, t.broken ? " broken" : "", t.resampled ? " resampled" : "");
        text += t.warnings.empty() ? "\n" : volfocus::format(" warnings {}\n", t.warnings.size());
    }
    const int selected = machine.selectedCase();
    if (selected >= 0 && selected < static_cast<int>(cases.size())) {
        const CaseTile& t = cases[static_cast<std::size_t>(selected)];
        text += volfocus::format("selected {} {}\n", selected, t.id);
        for (const auto& w : t.warnings) text += "selected-warning " + w + "\n";
    }
    const TileGrid grid = machine.caseGrid();
    text += volfocus::format("tiles-on-screen {} {}\n", grid.first, grid.tiles.size());
    if (machine.state() == State::Explore || machine.state() == State::Playback) {
        // Where the focus region is drawn in each pane, for pixel checks.
        for (int p = 0; p < kPaneCount; ++p) {
            const auto& rect = machine.layout().panes[static_cast<std::size_t>(p)];
            if (!rect) continue;
            const FocusOnScreen f = focusOnScreen(machine.scene(), static_cast<Pane>(p), *rect);
            text += volfocus::format("focus-on-screen-{} {} {} {} {}\n", p, f.centre.x, f.centre.y, f.halfSize.x,
                                     f.halfSize.y);
        }
        const auto& ms = machine.scene().measurements;
        for (std::size_t i = 0; i < ms.size(); ++i) {
            const Measurement& m = ms[i];
            text += volfocus::format("measurement {} {} {} {} {} {} {} {}\n", m.distanceMm(), m.fromLps.x, m.fromLps.y,
                                     m.fromLps.z, m.toLps.x, m.toLps.y, m.toLps.z, toString(m.kind));
            if (!domeOfNeck(ms, i)) continue;
            if (auto r = domeNeckRatioOf(ms, i, machine.scene().geometry))
                text += volfocus::format("dome-neck {} {} {} {} {} {}\n", r->dome.mm, r->neck.mm, r->ratio,
                                         r->lowestRatio, r->highestRatio, toString(r->neckClass));
        }
        for (std::size_t i = 0; i < ms.size(); ++i) {
            if (!neckOfHeight(ms, i)) continue;
            if (auto r = aspectRatioOf(ms, i, machine.scene().geometry))
                text += volfocus::format("aspect-ratio {} {} {} {} {}\n", r->height.mm, r->neck.mm, r->ratio,
                                         r->lowestRatio, r->highestRatio);
        }
        if (placesPoints(machine.mode())) {
            if (const auto pane = machine.measurePane()) {
                const glm::dvec2 c = machine.measureCursor();
                text += volfocus::format("measure-cursor {} {} {}\n", static_cast<int>(*pane), c.x, c.y);
            }
            if (const auto& a = machine.measureStart())
                text += volfocus::format("measure-start {} {} {}\n", a->x, a->y, a->z);
        }
        if (!machine.measureRefusal().empty()) text += "measure-refused " + machine.measureRefusal() + "\n";
        if (machine.mode() == Mode::Send) text += "send-state " + machine.modeValues() + "\n";
        if (machine.mode() == Mode::FocusHere)
            if (const auto c = machine.focusCursor()) text += volfocus::format("focus-cursor {} {}\n", c->x, c->y);
        text += viewStateText(machine.scene());
    }
    return text;
}

}  // namespace volfocus::kiosk
