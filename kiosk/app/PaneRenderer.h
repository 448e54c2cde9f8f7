#pragma once
// Renders the Explore screen's four panes (3D view and three slices) into
// their own targets, each only when what it shows changed.

#include "core/BodyMask.h"
#include "core/Result.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <map>
#include <string>

namespace volfocus::kiosk {

class PaneRenderer {
public:
    // `moving`: the user moves the view, so the 3D view drops to the
    // interactive quality. `bodyMask`: the case's, when it has one.
    Result<void> render(render::GpuVolume& gpu, render::VolumeRenderer& volumes, render::SliceRenderer& slices,
                        const ui::Scene& scene, const ui::ScreenLayout& layout, bool moving, const BodyMask* bodyMask);
    // A new case (or none): every target is drawn anew.
    void clear();
    render::RenderTarget* target(int pane);  // null before its first render

private:
    std::map<int, render::RenderTarget> targets_;
    std::map<int, std::string> renderedKey_;
};

}  // namespace volfocus::kiosk
