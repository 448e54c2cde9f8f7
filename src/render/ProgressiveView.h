#pragma once
// The 3D view as the kiosk shows it, so that no input waits behind a long
// frame: a changed or moving scene is drawn at once at the interaction
// level (fewer pixels, a larger step), and the full-quality picture is then
// built over the following frames in pieces that fit each frame's budget
// (core/RefinementBands.h), the devices asked between the pieces. It is
// shown when finished, whole: no band seams, no half-refined picture. Any
// change drops the refinement, and the next frame is at the interaction
// level again.

#include "core/RefinementBands.h"
#include "core/RenderParams.h"
#include "core/Result.h"
#include "core/SceneSetup.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <glm/vec2.hpp>

#include <functional>
#include <optional>

namespace volfocus::render {

struct ViewFrame {
    int width = 0, height = 0;  // the pane's pixels
    // The scene differs from the last frame's (a key the caller keeps).
    bool changed = false;
    // The user moves the view: no refinement while it lasts.
    bool moving = false;
    QualityLevel interaction = qualityLevel(Quality::Interactive);
    RefineBudget budget;
    // Asked after each piece of the refinement: true ends the frame, so that
    // the input is read and answered by the next one.
    std::function<bool()> inputWaiting;
};

// What a frame drew, for the frame budget and --timing.
struct ViewFrameWork {
    std::optional<double> interactionMs;  // the interaction-level picture, drawn and finished
    int piecesDrawn = 0;
    bool interrupted = false;  // input waited, and the frame ended before its budget
    bool finished = false;     // the full-quality picture was completed this frame
};

class ProgressiveView {
public:
    // One call a frame. `params` is the scene's; its step is set here, the
    // interaction level's or full quality's.
    Result<ViewFrameWork> draw(GpuVolume& gpu, VolumeRenderer& renderer, const VolumeRenderParams& params,
                               const ViewFrame& frame);

    // Whether draw() has anything to draw for `frame`: a change, a coarser
    // or finer interaction level while moving, or pieces left at rest.
    bool needsDraw(const ViewFrame& frame) const;

    // The picture to show: the full-quality one once finished, else the
    // interaction level's. Null before the first draw.
    const RenderTarget* shown() const;
    // Refining: the fraction of the full picture's pixels drawn; none when
    // the shown picture is final (or the user moves).
    std::optional<double> refining() const;
    // A new case: every target drawn anew.
    void clear();

private:
    static glm::ivec2 interactionSize(const ViewFrame& frame);
    bool interactionCurrent(const ViewFrame& frame) const;
    Result<void> ensureTarget(std::optional<RenderTarget>& target, int width, int height);
    // `params` is the scene to refine once at rest, at full quality.
    void pending(const VolumeRenderParams& params);

    std::optional<RenderTarget> interaction_, full_;
    std::optional<VolumeRenderParams> refining_;  // the scene shown, at full quality's step
    bool started_ = false;                        // its pieces begun
    RefinementBands bands_;
    bool fullShown_ = false;
    bool moving_ = false;  // at the last draw
};

}  // namespace volfocus::render
