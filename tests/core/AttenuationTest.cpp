#include "core/Attenuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace volfocus {
namespace {

struct Interval {
    double lo, hi;
};

// Displayed focus intervals: central, touching each edge, degenerate (a
// fisheye focal point), whole volume.
const std::vector<Interval> kIntervals = {{0.4, 0.6}, {0.0, 0.2},   {0.8, 1.0},  {0.5, 0.5},
                                          {0.0, 1.0}, {1e-4, 0.01}, {0.999, 1.0}};
const std::vector<double> kFractions = {0.0, 0.5, 0.9, 1.0};
const std::vector<double> kGaze = {-1.0, -0.7071, -1e-9, 0.0, 1e-9, 0.5, 1.0};

std::vector<AttenuationParams> allParams() {
    std::vector<AttenuationParams> out;
    for (double a : kFractions) {
        for (auto f : {EffectFunction::Linear, EffectFunction::Quadratic, EffectFunction::Cubic}) {
            out.push_back({AttenuationMode::Distance, f, 8.0, a});
        }
        for (double p : {1.0, 8.0, 30.0}) {
            out.push_back({AttenuationMode::Viewpoint, EffectFunction::Linear, p, a});
        }
    }
    return out;
}

TEST(AttenuationTest, StaysInUnitRangeAndRisesTowardsTheFocusOverTheGrid) {
    for (const auto& p : allParams()) {
        for (const auto& iv : kIntervals) {
            for (double g : kGaze) {
                double previous = -1.0;
                bool pastFocus = false;
                for (int i = 0; i <= 4000; ++i) {
                    const double x = i / 4000.0;
                    const double v = attenuation(p, iv.lo, iv.hi, g, x);
                    ASSERT_TRUE(std::isfinite(v));
                    ASSERT_GE(v, 0.0);
                    ASSERT_LE(v, 1.0);
                    if (x >= iv.lo && x <= iv.hi) {
                        ASSERT_EQ(v, 1.0) << "no attenuation inside the focus";
                        pastFocus = true;
                    } else if (!pastFocus) {
                        ASSERT_GE(v, previous) << "falls before the focus at x = " << x;
                    } else {
                        ASSERT_LE(v, previous) << "rises after the focus at x = " << x;
                    }
                    previous = v;
                }
            }
        }
    }
}

TEST(AttenuationTest, DistanceBasedIsEquation51And53) {
    const AttenuationParams linear{AttenuationMode::Distance, EffectFunction::Linear, 8, 0.0};
    EXPECT_DOUBLE_EQ(attenuation(linear, 0.4, 0.6, 0.0, 0.2), 0.2 / 0.4);
    EXPECT_DOUBLE_EQ(attenuation(linear, 0.4, 0.6, 0.0, 0.9), 0.1 / 0.4);
    EXPECT_DOUBLE_EQ(attenuation(linear, 0.4, 0.6, 0.0, 0.0), 0.0) << "the edge is transparent";
    const AttenuationParams cubic{AttenuationMode::Distance, EffectFunction::Cubic, 8, 0.5};
    const double r = (0.3 - 0.5 * 0.4) / (0.4 - 0.5 * 0.4);
    EXPECT_NEAR(attenuation(cubic, 0.4, 0.6, 0.0, 0.3), r * r * r, 1e-15);
    EXPECT_DOUBLE_EQ(attenuation(cubic, 0.4, 0.6, 0.0, 0.15), 0.0) << "inside the attenuation region";
}

TEST(AttenuationTest, RegionAtTheFocusEdgeMakesTheContextTransparent) {
    // a = 1 makes eq. 5.3 divide by zero; it becomes a step at the focus edge.
    const AttenuationParams p{AttenuationMode::Distance, EffectFunction::Linear, 8, 1.0};
    EXPECT_EQ(attenuation(p, 0.4, 0.6, 0.0, 0.39), 0.0);
    EXPECT_EQ(attenuation(p, 0.4, 0.6, 0.0, 0.61), 0.0);
    EXPECT_EQ(attenuation(p, 0.4, 0.6, 0.0, 0.4), 1.0);
}

TEST(AttenuationTest, ViewpointBasedAttenuatesOnlyTheSideFacingTheViewer) {
    const AttenuationParams p{AttenuationMode::Viewpoint, EffectFunction::Linear, 1.0, 0.0};
    // Viewer on the low side (gaze < 0), eq. 5.4.
    EXPECT_NEAR(attenuation(p, 0.4, 0.6, -0.6, 0.2), (1 - 0.6) + 0.5 * 0.6, 1e-15);
    EXPECT_EQ(attenuation(p, 0.4, 0.6, -0.6, 0.8), 1.0);
    EXPECT_EQ(attenuation(p, 0.4, 0.6, 0.6, 0.2), 1.0);
    // On a perpendicular axis nothing is attenuated, and the limit is smooth.
    EXPECT_EQ(attenuation(p, 0.4, 0.6, 0.0, 0.0), 1.0);
    EXPECT_NEAR(attenuation(p, 0.4, 0.6, -1e-9, 0.0), 1.0, 1e-8);
    const AttenuationParams p15{AttenuationMode::Viewpoint, EffectFunction::Linear, 15.0, 0.0};
    EXPECT_NEAR(attenuation(p15, 0.4, 0.6, -1.0, 0.2), std::pow(0.5, 15.0), 1e-15);
}

TEST(AttenuationTest, FocusTouchingTheEdgeLeavesThatSideOpaque) {
    // x'_min = 0: eq. 5.1 would be 0/0; there is no context on that side.
    const AttenuationParams p{AttenuationMode::Distance, EffectFunction::Linear, 8, 0.0};
    EXPECT_EQ(attenuation(p, 0.0, 0.2, 0.0, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(attenuation(p, 0.0, 0.2, 0.0, 0.6), 0.4 / 0.8);
}

TEST(AttenuationTest, FloatAgreesWithDouble) {
    // Bound 1e-5 over the grid. Float rounding grows with the power p and
    // with 1 / (1 - a), the cancellation in eq. 5.3's x - dist: the worst
    // case, p = 30 and a = 0.9, is 5.6e-6.
    for (const auto& p : allParams()) {
        for (const auto& iv : kIntervals) {
            for (double g : kGaze) {
                for (int i = 0; i <= 2000; ++i) {
                    const float x = static_cast<float>(i) / 2000.0f;
                    const double d = attenuation(p, static_cast<double>(static_cast<float>(iv.lo)),
                                                 static_cast<double>(static_cast<float>(iv.hi)),
                                                 static_cast<double>(static_cast<float>(g)), static_cast<double>(x));
                    const float f =
                        attenuation(p, static_cast<float>(iv.lo), static_cast<float>(iv.hi), static_cast<float>(g), x);
                    ASSERT_NEAR(static_cast<double>(f), d, 1e-5) << "x = " << x;
                }
            }
        }
    }
}

TEST(AttenuationTest, RejectsBadParameters) {
    auto bad = [](AttenuationParams p) { return !validateAttenuationParams(p).ok(); };
    EXPECT_TRUE(bad({AttenuationMode::Viewpoint, EffectFunction::Linear, 0.5, 0.0}));
    EXPECT_TRUE(bad({AttenuationMode::Viewpoint, EffectFunction::Linear, NAN, 0.0}));
    EXPECT_TRUE(bad({AttenuationMode::Distance, EffectFunction::Linear, 8, 1.5}));
    EXPECT_TRUE(bad({AttenuationMode::Distance, static_cast<EffectFunction>(7), 8, 0.0}));
    EXPECT_FALSE(bad({AttenuationMode::Distance, EffectFunction::Cubic, 30, 0.9}));
    const auto v = validateAttenuationParams({AttenuationMode::Viewpoint, EffectFunction::Linear, 100, 0});
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().message, "The viewpoint attenuation power is 100; it must be between 1 and 64.");
}

}  // namespace
}  // namespace volfocus
