#include "kiosk/ui/ScreenLayout.h"

#include "kiosk/ui/ModeMenu.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::ui {

const char* toString(Mode mode) {
    constexpr const char* names[] = {"Rotate",  "Focus move", "Focus size", "Magnify",     "Attenuate", "Highlight",
                                     "Slice",   "Window",     "Opacity",    "Crop",        "View",      "Snapshot",
                                     "Measure", "Dome/neck",  "Focus here", "Send to PACS"};
    return names[static_cast<int>(mode)];
}

ScreenLayout computeLayout(int width, int height, const Layout& layout) {
    ScreenLayout s;
    s.width = width;
    s.height = height;
    s.scale = std::max(0.2, std::min(height / 1080.0, width / 1440.0));
    s.textPx = std::max(9.0, 34.0 * s.scale);
    s.modeLinePx = s.letterPx = s.markPx = s.noticePx = std::max(9.0, kLegibleTextPx * s.scale);
    // The toolbar: the mode line (a line of DejaVu is 1.17 em high) over a
    // row of buttons.
    const double modeRow = std::round(1.3 * s.modeLinePx);
    const double buttonRow = std::round(std::max(1.1 * s.textPx, 0.9 * s.textPx + 6.0));
    const double bar = modeRow + buttonRow;
    s.header = {0, 0, double(width), std::round(std::max(s.textPx * 1.6, s.markPx * 1.3))};
    s.toolbar = {0, height - bar, double(width), bar};
    s.modeLine = {0, s.toolbar.y, double(width), modeRow};
    // Five lines of the notes' text: a heading and up to four of warnings.
    const double notesH = std::min(std::round(5 * 1.2 * s.modeLinePx), 0.3 * (s.toolbar.y - s.header.h));
    s.caseNotes = {0, s.toolbar.y - notesH, double(width), notesH};
    const Rect area{0, s.header.h, double(width), s.toolbar.y - s.header.h};
    if (layout.maximised) {
        s.panes[static_cast<std::size_t>(*layout.maximised)] = area;
    } else {
        // Quad view as in 7.2.1: axial top left, 3D top right, coronal and
        // sagittal below.
        const double hw = std::floor(area.w / 2), hh = std::floor(area.h / 2);
        s.panes[static_cast<std::size_t>(Pane::Axial)] = Rect{area.x, area.y, hw, hh};
        s.panes[static_cast<std::size_t>(Pane::Volume)] = Rect{area.x + hw, area.y, area.w - hw, hh};
        s.panes[static_cast<std::size_t>(Pane::Coronal)] = Rect{area.x, area.y + hh, hw, area.h - hh};
        s.panes[static_cast<std::size_t>(Pane::Sagittal)] = Rect{area.x + hw, area.y + hh, area.w - hw, area.h - hh};
    }
    // Buttons in the lower row of the toolbar, below the mode line: the
    // modes group by group, as the mode menu holds them (ModeMenu.h).
    std::vector<ScreenButton> row;
    for (const ModeGroup& group : modeGroups())
        for (const auto& mode : group.modes)
            if (mode) row.push_back({ButtonKind::Mode, *mode, {}});
    for (ButtonKind kind :
         {ButtonKind::Option, ButtonKind::Effects, ButtonKind::Maximise, ButtonKind::Reset, ButtonKind::Close})
        row.push_back({kind, Mode::Rotate, {}});
    const double bw = double(width) / double(row.size());
    const double by = s.toolbar.y + modeRow, bh = buttonRow;
    for (std::size_t i = 0; i < row.size(); ++i) {
        const double x0 = std::floor(double(i) * bw), x1 = std::floor(double(i + 1) * bw);
        row[i].rect = {x0, by, x1 - x0, bh};
        s.buttons.push_back(row[i]);
    }
    return s;
}

double volumePaneAspect(int width, int height, const Layout& layout) {
    Layout shown = layout;
    if (shown.maximised && *shown.maximised != Pane::Volume) shown.maximised.reset();
    const ScreenLayout s = computeLayout(width, height, shown);
    const Rect r = *s.panes[static_cast<std::size_t>(Pane::Volume)];
    return r.h > 0.0 ? r.w / r.h : 0.0;
}

std::optional<Pane> paneAt(const ScreenLayout& layout, glm::dvec2 point) {
    for (int i = 0; i < kPaneCount; ++i) {
        const auto& r = layout.panes[static_cast<std::size_t>(i)];
        if (r && r->contains(point)) return static_cast<Pane>(i);
    }
    return std::nullopt;
}

const ScreenButton* buttonAt(const ScreenLayout& layout, glm::dvec2 point) {
    for (const auto& b : layout.buttons)
        if (b.rect.contains(point)) return &b;
    return nullptr;
}

TileGrid caseTiles(const ScreenLayout& layout, int count, int firstRow) {
    TileGrid grid;
    const double margin = 24.0 * layout.scale;
    const double tileW = 560.0 * layout.scale, tileH = 300.0 * layout.scale;
    grid.columns = std::max(1, static_cast<int>((layout.width - margin) / (tileW + margin)));
    grid.rows = std::max(1, static_cast<int>((layout.caseNotes.y - layout.header.h - margin) / (tileH + margin)));
    const double usedW = grid.columns * (tileW + margin) - margin;
    const double x0 = std::max(margin, 0.5 * (layout.width - usedW));
    grid.first = std::max(0, firstRow) * grid.columns;
    for (int i = grid.first; i < std::min(count, grid.first + grid.rows * grid.columns); ++i) {
        const int row = i / grid.columns - firstRow, col = i % grid.columns;
        grid.tiles.push_back(
            {x0 + col * (tileW + margin), layout.header.h + margin + row * (tileH + margin), tileW, tileH});
    }
    return grid;
}

bool FocusOnScreen::contains(glm::dvec2 p) const {
    return visible && std::abs(p.x - centre.x) <= halfSize.x && std::abs(p.y - centre.y) <= halfSize.y;
}

double sliceMmPerPixel(const Scene& scene, Pane pane, const Rect& rect) {
    return sliceView(scene, pane).viewHeightMm / std::max(rect.h, 1.0);
}

glm::dvec2 sliceScreenPoint(const Scene& scene, Pane pane, const Rect& rect, glm::dvec3 lps) {
    const SliceView view = sliceView(scene, pane);
    const SliceBasis basis = sliceBasis(view.orientation);
    const double perMm = 1.0 / sliceMmPerPixel(scene, pane, rect);
    const glm::dvec3 d = lps - view.centreLps;
    return rect.centre() + glm::dvec2(glm::dot(d, basis.right), -glm::dot(d, basis.up)) * perMm;
}

FocusOnScreen focusOnScreen(const Scene& scene, Pane pane, const Rect& rect) {
    FocusOnScreen f;
    const auto& m = scene.effects.mapping;
    const double grow = (m.kind == MappingKind::Bifocal || m.kind == MappingKind::VolumeLens) ? m.magnification : 1.0;
    const glm::dvec3 centre = focusCentreLps(scene);
    // Half extent of the box along an LPS direction.
    auto along = [&](glm::dvec3 dirLps) {
        const glm::dvec3 v = lpsToVolumeDirection(scene.geometry, dirLps);
        return std::abs(v.x) * scene.focus.halfSizeMm.x + std::abs(v.y) * scene.focus.halfSizeMm.y +
               std::abs(v.z) * scene.focus.halfSizeMm.z;
    };
    if (pane != Pane::Volume) {
        const SliceBasis basis = sliceBasis(sliceOrientation(pane));
        const double perMm = 1.0 / sliceMmPerPixel(scene, pane, rect);
        f.centre = sliceScreenPoint(scene, pane, rect, centre);
        f.halfSize = glm::dvec2(along(basis.right), along(basis.up)) * perMm * grow;
        f.visible = true;
        return f;
    }
    const CameraFrame frame = cameraFrame(scene.camera);
    const glm::dvec2 half = imagePlaneHalfExtent(scene.camera, int(rect.w), int(rect.h));
    const glm::dvec3 v = centre - frame.eye;
    double depth = 1.0;
    if (scene.camera.projection == Projection::Perspective) {
        depth = glm::dot(v, frame.forward);
        if (depth <= 1e-6) return f;  // behind the eye
    }
    const glm::dvec2 ndc(glm::dot(v, frame.right) / depth / half.x, glm::dot(v, frame.up) / depth / half.y);
    f.centre = rect.centre() + glm::dvec2(ndc.x, -ndc.y) * glm::dvec2(0.5 * rect.w, 0.5 * rect.h);
    f.halfSize = glm::dvec2(along(frame.right) / depth / half.x * 0.5 * rect.w,
                            along(frame.up) / depth / half.y * 0.5 * rect.h) *
                 grow;
    f.visible = true;
    return f;
}

}  // namespace volfocus::ui
