#include "core/InteractionLevel.h"

#include "core/Assert.h"

#include <algorithm>
#include <optional>

namespace volfocus {

// A frame's time at another level: the rays are the pixels, (1 / d)^2 of
// the pane's, and each takes samples in proportion to 1 / step. The fixed
// cost of a frame makes the true time fall slower than this, so a finer
// level is predicted dearer than it is (refining is cautious) and a coarser
// one cheaper (the next frames at it coarsen again if need be).
double InteractionLevel::scaledMs(double ms, int from, int to) const {
    const auto at = [this](int rung) {
        const double d = std::min(bounds_.finestDivisor + rung, bounds_.coarsestDivisor);
        const int doublings = std::max(0, bounds_.finestDivisor + rung - bounds_.coarsestDivisor);
        return d * d * static_cast<double>(1 << doublings);
    };
    return ms * at(from) / at(to);
}

double InteractionLevel::stepVoxels() const {
    const int doublings = std::max(0, bounds_.finestDivisor + rung_ - bounds_.coarsestDivisor);
    return qualityLevel(Quality::Interactive).stepVoxels * static_cast<double>(1 << doublings);
}

InteractionLevel::InteractionLevel(InteractionBounds bounds)
    : bounds_(bounds),
      rung_(std::clamp(qualityLevel(Quality::Interactive).pixelDivisor, bounds.finestDivisor, bounds.coarsestDivisor) -
            bounds.finestDivisor) {
    VOLFOCUS_ASSERT(bounds.finestDivisor >= 1 && bounds.finestDivisor <= bounds.coarsestDivisor,
                    "the finest divisor is 1 or more and at most the coarsest");
    VOLFOCUS_ASSERT(bounds.stepDoublings >= 0 && bounds.stepDoublings <= 4, "the step doubles 0 to 4 times");
    VOLFOCUS_ASSERT(bounds.targetMs > 0.0, "the target frame time is positive");
}

bool InteractionLevel::rendered(double ms) {
    recentMs_[recentCount_ % kWindow] = ms;
    ++recentCount_;
    const double target = bounds_.targetMs;
    std::optional<double> coarsenFor;  // the time the coarser level is chosen for
    int next = rung_;
    if (ms > 2.0 * target) coarsenFor = ms;
    if (recentCount_ >= kWindow) {
        std::array<double, kWindow> sorted = recentMs_;
        std::sort(sorted.begin(), sorted.end());
        if (!coarsenFor && sorted[kWindow / 2] > target) coarsenFor = sorted[kWindow / 2];
        if (!coarsenFor && rung_ > 0 && scaledMs(sorted.back(), rung_, rung_ - 1) <= kFinerShare * target)
            next = rung_ - 1;
    }
    if (coarsenFor) {
        next = rung_ + 1;
        while (next < topRung() && scaledMs(*coarsenFor, rung_, next) > kCoarserShare * target) ++next;
    }
    next = std::clamp(next, 0, topRung());
    if (next == rung_) return false;
    rung_ = next;
    recentCount_ = 0;  // the next decision on frames at the new level only
    return true;
}

}  // namespace volfocus
