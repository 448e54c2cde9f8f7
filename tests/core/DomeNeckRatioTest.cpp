#include "core/DomeNeckRatio.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace volfocus {
namespace {

struct RatioCase {
    const char* name;
    double domeMm, neckMm, toleranceMm;
    double ratio;
    NeckClass neck;
};

// The class read from the range the ratio may lie in, not from the ratio.
constexpr RatioCase kRatioCases[] = {
    // The phantom's 5 mm paraclinoid aneurysm, neck as an axial slice shows it, 0.449 mm voxels.
    {"PhantomParaclinoid", 5.0, 3.55, 0.2245, 5.0 / 3.55, NeckClass::Wide},
    {"SmallNeckTallDome", 8.0, 2.5, 0.2, 3.2, NeckClass::Narrow},
    {"WideByTheNeckAlone", 12.0, 5.0, 0.2, 2.4, NeckClass::Wide},
    {"RatioOfTwoWithinItsRange", 6.0, 3.0, 0.2, 2.0, NeckClass::Borderline},
    {"NeckWithinItsToleranceOf4mm", 12.0, 4.1, 0.2, 12.0 / 4.1, NeckClass::Borderline},
    // Exactly 2 is not under 2.
    {"ExactlyTwoWithNoTolerance", 6.0, 3.0, 0.0, 2.0, NeckClass::Narrow},
};

class DomeNeckRatioTest : public ::testing::TestWithParam<RatioCase> {};

TEST_P(DomeNeckRatioTest, ClassifiesTheNeckFromTheRatiosRange) {
    const RatioCase& c = GetParam();
    const auto r = domeNeckRatio(c.domeMm, c.neckMm, c.toleranceMm);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(r->ratio, c.ratio, 1e-12);
    EXPECT_EQ(r->neck, c.neck) << toString(r->neck);
    const double w = 2.0 * c.toleranceMm;
    EXPECT_NEAR(r->lowestRatio, (c.domeMm - w) / (c.neckMm + w), 1e-12);
    EXPECT_NEAR(r->highestRatio, (c.domeMm + w) / (c.neckMm - w), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Cases, DomeNeckRatioTest, ::testing::ValuesIn(kRatioCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(DomeNeckRatioRangeTest, HoldsTheRatioAndWidensWithTheTolerance) {
    for (double dome = 1.0; dome <= 25.0; dome += 1.7)
        for (double neck = 1.0; neck <= 9.0; neck += 0.9) {
            const auto tight = domeNeckRatio(dome, neck, 0.1);
            const auto loose = domeNeckRatio(dome, neck, 0.2);
            ASSERT_TRUE(tight.ok() && loose.ok()) << dome << " " << neck;
            EXPECT_LE(tight->lowestRatio, tight->ratio);
            EXPECT_GE(tight->highestRatio, tight->ratio);
            EXPECT_LE(loose->lowestRatio, tight->lowestRatio);
            EXPECT_GE(loose->highestRatio, tight->highestRatio);
            // A looser placing can only make a sure class borderline.
            if (loose->neck != NeckClass::Borderline) {
                EXPECT_EQ(loose->neck, tight->neck);
            }
        }
}

TEST(DomeNeckRatioRefusalTest, SaysWhyTheRatioHasNoMeaning) {
    const auto close = domeNeckRatio(5.0, 0.3, 0.2);
    ASSERT_FALSE(close.ok());
    EXPECT_EQ(close.error().message,
              "The neck's two points are 0.30 mm apart, within the 0.40 mm that placing them allows; place them on "
              "either side of the neck.");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(domeNeckRatio(nan, 3.0, 0.2).error().message, "A dome of nan mm and a neck of 3 mm are not widths.");
    EXPECT_FALSE(domeNeckRatio(5.0, -3.0, 0.2).ok());
    EXPECT_EQ(domeNeckRatio(5.0, 3.0, -1.0).error().message, "A point tolerance of -1 mm is not a distance.");
}

TEST(DomeNeckRatioToleranceTest, IsHalfTheLongestSideOfAVoxel) {
    EXPECT_DOUBLE_EQ(pointToleranceMm({0.449, 0.449, 0.449}), 0.2245);
    EXPECT_DOUBLE_EQ(pointToleranceMm({0.45, 0.45, 2.5}), 1.25) << "thick slices: the neck may lie between them";
}

TEST(DomeNeckRatioTextTest, GivesTheRatioItsRangeAndTheClass) {
    const auto r = domeNeckRatio(5.0, 3.55, 0.2245);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(domeNeckText(*r), "dome/neck 1.41 (1.14-1.76), wide neck");
}

}  // namespace
}  // namespace volfocus
