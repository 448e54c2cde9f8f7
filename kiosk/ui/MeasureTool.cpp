#include "kiosk/ui/MeasureTool.h"

#include "kiosk/ui/PaneScreen.h"
#include "kiosk/ui/SceneText.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cstdio>

namespace volfocus::ui {

namespace {
constexpr double kCursorPanes = 0.5;  // the cursor at full deflection: pane heights per second
constexpr double kGrabPx = 16.0;      // a click this near a measurement's end (at 1080 lines) drags it

Rect paneRect(const ScreenLayout& layout, Pane pane) { return *layout.panes[static_cast<std::size_t>(pane)]; }
}  // namespace

std::optional<Pane> MeasureTool::pane(const Scene& scene, const ScreenLayout& layout) {
    auto shown = [&](Pane p) { return layout.panes[static_cast<std::size_t>(p)].has_value(); };
    if (scene.layout.active != Pane::Volume && shown(scene.layout.active)) return scene.layout.active;
    for (Pane p : {Pane::Axial, Pane::Coronal, Pane::Sagittal})
        if (shown(p)) return p;
    if (shown(Pane::Volume)) return Pane::Volume;
    return std::nullopt;
}

glm::dvec2 MeasureTool::cursor(const Scene& scene, const ScreenLayout& layout) const {
    const auto p = pane(scene, layout);
    if (!p) return glm::dvec2(0.0);
    const Rect r = paneRect(layout, *p);
    const glm::dvec2 local = glm::clamp(cursor_.value_or(glm::dvec2(0.5 * r.w, 0.5 * r.h)), glm::dvec2(0.0),
                                        glm::dvec2(std::max(0.0, r.w - 1), std::max(0.0, r.h - 1)));
    return glm::dvec2(r.x, r.y) + local;
}

void MeasureTool::moveCursor(const Scene& scene, const ScreenLayout& layout, glm::dvec2 amount) {
    const auto p = pane(scene, layout);
    if (!p) return;
    const Rect r = paneRect(layout, *p);
    cursor_ = cursor(scene, layout) - glm::dvec2(r.x, r.y) + amount * (kCursorPanes * r.h);
    cursor_ = cursor(scene, layout) - glm::dvec2(r.x, r.y);  // kept on the pane
}

Result<glm::dvec3> MeasureTool::pointUnderCursor(const Scene& scene, const ScreenLayout& layout) const {
    const auto p = pane(scene, layout);
    if (!p) return Error{"No view is on screen; a point is picked on a view."};
    return pointAt(scene, layout, *p, cursor(scene, layout));
}

Result<glm::dvec3> MeasureTool::pointAt(const Scene& scene, const ScreenLayout& layout, Pane on,
                                        glm::dvec2 point) const {
    const Rect r = paneRect(layout, on);
    if (on == Pane::Volume) {
        VOLFOCUS_TRY(auto pick, pickOnVolumePane(picker_, scene, r, point));
        return *pick.lps;
    }
    VOLFOCUS_TRY(auto screen, paneSliceScreen(scene, on, r));
    // The pixel's centre: what the slice renderer samples there.
    return patientPointAt(screen, glm::floor(point - glm::dvec2(r.x, r.y)) + 0.5);
}

void MeasureTool::refuse(const std::string& why, Pane on, const Emit& emit) {
    refusal_ = why;
    emit({CommandKind::ShowNotice, on, 0, {}, refusal_});
}

void MeasureTool::place(const Scene& scene, const ScreenLayout& layout, Mode mode, const Emit& emit) {
    const Pane on = pane(scene, layout).value_or(Pane::Volume);
    placePoint(scene, mode, on, pointUnderCursor(scene, layout), emit);
}

void MeasureTool::placePoint(const Scene& scene, Mode mode, Pane on, const Result<glm::dvec3>& lps, const Emit& emit) {
    if (!lps) return refuse(lps.error().message, on, emit);
    const MeasurementKind next = nextKind(scene, mode);
    if (next == MeasurementKind::DomeHeight) {
        // One point: the height runs from the neck's centre.
        const Measurement& neck = scene.measurements.back();  // nextKind: the last is the neck
        refusal_.clear();
        Command add{CommandKind::AddMeasurement, on, static_cast<int>(next), 0.5 * (neck.fromLps + neck.toLps)};
        add.value2 = *lps;
        start_.reset();
        emit(add);
        return;
    }
    if (!start_) {
        refusal_.clear();
        start_ = *lps;
        return;
    }
    const MeasurementKind kind = nextKind(scene, mode);
    if (kind == MeasurementKind::NeckWidth) {
        // A neck too narrow to read a ratio from is refused like a point over
        // no tissue: the first edge stays, for the other to be placed again.
        const Measurement& dome = scene.measurements.back();  // nextKind: the last is its dome
        const auto ratio = domeNeckRatio(widthBetween(scene.geometry, dome.fromLps, dome.toLps),
                                         widthBetween(scene.geometry, *start_, *lps));
        if (!ratio) return refuse(ratio.error().message, on, emit);
    }
    refusal_.clear();
    Command add{CommandKind::AddMeasurement, on, static_cast<int>(kind), *start_};
    add.value2 = *lps;
    start_.reset();
    emit(add);
}

void MeasureTool::press(const Scene& scene, const ScreenLayout& layout, Mode mode, Pane on, glm::dvec2 point,
                        const Emit& emit) {
    grabbed_ = -1;
    const Rect rect = paneRect(layout, on);
    if (on == Pane::Volume) {
        // A new point at the pick (the ends on the 3D view are not grabbed).
        const bool second = start_.has_value() || nextKind(scene, mode) == MeasurementKind::DomeHeight;
        placePoint(scene, mode, on, pointAt(scene, layout, on, point), emit);
        if (second && !start_ && refusal_.empty()) grabbed_ = 2 * static_cast<int>(scene.measurements.size()) - 1;
        else if (!second && start_) grabbed_ = kGrabStart;
        return;
    }
    auto screen = paneSliceScreen(scene, on, rect);
    if (!screen) return refuse(screen.error().message, on, emit);
    cursor_ = point - glm::dvec2(rect.x, rect.y);
    double nearest = kGrabPx * layout.scale;
    const auto& ms = scene.measurements;
    for (std::size_t i = 0; i < ms.size(); ++i)
        for (int end = 0; end < 2; ++end)
            if (auto p = pixelShowing(*screen, end == 0 ? ms[i].fromLps : ms[i].toLps)) {
                const double d = glm::distance(*p, *cursor_);
                if (d < nearest) {
                    nearest = d;
                    grabbed_ = 2 * static_cast<int>(i) + end;
                }
            }
    if (grabbed_ >= 0) return;
    const bool second = start_.has_value();
    place(scene, layout, mode, emit);
    if (second && !start_) grabbed_ = 2 * static_cast<int>(ms.size()) - 1;  // the end just placed
    else if (!second && start_) grabbed_ = kGrabStart;
}

void MeasureTool::drag(const Scene& scene, const ScreenLayout& layout, Pane on, glm::dvec2 point, const Emit& emit) {
    if (grabbed_ == -1) return;
    const Rect rect = paneRect(layout, on);
    if (on != Pane::Volume) cursor_ = point - glm::dvec2(rect.x, rect.y);
    auto lps = pointAt(scene, layout, on, point);
    if (!lps) {
        if (refusal_ != lps.error().message) refuse(lps.error().message, on, emit);
        return;
    }
    refusal_.clear();
    if (grabbed_ == kGrabStart) start_ = *lps;
    else emit({CommandKind::MoveMeasurementEnd, on, grabbed_, *lps});
}

// Dome/neck mode places a dome width, then the neck read against it.
MeasurementKind MeasureTool::nextKind(const Scene& scene, Mode mode) const {
    if (mode != Mode::DomeNeck) return MeasurementKind::Distance;
    const auto& ms = scene.measurements;
    if (ms.empty()) return MeasurementKind::DomeWidth;
    if (ms.back().kind == MeasurementKind::DomeWidth) return MeasurementKind::NeckWidth;
    if (ms.back().kind == MeasurementKind::NeckWidth && domeOfNeck(ms, ms.size() - 1))
        return MeasurementKind::DomeHeight;
    return MeasurementKind::DomeWidth;
}

std::string MeasureTool::optionLabel(const Scene& scene, Mode mode) const {
    if (mode == Mode::Measure) return start_ ? "Place second point" : "Place first point";
    if (nextKind(scene, mode) == MeasurementKind::NeckWidth)
        return start_ ? "Place neck's other edge" : "Place neck edge";
    if (nextKind(scene, mode) == MeasurementKind::DomeHeight) return "Place dome's far wall";
    return start_ ? "Place dome's other edge" : "Place dome edge";
}

std::string MeasureTool::values(const Scene& scene, const ScreenLayout& layout, Mode mode) const {
    if (!pane(scene, layout)) return "measure on a view";
    if (mode == Mode::DomeNeck) return domeNeckValues(scene);
    if (start_) return "first point placed";
    if (scene.measurements.empty()) return "no distance yet";
    return distanceText(scene, scene.measurements.back());
}

std::string MeasureTool::domeNeckValues(const Scene& scene) const {
    const auto& ms = scene.measurements;
    if (nextKind(scene, Mode::DomeNeck) == MeasurementKind::NeckWidth)
        return distanceText(scene, ms.back()) + (start_ ? "; neck: one edge placed" : "; now the neck");
    if (start_) return "dome: one edge placed";
    if (!ms.empty() && neckOfHeight(ms, ms.size() - 1)) {
        const std::size_t height = ms.size() - 1;
        auto r = aspectRatioOf(ms, height, scene.geometry);
        char text[64];
        std::snprintf(text, sizeof text, "height %.1f mm%s: ", ms[height].distanceMm(),
                      isDistorted(scene) ? " (true mm)" : "");
        return text + (r ? aspectRatioText(*r) + "; " + aspectRatioReference(*r) : r.error().message);
    }
    if (ms.empty() || !domeOfNeck(ms, ms.size() - 1)) return "no dome yet";
    const std::size_t neck = ms.size() - 1;
    auto ratio = domeNeckRatioOf(ms, neck, scene.geometry);
    char widths[64];
    std::snprintf(widths, sizeof widths, "dome %.1f mm, neck %.1f mm%s: ", ms[neck - 1].distanceMm(),
                  ms[neck].distanceMm(), isDistorted(scene) ? " (true mm)" : "");
    return widths + (ratio ? domeNeckText(*ratio) : ratio.error().message) + "; now the dome's far wall";
}

}  // namespace volfocus::ui
