#include "kiosk/ui/PointerGesture.h"

#include "kiosk/ui/PaneScreen.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace volfocus::ui {

namespace {
// The modes in which a plain left drag rotates the 3D view or pages a slice.
bool isSliceMode(Mode m) { return m == Mode::Rotate || m == Mode::FocusMove || m == Mode::Slice; }

// The focus follows the pointer on the pane it was grabbed on.
Command focusMoved(const Scene& scene, Pane pane, const Rect& rect, glm::dvec2 d) {
    glm::dvec3 right, up;
    double mmPerPx;
    if (pane == Pane::Volume) {
        const CameraFrame f = cameraFrame(scene.camera);
        right = f.right;
        up = f.up;
        mmPerPx = scene.camera.viewHeightMm / rect.h;
    } else {
        const SliceBasis b = sliceBasis(sliceOrientation(pane));
        right = b.right;
        up = b.up;
        mmPerPx = sliceMmPerPixel(scene, pane, rect);
    }
    return {CommandKind::MoveFocus, pane, 0, (right * d.x - up * d.y) * mmPerPx};
}
}  // namespace

std::optional<ScreenButton> PointerGesture::press(const Scene& scene, const ScreenLayout& layout, ModeState& modes,
                                                  int button, glm::dvec2 point, const Emit& emit) {
    if (const ScreenButton* b = buttonAt(layout, point)) {
        drag_ = Drag::Toolbar;
        if (button != 0) return std::nullopt;
        return *b;
    }
    const auto pane = paneAt(layout, point);
    if (!pane) return std::nullopt;
    if (scene.layout.active != *pane) emit({CommandKind::SelectPane, *pane});
    pane_ = *pane;
    const Rect rect = *layout.panes[static_cast<std::size_t>(*pane)];
    if (modes.mode == Mode::FocusHere && button == 0 && *pane == Pane::Volume) {
        drag_ = Drag::None;  // one action: the drag after it moves nothing
        modes.focusHere.click(modes.picker, scene, layout, point, emit);
        return std::nullopt;
    }
    if (placesPoints(modes.mode) && button == 0) {
        drag_ = Drag::Measure;
        modes.measure.press(scene, layout, modes.mode, *pane, point, emit);
        return std::nullopt;
    }
    const bool inFocus = focusOnScreen(scene, *pane, rect).contains(point);
    if (button == 0 && inFocus) drag_ = Drag::Focus;
    else if (button == 2 && inFocus) drag_ = Drag::Magnify;
    else if (button == 1) drag_ = Drag::Pan;
    else if (button == 2) drag_ = Drag::ZoomRoll;
    else if (!isSliceMode(modes.mode)) drag_ = Drag::Params;
    else drag_ = *pane == Pane::Volume ? Drag::Rotate : Drag::Slice;
    return std::nullopt;
}

void PointerGesture::move(const Scene& scene, const ScreenLayout& layout, ModeState& modes, glm::dvec2 point,
                          glm::dvec2 d, const Emit& emit) const {
    if (drag_ == Drag::None || drag_ == Drag::Toolbar) return;
    const auto& shown = layout.panes[static_cast<std::size_t>(pane_)];
    if (!shown) return;
    const Rect rect = *shown;
    const bool volume = pane_ == Pane::Volume;
    switch (drag_) {
    case Drag::Rotate:
        emit({CommandKind::Orbit, pane_, 0,
              glm::dvec3(-d.x / rect.w * std::numbers::pi, -d.y / rect.h * std::numbers::pi, 0)});
        break;
    case Drag::Pan:
        if (volume) emit({CommandKind::Pan, pane_, 0, glm::dvec3(2 * d.x / rect.w, -2 * d.y / rect.h, 0)});
        else {
            const double mm = sliceMmPerPixel(scene, pane_, rect);
            emit({CommandKind::PanSlice, pane_, 0, glm::dvec3(-d.x * mm, d.y * mm, 0)});
        }
        break;
    case Drag::ZoomRoll: {
        const double factor = std::exp(-2.0 * d.y / rect.h);
        emit({volume ? CommandKind::Zoom : CommandKind::ZoomSlice, pane_, 0, glm::dvec3(factor, 0, 0)});
        if (volume && d.x != 0.0)
            emit({CommandKind::Roll, pane_, 0, glm::dvec3(-d.x / rect.w * std::numbers::pi, 0, 0)});
        break;
    }
    case Drag::Focus: emit(focusMoved(scene, pane_, rect, d)); break;
    case Drag::Magnify: emit({CommandKind::AdjustMapping, pane_, 0, glm::dvec3(-4.0 * d.y / rect.h, 0, 0)}); break;
    case Drag::Slice: {
        const double mm = sliceMmPerPixel(scene, pane_, rect);
        emit({CommandKind::MoveSlice, pane_, 0, glm::dvec3(-d.y * mm, 0, 0)});
        break;
    }
    // Half a pane height is the rates at full deflection for a second.
    case Drag::Params: applyParams(modes, scene, layout, glm::dvec2(d.x, -d.y) / (0.5 * rect.h), emit); break;
    case Drag::Measure: modes.measure.drag(scene, layout, pane_, point, emit); break;
    case Drag::None:
    case Drag::Toolbar: break;
    }
}

void PointerGesture::release(ModeState& modes) {
    drag_ = Drag::None;
    modes.measure.release();
}

void PointerGesture::wheel(const Scene& scene, const ScreenLayout& layout, glm::dvec2 point, double notches,
                           const Emit& emit) {
    const Pane p = paneAt(layout, point).value_or(scene.layout.active);
    if (p == Pane::Volume) {
        if (scene.effects.attenuation.mode == AttenuationMode::Viewpoint)
            emit({CommandKind::AdjustAttenuation, p, 0, glm::dvec3(notches, 0, 0)});
        else emit({CommandKind::Zoom, p, 0, glm::dvec3(std::pow(1.1, notches), 0, 0)});
    } else {
        const glm::dvec3 spacing = scene.geometry.spacingMm;
        emit({CommandKind::MoveSlice, p, 0, glm::dvec3(notches * std::min({spacing.x, spacing.y, spacing.z}), 0, 0)});
    }
}

}  // namespace volfocus::ui
