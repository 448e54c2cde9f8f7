// The moving 3D view's level follows the frame times it is fed (synthetic:
// no wall clock), within its bounds and without flickering.

#include "core/InteractionLevel.h"

#include <gtest/gtest.h>

#include <vector>

namespace volfocus {
namespace {

// A scene whose 3D view costs `fullPaneMs` at divisor 1 and the
// interactive step: a frame at divisor d and step s costs fullPaneMs / d^2,
// in proportion to the samples (1 / s), plus a fixed `overheadMs`.
double frameMs(double fullPaneMs, double overheadMs, QualityLevel at) {
    const double samples = qualityLevel(Quality::Interactive).stepVoxels / at.stepVoxels;
    return fullPaneMs / (at.pixelDivisor * at.pixelDivisor) * samples + overheadMs;
}

double frameMs(double fullPaneMs, double overheadMs, int divisor) {
    return frameMs(fullPaneMs, overheadMs, {divisor, qualityLevel(Quality::Interactive).stepVoxels});
}

// The divisors of `frames` moving frames of a scene, one per frame.
std::vector<int> drive(InteractionLevel& level, double fullPaneMs, double overheadMs, int frames) {
    std::vector<int> divisors;
    for (int f = 0; f < frames; ++f) {
        divisors.push_back(level.divisor());
        level.rendered(frameMs(fullPaneMs, overheadMs, level.level()));
    }
    return divisors;
}

struct SceneCase {
    const char* name;
    double fullPaneMs;  // the 3D view at full size
    double overheadMs;
    int settles;  // the divisor it must settle on
    double settlesStep = 1.0;
};

// Bounds 2 to 16 and two doublings of the step of 1 voxel, target 40 ms.
const SceneCase kScenes[] = {
    // 200 ms at full size: 50 ms at 1/2 is over, 22 ms at 1/3 fits.
    {"ALightSceneAtAThird", 200.0, 0.0, 3},
    // 100 ms: 25 ms at 1/2 fits and 1/2 is the finest.
    {"ALighterOneAtTheFinestLevel", 100.0, 0.0, 2},
    // 4 s at full size: 1/12 is 28 ms; 1/11 would be 33 ms, too near.
    {"AHeavySceneAtATwelfth", 4000.0, 0.0, 12},
    // 15 s: 59 ms at 1/16, 29 ms with the step doubled there.
    {"AHeavierSceneAtTheCoarsestWithTheStepDoubled", 15000.0, 0.0, 16, 2.0},
    // 40 s: 78 ms at 1/16 and step 2, 39 ms at step 4.
    {"AVeryHeavySceneAtStep4", 40000.0, 0.0, 16, 4.0},
    // 100 s: 98 ms even at the coarsest rung, where it stays (resolution
    // gives way only so far).
    {"AnImpossibleSceneAtTheCoarsest", 100000.0, 0.0, 16, 4.0},
    // 1 s: 1/5 is 40 ms (not under), 1/6 is 28 ms.
    {"AMidSceneBetween", 1000.0, 0.0, 6},
    // 10 ms of fixed cost per frame that no divisor removes.
    {"AFixedCostPerFrame", 600.0, 10.0, 5},
};

class InteractionLevelScenes : public testing::TestWithParam<SceneCase> {};

TEST_P(InteractionLevelScenes, SettleOnTheFinestLevelThatHoldsTheTargetAndStay) {
    const SceneCase& c = GetParam();
    InteractionLevel level;
    const std::vector<int> divisors = drive(level, c.fullPaneMs, c.overheadMs, 60);
    // Settled within 12 frames, and no change in the 48 after: no flicker.
    for (std::size_t f = 12; f < divisors.size(); ++f) EXPECT_EQ(divisors[f], c.settles) << "frame " << f;
    EXPECT_EQ(level.stepVoxels(), c.settlesStep);
}

INSTANTIATE_TEST_SUITE_P(Scenes, InteractionLevelScenes, testing::ValuesIn(kScenes),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(InteractionLevelTest, StartsAtTheInteractiveLevelWithItsStep) {
    const InteractionLevel level;
    EXPECT_EQ(level.divisor(), qualityLevel(Quality::Interactive).pixelDivisor);
    EXPECT_EQ(level.level().stepVoxels, qualityLevel(Quality::Interactive).stepVoxels);
}

TEST(InteractionLevelTest, StepsDownWhenFramesGetSlowAndBackUpWhenFast) {
    InteractionLevel level;
    drive(level, 200.0, 0.0, 20);
    ASSERT_EQ(level.divisor(), 3);
    // The lens goes on: 2 s at full size. One frame over twice the target
    // coarsens at once, not after three.
    EXPECT_TRUE(level.rendered(frameMs(2000.0, 0.0, 3)));
    EXPECT_GT(level.divisor(), 3);
    drive(level, 2000.0, 0.0, 20);
    EXPECT_EQ(level.divisor(), 8);
    // And off: back to a third, a step at a time.
    const std::vector<int> back = drive(level, 200.0, 0.0, 40);
    for (std::size_t f = 1; f < back.size(); ++f) EXPECT_GE(back[f - 1], back[f]) << "frame " << f;
    EXPECT_EQ(level.divisor(), 3);
}

TEST(InteractionLevelTest, OneSlowFrameAmongFastOnesDoesNotCoarsen) {
    InteractionLevel level;
    drive(level, 200.0, 0.0, 20);
    ASSERT_EQ(level.divisor(), 3);
    for (int i = 0; i < 10; ++i) {
        // Every third frame 70 ms (a hiccup under twice the target): the
        // median of three stays at 22 ms.
        EXPECT_FALSE(level.rendered(i % 3 == 0 ? 70.0 : frameMs(200.0, 0.0, 3))) << "frame " << i;
    }
}

TEST(InteractionLevelTest, KeepsItsBounds) {
    InteractionBounds bounds;
    bounds.finestDivisor = 4;
    bounds.coarsestDivisor = 5;
    InteractionLevel level(bounds);
    EXPECT_EQ(level.divisor(), 4);  // the interactive 3 is below the finest
    drive(level, 1.0, 0.0, 20);
    EXPECT_EQ(level.divisor(), 4);
    drive(level, 1e6, 0.0, 20);
    EXPECT_EQ(level.divisor(), 5);
    EXPECT_EQ(level.stepVoxels(), 4.0);
    bounds.stepDoublings = 0;
    InteractionLevel fixedStep(bounds);
    drive(fixedStep, 1e6, 0.0, 20);
    EXPECT_EQ(fixedStep.level().stepVoxels, qualityLevel(Quality::Interactive).stepVoxels);
}

TEST(InteractionLevelTest, TheStepComesBackBeforeTheResolution) {
    InteractionLevel level;
    drive(level, 15000.0, 0.0, 20);
    ASSERT_EQ(level.level().stepVoxels, 2.0);
    // The effects go off: back to a finer step first, then finer pixels.
    level.rendered(frameMs(1000.0, 0.0, level.level()));
    level.rendered(frameMs(1000.0, 0.0, level.level()));
    level.rendered(frameMs(1000.0, 0.0, level.level()));
    EXPECT_EQ(level.divisor(), 16);
    EXPECT_EQ(level.stepVoxels(), 1.0);
    drive(level, 1000.0, 0.0, 60);
    EXPECT_EQ(level.divisor(), 6);
}

}  // namespace
}  // namespace volfocus
