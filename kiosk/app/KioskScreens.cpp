#include "kiosk/app/KioskScreens.h"

#include "core/DisplayedPoint.h"
#include "core/Format.h"
#include "core/TextWords.h"
#include "io/PngImage.h"
#include "kiosk/app/PaneRenderer.h"
#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/SceneText.h"
#include "render/ViewMarkers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volfocus::kiosk {

using namespace volfocus::ui;

namespace {
std::string prettyDate(const std::string& d) {
    return d.size() == 8 ? d.substr(0, 4) + "-" + d.substr(4, 2) + "-" + d.substr(6, 2) : d;
}

const glm::vec4 kWhite{1, 1, 1, 1}, kGrey{0.7f, 0.7f, 0.7f, 1}, kYellow{1, 0.85f, 0.1f, 1}, kRed{1, 0.2f, 0.15f, 1},
    kCyan{0.2f, 0.8f, 1, 0.8f}, kBar{0.08f, 0.09f, 0.11f, 0.92f}, kButton{0.2f, 0.22f, 0.26f, 1},
    kActive{0.1f, 0.45f, 0.85f, 1};

// The part of the segment a-b inside `r` (Liang-Barsky), if any: rulers
// stay in their own pane.
std::optional<std::pair<glm::dvec2, glm::dvec2>> clipped(glm::dvec2 a, glm::dvec2 b, const Rect& r) {
    double t0 = 0.0, t1 = 1.0;
    const glm::dvec2 d = b - a;
    const double p[4] = {-d.x, d.x, -d.y, d.y};
    const double q[4] = {a.x - r.x, r.x + r.w - a.x, a.y - r.y, r.y + r.h - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0) return std::nullopt;
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0.0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
    }
    if (t0 > t1) return std::nullopt;
    return std::pair{a + t0 * d, a + t1 * d};
}

// A measurement's number just above its ruler's topmost point, away from
// the legend below, kept on the pane and moved up past any number it would
// cover (a dome's and its neck's rulers lie close together).
void drawMeasurementTag(UiPainter& o, const ScreenLayout& l, const Rect& rect, const std::string& tag,
                        glm::dvec2 anchor, std::vector<Rect>& placed) {
    const double px = l.markPx;
    Rect block{0, 0, o.textWidth(tag, px, true), 1.3 * px};
    block.x = std::clamp(anchor.x - 0.5 * block.w, rect.x + 4, std::max(rect.x + 4, rect.x + rect.w - block.w - 4));
    block.y = anchor.y - 1.1 * block.h;
    auto overlap = [](const Rect& a, const Rect& b) {
        return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
    };
    for (bool moved = true; moved;) {
        moved = false;
        for (const Rect& r : placed)
            if (overlap(r, block)) {
                block.y = r.y - block.h;
                moved = true;
            }
    }
    block.y =
        std::clamp(block.y, rect.y + 1.3 * l.letterPx, std::max(rect.y + 1.3 * l.letterPx, rect.y + rect.h - block.h));
    placed.push_back(block);
    o.text(tag, block.x, block.y, px, render::kRulerColour, Align::Left, true, true);
}

// The values of the numbered rulers, at the pane's left edge from just above
// its lower orientation letter upwards: the slices are centred on the focus,
// so the legend stays off the aneurysm.
void drawMeasurementLegend(UiPainter& o, const ScreenLayout& l, const Rect& rect,
                           const std::vector<std::string>& lines) {
    const double px = l.markPx, lineH = 1.3 * px;
    double y = std::max(rect.y + 1.3 * l.letterPx,
                        rect.y + rect.h - 1.3 * l.letterPx - lineH * static_cast<double>(lines.size()));
    for (const std::string& line : lines) {
        o.text(line, rect.x + 4, y, px, render::kRulerColour, Align::Left, true, true);
        y += lineH;
    }
}

}  // namespace

void KioskScreens::drawHeader(const Frame& f) {
    const ScreenLayout& l = f.layout;
    UiPainter& o = painter_;
    o.fill(l.header, kBar);
    // The mark is read from 3 m (ScreenLayout's markPx), the patient line
    // beside it is smaller; both sit on the mark's baseline (DejaVu's ascent
    // is 0.93 em).
    const double px = l.textPx * 0.8, markY = l.header.y + 0.5 * (l.header.h - l.markPx * 1.17);
    const double y = markY + 0.93 * (l.markPx - px);
    const State s = f.machine.state();
    if (s == State::Explore || s == State::Playback) {
        // As read with the voxels: the folder may be gone or replaced since.
        const CaseTile* tile = f.app.shownCase;
        double markWidth = 0.0;
        if (isDistorted(f.machine.scene()))
            markWidth =
                o.text("DISTORTED - NOT TO SCALE", l.width - l.scale * 16, markY, l.markPx, kRed, Align::Right, true);
        else if (s == State::Playback)
            markWidth = o.text("PLAYBACK", l.width - l.scale * 16, markY, l.markPx, kYellow, Align::Right, true);
        if (tile) {
            // Cut, never under the mark: the name and ID come first.
            std::string line = volfocus::format("{}   ID {}   {}   {}", tile->patientName, tile->patientId,
                                                prettyDate(tile->studyDate), tile->description);
            const double room = l.width - 2 * l.scale * 16 - markWidth - l.scale * 24;
            while (line.size() > 4 && o.textWidth(line, px, true) > room)
                line = line.substr(0, line.size() - 4) + "...";
            o.text(line, l.scale * 16, y, px, kWhite, Align::Left, true);
        }
    } else {
        o.text("VolFocus", l.scale * 16, y, px, kWhite, Align::Left, true);
    }
}

void KioskScreens::drawColourEditor(const Frame& f, const Rect& pane) {
    // 7.2.5: separate colour (top) and opacity (bottom) ramps, each set by
    // window centre and width, shown over the volume view.
    UiPainter& o = painter_;
    const ScreenLayout& l = f.layout;
    // Above the bottom orientation letter, which must stay in sight.
    const double boxH = 0.28 * pane.h;
    const Rect box{pane.x + 0.05 * pane.w, pane.y + pane.h - 1.3 * l.letterPx - boxH, 0.9 * pane.w, boxH};
    o.fill(box, glm::vec4(0, 0, 0, 0.55f));
    const double huMin = -1024, huMax = 3071;
    const TransferFunction& tf = f.machine.scene().transfer;
    const RenderPreset* preset = currentPreset(f.machine.scene());
    for (int ramp = 0; ramp < 2; ++ramp) {
        const WindowRamp& r = ramp == 0 ? tf.colour : tf.opacity;
        const Rect bar{box.x + 0.04 * box.w, box.y + box.h * (0.12 + 0.45 * ramp), 0.92 * box.w, box.h * 0.25};
        const int n = 96;
        for (int i = 0; i < n; ++i) {
            const double hu = huMin + (huMax - huMin) * (i + 0.5) / n;
            const float v = static_cast<float>(rampValue(r, hu));
            glm::vec4 c = ramp == 0 ? glm::vec4(v, v, v, 1) : glm::vec4(1, 1, 1, v);
            // A preset's curves as the windows move and stretch them: what the 3D view shows.
            if (preset) {
                const glm::dvec4 k = classify(*preset, tf, hu);
                c = ramp == 0 ? glm::vec4(glm::dvec3(k), 1.0) : glm::vec4(1, 1, 1, static_cast<float>(k.a));
            }
            const Rect cell{bar.x + bar.w * i / n, bar.y, bar.w / n + 1, bar.h};
            if (ramp == 1) {
                // The usual checkerboard under transparency (fig. 7.15).
                const glm::vec4 light(0.45f, 0.45f, 0.45f, 1), dark(0.2f, 0.2f, 0.2f, 1);
                o.fill({cell.x, cell.y, cell.w, 0.5 * cell.h}, (i / 2) % 2 ? light : dark);
                o.fill({cell.x, cell.y + 0.5 * cell.h, cell.w, 0.5 * cell.h}, (i / 2) % 2 ? dark : light);
            }
            o.fill(cell, c);
        }
        auto xOf = [&](double hu) { return bar.x + bar.w * (hu - huMin) / (huMax - huMin); };
        const bool editing = f.machine.windowRamp() == ramp;
        const glm::vec4 mark = editing ? kYellow : kGrey;
        o.line({xOf(r.centre), bar.y - 4}, {xOf(r.centre), bar.y + bar.h + 4}, mark, 3 * l.scale + 1);
        o.line({xOf(r.centre - 0.5 * r.width), bar.y}, {xOf(r.centre - 0.5 * r.width), bar.y + bar.h}, mark,
               l.scale + 1);
        o.line({xOf(r.centre + 0.5 * r.width), bar.y}, {xOf(r.centre + 0.5 * r.width), bar.y + bar.h}, mark,
               l.scale + 1);
        o.text(volfocus::format("{}  C {}  W {}", ramp == 0 ? "colour" : "opacity", std::round(r.centre),
                                std::round(r.width)),
               bar.x, bar.y + bar.h + 1, l.textPx * 0.55, mark);
    }
}

// One pane: its rendered image, the slice axes, the focus region, the
// orientation letters and its name, and the colour editor over the 3D view.
void KioskScreens::drawPane(const Frame& f, Pane pane, const Rect& rect) {
    const ScreenLayout& l = f.layout;
    UiPainter& o = painter_;
    const Scene& scene = f.machine.scene();
    const double px = l.textPx * 0.7;
    const int p = static_cast<int>(pane);
    if (const render::RenderTarget* target = f.panes.target(p)) {
        // The pane's framebuffer, blitted into the window (GL's rows run
        // bottom up) after what is batched above it.
        o.flush();
        target->bind();
        GLint fbo = 0;
        glGetIntegerv(GL_FRAMEBUFFER_BINDING, &fbo);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(fbo));
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        const GLint x0 = static_cast<GLint>(rect.x), y0 = static_cast<GLint>(f.app.height - rect.y - rect.h);
        const GLint w = static_cast<GLint>(rect.w), h = static_cast<GLint>(rect.h);
        const bool scaled = target->width() != w || target->height() != h;
        glBlitFramebuffer(0, 0, target->width(), target->height(), x0, y0, x0 + w, y0 + h, GL_COLOR_BUFFER_BIT,
                          scaled ? GL_LINEAR : GL_NEAREST);
        o.begin(f.app.width, f.app.height);
    }
    // Slice axes: where the other views cut this one.
    if (pane != Pane::Volume) {
        const glm::dvec2 c = sliceScreenPoint(scene, pane, rect, scene.sliceCentreLps);
        if (rect.contains({c.x, rect.y + 1})) o.line({c.x, rect.y}, {c.x, rect.y + rect.h}, kCyan, 1);
        if (rect.contains({rect.x + 1, c.y})) o.line({rect.x, c.y}, {rect.x + rect.w, c.y}, kCyan, 1);
    }
    // The focus region, in every view including 3D (9.6.3).
    const FocusOnScreen focus = focusOnScreen(scene, pane, rect);
    if (focus.visible) {
        Rect fr{focus.centre.x - focus.halfSize.x, focus.centre.y - focus.halfSize.y, 2 * focus.halfSize.x,
                2 * focus.halfSize.y};
        const double x0 = std::max(fr.x, rect.x), y0 = std::max(fr.y, rect.y);
        const double x1 = std::min(fr.x + fr.w, rect.x + rect.w), y1 = std::min(fr.y + fr.h, rect.y + rect.h);
        if (x1 > x0 && y1 > y0) o.outline({x0, y0, x1 - x0, y1 - y0}, kYellow, std::max(1.0, 2 * l.scale));
    }
    drawMeasurements(f, pane, rect);
    drawMeasureCursor(f, pane, rect);
    drawFocusPick(f, pane, rect);
    // Orientation letters on every view.
    EdgeLetters letters;
    if (pane == Pane::Volume) {
        const CameraFrame frame = cameraFrame(scene.camera);
        letters = edgeLetters(frame.right, frame.up);
    } else {
        letters = sliceEdgeLetters(sliceOrientation(pane));
    }
    const double lp = l.letterPx;
    o.text(letters.left, rect.x + 4, rect.y + 0.5 * rect.h - 0.6 * lp, lp, kYellow, Align::Left, true, true);
    o.text(letters.right, rect.x + rect.w - 4, rect.y + 0.5 * rect.h - 0.6 * lp, lp, kYellow, Align::Right, true, true);
    o.text(letters.top, rect.x + 0.5 * rect.w, rect.y + 2, lp, kYellow, Align::Centre, true, true);
    o.text(letters.bottom, rect.x + 0.5 * rect.w, rect.y + rect.h - 1.25 * lp, lp, kYellow, Align::Centre, true, true);
    o.text(toString(pane), rect.x + 4, rect.y + 2, px, kWhite, Align::Left, false, true);
    if (isDistorted(scene))
        o.text("DISTORTED", rect.x + rect.w - 4, rect.y + 2, px * 0.8, kRed, Align::Right, true, true);
    o.outline(rect, scene.layout.active == pane ? kActive : glm::vec4(0.25f, 0.25f, 0.25f, 1),
              scene.layout.active == pane ? std::max(2.0, 3 * l.scale) : 1.0);
    if (pane == Pane::Volume && (f.machine.mode() == Mode::Window || f.machine.mode() == Mode::Opacity))
        drawColourEditor(f, rect);
    // While the full-quality picture is being built behind the coarse one:
    // a thin bar along the pane's foot, filled as far as it has come.
    if (const auto share = f.panes.refining(); pane == Pane::Volume && share) {
        const double barH = std::max(3.0, 4.0 * l.scale);
        const Rect bar{rect.x + 1, rect.y + rect.h - barH - 1, rect.w - 2, barH};
        o.fill(bar, glm::vec4(0.15f, 0.15f, 0.15f, 0.8f));
        o.fill({bar.x, bar.y, bar.w * *share, bar.h}, glm::vec4(0.55f, 0.75f, 1.0f, 0.9f));
    }
}

// Every measurement the pane shows: its ruler drawn through the mapping (a
// curve where the view is distorted; render/ViewMarkers.h), numbered, and
// its true distance in the pane's legend, at the size read from 3 m.
void KioskScreens::drawMeasurements(const Frame& f, Pane pane, const Rect& rect) {
    const ScreenLayout& l = f.layout;
    const Scene& scene = f.machine.scene();
    if (scene.measurements.empty()) return;
    UiPainter& o = painter_;
    auto effects = sceneEffects(scene);
    if (!effects) return;
    std::optional<SliceScreen> screen;
    if (pane != Pane::Volume) {
        auto s = paneSliceScreen(scene, pane, rect);
        if (!s) return;
        screen = *s;
    }
    const glm::dvec2 origin(rect.x, rect.y);
    const int w = static_cast<int>(rect.w), h = static_cast<int>(rect.h);
    if (!screen && f.machine.volumePicker() && !f.machine.moving()) {
        // Depth-tested at rest: a pick per piece is too much for every frame of a turn.
        const std::string key = volfocus::format("{}x{}\n", w, h) + viewStateText(scene);
        if (key != rulerKey_) {
            rulerKey_ = key;
            rulerHidden_.clear();
            const VolumePicker& picker = f.machine.volumePicker();
            const PickAt pickAt = [&](glm::dvec2 point) { return picker(scene, point, w, h); };
            for (const Measurement& m : scene.measurements) {
                auto hidden = hiddenRulerPieces(scene.geometry, scene.camera, *effects, w, h, m.fromLps, m.toLps,
                                                render::kRulerSegments, pickAt);
                rulerHidden_.push_back(hidden ? *hidden : std::vector<bool>());
            }
        }
    }
    const bool tested = !screen && rulerHidden_.size() == scene.measurements.size() && !f.machine.moving() &&
                        rulerKey_ == volfocus::format("{}x{}\n", w, h) + viewStateText(scene);
    std::vector<Rect> placed;         // the numbers drawn so far
    std::vector<std::string> legend;  // and what they measure
    for (std::size_t i = 0; i < scene.measurements.size(); ++i) {
        const Measurement& m = scene.measurements[i];
        const auto lines = screen ? render::sliceRulerLines(*screen, m.fromLps, m.toLps)
                                  : render::volumeRulerLines(scene.camera, scene.geometry, *effects, m.fromLps, m.toLps,
                                                             w, h, tested ? &rulerHidden_[i] : nullptr);
        std::optional<glm::dvec2> topmost;
        for (const auto& line : lines) {
            const auto part = clipped(origin + line.from, origin + line.to, rect);
            if (!part) continue;
            o.line(part->first, part->second, line.colour, std::max(2.0, 3 * l.scale));
            for (glm::dvec2 p : {part->first, part->second})
                if (!topmost || p.y < topmost->y) topmost = p;
        }
        if (!topmost) continue;
        const std::string tag = std::to_string(i + 1);
        drawMeasurementTag(o, l, rect, tag, *topmost, placed);
        legend.push_back(tag + "  " + distanceText(scene, m));
        // A neck carries its dome's ratio on a line of its own.
        if (domeOfNeck(scene.measurements, i)) {
            auto ratio = domeNeckRatioOf(scene.measurements, i, scene.geometry);
            legend.push_back("    " + (ratio ? domeNeckText(*ratio) : std::string("no dome/neck ratio")));
        }
        // A height, its aspect ratio.
        if (neckOfHeight(scene.measurements, i)) {
            auto ratio = aspectRatioOf(scene.measurements, i, scene.geometry);
            legend.push_back("    " + (ratio ? aspectRatioText(*ratio) : std::string("no aspect ratio")));
        }
    }
    drawMeasurementLegend(o, l, rect, legend);
}

// Measure mode: the cursor over its pane, and the first point once placed.
void KioskScreens::drawMeasureCursor(const Frame& f, Pane pane, const Rect& rect) {
    const ScreenLayout& l = f.layout;
    if (!placesPoints(f.machine.mode()) || f.machine.measurePane() != pane) return;
    UiPainter& o = painter_;
    const glm::dvec2 c = f.machine.measureCursor();
    const double arm = 14 * l.scale + 4, gap = 3 * l.scale + 1, thick = std::max(2.0, 2 * l.scale);
    for (glm::dvec2 dir : {glm::dvec2(1, 0), glm::dvec2(-1, 0), glm::dvec2(0, 1), glm::dvec2(0, -1)})
        if (auto part = clipped(c + dir * gap, c + dir * arm, rect)) o.line(part->first, part->second, kYellow, thick);
    if (const auto& start = f.machine.measureStart()) {
        auto screen = paneSliceScreen(f.machine.scene(), pane, rect);
        if (!screen) return;
        if (auto p = pixelShowing(*screen, *start)) {
            const glm::dvec2 q = glm::dvec2(rect.x, rect.y) + *p;
            const double r = 6 * l.scale + 3;
            o.line(q - glm::dvec2(r, r), q + glm::dvec2(r, r), render::kRulerColour, thick);
            o.line(q - glm::dvec2(r, -r), q + glm::dvec2(r, -r), render::kRulerColour, thick);
        }
    }
}

// Focus here: the point it picked, marked in every view that shows it, and
// in its mode the cursor over the 3D view.
void KioskScreens::drawFocusPick(const Frame& f, Pane pane, const Rect& rect) {
    const ScreenLayout& l = f.layout;
    const Scene& scene = f.machine.scene();
    UiPainter& o = painter_;
    const double thick = std::max(2.0, 2 * l.scale);
    if (pane == Pane::Volume && f.machine.mode() == Mode::FocusHere) {
        if (const auto c = f.machine.focusCursor()) {
            const double arm = 14 * l.scale + 4, gap = 3 * l.scale + 1;
            for (glm::dvec2 dir : {glm::dvec2(1, 0), glm::dvec2(-1, 0), glm::dvec2(0, 1), glm::dvec2(0, -1)})
                if (auto part = clipped(*c + dir * gap, *c + dir * arm, rect))
                    o.line(part->first, part->second, kYellow, thick);
        }
    }
    if (!scene.focusPickLps) return;
    std::optional<glm::dvec2> at;
    if (pane == Pane::Volume) {
        auto effects = sceneEffects(scene);
        if (!effects) return;
        auto shown = displayedPatientPoint(scene.geometry, *effects, *scene.focusPickLps);
        if (!shown) return;
        at = projectToScreen(scene.camera, static_cast<int>(rect.w), static_cast<int>(rect.h), *shown);
    } else if (auto screen = paneSliceScreen(scene, pane, rect)) {
        if (auto p = pixelShowing(*screen, *scene.focusPickLps)) at = *p;
    }
    if (!at) return;
    const glm::dvec2 q = glm::dvec2(rect.x, rect.y) + *at;
    const double r = 5 * l.scale + 3;
    const glm::vec4 mark(1.0f, 0.3f, 0.8f, 1.0f);
    const glm::dvec2 corners[] = {q + glm::dvec2(0, -r), q + glm::dvec2(r, 0), q + glm::dvec2(0, r),
                                  q + glm::dvec2(-r, 0)};
    for (int i = 0; i < 4; ++i)
        if (auto part = clipped(corners[i], corners[(i + 1) % 4], rect)) o.line(part->first, part->second, mark, thick);
}

void KioskScreens::drawExplore(const Frame& f) {
    for (int p = 0; p < kPaneCount; ++p)
        if (const auto& rect = f.layout.panes[static_cast<std::size_t>(p)]) drawPane(f, static_cast<Pane>(p), *rect);
    drawToolbar(f);
    if (f.machine.modeMenu().open) drawModeMenu(f);
}

// The mode menu over the panes: the groups (or the chosen group's modes)
// around the centre, each on the side its direction points to, read from
// 3 m like the mode line.
void KioskScreens::drawModeMenu(const Frame& f) {
    UiPainter& o = painter_;
    const MenuLayout menu = f.machine.modeMenuLayout();
    const double px = menu.px, line = 1.25 * px, pad = 0.25 * px;
    constexpr const char* arrows[] = {"\u25B2", "\u25B6", "\u25BC", "\u25C0"};
    o.fill(menu.area, glm::vec4(0.0f, 0.0f, 0.0f, 0.55f));
    for (const MenuItem& item : menu.items) {
        const Rect& r = item.rect;
        if (item.title.empty()) {
            o.outline(r, kGrey, 1.0);
            continue;
        }
        o.fill(r, item.current ? kActive : kButton);
        o.outline(r, kYellow, std::max(2.0, 3 * f.layout.scale));
        const std::string title = std::string(arrows[static_cast<int>(item.direction)]) + " " + item.title;
        const bool group = !item.modes[0].empty() || !item.modes[1].empty();
        const double top = group ? r.y + pad : r.y + 0.5 * (r.h - 1.17 * px);
        o.text(fitText(title, px, true, r.w - 2 * pad).first, r.x + 0.5 * r.w, top, px, kWhite, Align::Centre, true);
        for (int i = 0; i < kDirectionCount; ++i) {
            const std::string& mode = item.modes[static_cast<std::size_t>(i)];
            if (mode.empty()) continue;
            const auto [text, mpx] = fitText(std::string(arrows[i]) + " " + mode, px, false, r.w - 2 * pad);
            o.text(text, r.x + 2 * pad, top + (i + 1) * line, mpx, kGrey, Align::Left);
        }
    }
    // The centre: the group, then what the two buttons do. Button 1 and 2
    // are the joystick's and the 3D mouse's own numbers (Primary, Option).
    const Rect& c = menu.centre;
    o.fill(c, glm::vec4(glm::vec3(kBar), 1.0f));
    const double x = c.x + 0.5 * c.w, room = c.w - 2 * pad, small = 0.85 * px;
    o.text(menu.heading, x, c.y + pad, px, kYellow, Align::Centre, true);
    if (!menu.optionLabel.empty()) {
        o.text("Button 2:", x, c.y + 1.6 * px, small, kGrey, Align::Centre);
        o.text(fitText(menu.optionLabel, px, true, room).first, x, c.y + 2.6 * px, px, kWhite, Align::Centre, true);
    }
    o.text("Button 1:", x, c.y + 4.0 * px, small, kGrey, Align::Centre);
    o.text(fitText(menu.backLabel, px, true, room).first, x, c.y + 5.0 * px, px, kWhite, Align::Centre, true);
}

// The mode and its values above, the buttons below, and a hold's progress.
void KioskScreens::drawToolbar(const Frame& f) {
    const ScreenLayout& l = f.layout;
    UiPainter& o = painter_;
    const Scene& scene = f.machine.scene();
    o.fill(l.toolbar, kBar);
    // The mode line is read from 3 m (ScreenLayout's modeLinePx); only a
    // line too long for the screen is made smaller, rather than cut.
    const ModeMenu& menu = f.machine.modeMenu();
    const std::string modeLine =
        !menu.open   ? volfocus::format("{}:  {}", toString(f.machine.mode()), f.machine.modeValues())
        : menu.group ? volfocus::format("Mode menu:  push towards a mode of {}",
                                        modeGroups()[static_cast<std::size_t>(*menu.group)].name)
                     : std::string("Mode menu:  push towards a group");
    const double margin = l.scale * 16, room = l.width - 2 * margin;
    double modePx = l.modeLinePx;
    const double modeWidth = o.textWidth(modeLine, modePx, true);
    if (modeWidth > room && modeWidth > 0) modePx *= room / modeWidth;
    const double ty = l.modeLine.y + 0.5 * (l.modeLine.h - 1.17 * modePx);
    const double used = o.text(modeLine, margin, ty, modePx, kWhite, Align::Left, true);
    if (const std::string* notice = f.app.notice) {
        // Beside the mode line where it fits, else just above the toolbar;
        // read from 3 m like the mode line, since it says why a command
        // did nothing.
        const double noticePx = l.noticePx;
        const bool beside = used + margin + o.textWidth(*notice, noticePx) <= room;
        const double ny = beside ? l.modeLine.y + 0.5 * (l.modeLine.h - 1.17 * noticePx) : l.toolbar.y - 1.3 * noticePx;
        o.text(*notice, l.width - margin, ny, noticePx, kYellow, Align::Right, false, !beside);
    }
    for (const auto& b : l.buttons) {
        const bool current = b.kind == ButtonKind::Mode && b.mode == f.machine.mode();
        const Rect r{b.rect.x + 1, b.rect.y + 1, b.rect.w - 2, b.rect.h - 2};
        o.fill(r, current ? kActive : kButton);
        std::string label;
        switch (b.kind) {
        case ButtonKind::Mode: label = toString(b.mode); break;
        case ButtonKind::Option: label = f.machine.optionLabel(); break;
        case ButtonKind::Effects: label = menuActionLabel(MenuAction::ToggleEffects, scene); break;
        case ButtonKind::Maximise: label = scene.layout.maximised ? "Four panes" : "Maximise"; break;
        case ButtonKind::Reset: label = "Hold: Reset"; break;
        case ButtonKind::Close: label = "Hold: Close"; break;
        }
        double lpx = l.textPx * 0.55;
        const double w = o.textWidth(label, lpx);
        if (w > r.w - 4 && w > 0) lpx *= (r.w - 4) / w;
        o.text(label, r.x + 0.5 * r.w, r.y + 0.5 * r.h - 0.6 * lpx, lpx, kWhite, Align::Centre);
    }
    if (auto progress = f.machine.holdProgress()) {
        const Rect bar{0, l.toolbar.y - 10 * l.scale - 2, l.width * *progress, 10 * l.scale + 2};
        o.fill(bar, kRed);
        const bool close = f.machine.hold()->role == Role::Secondary || f.machine.hold()->role == Role::CloseButton;
        o.text(close ? "Keep holding to close the case" : "Keep holding to reset view and effects", l.width * 0.5,
               bar.y - l.textPx * 1.3, l.textPx, kWhite, Align::Centre, true, true);
    }
}

// Text shrunk (to 60 %) and then cut to stay inside `room` pixels.
std::pair<std::string, double> KioskScreens::fitText(std::string text, double px, bool bold, double room) {
    UiPainter& o = painter_;
    const double w = o.textWidth(text, px, bold);
    if (w > room) px = std::max(0.6 * px, px * room / w);
    while (text.size() > 4 && o.textWidth(text, px, bold) > room) text = text.substr(0, text.size() - 4) + "...";
    return {text, px};
}

void KioskScreens::drawCaseTile(const ScreenLayout& l, const Rect& r, const CaseTile& t, bool selected) {
    UiPainter& o = painter_;
    o.fill(r, selected ? glm::vec4(0.12f, 0.25f, 0.45f, 1) : kButton);
    o.outline(r, selected ? kYellow : glm::vec4(0.4f, 0.4f, 0.4f, 1), selected ? std::max(2.0, 4 * l.scale) : 1.0);
    const double px = l.textPx * 0.8, x = r.x + 0.05 * r.w;
    double y = r.y + 0.08 * r.h;
    // The thumbnail on the right of the tile, the text on the left.
    if (!t.thumbnail.empty()) o.image(t.thumbnail, {r.x + 0.62 * r.w, r.y + 0.3 * r.h, 0.34 * r.w, 0.64 * r.h});
    const double textRoom = (t.thumbnail.empty() ? 0.9 : 0.55) * r.w;
    auto [title, titlePx] = fitText(t.patientName.empty() ? t.id : t.patientName, px, true, 0.9 * r.w);
    o.text(title, x, y, titlePx, kWhite, Align::Left, true);
    y += px * 1.4;
    auto [idLine, idPx] = fitText("ID " + t.patientId + "   " + prettyDate(t.studyDate), px * 0.8, false, textRoom);
    o.text(idLine, x, y, idPx, kGrey);
    y += px * 1.2;
    auto [description, descriptionPx] = fitText(t.description, px * 0.8, false, textRoom);
    o.text(description, x, y, descriptionPx, kGrey);
    y += px * 1.2;
    if (t.broken) {
        // The reason, over as many lines as the tile holds.
        std::string rest = "BROKEN: " + t.problem;
        for (int line = 0; line < 4 && !rest.empty(); ++line, y += px * 0.9) {
            std::size_t n = rest.size();
            while (n > 8 && o.textWidth(rest.substr(0, n), px * 0.7, true) > 0.9 * r.w) n -= 4;
            o.text(rest.substr(0, n), x, y, px * 0.7, kRed, Align::Left, true);
            rest = rest.substr(n);
        }
        return;
    }
    if (t.hasSession) o.text("session recorded", x, y, px * 0.7, kCyan);
    // Marks read from 3 m (the distortion mark's size), from the tile's foot
    // up: the surgeon knows before opening it that this is not the scan as
    // the scanner wrote it.
    double markY = r.y + r.h - 0.04 * r.h - 1.17 * l.markPx;
    if (!t.warnings.empty()) {
        const std::string text = volfocus::format("{} WARNING{}", t.warnings.size(), t.warnings.size() == 1 ? "" : "S");
        auto [mark, markPx] = fitText(text, l.markPx, true, textRoom);
        o.text(mark, x, markY, markPx, kYellow, Align::Left, true);
        markY -= 1.1 * l.markPx;
    }
    if (t.resampled) {
        auto [mark, markPx] = fitText("RESAMPLED", l.markPx, true, textRoom);
        o.text(mark, x, markY, markPx, kYellow, Align::Left, true);
    }
}

// The highlighted case's import warnings, whole sentences wrapped at word
// boundaries, in the band above the toolbar at the mode line's size.
void KioskScreens::drawCaseNotes(const ScreenLayout& l, const CaseTile& t) {
    if (t.broken || (!t.resampled && t.warnings.empty())) return;
    UiPainter& o = painter_;
    const double px = l.modeLinePx, lineH = 1.2 * px, margin = l.scale * 16, room = l.width - 2 * margin;
    const int lines = std::max(1, static_cast<int>(l.caseNotes.h / lineH));
    std::vector<std::string> out{t.resampled ? "Resampled onto a regular grid on import:" : "Import warnings:"};
    if (t.warnings.empty()) out.back().pop_back();
    for (const std::string& sentence : t.warnings) {
        std::string line;
        for (std::string_view word : splitWords(sentence)) {
            const std::string longer = line.empty() ? std::string(word) : line + " " + std::string(word);
            if (!line.empty() && o.textWidth(longer, px) > room) {
                out.push_back(line);
                line = std::string(word);
            } else {
                line = longer;
            }
        }
        out.push_back(line);
    }
    o.fill(l.caseNotes, kBar);
    for (int i = 0; i < std::min(lines, static_cast<int>(out.size())); ++i) {
        const bool cut = i == lines - 1 && static_cast<int>(out.size()) > lines;
        auto [text, textPx] = fitText(
            cut ? out[static_cast<std::size_t>(i)] + " ..." : out[static_cast<std::size_t>(i)], px, i == 0, room);
        o.text(text, margin, l.caseNotes.y + 0.1 * px + i * lineH, textPx, i == 0 ? kYellow : kWhite, Align::Left,
               i == 0);
    }
}

void KioskScreens::drawCaseSelect(const Frame& f) {
    const ScreenLayout& l = f.layout;
    const TileGrid grid = f.machine.caseGrid();
    const auto& cases = f.machine.cases();
    for (std::size_t i = 0; i < grid.tiles.size(); ++i) {
        const int index = grid.first + static_cast<int>(i);
        drawCaseTile(l, grid.tiles[i], cases[static_cast<std::size_t>(index)], index == f.machine.selectedCase());
    }
    UiPainter& o = painter_;
    // More cases than rows: which ones are on screen, so that none is missed.
    const int count = static_cast<int>(cases.size()), shown = static_cast<int>(grid.tiles.size());
    if (shown < count) {
        const double px = l.textPx * 0.7;
        o.text(volfocus::format("cases {} to {} of {}", grid.first + 1, grid.first + shown, count),
               l.width - l.scale * 16, l.caseNotes.y - 1.25 * px, px, kGrey, Align::Right);
    }
    const int selected = f.machine.selectedCase();
    const CaseTile* chosen = selected >= 0 && selected < count ? &cases[static_cast<std::size_t>(selected)] : nullptr;
    if (chosen) drawCaseNotes(l, *chosen);
    o.fill(l.toolbar, kBar);
    // The stick and the puck step through the grid both ways (UiMachine's caseSelectTick).
    const bool playable = chosen && chosen->hasSession && !chosen->broken;
    const std::string hint =
        std::string("Choose a case with the joystick or the 3D mouse; button 1 (or a click) opens it") +
        (playable ? ", button 2 plays its recorded session" : "");
    o.text(hint, l.width * 0.5, l.toolbar.y + 0.25 * l.toolbar.h, l.textPx * 0.7, kWhite, Align::Centre);
}

void KioskScreens::drawCentred(const ScreenLayout& l, const std::string& title, const std::string& detail,
                               double progress) {
    UiPainter& o = painter_;
    o.text(title, l.width * 0.5, l.height * 0.35, l.textPx * 1.3, kWhite, Align::Centre, true);
    if (!detail.empty())
        o.text(detail, l.width * 0.5, l.height * 0.35 + l.textPx * 2.0, l.textPx * 0.7, kGrey, Align::Centre);
    if (progress >= 0) {
        const Rect bar{l.width * 0.2, l.height * 0.6, l.width * 0.6, l.textPx * 0.6};
        o.outline(bar, kGrey, 2);
        o.fill({bar.x + 2, bar.y + 2, (bar.w - 4) * std::clamp(progress, 0.0, 1.0), bar.h - 4}, kActive);
    }
}

void KioskScreens::draw(const UiMachine& machine, PaneRenderer& panes, const ScreenFrame& frame) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, frame.width, frame.height);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    UiPainter& o = painter_;
    o.begin(frame.width, frame.height);
    const Frame f{machine, panes, frame, machine.layout()};
    const ScreenLayout& l = f.layout;
    switch (machine.state()) {
    case State::CaseSelect: drawCaseSelect(f); break;
    case State::Loading: {
        // No progress from the generator: an estimate that never claims done.
        drawCentred(l, "Loading " + frame.loadingCase, "Hold button 2 (or Close) to cancel",
                    1.0 - std::exp(-frame.loadingSeconds / 3.0));
        o.fill(l.toolbar, kBar);
        for (const auto& b : l.buttons)
            if (b.kind == ButtonKind::Close) {
                o.fill(b.rect, kButton);
                o.text("Hold: Close", b.rect.x + 0.5 * b.rect.w, b.rect.y + 0.2 * b.rect.h, l.textPx * 0.5, kWhite,
                       Align::Centre);
            }
        break;
    }
    case State::Error: drawCentred(l, "This case cannot be opened", machine.message(), -1); break;
    case State::Explore:
    case State::Playback: drawExplore(f); break;
    }
    drawHeader(f);
    o.endFrame();
}

Result<void> writeFrame(const std::filesystem::path& dir, long frame, int width, int height) {
    Image image = Image::blank(width, height, 4);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    Image flipped = Image::blank(width, height, 4);
    for (int y = 0; y < height; ++y)
        std::copy(image.row(height - 1 - y), image.row(height - 1 - y) + image.rowBytes(), flipped.row(y));
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05ld.png", frame);
    return io::writePng(dir / name, flipped);
}

}  // namespace volfocus::kiosk
