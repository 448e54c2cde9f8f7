#include "kiosk/ui/PaneScreen.h"

#include "core/Format.h"
#include "core/SceneSetup.h"

#include <glm/common.hpp>

#include <algorithm>

namespace volfocus::ui {

Result<std::optional<FocusContext>> sceneEffects(const Scene& s) {
    const bool any = s.effects.mapping.kind != MappingKind::None ||
                     s.effects.attenuation.mode != AttenuationMode::Off || s.effects.highlight.enabled;
    if (!any) return std::optional<FocusContext>();
    auto context = focusContextForCamera(s.geometry, s.focus, s.effects, s.camera, s.crop);
    if (!context) return context.error();
    return std::optional<FocusContext>(std::move(context.value()));
}

Result<SliceScreen> paneSliceScreen(const Scene& scene, Pane pane, const Rect& rect) {
    if (pane == Pane::Volume)
        return Error{"The 3D view shows no one depth under a pixel; a point is picked on a slice view."};
    VOLFOCUS_TRY(auto effects, sceneEffects(scene));
    // The pane's target is rect's whole pixels (PaneRenderer: slices are never coarse).
    return SliceScreen{sliceView(scene, pane), scene.geometry, effects, std::max(1, static_cast<int>(rect.w)),
                       std::max(1, static_cast<int>(rect.h))};
}

VolumeRenderParams volumeRenderParams(const Scene& scene, const std::optional<FocusContext>& effects,
                                      const BodyMask* bodyMask) {
    VolumeRenderParams params;
    params.camera = scene.camera;
    params.transfer = scene.transfer;
    params.effects = effects;
    params.raycast.mode = scene.compositeMode;
    params.preset = currentPreset(scene);
    // The preset's lighting; "shaded" asked for on a preset without any (the
    // user's choice in Rotate mode) gets the default one.
    if (scene.shaded)
        params.lighting = params.preset && params.preset->lighting ? *params.preset->lighting : Lighting{};
    // The 3D view only: the slices always show everything.
    params.bodyMask = scene.hideOutsideBody ? bodyMask : nullptr;
    params.raycast.crop = scene.crop;
    return params;
}

VolumePicker volumePicker(const Volume& volume, const BodyMask* bodyMask) {
    return [&volume, bodyMask](const Scene& scene, glm::dvec2 point, int width, int height) -> Result<VolumePick> {
        VOLFOCUS_TRY(auto effects, sceneEffects(scene));
        return pickVolume(volume, volumeRenderParams(scene, effects, bodyMask), width, height, point);
    };
}

Result<VolumePick> pickOnVolumePane(const VolumePicker& picker, const Scene& scene, const Rect& rect,
                                    glm::dvec2 point) {
    if (!picker) return Error{"No case is shown in the 3D view; there is nothing to pick."};
    // The pane's target is rect's whole pixels, as the slices'.
    const int w = std::max(1, static_cast<int>(rect.w)), h = std::max(1, static_cast<int>(rect.h));
    const glm::dvec2 local = glm::floor(point - glm::dvec2(rect.x, rect.y)) + 0.5;
    VOLFOCUS_TRY(VolumePick pick, picker(scene, local, w, h));
    if (!pick.lps) return Error{pick.missed};
    return pick;
}

}  // namespace volfocus::ui
