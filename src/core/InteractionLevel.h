#pragma once
// The 3D view's level while the user moves it, chosen from the frame times
// the kiosk measures so that a heavy scene costs resolution, not frame rate
// (the picture follows the stick on any hardware). The levels are a ladder:
// the pixel divisor from the finest to the coarsest at the interactive
// step, then, at the coarsest divisor, the step doubled. The level moves
// with hysteresis: it coarsens at once when the moving frames are over the
// target and refines one rung only when the finer one is predicted well
// under it, so that it does not flicker between two levels.

#include "core/SceneSetup.h"

#include <algorithm>
#include <array>

namespace volfocus {

struct InteractionBounds {
    int finestDivisor = 2;  // a half of the pane per axis at most
    // A sixteenth at least: with every effect on, llvmpipe's picture of
    // phantom-tilt at 1920x1080 costs 10 s at full quality, 80 ms at an eighth.
    int coarsestDivisor = 16;
    // At the coarsest divisor, the step doubled this many times at most: a
    // sixteenth of 1920 x 938 is 120 x 58 pixels, where a pixel spans 4 or
    // more voxels of a head and a step of up to 4 voxels loses little it
    // shows. The noisy phantom with every effect there: 776 fetches a pixel
    // and 79 ms at step 1, 468 and 50 ms at step 2 (llvmpipe).
    int stepDoublings = 2;
    // The 3D view's share of a moving frame: with the slices, the overlay
    // and the swap, a frame of at most 66 ms (15 frames per second).
    double targetMs = 40.0;
};

class InteractionLevel {
public:
    explicit InteractionLevel(InteractionBounds bounds = {});

    // What the next moving frame renders at.
    QualityLevel level() const { return {divisor(), stepVoxels()}; }
    int divisor() const { return std::min(bounds_.finestDivisor + rung_, bounds_.coarsestDivisor); }
    double stepVoxels() const;

    // A moving frame's 3D view, rendered at level(), took `ms` (its GPU time,
    // or the CPU clock around a finished frame). Returns whether the level
    // changed: coarser when the median of the last kWindow frames at this
    // level is over the target, or at once when one frame is over twice it;
    // one rung finer when the slowest of them, scaled to the finer level's
    // rays and samples, is under kFinerShare of the target.
    bool rendered(double ms);

    static constexpr std::size_t kWindow = 3;
    static constexpr double kCoarserShare = 0.8;  // a coarser level aims under this share of the target
    static constexpr double kFinerShare = 0.7;

private:
    int topRung() const { return bounds_.coarsestDivisor - bounds_.finestDivisor + bounds_.stepDoublings; }
    // A frame's time at rung `to`, from one at `from`.
    double scaledMs(double ms, int from, int to) const;

    InteractionBounds bounds_;
    int rung_;  // 0: the finest divisor
    std::array<double, kWindow> recentMs_{};
    std::size_t recentCount_ = 0;
};

}  // namespace volfocus
