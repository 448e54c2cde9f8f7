#include "kiosk/FrameTiming.h"

#include <gtest/gtest.h>

using namespace volfocus::kiosk;

TEST(FrameTimingTest, MedianAndP95OfAKnownRunWithinOnePercent) {
    DurationHistogram h;
    EXPECT_EQ(h.median(), 0.0);
    for (int i = 1; i <= 100; ++i) h.add(i);  // 1 .. 100 ms
    EXPECT_EQ(h.count(), 100);
    EXPECT_NEAR(h.median(), 51.0, 0.51);  // the upper median, element 50 of 0..99
    EXPECT_NEAR(h.quantile(0.95), 96.0, 0.96);
    EXPECT_EQ(h.max(), 100.0);
}

TEST(FrameTimingTest, TimesBeyondTheRangeLandInItsEndBins) {
    DurationHistogram h;
    h.add(0.0);
    h.add(1e9);
    EXPECT_LE(h.quantile(0.0), 1.01e-3);
    EXPECT_NEAR(h.quantile(0.99), 1e5, 1e3);  // 100 s, the last bin
    EXPECT_EQ(h.max(), 1e9);
}

TEST(FrameTimingTest, LatencyRunsFromTheEarliestInputOfTheFrameToItsSwap) {
    FrameTiming t;
    t.beginFrame();
    t.frameShown(0, 10'000);  // no input: counts for the frame times only
    t.beginFrame();
    t.inputArrived(95'000);
    t.inputArrived(90'000);
    t.frameShown(100'000, 120'000);
    EXPECT_EQ(t.frames().count(), 2);
    EXPECT_EQ(t.inputFrames().count(), 1);
    EXPECT_NEAR(t.inputFrames().median(), 20.0, 0.2);
    EXPECT_NEAR(t.latency().median(), 30.0, 0.3);
    const std::string s = t.summary(1280, 720, "llvmpipe");
    EXPECT_NE(s.find("2 frames showing the case at 1280x720 on llvmpipe"), std::string::npos) << s;
    EXPECT_NE(s.find("1 frames with new input: median input-to-swap 30."), std::string::npos) << s;
    EXPECT_NE(s.find("Frame pacing with new input: median frame 20."), std::string::npos) << s;
}

TEST(FrameTimingTest, InputWhileRefiningAndTheTimeToFullQualityHaveTheirOwnLine) {
    FrameTiming t;
    t.beginFrame();
    t.inputArrived(0);
    t.frameShown(0, 40'000, false);  // moving
    t.beginFrame();
    t.inputArrived(100'000);
    t.frameShown(100'000, 160'000, true);  // a nudge while the picture refined
    t.refined(1500.0);
    EXPECT_EQ(t.refiningLatency().count(), 1);
    EXPECT_NEAR(t.refiningLatency().median(), 60.0, 0.6);
    const std::string s = t.summary(1920, 1080, "llvmpipe");
    EXPECT_NE(s.find("Refinement: 1 pictures refined to full quality, median 15"), std::string::npos) << s;
    // The median within the histogram's 1 % bins, the max exact.
    EXPECT_NE(s.find("1 frames with input while refining: median input-to-swap 59.9 ms, max 60.0 ms"),
              std::string::npos)
        << s;
    EXPECT_NE(s.find("2 frames with new input"), std::string::npos) << s;
}
