#include "kiosk/ui/Scene.h"
#include "kiosk/ui/Command.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::ui {

namespace {
constexpr double kMinFocusHalfMm = 2.0;
constexpr double kMaxMagnification = 8.0;  // beyond this the context is a thin rim
constexpr double kMaxDistortion = 20.0;
constexpr double kMinCropSpan = 0.05;

glm::dvec3 axisDirection(const VolumeGeometry& g, int axis) { return glm::normalize(glm::dvec3(g.voxelToLps[axis])); }

void followFocus(Scene& scene) {
    if (scene.slicesLockedToFocus) scene.sliceCentreLps = focusCentreLps(scene);
}

void clampFocus(Scene& scene) {
    const glm::dvec3 extent = scene.geometry.extentMm();
    for (int a = 0; a < 3; ++a) {
        // Strictly inside: normalizeFocus wants the centre within the volume.
        scene.focus.centreMm[a] = std::clamp(scene.focus.centreMm[a], 0.0, extent[a] * (1.0 - 1e-9));
        scene.focus.halfSizeMm[a] = std::clamp(scene.focus.halfSizeMm[a], kMinFocusHalfMm, 0.5 * extent[a]);
    }
}

template <typename Enum>
Enum next(Enum value, int count) {
    return static_cast<Enum>((static_cast<int>(value) + 1) % count);
}
}  // namespace

const char* toString(Pane pane) {
    switch (pane) {
    case Pane::Axial: return "axial";
    case Pane::Coronal: return "coronal";
    case Pane::Sagittal: return "sagittal";
    case Pane::Volume: return "3D";
    }
    return "?";
}

SliceOrientation sliceOrientation(Pane pane) {
    switch (pane) {
    case Pane::Coronal: return SliceOrientation::Coronal;
    case Pane::Sagittal: return SliceOrientation::Sagittal;
    default: return SliceOrientation::Axial;
    }
}

glm::dvec3 focusCentreLps(const Scene& scene) { return volfocus::focusCentreLps(scene.geometry, scene.focus); }

glm::dvec3 lpsToVolumeDirection(const VolumeGeometry& geometry, glm::dvec3 lps) {
    return {glm::dot(lps, axisDirection(geometry, 0)), glm::dot(lps, axisDirection(geometry, 1)),
            glm::dot(lps, axisDirection(geometry, 2))};
}

SliceView sliceView(const Scene& scene, Pane pane) {
    const int i = static_cast<int>(sliceOrientation(pane));
    SliceView view = frameSlice(scene.geometry, sliceOrientation(pane), scene.sliceCentreLps);
    const SliceBasis basis = sliceBasis(view.orientation);
    view.viewHeightMm = scene.sliceViewHeightMm[static_cast<std::size_t>(i)];
    const glm::dvec2 pan = scene.slicePanMm[static_cast<std::size_t>(i)];
    view.centreLps += basis.right * pan.x + basis.up * pan.y;
    return view;
}

bool isDistorted(const Scene& scene) {
    const auto& m = scene.effects.mapping;
    switch (m.kind) {
    case MappingKind::None: return false;
    case MappingKind::Fisheye: return m.distortion > 0.0;
    default: return m.magnification > 1.0;
    }
}

Scene makeScene(const std::string& caseId, const VolumeGeometry& geometry, const FocusRegion& defaultFocus,
                const CaseLook& look, double volumeAspect) {
    Scene scene;
    scene.caseId = caseId;
    scene.geometry = geometry;
    scene.defaultFocus = defaultFocus;
    scene.look = look;
    scene.focus = defaultFocus;
    clampFocus(scene);
    if (const RenderPreset* p = findPreset(look.preset)) applyPreset(scene, *p);
    resetView(scene, volumeAspect);
    return scene;
}

Camera framedCamera(const Scene& scene, double aspect) {
    return volfocus::framedCamera(scene.geometry, scene.look.bodyBox, {Projection::Perspective, aspect, kFrameMargin});
}

bool cameraIsFramed(const Scene& scene, double aspect) {
    const Camera f = framedCamera(scene, aspect);
    const Camera& c = scene.camera;
    return c.projection == f.projection && c.target == f.target && c.orientation == f.orientation &&
           c.viewHeightMm == f.viewHeightMm && c.fieldOfViewY == f.fieldOfViewY && c.sceneRadiusMm == f.sceneRadiusMm;
}

const RenderPreset* currentPreset(const Scene& scene) {
    return scene.preset.empty() ? nullptr : findPreset(scene.preset);
}

std::vector<const RenderPreset*> presetChoices(const Scene& scene) {
    const RenderPreset* own = findPreset(scene.look.preset);
    std::vector<const RenderPreset*> out;
    for (const RenderPreset& p : builtInPresets())
        if (!own || p.values == own->values) out.push_back(&p);
    return out;
}

void applyPreset(Scene& scene, const RenderPreset& preset) {
    scene.preset = preset.name;
    scene.transfer = preset.window;
    scene.compositeMode = preset.mode;
    scene.shaded = preset.lighting.has_value();
}

std::string presetTitle(const Scene& scene) {
    const RenderPreset* p = currentPreset(scene);
    return p ? p->title : "no preset";
}

const char* renderModeName(const Scene& scene) {
    if (scene.compositeMode == CompositeMode::Mip) return "mip";
    return scene.shaded ? "shaded" : "composite";
}

const char* renderModeTitle(const Scene& scene) {
    if (scene.compositeMode == CompositeMode::Mip) return "MIP";
    return scene.shaded ? "shaded" : "as is";
}

void resetView(Scene& scene, double volumeAspect) {
    scene.camera = framedCamera(scene, volumeAspect);
    scene.effects.mapping = MappingParams{};
    scene.effects.attenuation = AttenuationParams{};
    scene.effects.highlight.enabled = false;
    scene.effects.highlight.restrictToFocus = false;
    scene.effectsSetAside.reset();
    if (const RenderPreset* own = findPreset(scene.look.preset)) {
        // The edited windows stay on the case's own preset; another preset's
        // windows would stretch its curves where nobody asked for it.
        if (scene.preset != own->name) {
            applyPreset(scene, *own);
        } else {
            scene.compositeMode = own->mode;
            scene.shaded = own->lighting.has_value();
        }
    } else {
        scene.preset.clear();
        scene.compositeMode = CompositeMode::Composite;
        scene.shaded = true;
    }
    scene.hideOutsideBody = true;
    scene.crop = CropBox{};
    const double height =
        std::max({scene.geometry.extentMm().x, scene.geometry.extentMm().y, scene.geometry.extentMm().z});
    scene.sliceViewHeightMm = {height, height, height};
    scene.slicePanMm = {};
    scene.slicesLockedToFocus = true;
    scene.sliceCentreLps = focusCentreLps(scene);
    scene.layout.maximised.reset();
    scene.measurements.clear();
    scene.focusPickLps.reset();
}

const char* toString(CommandKind kind) {
    switch (kind) {
    case CommandKind::Orbit: return "orbit";
    case CommandKind::Roll: return "roll";
    case CommandKind::Zoom: return "zoom";
    case CommandKind::Pan: return "pan";
    case CommandKind::MoveFocus: return "move-focus";
    case CommandKind::ScaleFocus: return "scale-focus";
    case CommandKind::AdjustMapping: return "adjust-mapping";
    case CommandKind::CycleMapping: return "cycle-mapping";
    case CommandKind::CycleAttenuation: return "cycle-attenuation";
    case CommandKind::AdjustAttenuation: return "adjust-attenuation";
    case CommandKind::CycleHighlight: return "cycle-highlight";
    case CommandKind::ToggleEffects: return "toggle-effects";
    case CommandKind::MoveSlice: return "move-slice";
    case CommandKind::ToggleSliceLock: return "toggle-slice-lock";
    case CommandKind::ZoomSlice: return "zoom-slice";
    case CommandKind::PanSlice: return "pan-slice";
    case CommandKind::AdjustWindow: return "adjust-window";
    case CommandKind::NextPreset: return "next-preset";
    case CommandKind::ToggleOutsideBody: return "toggle-outside-body";
    case CommandKind::AdjustCrop: return "adjust-crop";
    case CommandKind::ToggleComposite: return "toggle-composite";
    case CommandKind::SelectPane: return "select-pane";
    case CommandKind::ToggleMaximise: return "toggle-maximise";
    case CommandKind::Reset: return "reset";
    case CommandKind::OpenCase: return "open-case";
    case CommandKind::CloseCase: return "close-case";
    case CommandKind::SaveSnapshot: return "save-snapshot";
    case CommandKind::RestoreSnapshot: return "restore-snapshot";
    case CommandKind::AddMeasurement: return "add-measurement";
    case CommandKind::MoveMeasurementEnd: return "move-measurement-end";
    case CommandKind::FocusHere: return "focus-here";
    case CommandKind::ShowNotice: return "show-notice";
    case CommandKind::SendToPacs: return "send-to-pacs";
    }
    return "?";
}

bool effectsOn(const Scene& scene) {
    const auto& fx = scene.effects;
    return fx.mapping.kind != MappingKind::None || fx.attenuation.mode != AttenuationMode::Off || fx.highlight.enabled;
}

bool isSceneCommand(CommandKind kind) {
    return kind != CommandKind::OpenCase && kind != CommandKind::CloseCase && kind != CommandKind::SaveSnapshot &&
           kind != CommandKind::RestoreSnapshot && kind != CommandKind::ShowNotice && kind != CommandKind::SendToPacs;
}

namespace {
// Off, then the distance attenuation linear, quadratic, cubic (eq. 5.1-5.2),
// then the viewpoint attenuation (eq. 5.3-5.4), then off again.
void cycleAttenuation(AttenuationParams& attenuation) {
    if (attenuation.mode == AttenuationMode::Off) {
        attenuation.mode = AttenuationMode::Distance;
        attenuation.function = EffectFunction::Linear;
    } else if (attenuation.mode == AttenuationMode::Distance && attenuation.function != EffectFunction::Cubic) {
        attenuation.function = static_cast<EffectFunction>(static_cast<int>(attenuation.function) + 1);
    } else if (attenuation.mode == AttenuationMode::Distance) {
        attenuation.mode = AttenuationMode::Viewpoint;
    } else {
        attenuation.mode = AttenuationMode::Off;
    }
}

// Every effect off, their kinds kept; again: back as they were. With none
// on and none set aside there is nothing to switch.
void toggleEffects(Scene& scene) {
    auto& fx = scene.effects;
    if (const auto aside = std::exchange(scene.effectsSetAside, std::nullopt)) {
        fx.mapping.kind = aside->mapping;
        fx.attenuation.mode = aside->attenuation;
        fx.highlight.enabled = aside->highlight;
        return;
    }
    if (!effectsOn(scene)) return;
    scene.effectsSetAside = EffectsSetAside{fx.mapping.kind, fx.attenuation.mode, fx.highlight.enabled};
    fx.mapping.kind = MappingKind::None;
    fx.attenuation.mode = AttenuationMode::Off;
    fx.highlight.enabled = false;
}

// Off, then linear, quadratic, cubic (5.3.3), then cubic restricted to the
// focus, then off again.
void cycleHighlight(HighlightParams& highlight) {
    if (!highlight.enabled) {
        highlight.enabled = true;
        highlight.restrictToFocus = false;
        highlight.function = EffectFunction::Linear;
    } else if (highlight.restrictToFocus) {
        highlight.enabled = false;
        highlight.restrictToFocus = false;
    } else if (highlight.function != EffectFunction::Cubic) {
        highlight.function = static_cast<EffectFunction>(static_cast<int>(highlight.function) + 1);
    } else {
        highlight.restrictToFocus = true;
    }
}

// Shaded, then unshaded ("as is"), then MIP, then shaded again.
void cycleRendering(Scene& scene) {
    if (scene.compositeMode == CompositeMode::Mip) {
        scene.compositeMode = CompositeMode::Composite;
        scene.shaded = true;
    } else if (scene.shaded) {
        scene.shaded = false;
    } else {
        scene.compositeMode = CompositeMode::Mip;
    }
}

// The next (or, `step` -1, the previous) preset for the case's kind of
// values; from none, the case's own preset.
void stepPreset(Scene& scene, int step) {
    const auto choices = presetChoices(scene);
    if (choices.empty()) return;
    const int n = static_cast<int>(choices.size());
    int at = -1;
    for (int i = 0; i < n; ++i)
        if (choices[static_cast<std::size_t>(i)]->name == scene.preset) at = i;
    const RenderPreset* own = findPreset(scene.look.preset);
    const RenderPreset* to = nullptr;
    if (at >= 0) to = choices[static_cast<std::size_t>(((at + step) % n + n) % n)];
    else to = own ? own : choices.front();
    applyPreset(scene, *to);
}

// Pages the pane's slice along its normal, within the volume.
void moveSlice(Scene& scene, const Command& c) {
    const glm::dvec3 normal = sliceBasis(sliceOrientation(c.pane)).normal * c.value.x;
    if (scene.slicesLockedToFocus) {
        // Locked: paging a slice moves the focus, and all views follow it.
        applyCommand(scene, Command{CommandKind::MoveFocus, c.pane, 0, normal, {}});
        return;
    }
    scene.sliceCentreLps += normal;
    const glm::dmat4 toTexture = lpsToTexture(scene.geometry);
    glm::dvec3 t = glm::dvec3(toTexture * glm::dvec4(scene.sliceCentreLps, 1.0));
    t = glm::clamp(t, glm::dvec3(0.0), glm::dvec3(1.0));
    scene.sliceCentreLps = glm::dvec3(textureToLps(scene.geometry) * glm::dvec4(t, 1.0));
}

// An index out of range (a kind, an end) changes nothing.
void applyMeasurementCommand(Scene& scene, const Command& c) {
    if (c.kind == CommandKind::AddMeasurement) {
        if (c.index >= 0 && c.index < kMeasurementKindCount)
            scene.measurements.push_back({c.value, c.value2, static_cast<MeasurementKind>(c.index)});
        return;
    }
    const auto i = static_cast<std::size_t>(c.index / 2);
    if (c.index < 0 || i >= scene.measurements.size()) return;
    (c.index % 2 == 0 ? scene.measurements[i].fromLps : scene.measurements[i].toLps) = c.value;
}
}  // namespace

void applyCommand(Scene& scene, const Command& c) {
    auto& mapping = scene.effects.mapping;
    auto& attenuation = scene.effects.attenuation;
    auto& highlight = scene.effects.highlight;
    const std::size_t slice = static_cast<std::size_t>(sliceOrientation(c.pane));
    switch (c.kind) {
    case CommandKind::Orbit: {
        // Yaw about the patient's superior axis (a turntable, so the head
        // stays upright), pitch about the camera's right axis.
        scene.camera = orbit(scene.camera, glm::dvec3(0.0, 0.0, 1.0), c.value.x);
        scene.camera = orbit(scene.camera, cameraFrame(scene.camera).right, c.value.y);
        break;
    }
    case CommandKind::Roll: scene.camera = roll(scene.camera, c.value.x); break;
    case CommandKind::Zoom:
        if (c.value.x > 0.0 && std::isfinite(c.value.x)) {
            scene.camera = zoom(scene.camera, c.value.x);
            scene.camera.viewHeightMm = std::clamp(scene.camera.viewHeightMm, 10.0, 4.0 * scene.camera.sceneRadiusMm);
        }
        break;
    case CommandKind::Pan: scene.camera = pan(scene.camera, glm::dvec2(c.value), 1.0); break;
    case CommandKind::MoveFocus:
        scene.focus.centreMm += lpsToVolumeDirection(scene.geometry, c.value);
        clampFocus(scene);
        followFocus(scene);
        break;
    case CommandKind::FocusHere:
        // A point outside the volume (none is picked there) changes nothing.
        if (auto moved = focusCentredAt(scene.focus, scene.geometry, c.value)) {
            scene.focus = *moved;
            clampFocus(scene);
            followFocus(scene);
            scene.focusPickLps = c.value;
        }
        break;
    case CommandKind::ScaleFocus:
        if (c.value.x > 0.0 && std::isfinite(c.value.x)) scene.focus.halfSizeMm *= c.value.x;
        clampFocus(scene);
        break;
    case CommandKind::AdjustMapping:
        if (mapping.kind == MappingKind::Fisheye)
            mapping.distortion = std::clamp(mapping.distortion + c.value.x, 0.0, kMaxDistortion);
        else mapping.magnification = std::clamp(mapping.magnification + c.value.x, 1.0, kMaxMagnification);
        break;
    case CommandKind::CycleMapping:
        mapping.kind = next(mapping.kind, 4);
        scene.effectsSetAside.reset();
        break;
    case CommandKind::CycleAttenuation:
        cycleAttenuation(attenuation);
        scene.effectsSetAside.reset();
        break;
    case CommandKind::AdjustAttenuation:
        attenuation.viewpointPower = std::clamp(attenuation.viewpointPower + c.value.x, 1.0, 64.0);
        attenuation.regionFraction = std::clamp(attenuation.regionFraction + c.value.y, 0.0, 0.95);
        break;
    case CommandKind::CycleHighlight:
        cycleHighlight(highlight);
        scene.effectsSetAside.reset();
        break;
    case CommandKind::ToggleEffects: toggleEffects(scene); break;
    case CommandKind::MoveSlice: moveSlice(scene, c); break;
    case CommandKind::ToggleSliceLock:
        scene.slicesLockedToFocus = !scene.slicesLockedToFocus;
        followFocus(scene);
        break;
    case CommandKind::ZoomSlice:
        if (c.value.x > 0.0 && std::isfinite(c.value.x))
            scene.sliceViewHeightMm[slice] = std::clamp(scene.sliceViewHeightMm[slice] / c.value.x, 10.0, 1000.0);
        break;
    case CommandKind::PanSlice: scene.slicePanMm[slice] += glm::dvec2(c.value); break;
    case CommandKind::AdjustWindow: {
        WindowRamp& ramp = c.index == 0 ? scene.transfer.colour : scene.transfer.opacity;
        ramp.centre = std::clamp(ramp.centre + c.value.x, -1024.0, 3071.0);
        ramp.width = std::clamp(ramp.width + c.value.y, 1.0, 4096.0);
        break;
    }
    case CommandKind::AdjustCrop: {
        const int a = std::clamp(c.index, 0, 2);
        double& lo = scene.crop.min[a];
        double& hi = scene.crop.max[a];
        lo = std::clamp(lo + c.value.x, 0.0, hi - kMinCropSpan);
        hi = std::clamp(hi + c.value.y, lo + kMinCropSpan, 1.0);
        break;
    }
    case CommandKind::NextPreset: stepPreset(scene, c.value.x < 0.0 ? -1 : 1); break;
    case CommandKind::ToggleOutsideBody:
        // Without a mask there is nothing to show or hide; the flag stays as
        // it is rather than change what the screen says and not what it shows.
        if (scene.look.bodyMask) scene.hideOutsideBody = !scene.hideOutsideBody;
        break;
    case CommandKind::ToggleComposite: cycleRendering(scene); break;
    case CommandKind::SelectPane: scene.layout.active = c.pane; break;
    case CommandKind::ToggleMaximise: {
        // The body stays framed through maximising and back, unless the user
        // moved the camera since the reset (then it stays as they left it).
        const bool framed = c.value.x > 0.0 && cameraIsFramed(scene, c.value.x);
        if (scene.layout.maximised) scene.layout.maximised.reset();
        else scene.layout.maximised = scene.layout.active;
        if (framed && c.value.y > 0.0) scene.camera = framedCamera(scene, c.value.y);
        break;
    }
    case CommandKind::Reset: resetView(scene, c.value.x); break;
    case CommandKind::AddMeasurement:
    case CommandKind::MoveMeasurementEnd: applyMeasurementCommand(scene, c); break;
    case CommandKind::ShowNotice:
    case CommandKind::OpenCase:
    case CommandKind::CloseCase:
    case CommandKind::SaveSnapshot:
    case CommandKind::RestoreSnapshot:
    case CommandKind::SendToPacs: break;
    }
}

}  // namespace volfocus::ui
