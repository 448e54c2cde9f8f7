#pragma once
// A slice pane as it is on screen (core/SliceScreen.h): the slice view, the
// effects and the pane's size, exactly as the kiosk renders it
// (kiosk/PaneRenderer uses sceneEffects too), so that a pixel picked in the
// pane goes back to the tissue it shows. Pure arithmetic on the Scene: the
// state machine converts a confirmed point itself, with no GL.

#include "core/BodyMask.h"
#include "core/FocusContext.h"
#include "core/RenderParams.h"
#include "core/Result.h"
#include "core/SliceScreen.h"
#include "core/Volume.h"
#include "core/VolumePick.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"

#include <functional>
#include <optional>

namespace volfocus::ui {

// The effects the views show: none when every effect is off; else the focus
// region's for the current camera (the gaze of viewpoint attenuation, eq.
// 5.4, follows it), spanning the crop box.
Result<std::optional<FocusContext>> sceneEffects(const Scene& scene);

// The slice pane `pane` (not Volume) drawn in `rect`, whose pixel (0, 0) is
// the rectangle's top-left corner.
Result<SliceScreen> paneSliceScreen(const Scene& scene, Pane pane, const Rect& rect);

// The 3D view's scene as the kiosk draws it (kiosk/app/PaneRenderer) and
// picks in it: camera, windows, mode, preset and its lighting, crop, the
// body mask where the scene hides what lies outside it. The step is the
// renderer's own (its interaction level) and the pick's (the reference's).
VolumeRenderParams volumeRenderParams(const Scene& scene, const std::optional<FocusContext>& effects,
                                      const BodyMask* bodyMask);

// The pick at `point` (pixels of the 3D pane, (0, 0) its top-left corner)
// of a width x height 3D pane showing `scene` (core/VolumePick.h). The app
// makes one for the case it shows (volumePicker); none before a case is shown.
using VolumePicker = std::function<Result<VolumePick>(const Scene& scene, glm::dvec2 point, int width, int height)>;

// The picker of a case's voxels and body mask (none: not CT), which must
// outlive it.
VolumePicker volumePicker(const Volume& volume, const BodyMask* bodyMask);

// The pick under window pixel `point` on the 3D pane (`rect`) with `picker`:
// the pixel's centre, as the renderer samples it. A miss, or no picker, is
// an Error with the sentence saying why.
Result<VolumePick> pickOnVolumePane(const VolumePicker& picker, const Scene& scene, const Rect& rect, glm::dvec2 point);

}  // namespace volfocus::ui
