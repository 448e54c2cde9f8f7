#pragma once
// The kiosk's screens, drawn with the UiPainter over the rendered panes from
// the UI machine's state: case select, loading, error, and the explore view
// with its overlays; and the window read back for --frames-out.

#include "core/Result.h"
#include "kiosk/app/UiPainter.h"
#include "kiosk/ui/UiMachine.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace volfocus::kiosk {

class PaneRenderer;

// A sentence over the toolbar for three seconds: why a command did nothing,
// a device that came or went, a snapshot saved.
struct Notice {
    std::string text;
    std::int64_t untilUs = 0;

    void show(std::string sentence, std::int64_t nowUs) {
        text = std::move(sentence);
        untilUs = nowUs + 3'000'000;
    }
    const std::string* showing(std::int64_t nowUs) const { return nowUs < untilUs ? &text : nullptr; }
};

// What a frame shows that the machine does not hold: the app's own.
struct ScreenFrame {
    int width = 0, height = 0;                // the window's drawable, in pixels
    const std::string* notice = nullptr;      // showing this frame
    const ui::CaseTile* shownCase = nullptr;  // the open case, as read with its voxels
    std::string loadingCase;                  // the case loading, for how long
    double loadingSeconds = 0.0;
};

class KioskScreens {
public:
    explicit KioskScreens(UiPainter painter) : painter_(std::move(painter)) {}

    // The machine's screen into the window (the default framebuffer), the
    // Explore panes from `panes`' targets.
    void draw(const ui::UiMachine& machine, PaneRenderer& panes, const ScreenFrame& frame);
    std::size_t cachedTexts() const { return painter_.cachedTexts(); }  // --resource-report

private:
    // The frame being drawn, for its parts.
    struct Frame {
        const ui::UiMachine& machine;
        PaneRenderer& panes;
        const ScreenFrame& app;
        const ui::ScreenLayout& layout;
    };
    void drawHeader(const Frame& f);
    void drawExplore(const Frame& f);
    void drawPane(const Frame& f, ui::Pane pane, const Rect& rect);
    void drawMeasurements(const Frame& f, ui::Pane pane, const Rect& rect);
    void drawFocusPick(const Frame& f, ui::Pane pane, const Rect& rect);
    void drawMeasureCursor(const Frame& f, ui::Pane pane, const Rect& rect);
    void drawToolbar(const Frame& f);
    void drawModeMenu(const Frame& f);
    void drawColourEditor(const Frame& f, const Rect& pane);
    void drawCaseSelect(const Frame& f);
    void drawCaseTile(const ui::ScreenLayout& l, const Rect& r, const ui::CaseTile& tile, bool selected);
    void drawCaseNotes(const ui::ScreenLayout& l, const ui::CaseTile& tile);
    std::pair<std::string, double> fitText(std::string text, double px, bool bold, double room);
    void drawCentred(const ui::ScreenLayout& l, const std::string& title, const std::string& detail, double progress);

    UiPainter painter_;
    // The 3D view's rulers depth-tested (core/VolumePick.h,
    // hiddenRulerPieces) for the view state and pane size in the key: picked
    // again only when either changes and the view is at rest.
    std::string rulerKey_;
    std::vector<std::vector<bool>> rulerHidden_;
};

// The window's pixels as `dir`/frame-NNNNN.png, top row first.
Result<void> writeFrame(const std::filesystem::path& dir, long frame, int width, int height);

}  // namespace volfocus::kiosk
