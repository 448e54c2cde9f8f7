#include "core/TransferFunction.h"

#include <gtest/gtest.h>

namespace volfocus {
namespace {

TEST(TransferFunctionTest, RampFollowsDicomWindowing) {
    // A CT "brain" window, centre 40 HU, width 80 HU.
    const WindowRamp brain{40.0, 80.0};
    EXPECT_DOUBLE_EQ(rampValue(brain, -1000.0), 0.0);
    EXPECT_DOUBLE_EQ(rampValue(brain, 1000.0), 1.0);
    EXPECT_NEAR(rampValue(brain, 39.5), 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(rampValue(brain, 40.0 - 0.5 - 79.0 / 2), 0.0);
    EXPECT_DOUBLE_EQ(rampValue(brain, 40.0 - 0.5 + 79.0 / 2), 1.0);
}

TEST(TransferFunctionTest, WidthOneIsAThreshold) {
    const WindowRamp bone{300.0, 1.0};
    EXPECT_EQ(rampValue(bone, 299.0), 0.0);
    EXPECT_EQ(rampValue(bone, 300.0), 1.0);
}

TEST(TransferFunctionTest, ColourLutHasGreyFromColourAndAlphaFromOpacity) {
    const TransferFunction tf{{0.0, 1000.0}, {500.0, 2.0}};
    const auto lut = buildColourLut(tf, -1000.0, 1000.0, 2001);
    ASSERT_TRUE(lut.ok());
    const glm::vec4 at0 = lut->entries[1000];  // 0 HU
    EXPECT_NEAR(at0.r, rampValue(tf.colour, 0.0), 1e-6);
    EXPECT_EQ(at0.r, at0.g);
    EXPECT_EQ(at0.r, at0.b);
    EXPECT_EQ(at0.a, 0.0f);
    EXPECT_EQ(lut->entries[2000].a, 1.0f);
}

TEST(TransferFunctionTest, RejectsBadInput) {
    EXPECT_FALSE(buildColourLut({{0, 0.5}, {0, 10}}, -1000, 1000, 256).ok());
    EXPECT_FALSE(buildColourLut({{0, 10}, {0, 10}}, 100, 100, 256).ok());
    EXPECT_FALSE(buildColourLut({{0, 10}, {0, 10}}, -1000, 1000, 1).ok());
    const auto v = validateTransferFunction({{NAN, 10}, {0, 10}});
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().message,
              "The colour ramp (centre nan HU, width 10 HU) needs a finite centre and a width of at least 1 HU.");
}

}  // namespace
}  // namespace volfocus
