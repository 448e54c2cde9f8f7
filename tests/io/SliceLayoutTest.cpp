// The phases of a DICOM series' layout on frames alone (no files): where
// slices lie, which are duplicates or missing, and the grid they become.
#include "io/SliceLayout.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

using namespace volfocus;

namespace {
// An axial series of `n` 64 x 64 slices, 0.5 mm pixels, `gapMm` apart,
// each shifted sideways by `shiftMm` from the one before (a gantry tilt).
DicomSeries axial(int n, double gapMm = 2.0, double shiftMm = 0.0) {
    DicomSeries s;
    s.format.rows = s.format.columns = 64;
    for (int k = 0; k < n; ++k) {
        DicomFrame f;
        f.file = "slice" + std::to_string(k) + ".dcm";
        f.sopInstanceUid = "1.2.3." + std::to_string(k);
        f.instanceNumber = n - k;  // scanned from the top down
        f.hasGeometry = true;
        f.position = {-16.0, -16.0 + k * shiftMm, 10.0 + k * gapMm};
        f.pixelSpacing = {0.5, 0.5};
        s.frames.push_back(f);
    }
    return s;
}
}  // namespace

TEST(SliceLayoutTest, PositionsSortTheSlicesAlongTheNormalWhateverTheirInstanceNumbers) {
    const DicomSeries s = axial(5);
    std::vector<std::string> warnings;
    auto layout = layoutFromGeometry(s, warnings);
    ASSERT_TRUE(layout.ok()) << layout.error().message;
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(layout->geometry.dimensions, glm::ivec3(64, 64, 5));
    EXPECT_DOUBLE_EQ(layout->sliceMm, 2.0);
    EXPECT_FALSE(layout->resample);
    EXPECT_EQ(layout->planes.front().frame->file, "slice0.dcm");
    // Voxel (0,0,0) is the first slice's first pixel, in LPS mm.
    EXPECT_EQ(glm::dvec3(layout->geometry.voxelToLps[3]), glm::dvec3(-16.0, -16.0, 10.0));
}

TEST(SliceLayoutTest, FramesOfAnotherOrientationOrPixelSpacingAreRefusedByName) {
    DicomSeries turned = axial(3);
    turned.frames[2].rowDirection = {0, 1, 0};
    turned.frames[2].columnDirection = {1, 0, 0};
    SliceLayout layout;
    auto r = placeByPosition(turned, layout);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("'slice2.dcm' is oriented differently from 'slice0.dcm'"), std::string::npos)
        << r.error().message;

    DicomSeries finer = axial(3);
    finer.frames[1].pixelSpacing = {0.4, 0.4};
    SliceLayout other;
    r = placeByPosition(finer, other);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("'slice1.dcm' has a pixel spacing of 0.4 \\ 0.4 mm"), std::string::npos)
        << r.error().message;
}

TEST(SliceLayoutTest, WithoutPositionsTheSlicesAreStackedByInstanceNumberAtTheFallbackSpacing) {
    DicomSeries s = axial(3);
    for (auto& f : s.frames) f.hasGeometry = false;
    EXPECT_EQ(fallbackSliceSpacing(s), 1.0);
    s.sliceThickness = 3.0;
    EXPECT_EQ(fallbackSliceSpacing(s), 3.0);
    s.spacingBetweenSlices = 2.5;  // (0018,0088) before (0018,0050)
    EXPECT_EQ(fallbackSliceSpacing(s), 2.5);
    SliceLayout layout;
    stackByInstanceNumber(s, 2.5, layout);
    ASSERT_EQ(layout.planes.size(), 3u);
    EXPECT_EQ(layout.planes[0].frame->instanceNumber, 1);
    EXPECT_EQ(layout.planes[2].along, 5.0);
}

TEST(SliceLayoutTest, ACopyIsDroppedButTwoImagesInOnePlaceAreRefused) {
    DicomSeries s = axial(3);
    s.frames.push_back(s.frames[1]);
    s.frames.back().file = "copy.dcm";
    SliceLayout layout;
    ASSERT_TRUE(placeByPosition(s, layout).ok());
    std::vector<std::string> warnings;
    ASSERT_TRUE(dropDuplicatePlanes(layout, warnings).ok());
    EXPECT_EQ(layout.planes.size(), 3u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "'copy.dcm' is a copy of 'slice1.dcm'; the copy was ignored.");

    s.frames.back().sopInstanceUid = "1.2.3.99";  // another image
    SliceLayout clash;
    ASSERT_TRUE(placeByPosition(s, clash).ok());
    auto r = dropDuplicatePlanes(clash, warnings);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("two different slices in one place"), std::string::npos);
}

TEST(SliceLayoutTest, AGapOfMoreThanOneAndAHalfSpacingsIsMissingSlicesAndUnevenGapsResample) {
    DicomSeries s = axial(5);
    s.frames.erase(s.frames.begin() + 2);
    SliceLayout missing;
    ASSERT_TRUE(placeByPosition(s, missing).ok());
    std::vector<std::string> warnings;
    auto r = measureSliceSpacing(missing, 1.0, warnings);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("Slice 3 ('slice3.dcm') is 4 mm from slice 2"), std::string::npos)
        << r.error().message;

    DicomSeries uneven = axial(5);
    uneven.frames[2].position.z += 0.2;
    SliceLayout layout;
    ASSERT_TRUE(placeByPosition(uneven, layout).ok());
    ASSERT_TRUE(measureSliceSpacing(layout, 1.0, warnings).ok());
    EXPECT_TRUE(layout.resample);
    EXPECT_DOUBLE_EQ(layout.sliceMm, 2.0);  // the median gap
}

TEST(SliceLayoutTest, ATiltedStackIsResampledOntoAGridThatHoldsEverySlice) {
    const DicomSeries s = axial(5, 2.0, 1.0);  // 1 mm (2 pixels) sideways per 2 mm: 26.57 degrees
    std::vector<std::string> warnings;
    auto layout = layoutFromGeometry(s, warnings);
    ASSERT_TRUE(layout.ok()) << layout.error().message;
    EXPECT_TRUE(layout->resample);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("sheared by 26.57 degrees"), std::string::npos) << warnings[0];
    EXPECT_EQ(layout->geometry.dimensions, glm::ivec3(64, 64 + 8, 5));  // 4 steps of 2 pixels
    EXPECT_EQ(layout->offsets.back(), glm::dvec2(0.0, -8.0));
}
