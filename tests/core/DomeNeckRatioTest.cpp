#include "core/DomeNeckRatio.h"

#include <glm/ext/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace volfocus {
namespace {

struct RatioCase {
    const char* name;
    Width dome, neck;
    double ratio;
    NeckClass neckClass;
};

// The class read from the range the ratio may lie in, not from the ratio.
constexpr RatioCase kRatioCases[] = {
    // The phantom's 5 mm paraclinoid aneurysm, neck as its axial slice shows
    // it, 0.449 mm voxels.
    {"PhantomParaclinoid", {5.0, 0.449}, {3.55, 0.449}, 5.0 / 3.55, NeckClass::Wide},
    {"SmallNeckTallDome", {8.0, 0.4}, {2.5, 0.4}, 3.2, NeckClass::Narrow},
    {"WideByTheNeckAlone", {12.0, 0.4}, {5.0, 0.4}, 2.4, NeckClass::Wide},
    {"RatioOfTwoWithinItsRange", {6.0, 0.4}, {3.0, 0.4}, 2.0, NeckClass::Borderline},
    {"NeckWithinItsToleranceOf4mm", {12.0, 0.4}, {4.1, 0.4}, 12.0 / 4.1, NeckClass::Borderline},
    // Across 2.5 mm slices the same neck is no longer surely narrow.
    {"NeckAcrossThickSlices", {8.0, 0.4}, {2.9, 2.5}, 8.0 / 2.9, NeckClass::Borderline},
    // Exactly 2 is not under 2.
    {"ExactlyTwoWithNoTolerance", {6.0, 0.0}, {3.0, 0.0}, 2.0, NeckClass::Narrow},
};

class DomeNeckRatioTest : public ::testing::TestWithParam<RatioCase> {};

TEST_P(DomeNeckRatioTest, ClassifiesTheNeckFromTheRatiosRange) {
    const RatioCase& c = GetParam();
    const auto r = domeNeckRatio(c.dome, c.neck);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(r->ratio, c.ratio, 1e-12);
    EXPECT_EQ(r->neckClass, c.neckClass) << toString(r->neckClass);
    EXPECT_NEAR(r->lowestRatio, (c.dome.mm - c.dome.toleranceMm) / (c.neck.mm + c.neck.toleranceMm), 1e-12);
    EXPECT_NEAR(r->highestRatio, (c.dome.mm + c.dome.toleranceMm) / (c.neck.mm - c.neck.toleranceMm), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Cases, DomeNeckRatioTest, ::testing::ValuesIn(kRatioCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(DomeNeckRatioRangeTest, HoldsTheRatioAndWidensWithTheTolerance) {
    for (double dome = 1.0; dome <= 25.0; dome += 1.7)
        for (double neck = 1.0; neck <= 9.0; neck += 0.9) {
            const auto tight = domeNeckRatio({dome, 0.2}, {neck, 0.2});
            const auto loose = domeNeckRatio({dome, 0.4}, {neck, 0.4});
            ASSERT_TRUE(tight.ok() && loose.ok()) << dome << " " << neck;
            EXPECT_LE(tight->lowestRatio, tight->ratio);
            EXPECT_GE(tight->highestRatio, tight->ratio);
            EXPECT_LE(loose->lowestRatio, tight->lowestRatio);
            EXPECT_GE(loose->highestRatio, tight->highestRatio);
            // A looser placing can only make a sure class borderline.
            if (loose->neckClass != NeckClass::Borderline) {
                EXPECT_EQ(loose->neckClass, tight->neckClass);
            }
        }
}

TEST(DomeNeckRatioRefusalTest, SaysWhyTheRatioHasNoMeaning) {
    const auto close = domeNeckRatio({5.0, 0.4}, {0.3, 0.4});
    ASSERT_FALSE(close.ok());
    EXPECT_EQ(close.error().message,
              "The neck's two points are 0.30 mm apart, within the 0.40 mm that placing them allows; place them on "
              "either side of the neck.");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(domeNeckRatio({nan, 0.4}, {3.0, 0.4}).error().message,
              "A width of nan mm, known to 0.4 mm, is not a width.");
    EXPECT_FALSE(domeNeckRatio({5.0, 0.4}, {-3.0, 0.4}).ok());
    EXPECT_FALSE(domeNeckRatio({5.0, -1.0}, {3.0, 0.4}).ok());
}

// One voxel's extent along the segment, in the volume's own axes, which an
// oblique (tilt-resampled) series does not share with LPS.
TEST(DomeNeckWidthTest, IsKnownToAVoxelsExtentAlongIt) {
    const auto iso = makeAxisAlignedGeometry({64, 64, 64}, {0.5, 0.5, 0.5});
    EXPECT_DOUBLE_EQ(widthBetween(iso, {0, 0, 0}, {3, 0, 0}).toleranceMm, 0.5);
    EXPECT_NEAR(widthBetween(iso, {0, 0, 0}, {3, 3, 0}).toleranceMm, 0.5 * std::sqrt(2.0), 1e-12);
    EXPECT_DOUBLE_EQ(widthBetween(iso, {0, 0, 0}, {3, 4, 0}).mm, 5.0);

    const auto thick = makeAxisAlignedGeometry({512, 512, 40}, {0.45, 0.45, 2.5});
    EXPECT_DOUBLE_EQ(widthBetween(thick, {0, 0, 0}, {0, 4, 0}).toleranceMm, 0.45);
    EXPECT_DOUBLE_EQ(widthBetween(thick, {0, 0, 0}, {0, 0, 4}).toleranceMm, 2.5);
    EXPECT_DOUBLE_EQ(widthBetween(thick, {1, 1, 1}, {1, 1, 1}).toleranceMm, 2.5) << "no direction: the longest side";

    VolumeGeometry tilted = thick;
    tilted.voxelToLps = glm::rotate(glm::dmat4(1.0), 0.35, glm::dvec3(1, 0, 0)) * thick.voxelToLps;
    const glm::dvec3 alongSlice(tilted.voxelToLps[1]);
    EXPECT_NEAR(widthBetween(tilted, {0, 0, 0}, 8.0 * alongSlice).toleranceMm, 0.45, 1e-12);
}

TEST(DomeNeckRatioTextTest, GivesTheRatioItsRangeAndTheClass) {
    const auto r = domeNeckRatio({5.0, 0.449}, {3.55, 0.449});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(domeNeckText(*r), "dome/neck 1.41 (1.14-1.76), wide neck");
}

TEST(AspectRatioTest, TheHeightRunsFromTheNecksCentreAndIsKnownToAVoxel) {
    const auto iso = makeAxisAlignedGeometry({64, 64, 64}, {0.5, 0.5, 0.5});
    // A neck from (-2, 0, 0) to (2, 0, 0), the far wall 6 mm above its centre.
    const Width h = domeHeight(iso, {-2.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {0.0, 0.0, 6.0});
    EXPECT_DOUBLE_EQ(h.mm, 6.0);
    EXPECT_DOUBLE_EQ(h.toleranceMm, 0.5);
}

struct AspectCase {
    const char* name;
    Width height, neck;
    double ratio;
    const char* reference;  // a part of what is shown beside it
};

constexpr AspectCase kAspectCases[] = {
    // The phantom's dome: 5 mm across on a 3.55 mm neck, its height a little under 5 mm.
    {"PhantomParaclinoid", {4.2, 0.449}, {3.55, 0.449}, 4.2 / 3.55, "J Neurosurg 2003: <= 1.38"},
    {"SurelyLow", {3.0, 0.4}, {3.5, 0.4}, 3.0 / 3.5, "<= 1.38: found in 45 % of unruptured"},
    {"SurelyHigh", {12.0, 0.4}, {2.5, 0.4}, 12.0 / 2.5, "> 3.47: 20 times the odds"},
    {"HighButNotSurely", {9.0, 0.4}, {2.5, 0.4}, 9.0 / 2.5, "J Neurosurg 2003: <= 1.38"},
};

class AspectRatioCaseTest : public ::testing::TestWithParam<AspectCase> {};

TEST_P(AspectRatioCaseTest, GivesTheRatioItsRangeAndWhereTheRangeLiesAgainstWeir) {
    const AspectCase& c = GetParam();
    const auto r = aspectRatio(c.height, c.neck);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(r->ratio, c.ratio, 1e-12);
    EXPECT_NEAR(r->lowestRatio, (c.height.mm - c.height.toleranceMm) / (c.neck.mm + c.neck.toleranceMm), 1e-12);
    EXPECT_NEAR(r->highestRatio, (c.height.mm + c.height.toleranceMm) / (c.neck.mm - c.neck.toleranceMm), 1e-12);
    EXPECT_NE(aspectRatioReference(*r).find(c.reference), std::string::npos) << aspectRatioReference(*r);
    EXPECT_NE(aspectRatioReference(*r).find(kAspectRatioSource), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Cases, AspectRatioCaseTest, ::testing::ValuesIn(kAspectCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(AspectRatioTest, IsRefusedForANeckNoWiderThanItsTolerance) {
    const auto r = aspectRatio({5.0, 0.45}, {0.3, 0.45});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("0.30 mm apart"), std::string::npos) << r.error().message;
    EXPECT_FALSE(aspectRatio({std::nan(""), 0.4}, {3.0, 0.4}).ok());
    const auto shown = aspectRatio({4.2, 0.449}, {3.55, 0.449});
    ASSERT_TRUE(shown.ok());
    EXPECT_EQ(aspectRatioText(*shown), "aspect ratio 1.18 (0.94-1.50)");
}

}  // namespace
}  // namespace volfocus
