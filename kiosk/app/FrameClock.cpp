#include "kiosk/app/FrameClock.h"

#include <chrono>

namespace volfocus::kiosk {

std::int64_t steadyUs() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void FrameClock::start(bool fixed) {
    fixed_ = fixed;
    startUs_ = steadyUs();
    nowUs_ = 0;
}

void FrameClock::beginFrame(long frame) {
    constexpr std::int64_t kFrameUs = 33'333;
    timing_.beginFrame();
    const std::int64_t nowUs = fixed_ ? frame * kFrameUs : steadyUs() - startUs_;
    dtUs_ = frame == 0 ? 0 : nowUs - nowUs_;
    nowUs_ = nowUs;
}

}  // namespace volfocus::kiosk
