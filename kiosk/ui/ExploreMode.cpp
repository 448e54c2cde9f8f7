#include "kiosk/ui/ExploreMode.h"

#include "core/Format.h"
#include "kiosk/ui/PaneScreen.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace volfocus::ui {

namespace {
using Emit = ExploreMode::Emit;

// Speeds at full deflection (rate control), per second.
constexpr double kRotateRadians = 0.5 * std::numbers::pi;
constexpr double kFocusMm = 40.0;
constexpr double kSliceMm = 30.0;
constexpr double kMagnification = 2.0;
constexpr double kDistortion = 3.0;
constexpr double kPower = 12.0;
constexpr double kRegionFraction = 0.4;
constexpr double kWindowCentreHu = 300.0;
constexpr double kWindowWidthHu = 600.0;
constexpr double kCrop = 0.3;

Pane active(const Scene& scene) { return scene.layout.active; }

// The rates move the focus on the active pane: right and up, or right and
// in depth (focus depth).
void moveFocus(ModeState& s, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
    glm::dvec3 right, up, toward;
    if (active(scene) == Pane::Volume) {
        const CameraFrame f = cameraFrame(scene.camera);
        right = f.right;
        up = f.up;
        toward = -f.forward;
    } else {
        const SliceBasis b = sliceBasis(sliceOrientation(active(scene)));
        right = b.right;
        up = b.up;
        toward = b.normal;
    }
    const glm::dvec3 move = right * a.x + (s.focusDepth ? toward : up) * a.y;
    emit({CommandKind::MoveFocus, active(scene), 0, move * kFocusMm});
}

void adjustWindow(ModeState& s, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
    emit({CommandKind::AdjustWindow, active(scene), windowRamp(s.mode),
          glm::dvec3(a.x * kWindowCentreHu, a.y * kWindowWidthHu, 0)});
}

std::string focusValues(const ModeState&, const Scene& scene, const ScreenLayout&) {
    const glm::dvec3 size = 2.0 * scene.focus.halfSizeMm;
    return volfocus::format("focus {} x {} x {} mm", std::round(size.x), std::round(size.y), std::round(size.z));
}

std::string windowValues(const ModeState& s, const Scene& scene, const ScreenLayout&) {
    const int ramp = windowRamp(s.mode);
    const WindowRamp& r = ramp == 0 ? scene.transfer.colour : scene.transfer.opacity;
    return volfocus::format("{}, {} C {} W {}", presetTitle(scene), ramp == 0 ? "colour" : "opacity",
                            std::round(r.centre), std::round(r.width));
}

std::string attenuationValues(const ModeState&, const Scene& scene, const ScreenLayout&) {
    const auto& a = scene.effects.attenuation;
    if (a.mode == AttenuationMode::Viewpoint)
        return volfocus::format("viewpoint, power {}", std::round(a.viewpointPower * 10) / 10);
    if (a.mode == AttenuationMode::Distance)
        return volfocus::format("distance, {}, region {}%", toString(a.function), std::round(a.regionFraction * 100));
    return "attenuation off";
}

std::string highlightValues(const ModeState&, const Scene& scene, const ScreenLayout&) {
    const auto& h = scene.effects.highlight;
    if (!h.enabled) return "highlight off";
    return h.restrictToFocus ? "highlight focus region" : volfocus::format("highlight {}", toString(h.function));
}

std::string magnifyValues(const ModeState&, const Scene& scene, const ScreenLayout&) {
    const auto& m = scene.effects.mapping;
    if (m.kind == MappingKind::Fisheye) return volfocus::format("fisheye d = {}", std::round(m.distortion * 10) / 10);
    return volfocus::format("{} x{}", toString(m.kind), std::round(m.magnification * 10) / 10);
}

// The option of the modes whose option is one scene command and nothing else.
template <CommandKind kind>
void emitCommand(ModeState&, const Scene&, const ScreenLayout&, const Emit& emit) {
    emit({kind});
}

void measureOption(ModeState& s, const Scene& scene, const ScreenLayout& layout, const Emit& emit) {
    s.measure.place(scene, layout, s.mode, emit);
}
void measureParams(ModeState& s, const Scene& scene, const ScreenLayout& layout, glm::dvec2 a, const Emit&) {
    s.measure.moveCursor(scene, layout, glm::dvec2(a.x, -a.y));
}
std::string measureLabel(const ModeState& s, const Scene& scene) { return s.measure.optionLabel(scene, s.mode); }
std::string measureValues(const ModeState& s, const Scene& scene, const ScreenLayout& layout) {
    return s.measure.values(scene, layout, s.mode);
}

constexpr std::array<ExploreMode, kModeCount> kModes = {{
    {.mode = Mode::Rotate,
     .option = emitCommand<CommandKind::ToggleComposite>,
     .params =
         [](ModeState&, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
             emit({CommandKind::Orbit, active(scene), 0, glm::dvec3(-a.x * kRotateRadians, a.y * kRotateRadians, 0)});
         },
     .label = [](const ModeState&, const Scene& scene) -> std::string {
         if (scene.compositeMode == CompositeMode::Mip) return "Set shaded";
         return scene.shaded ? "Set as is" : "Set MIP";
     },
     .values = [](const ModeState&, const Scene& scene, const ScreenLayout&) -> std::string {
         return volfocus::format("{} rendering", renderModeTitle(scene));
     }},
    {.mode = Mode::FocusMove,
     .option = [](ModeState& s, const Scene&, const ScreenLayout&, const Emit&) { s.focusDepth = !s.focusDepth; },
     .params = moveFocus,
     .label = [](const ModeState& s, const Scene&) -> std::string {
         return s.focusDepth ? "Move across" : "Move in depth";
     },
     .values = focusValues},
    {.mode = Mode::FocusSize,
     // Back to the case's own focus size, centre kept.
     .option =
         [](ModeState&, const Scene& scene, const ScreenLayout&, const Emit& emit) {
             const double factor = scene.defaultFocus.halfSizeMm.x / std::max(scene.focus.halfSizeMm.x, 1e-9);
             emit({CommandKind::ScaleFocus, Pane::Volume, 0, glm::dvec3(factor, 0, 0)});
         },
     .params =
         [](ModeState&, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
             emit({CommandKind::ScaleFocus, active(scene), 0, glm::dvec3(std::exp2(a.y), 0, 0)});
         },
     .label = [](const ModeState&, const Scene&) -> std::string { return "Default size"; },
     .values = focusValues},
    {.mode = Mode::Magnify,
     .option = emitCommand<CommandKind::CycleMapping>,
     .params =
         [](ModeState&, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
             const double rate = scene.effects.mapping.kind == MappingKind::Fisheye ? kDistortion : kMagnification;
             emit({CommandKind::AdjustMapping, active(scene), 0, glm::dvec3(a.y * rate, 0, 0)});
         },
     .label = [](const ModeState&, const Scene&) -> std::string { return "Next mapping"; },
     .values = magnifyValues},
    {.mode = Mode::Attenuate,
     .option = emitCommand<CommandKind::CycleAttenuation>,
     .params =
         [](ModeState&, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
             emit({CommandKind::AdjustAttenuation, active(scene), 0,
                   glm::dvec3(a.y * kPower, a.x * kRegionFraction, 0)});
         },
     .label = [](const ModeState&, const Scene&) -> std::string { return "Next attenuation"; },
     .values = attenuationValues},
    {.mode = Mode::Highlight,
     .option = emitCommand<CommandKind::CycleHighlight>,
     .label = [](const ModeState&, const Scene&) -> std::string { return "Next highlight"; },
     .values = highlightValues},
    {.mode = Mode::Slice,
     .option = emitCommand<CommandKind::ToggleSliceLock>,
     // The 3D view pages the axial slice.
     .params =
         [](ModeState&, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
             const Pane pane = active(scene) == Pane::Volume ? Pane::Axial : active(scene);
             emit({CommandKind::MoveSlice, pane, 0, glm::dvec3(a.y * kSliceMm, 0, 0)});
         },
     .label = [](const ModeState&, const Scene& scene) -> std::string {
         return scene.slicesLockedToFocus ? "Unlock slices" : "Lock slices to focus";
     },
     .values = [](const ModeState&, const Scene& scene, const ScreenLayout&) -> std::string {
         return scene.slicesLockedToFocus ? "slices locked to focus" : "slices free";
     }},
    {.mode = Mode::Window,
     .option =
         [](ModeState&, const Scene&, const ScreenLayout&, const Emit& emit) {
             emit({CommandKind::NextPreset, Pane::Volume, 0, glm::dvec3(1, 0, 0)});
         },
     .params = adjustWindow,
     .label = [](const ModeState&, const Scene&) -> std::string { return "Next preset"; },
     .values = windowValues},
    {.mode = Mode::Opacity,
     .option = emitCommand<CommandKind::ToggleOutsideBody>,
     .params = adjustWindow,
     .label = [](const ModeState&, const Scene& scene) -> std::string {
         if (!scene.look.bodyMask) return "No body mask";
         return scene.hideOutsideBody ? "Show table" : "Hide table";
     },
     .values =
         [](const ModeState& s, const Scene& scene, const ScreenLayout& layout) {
             return windowValues(s, scene, layout) + (!scene.look.bodyMask    ? ", no body mask"
                                                      : scene.hideOutsideBody ? ", table hidden"
                                                                              : ", table shown");
         }},
    {.mode = Mode::Crop,
     .option = [](ModeState& s, const Scene&, const ScreenLayout&, const Emit&) { s.cropAxis = (s.cropAxis + 1) % 3; },
     .params =
         [](ModeState& s, const Scene& scene, const ScreenLayout&, glm::dvec2 a, const Emit& emit) {
             emit({CommandKind::AdjustCrop, active(scene), s.cropAxis, glm::dvec3(a.x * kCrop, a.y * kCrop, 0)});
         },
     .label = [](const ModeState& s, const Scene&) -> std::string {
         return volfocus::format("Crop axis {}", "XYZ"[(s.cropAxis + 1) % 3]);
     },
     .values =
         [](const ModeState& s, const Scene& scene, const ScreenLayout&) {
             return volfocus::format("crop {}: {}-{}%", "XYZ"[s.cropAxis], std::round(scene.crop.min[s.cropAxis] * 100),
                                     std::round(scene.crop.max[s.cropAxis] * 100));
         }},
    {.mode = Mode::View,
     .option = [](ModeState&, const Scene& scene, const ScreenLayout& layout, const Emit& emit) -> void {
         emit(maximiseCommand(scene, layout));
     },
     // Sideways: the next or previous pane.
     .step =
         [](const Scene& scene, glm::ivec2 steps, const Emit& emit) {
             if (steps.x == 0) return;
             const int p = (static_cast<int>(active(scene)) + steps.x + kPaneCount) % kPaneCount;
             emit({CommandKind::SelectPane, static_cast<Pane>(p)});
         },
     .label = [](const ModeState&, const Scene& scene) -> std::string {
         return scene.layout.maximised ? "Show four panes" : "Maximise pane";
     },
     .values = [](const ModeState&, const Scene& scene, const ScreenLayout&) -> std::string {
         return volfocus::format("active: {}", toString(active(scene)));
     }},
    {.mode = Mode::Snapshot,
     .option =
         [](ModeState&, const Scene& scene, const ScreenLayout&, const Emit& emit) {
             emit({CommandKind::SaveSnapshot, Pane::Volume, 0, {}, scene.caseId});
         },
     .step =
         [](const Scene& scene, glm::ivec2 steps, const Emit& emit) {
             if (steps.y < 0) emit({CommandKind::RestoreSnapshot, Pane::Volume, 0, {}, scene.caseId});
         },
     .label = [](const ModeState&, const Scene&) -> std::string { return "Save snapshot"; },
     .values = [](const ModeState&, const Scene&, const ScreenLayout&) -> std::string {
         return "pull back: restore snapshot";
     }},
    {.mode = Mode::Measure,
     .option = measureOption,
     .params = measureParams,
     .label = measureLabel,
     .values = measureValues},
    {.mode = Mode::DomeNeck,
     .option = measureOption,
     .params = measureParams,
     .label = measureLabel,
     .values = measureValues},
    {.mode = Mode::FocusHere,
     .option = [](ModeState& s, const Scene& scene, const ScreenLayout& layout,
                  const Emit& emit) { s.focusHere.pickAtCursor(s.picker, scene, layout, emit); },
     .params = [](ModeState& s, const Scene&, const ScreenLayout& layout, glm::dvec2 a,
                  const Emit&) { s.focusHere.moveCursor(layout, a); },
     .label = [](const ModeState&, const Scene&) -> std::string { return "Focus here"; },
     .values = [](const ModeState& s, const Scene& scene, const ScreenLayout&) -> std::string {
         if (!s.focusHere.refusal().empty()) return s.focusHere.refusal();
         if (!scene.focusPickLps) return "point at the 3D view";
         const glm::dvec3 p = *scene.focusPickLps;
         return volfocus::format("focus at ({}, {}, {}) mm", std::round(p.x * 10) / 10, std::round(p.y * 10) / 10,
                                 std::round(p.z * 10) / 10);
     }},
    // The app writes the objects and says what it queued (a notice), then
    // what became of them (sendState); the joystick's stick does nothing here.
    {.mode = Mode::Send,
     .option =
         [](ModeState&, const Scene& scene, const ScreenLayout&, const Emit& emit) {
             emit({CommandKind::SendToPacs, Pane::Volume, 0, {}, scene.caseId});
         },
     .label = [](const ModeState&, const Scene& scene) -> std::string {
         return scene.measurements.empty() ? "Send view" : "Send view and measurements";
     },
     .values = [](const ModeState& s, const Scene&, const ScreenLayout&) -> std::string {
         return s.sendState.empty() ? "nothing sent yet: the option queues the view and its measurements" : s.sendState;
     }},
}};
}  // namespace

const std::array<ExploreMode, kModeCount>& exploreModes() { return kModes; }

const ExploreMode& exploreMode(Mode mode) { return kModes.at(static_cast<std::size_t>(mode)); }

void applyParams(ModeState& state, const Scene& scene, const ScreenLayout& layout, glm::dvec2 amount,
                 const Emit& emit) {
    if (const auto params = exploreMode(state.mode).params) params(state, scene, layout, amount, emit);
}

void applyMotion(ModeState& state, const Scene& scene, const ScreenLayout& layout, glm::dvec3 t, glm::dvec3 r,
                 double dt, const Emit& emit) {
    // Twist (rz) yaws, tilt (rx) pitches, roll (ry) rolls.
    if (r != glm::dvec3(0.0)) {
        emit({CommandKind::Orbit, Pane::Volume, 0, glm::dvec3(-r.z, -r.x, 0) * (kRotateRadians * dt)});
        if (r.y != 0.0) emit({CommandKind::Roll, Pane::Volume, 0, glm::dvec3(-r.y * kRotateRadians * dt, 0, 0)});
    }
    if (t == glm::dvec3(0.0)) return;
    if (state.mode == Mode::Rotate || state.mode == Mode::FocusMove) {
        // In the camera's frame: right, push away (ty > 0 forward), lift
        // (tz < 0 is up on these devices).
        const CameraFrame f = cameraFrame(scene.camera);
        const glm::dvec3 move = f.right * t.x + f.forward * t.y - f.up * t.z;
        emit({CommandKind::MoveFocus, Pane::Volume, 0, move * (kFocusMm * dt)});
    } else {
        applyParams(state, scene, layout, glm::dvec2(t.x, -t.z) * dt, emit);
    }
}

Command maximiseCommand(const Scene& scene, const ScreenLayout& layout) {
    Layout next = scene.layout;
    if (next.maximised) next.maximised.reset();
    else next.maximised = next.active;
    return {CommandKind::ToggleMaximise, Pane::Volume, 0,
            glm::dvec3(volumePaneAspect(layout.width, layout.height, scene.layout),
                       volumePaneAspect(layout.width, layout.height, next), 0)};
}

}  // namespace volfocus::ui
