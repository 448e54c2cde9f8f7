#pragma once
// The 3D view's level while the user moves it, chosen from the frame times
// the kiosk measures so that a heavy scene costs resolution, not frame rate
// (the picture follows the stick on any hardware). The step stays the
// interactive one; the pixel divisor moves within bounds, with hysteresis:
// it coarsens at once when the moving frames are over the target and
// refines one step only when the finer level is predicted well under it, so
// that it does not flicker between two levels.

#include "core/SceneSetup.h"

#include <array>

namespace volfocus {

struct InteractionBounds {
    int finestDivisor = 2;  // a half of the pane per axis at most
    // A sixteenth at least: with every effect on, llvmpipe's picture of
    // phantom-tilt at 1920x1080 costs 10 s at full quality, 80 ms at an eighth.
    int coarsestDivisor = 16;
    // The 3D view's share of a moving frame: with the slices, the overlay
    // and the swap, a frame of at most 66 ms (15 frames per second).
    double targetMs = 40.0;
};

class InteractionLevel {
public:
    explicit InteractionLevel(InteractionBounds bounds = {});

    // What the next moving frame renders at: qualityLevel(Interactive)'s
    // step, divided into pixels by divisor().
    QualityLevel level() const { return {divisor_, qualityLevel(Quality::Interactive).stepVoxels}; }
    int divisor() const { return divisor_; }

    // A moving frame's 3D view, rendered at level(), took `ms` (its GPU time,
    // or the CPU clock around a finished frame). Returns whether the level
    // changed: coarser when the median of the last kWindow frames at this
    // level is over the target, or at once when one frame is over twice it;
    // one step finer when the slowest of them, scaled to the finer level's
    // pixels, is under kFinerShare of the target.
    bool rendered(double ms);

    static constexpr std::size_t kWindow = 3;
    static constexpr double kCoarserShare = 0.8;  // a coarser level aims under this share of the target
    static constexpr double kFinerShare = 0.7;

private:
    InteractionBounds bounds_;
    int divisor_;
    std::array<double, kWindow> recentMs_{};
    std::size_t recentCount_ = 0;
};

}  // namespace volfocus
