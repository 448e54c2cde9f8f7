#pragma once
// --timing: per frame the work time, and for frames that consumed input the
// time from the input's arrival to the end of the swap (also apart for
// input that came while the 3D view refined); and how long the 3D view took
// to refine to full quality once the scene came to rest.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

// Durations counted in 1 % bins from 1 us to 100 s: the median of a run
// without keeping every frame's time (8 bytes a frame grew the kiosk by
// 20 MB a day of --timing).
class DurationHistogram {
public:
    void add(double ms);
    long count() const { return count_; }
    // The element floor(q n) of the sorted times, ms, within 1 %; 0 when empty.
    double quantile(double q) const;
    double median() const { return quantile(0.5); }
    double max() const { return maxMs_; }

private:
    static constexpr double kMinMs = 1e-3, kStep = 1.01;
    static constexpr int kBins = 1852;  // log(1e8) / log(1.01)
    std::vector<long> bins_ = std::vector<long>(kBins, 0);
    long count_ = 0;
    double maxMs_ = 0.0;
};

class FrameTiming {
public:
    // At the start of a frame: no input has arrived yet.
    void beginFrame() { inputArrivalUs_.reset(); }
    // Input that arrived at `arrivalUs` (steady clock) was consumed this
    // frame; the earliest one counts.
    void inputArrived(std::int64_t arrivalUs) {
        inputArrivalUs_ = std::min(inputArrivalUs_.value_or(arrivalUs), arrivalUs);
    }
    // A frame showing the case, from its start to the end of its swap;
    // `refining`: the 3D view was refining when the frame began.
    void frameShown(std::int64_t frameStartUs, std::int64_t swappedUs, bool refining = false);
    // The 3D view's full-quality picture was finished `ms` after the scene
    // came to rest (the first frame without a change).
    void refined(double ms) { refinedMs_.add(ms); }

    // The lines printed at exit: every frame showing the case, the frames
    // with new input (the frame pacing a moving user sees) and their
    // input-to-swap latency.
    std::string summary(int width, int height, const std::string& renderer) const;

    const DurationHistogram& frames() const { return frameMs_; }
    const DurationHistogram& inputFrames() const { return inputFrameMs_; }
    const DurationHistogram& latency() const { return latencyMs_; }
    const DurationHistogram& refiningLatency() const { return refiningLatencyMs_; }
    const DurationHistogram& refinedAfterRest() const { return refinedMs_; }

private:
    std::optional<std::int64_t> inputArrivalUs_;
    DurationHistogram frameMs_, inputFrameMs_, latencyMs_, refiningLatencyMs_, refinedMs_;
};

}  // namespace volfocus::kiosk
