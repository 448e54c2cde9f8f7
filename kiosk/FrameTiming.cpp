#include "kiosk/FrameTiming.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volfocus::kiosk {

void DurationHistogram::add(double ms) {
    const double bin = std::floor(std::log(std::max(ms, kMinMs) / kMinMs) / std::log(kStep));
    ++bins_[static_cast<std::size_t>(std::min(bin, double(kBins - 1)))];
    ++count_;
    maxMs_ = std::max(maxMs_, ms);
}

double DurationHistogram::quantile(double q) const {
    if (count_ == 0) return 0.0;
    // For q = 0.5 the upper median, the element n / 2 of the sorted times.
    const long rank = std::min(count_ - 1, static_cast<long>(q * static_cast<double>(count_)));
    long seen = 0;
    for (int i = 0; i < kBins; ++i) {
        seen += bins_[static_cast<std::size_t>(i)];
        if (seen > rank) return kMinMs * std::pow(kStep, i + 0.5);
    }
    return kMinMs * std::pow(kStep, kBins);
}

void FrameTiming::frameShown(std::int64_t frameStartUs, std::int64_t swappedUs, bool refining) {
    const double frameMs = static_cast<double>(swappedUs - frameStartUs) * 1e-3;
    frameMs_.add(frameMs);
    if (inputArrivalUs_) {
        inputFrameMs_.add(frameMs);
        const double latencyMs = static_cast<double>(swappedUs - *inputArrivalUs_) * 1e-3;
        latencyMs_.add(latencyMs);
        if (refining) refiningLatencyMs_.add(latencyMs);
    }
}

std::string FrameTiming::summary(int width, int height, const std::string& renderer) const {
    const char* pattern =
        "%ld frames showing the case at %dx%d on %s: median frame %.1f ms; %ld frames with new input: "
        "median input-to-swap %.1f ms, p95 %.1f ms, max %.1f ms\n"
        "Frame pacing with new input: median frame %.1f ms, p95 %.1f ms, max %.1f ms\n"
        "Refinement: %ld pictures refined to full quality, median %.1f ms after the scene came to rest, max %.1f "
        "ms; %ld frames with input while refining: median input-to-swap %.1f ms, max %.1f ms\n";
    auto print = [&](char* to, std::size_t size) {
        return std::snprintf(to, size, pattern, frameMs_.count(), width, height, renderer.c_str(), frameMs_.median(),
                             latencyMs_.count(), latencyMs_.median(), latencyMs_.quantile(0.95), latencyMs_.max(),
                             inputFrameMs_.median(), inputFrameMs_.quantile(0.95), inputFrameMs_.max(),
                             refinedMs_.count(), refinedMs_.median(), refinedMs_.max(), refiningLatencyMs_.count(),
                             refiningLatencyMs_.median(), refiningLatencyMs_.max());
    };
    std::string text(static_cast<std::size_t>(std::max(0, print(nullptr, 0))), '\0');
    print(text.data(), text.size() + 1);
    return text;
}

}  // namespace volfocus::kiosk
