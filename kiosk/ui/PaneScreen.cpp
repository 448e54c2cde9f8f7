#include "kiosk/ui/PaneScreen.h"

#include "core/Format.h"
#include "core/SceneSetup.h"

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

}  // namespace volfocus::ui
