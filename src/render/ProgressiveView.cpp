#include "render/ProgressiveView.h"

#include <GLES3/gl3.h>

#include <algorithm>
#include <chrono>

#include <glm/common.hpp>

namespace volfocus::render {

namespace {
// The CPU clock around a finished draw: what the frame waits for, on any
// driver (llvmpipe has no GPU clock to ask).
template <typename Draw>
Result<double> timedDraw(Draw draw) {
    const auto start = std::chrono::steady_clock::now();
    VOLFOCUS_TRY(draw());
    glFinish();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

Result<void> ProgressiveView::ensureTarget(std::optional<RenderTarget>& target, int width, int height) {
    if (target && target->width() == width && target->height() == height) return success();
    target.reset();
    VOLFOCUS_TRY(auto made, RenderTarget::create(width, height));
    target.emplace(std::move(made));
    return success();
}

glm::ivec2 ProgressiveView::interactionSize(const ViewFrame& frame) {
    const int d = std::max(1, frame.interaction.pixelDivisor);
    return glm::max(glm::ivec2(frame.width, frame.height) / d, glm::ivec2(1));
}

// The interaction-level picture shown is of this frame's level.
bool ProgressiveView::interactionCurrent(const ViewFrame& frame) const {
    const glm::ivec2 size = interactionSize(frame);
    return interaction_ && interaction_->width() == size.x && interaction_->height() == size.y && !fullShown_;
}

bool ProgressiveView::needsDraw(const ViewFrame& frame) const {
    if (frame.changed) return true;
    // Moving, but nothing moved: what is shown stays.
    if (frame.moving) return !(interactionCurrent(frame) || fullShown_);
    return !fullShown_;
}

Result<ViewFrameWork> ProgressiveView::draw(GpuVolume& gpu, VolumeRenderer& renderer, const VolumeRenderParams& params,
                                            const ViewFrame& frame) {
    ViewFrameWork work;
    if (!needsDraw(frame)) return work;
    const int width = std::max(1, frame.width), height = std::max(1, frame.height);
    moving_ = frame.moving;
    // A budget that finishes the picture in one frame (headless runs) needs
    // no interaction-level picture first: it would be drawn and not shown.
    const bool oneFrame = frame.budget.rowsPerFrame >= height;
    if (frame.moving || (frame.changed && !oneFrame)) {
        const glm::ivec2 coarseSize = interactionSize(frame);
        VOLFOCUS_TRY(ensureTarget(interaction_, coarseSize.x, coarseSize.y));
        VolumeRenderParams coarse = params;
        coarse.raycast.stepVoxels = frame.interaction.stepVoxels;
        VOLFOCUS_TRY(work.interactionMs, timedDraw([&] { return renderer.render(gpu, coarse, *interaction_); }));
        // Refined once at rest, from the next frame on: the devices first.
        pending(params);
        return work;
    }
    const bool resized = full_ && (full_->width() != width || full_->height() != height);
    if (frame.changed || resized || !refining_) pending(params);
    if (!started_) {
        VOLFOCUS_TRY(ensureTarget(full_, width, height));
        bands_.start(width, height);
        started_ = true;
    }
    if (bands_.done()) return work;
    double spent = 0.0;
    for (;;) {
        RefinePiece piece;
        if (frame.budget.rowsPerFrame <= 0) piece = bands_.next(frame.budget, spent, work.piecesDrawn);
        else if (work.piecesDrawn == 0) piece = bands_.nextRows(frame.budget.rowsPerFrame);
        if (piece.pixels() == 0) break;
        VOLFOCUS_TRY(const double ms,
                     timedDraw([&] { return renderer.render(gpu, *refining_, *full_, GpuRaycastOptions{}, piece); }));
        bands_.rendered(piece, ms);
        ++work.piecesDrawn;
        spent += ms;
        if (!bands_.done() && frame.inputWaiting && frame.inputWaiting()) {
            work.interrupted = true;
            break;
        }
    }
    if (bands_.done()) {
        fullShown_ = true;
        work.finished = true;
    }
    return work;
}

void ProgressiveView::pending(const VolumeRenderParams& params) {
    refining_ = params;
    refining_->raycast.stepVoxels = qualityLevel(Quality::Full).stepVoxels;
    started_ = false;
    fullShown_ = false;
}

const RenderTarget* ProgressiveView::shown() const {
    if (fullShown_ && full_) return &*full_;
    return interaction_ ? &*interaction_ : nullptr;
}

std::optional<double> ProgressiveView::refining() const {
    if (fullShown_ || !refining_ || moving_) return std::nullopt;
    if (!started_ || bands_.pixels() == 0) return 0.0;
    return static_cast<double>(bands_.pixelsDone()) / static_cast<double>(bands_.pixels());
}

void ProgressiveView::clear() { *this = ProgressiveView(); }

}  // namespace volfocus::render
