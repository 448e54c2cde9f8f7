#include "core/Highlighting.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus {
namespace {

TEST(HighlightingTest, FallsOffOverHalfTheVolumeAndStaysInUnitRange) {
    for (auto f : {EffectFunction::Linear, EffectFunction::Quadratic, EffectFunction::Cubic}) {
        const HighlightParams p{true, f, false, {0, 1, 0}};
        for (double centre : {0.0, 0.3, 0.5, 1.0}) {
            EXPECT_DOUBLE_EQ(highlight(p, centre, centre, centre, centre), 1.0);
            for (int i = 0; i <= 1000; ++i) {
                const double x = i / 1000.0;
                const double h = highlight(p, centre, centre, centre, x);
                ASSERT_GE(h, 0.0);
                ASSERT_LE(h, 1.0);
                const double base = std::max(1 - 2 * std::abs(centre - x), 0.0);
                ASSERT_NEAR(h, std::pow(base, static_cast<int>(f)), 1e-15);
            }
        }
    }
}

TEST(HighlightingTest, RestrictedToTheFocusIsAConstantInsideIt) {
    const HighlightParams p{true, EffectFunction::Linear, true, {0, 1, 0}};
    EXPECT_EQ(highlight(p, 0.5, 0.4, 0.6, 0.45), 1.0);
    EXPECT_EQ(highlight(p, 0.5, 0.4, 0.6, 0.61), 0.0);
    EXPECT_EQ(highlight(p, 0.5, 0.5, 0.5, 0.5), 0.0) << "a zero-size focus highlights nothing";
}

TEST(HighlightingTest, DisabledHighlightsNothing) {
    const HighlightParams p{false, EffectFunction::Linear, false, {0, 1, 0}};
    EXPECT_EQ(highlight(p, 0.5, 0.4, 0.6, 0.5), 0.0);
}

TEST(HighlightingTest, ColouriseIsEquation55) {
    // The thesis' example: white under a green highlight keeps green.
    const glm::dvec3 c = colourise({1, 1, 1}, {0, 1, 0}, 0.25);
    EXPECT_DOUBLE_EQ(c.r, 0.75);
    EXPECT_DOUBLE_EQ(c.g, 1.0);
    EXPECT_DOUBLE_EQ(c.b, 0.75);
    const glm::dvec3 dark = colourise({0.2, 0.5, 0.1}, {0, 1, 0}, 1.0);
    EXPECT_DOUBLE_EQ(dark.r, 0.0) << "clamped at black, not negative";
    EXPECT_DOUBLE_EQ(dark.g, 0.5) << "the voxel's own shading stays";
}

TEST(HighlightingTest, RejectsColoursOutsideUnitRange) {
    const auto v = validateHighlightParams({true, EffectFunction::Linear, false, {0, 2, 0}});
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().message, "The highlight colour (0, 2, 0) must have components between 0 and 1.");
}

}  // namespace
}  // namespace volfocus
