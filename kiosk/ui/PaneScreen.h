#pragma once
// A slice pane as it is on screen (core/SliceScreen.h): the slice view, the
// effects and the pane's size, exactly as the kiosk renders it
// (kiosk/PaneRenderer uses sceneEffects too), so that a pixel picked in the
// pane goes back to the tissue it shows. Pure arithmetic on the Scene: the
// state machine converts a confirmed point itself, with no GL.

#include "core/FocusContext.h"
#include "core/Result.h"
#include "core/SliceScreen.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <optional>

namespace volfocus::ui {

// The effects the views show: none when every effect is off; else the focus
// region's for the current camera (the gaze of viewpoint attenuation, eq.
// 5.4, follows it), spanning the crop box.
Result<std::optional<FocusContext>> sceneEffects(const Scene& scene);

// The slice pane `pane` (not Volume) drawn in `rect`, whose pixel (0, 0) is
// the rectangle's top-left corner.
Result<SliceScreen> paneSliceScreen(const Scene& scene, Pane pane, const Rect& rect);

}  // namespace volfocus::ui
