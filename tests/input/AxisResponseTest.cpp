#include "input/AxisResponse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace volfocus::input;

TEST(AxisResponseTest, RestJitterInsideTheDeadZoneIsIgnored) {
    const AxisResponse response{0.15, 2.0};
    EXPECT_EQ(shapeAxis(0.1, response), 0.0);
    EXPECT_EQ(shapeAxis(-0.149, response), 0.0);
    EXPECT_EQ(shapeAxis(std::numeric_limits<double>::quiet_NaN(), response), 0.0);
}

TEST(AxisResponseTest, OutputStartsAtZeroAtTheDeadZoneEdgeAndReachesFullSpeedAtTheStop) {
    const AxisResponse response{0.2, 2.0};
    EXPECT_NEAR(shapeAxis(0.2001, response), 0.0, 1e-6);
    EXPECT_DOUBLE_EQ(shapeAxis(1.0, response), 1.0);
    EXPECT_DOUBLE_EQ(shapeAxis(-1.0, response), -1.0);
    EXPECT_DOUBLE_EQ(shapeAxis(3.0, response), 1.0);
    // Half of the live travel gives a quarter of the speed (exponent 2).
    EXPECT_NEAR(shapeAxis(0.6, response), 0.25, 1e-12);
    EXPECT_NEAR(shapeAxis(-0.6, response), -0.25, 1e-12);
}

TEST(AxisResponseTest, ShapingIsMonotonic) {
    const AxisResponse response{0.15, 1.5};
    double last = -2.0;
    for (int i = -100; i <= 100; ++i) {
        const double v = shapeAxis(i / 100.0, response);
        EXPECT_GE(v, last);
        last = v;
    }
}

TEST(AxisResponseTest, StickDeadZoneIsRadialAndKeepsTheDirection) {
    const AxisResponse response{0.2, 1.0};
    // Each component is inside a square dead zone's cross, the length is not.
    const glm::dvec2 diagonal = shapeStick({0.18, 0.18}, response);
    EXPECT_GT(diagonal.x, 0.0);
    EXPECT_NEAR(diagonal.x, diagonal.y, 1e-12);
    EXPECT_EQ(shapeStick({0.1, 0.1}, response), glm::dvec2(0.0));
    const glm::dvec2 full = shapeStick({0.0, -1.0}, response);
    EXPECT_DOUBLE_EQ(full.y, -1.0);
    EXPECT_EQ(full.x, 0.0);
}

TEST(AxisResponseTest, SdlAxisRangeReachesBothStops) {
    EXPECT_DOUBLE_EQ(normalizeSdlAxis(32767), 1.0);
    EXPECT_DOUBLE_EQ(normalizeSdlAxis(-32768), -1.0);
    EXPECT_DOUBLE_EQ(normalizeSdlAxis(0), 0.0);
}
