#include "core/InteractionLevel.h"

#include "core/Assert.h"

#include <algorithm>
#include <optional>

namespace volfocus {

namespace {
// A frame's time at divisor `to`, from one at `from`: the rays are the
// pixels, (1 / d)^2 of the pane's. The fixed cost of a frame makes the true
// time fall slower than this, so a finer level is predicted dearer than it
// is (refining is cautious) and a coarser one cheaper (the next frames at it
// coarsen again if need be).
double scaledMs(double ms, int from, int to) {
    const double r = static_cast<double>(from) / static_cast<double>(to);
    return ms * r * r;
}
}  // namespace

InteractionLevel::InteractionLevel(InteractionBounds bounds)
    : bounds_(bounds), divisor_(std::clamp(qualityLevel(Quality::Interactive).pixelDivisor, bounds.finestDivisor,
                                           bounds.coarsestDivisor)) {
    VOLFOCUS_ASSERT(bounds.finestDivisor >= 1 && bounds.finestDivisor <= bounds.coarsestDivisor,
                    "the finest divisor is 1 or more and at most the coarsest");
    VOLFOCUS_ASSERT(bounds.targetMs > 0.0, "the target frame time is positive");
}

bool InteractionLevel::rendered(double ms) {
    recentMs_[recentCount_ % kWindow] = ms;
    ++recentCount_;
    const double target = bounds_.targetMs;
    std::optional<double> coarsenFor;  // the time the coarser level is chosen for
    int next = divisor_;
    if (ms > 2.0 * target) coarsenFor = ms;
    if (recentCount_ >= kWindow) {
        std::array<double, kWindow> sorted = recentMs_;
        std::sort(sorted.begin(), sorted.end());
        if (!coarsenFor && sorted[kWindow / 2] > target) coarsenFor = sorted[kWindow / 2];
        if (!coarsenFor && divisor_ > bounds_.finestDivisor &&
            scaledMs(sorted.back(), divisor_, divisor_ - 1) <= kFinerShare * target)
            next = divisor_ - 1;
    }
    if (coarsenFor) {
        next = divisor_ + 1;
        while (next < bounds_.coarsestDivisor && scaledMs(*coarsenFor, divisor_, next) > kCoarserShare * target) ++next;
    }
    next = std::clamp(next, bounds_.finestDivisor, bounds_.coarsestDivisor);
    if (next == divisor_) return false;
    divisor_ = next;
    recentCount_ = 0;  // the next decision on frames at the new level only
    return true;
}

}  // namespace volfocus
