#pragma once
// Renders the Explore screen's four panes (3D view and three slices) into
// their own targets, each only when what it shows changed. The 3D view is a
// ProgressiveView: at once at the interaction level while the scene moves or
// changes, refined to full quality over the frames after, within a budget
// per frame; the interaction level's divisor follows the measured frame
// times (core/InteractionLevel.h).

#include "core/BodyMask.h"
#include "core/InteractionLevel.h"
#include "core/Result.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/ScreenLayout.h"
#include "render/GpuVolume.h"
#include "render/ProgressiveView.h"
#include "render/RenderTarget.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

namespace volfocus::kiosk {

// How the 3D view spends a frame.
struct PanePacing {
    // Live: the interaction level follows the frame times. Off (the fixed
    // clock of headless runs): the fixed interactive level, so that frames
    // are the same on any machine.
    bool adaptive = true;
    RefineBudget budget;                 // headless: rowsPerFrame set, the picture in one frame
    std::function<bool()> inputWaiting;  // live: the devices, asked between the refinement's pieces
};

class PaneRenderer {
public:
    explicit PaneRenderer(PanePacing pacing = {}) : pacing_(std::move(pacing)) {}
    void setPacing(PanePacing pacing) { pacing_ = std::move(pacing); }

    // `moving`: the user moves the view, so the 3D view drops to the
    // interaction level. `bodyMask`: the case's, when it has one.
    Result<void> render(render::GpuVolume& gpu, render::VolumeRenderer& volumes, render::SliceRenderer& slices,
                        const ui::Scene& scene, const ui::ScreenLayout& layout, bool moving, const BodyMask* bodyMask);
    // A new case (or none): every target is drawn anew.
    void clear();
    // The same case drawn otherwise (its gradient texture came in): the 3D
    // view is drawn anew, keeping what it learnt of its pixels' cost and
    // its interaction level.
    void redrawVolume() { volumeKey_.clear(); }
    const render::RenderTarget* target(int pane) const;  // null before its first render

    // The 3D view refines: the share of its rows drawn; none when final.
    std::optional<double> refining() const { return volume_.refining(); }
    // The time from rest to the finished full-quality picture, once per
    // picture finished since the last call.
    std::optional<double> takeRefinedMs();
    int interactionDivisor() const { return level_.divisor(); }

private:
    PanePacing pacing_;
    render::ProgressiveView volume_;
    std::string volumeKey_;
    InteractionLevel level_;
    std::optional<std::int64_t> restSinceUs_;  // the first frame at rest of the picture refining
    std::optional<double> refinedMs_;
    std::map<int, render::RenderTarget> slices_;
    std::map<int, std::string> sliceKey_;
};

}  // namespace volfocus::kiosk
