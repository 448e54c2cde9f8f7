#pragma once
// Where things are on the screen, as pure arithmetic on the window size:
// the header (patient name, ID, study date), the four panes (or one
// maximised), the toolbar of on-screen buttons and the case tiles. Text,
// bars and hit targets grow with the display so that the state is readable
// from 3 m on a wall display: sizes are set for 1080 lines and scaled.
// The same rectangles are used to draw and to hit-test, so what is drawn is
// what a click reaches.

#include "kiosk/ui/Scene.h"

#include <glm/vec2.hpp>

#include <optional>
#include <vector>

namespace volfocus::ui {

struct Rect {
    double x = 0, y = 0, w = 0, h = 0;  // window pixels, y down
    bool contains(glm::dvec2 p) const { return p.x >= x && p.x < x + w && p.y >= y && p.y < y + h; }
    glm::dvec2 centre() const { return {x + 0.5 * w, y + 0.5 * h}; }
    bool operator==(const Rect&) const = default;
};

// Window edits the colour window (the slices' grey, where the 3D colours
// sit) and Opacity the opacity window; both show the colour map editor.
enum class Mode {
    Rotate,
    FocusMove,
    FocusSize,
    Magnify,
    Attenuate,
    Highlight,
    Slice,
    Window,
    Opacity,
    Crop,
    View,
    Snapshot,
    Measure,
    DomeNeck,
    // A cursor over the 3D view, and the option moves the focus onto what it
    // shows (core/VolumePick.h). Rotate to here is the ring of modes that
    // sessions of UI version 1 step through (UiMachine.h); later modes are
    // reached only through the mode menu and the toolbar.
    FocusHere,
    // Send to PACS: the option queues the view as a secondary capture and
    // its measurements as a TID 1500 report into the outbox (issue 27; the
    // app writes them, kiosk/app/PacsSend.h).
    Send
};
inline constexpr int kModeCount = 16;
// Measure and Dome/neck place points with the same cursor, clicks and drags.
inline bool placesPoints(Mode mode) { return mode == Mode::Measure || mode == Mode::DomeNeck; }
const char* toString(Mode mode);

enum class ButtonKind { Mode, Option, Effects, Maximise, Reset, Close };

struct ScreenButton {
    ButtonKind kind = ButtonKind::Mode;
    Mode mode = Mode::Rotate;  // for ButtonKind::Mode
    Rect rect;
};

// Legibility from the sterile field. What the surgeon must read from 3 m on
// the wall display (what the joystick does now, the orientation letters,
// DISTORTED - NOT TO SCALE) has a cap height of at least 20 arcminutes
// there: 3000 mm x tan(20') = 17.5 mm, on a 55-inch 16:9 panel (685 mm
// high) 2.55 % of the screen's height: 28 px at 1080 lines, 55 at 2160.
// DejaVu Sans' cap height is 0.729 em, so the font is 39 px at 1080 lines
// (cap 28.4 px) and grows with the scale (78 px at 2160, cap 56.9).
inline constexpr double kReadingDistanceMm = 3000.0;
inline constexpr double kMinCapArcminutes = 20.0;
inline constexpr double kWallDisplayHeightMm = 685.0;  // 55 inch, 16:9
inline constexpr double kCapHeightEm = 0.729;          // DejaVu Sans and DejaVu Sans Bold
inline constexpr double kLegibleTextPx = 39.0;         // the font size at 1080 lines

struct ScreenLayout {
    int width = 0, height = 0;
    double scale = 1.0;    // 1 at 1080 lines (and at least 1440 columns)
    double textPx = 34.0;  // the font size of the main text
    // Font sizes (em, pixels) of the texts read from 3 m (kLegibleTextPx scaled).
    double modeLinePx = kLegibleTextPx;  // the toolbar's mode line
    double letterPx = kLegibleTextPx;    // orientation letters
    double markPx = kLegibleTextPx;      // DISTORTED - NOT TO SCALE
    double noticePx = kLegibleTextPx;    // why a command was refused (a point outside the volume, ...)
    Rect header;                         // patient name, ID, study date, state
    Rect toolbar;                        // buttons, mode and parameter values
    Rect modeLine;                       // the toolbar's upper row: the mode and its values
    // Case select: the band above the toolbar where the highlighted case's
    // import warnings are written, read from 3 m like the mode line (at
    // modeLinePx); the tiles stay above it.
    Rect caseNotes;
    std::array<std::optional<Rect>, kPaneCount> panes;
    std::vector<ScreenButton> buttons;
};

ScreenLayout computeLayout(int width, int height, const Layout& layout);

// Width / height of the 3D pane in the layout `layout` leads to; where that
// layout does not show it (another pane maximised), in the four panes, where
// it shows next.
double volumePaneAspect(int width, int height, const Layout& layout);

// Pane under a point, if any.
std::optional<Pane> paneAt(const ScreenLayout& layout, glm::dvec2 point);
const ScreenButton* buttonAt(const ScreenLayout& layout, glm::dvec2 point);

// The case select screen: tiles in a grid between the header and the case
// notes, as many rows as fit, from row `firstRow` on.
struct TileGrid {
    int columns = 1;
    int rows = 1;   // rows on screen
    int first = 0;  // the case tiles[0] shows: tiles[i] is case first + i
    std::vector<Rect> tiles;
};
TileGrid caseTiles(const ScreenLayout& layout, int count, int firstRow = 0);

// The focus region as drawn in a pane: centre and half extents on screen,
// grown by the magnification when a bifocal or lens mapping shows it larger.
struct FocusOnScreen {
    glm::dvec2 centre{0.0};
    glm::dvec2 halfSize{0.0};
    bool visible = false;
    bool contains(glm::dvec2 p) const;
};
FocusOnScreen focusOnScreen(const Scene& scene, Pane pane, const Rect& rect);

// Millimetres per pixel of a slice pane and the screen position of an LPS point.
double sliceMmPerPixel(const Scene& scene, Pane pane, const Rect& rect);
glm::dvec2 sliceScreenPoint(const Scene& scene, Pane pane, const Rect& rect, glm::dvec3 lps);

}  // namespace volfocus::ui
