#pragma once
// The frame clock: a fixed 30 Hz when frames are written (headless runs are
// deterministic), else the steady clock since the start; and, for --timing,
// what each frame took on the steady clock (kiosk/FrameTiming.h).

#include "kiosk/FrameTiming.h"

#include <cstdint>

namespace volfocus::kiosk {

// The monotonic clock in microseconds: what input arrival, the watchdog and
// --timing are measured on.
std::int64_t steadyUs();

class FrameClock {
public:
    // `fixed`: 30 Hz from 0, however long the frames take.
    void start(bool fixed);
    // At the start of frame `frame` (0 the first).
    void beginFrame(long frame);

    bool fixed() const { return fixed_; }
    std::int64_t nowUs() const { return nowUs_; }  // the frame's time since the start
    std::int64_t dtUs() const { return dtUs_; }    // since the frame before; 0 on the first
    // Since the start on the steady clock, fixed or not.
    std::int64_t runningUs() const { return steadyUs() - startUs_; }

    FrameTiming& timing() { return timing_; }
    const FrameTiming& timing() const { return timing_; }

private:
    bool fixed_ = false;
    std::int64_t startUs_ = 0, nowUs_ = 0, dtUs_ = 0;
    FrameTiming timing_;
};

}  // namespace volfocus::kiosk
