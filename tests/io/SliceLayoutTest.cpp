// The phases of a DICOM series' layout on frames alone (no files): where
// slices lie, which are duplicates or missing, and the grid they become.
#include "io/SliceLayout.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

using namespace volfocus;
using namespace volfocus::io;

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

namespace {
// An axial series of 64 x 64 slices whose steps along the normal are
// `stepsMm`, the first at z = 20 mm.
DicomSeries stepped(const std::vector<double>& stepsMm) {
    DicomSeries s = axial(static_cast<int>(stepsMm.size()) + 1);
    double z = 20.0;
    for (std::size_t k = 0; k < s.frames.size(); ++k) {
        s.frames[k].position.z = z;
        if (k < stepsMm.size()) z += stepsMm[k];
    }
    return s;
}

std::vector<double> repeated(std::initializer_list<std::pair<int, double>> runs) {
    std::vector<double> steps;
    for (const auto& [count, mm] : runs) steps.insert(steps.end(), static_cast<std::size_t>(count), mm);
    return steps;
}
}  // namespace

// How a spacing change is told from a gap: a new spacing is a run of at
// least three even steps; a lone step over 1.5 spacings of the runs on
// both sides is missing slices.
TEST(SliceLayoutTest, ASpacingChangeIsResampledAtTheFinestSpacingAndALoneLongStepIsAGap) {
    struct Case {
        const char* what;
        std::vector<double> stepsMm;
        bool imports;
        double sliceMm;        // of the grid, when it imports
        int planes;            // of the grid, when it imports
        const char* sentence;  // part of the warning or the error
    };
    const Case cases[] = {
        {"the GE head protocol: 14 slices 4 mm apart, a 1.08 mm step, 14 slices 7 mm apart",
         repeated({{13, 4.0}, {1, 1.08}, {13, 7.0}}), true, 4.0, 37,
         "The slice spacing changes: slices 1 to 14 are 4 mm apart, slices 15 to 28 7 mm apart (starting 53.08 mm "
         "from slice 1); the slices were resampled onto a regular grid 4 mm apart, the finest of them."},
        {"the same as the GE scanner of issue 15 wrote it", repeated({{13, 4.00193}, {1, 1.08}, {13, 6.99863}}), true,
         4.00193, 37,
         "slices 1 to 14 are 4 mm apart, slices 15 to 28 7 mm apart (starting 53.11 mm from slice 1); the slices were "
         "resampled onto a regular grid 4 mm apart"},
        {"two changes, 2.5 to 5 and back to 2.5 mm", repeated({{5, 2.5}, {4, 5.0}, {5, 2.5}}), true, 2.5, 19,
         "slices 1 to 6 are 2.5 mm apart, slices 6 to 10 5 mm apart (starting 12.5 mm from slice 1), slices 10 to 15 "
         "2.5 mm apart (starting 32.5 mm from slice 1)"},
        {"three double steps are a new spacing, not three gaps", repeated({{4, 4.0}, {3, 8.0}, {4, 4.0}}), true, 4.0,
         15, "slices 5 to 8 8 mm apart"},
        {"a short step between runs of one spacing", repeated({{4, 4.0}, {1, 1.08}, {4, 4.0}}), true, 4.0, 9,
         "The slice spacing varies by up to 2.92 mm around 4 mm"},
        {"a lone double step between runs of one spacing", repeated({{5, 4.0}, {1, 8.0}, {5, 4.0}}), false, 0, 0,
         "Slice 7 ('slice6.dcm') is 8 mm from slice 6 ('slice5.dcm'); the series spacing is 4 mm there, so a slice is "
         "missing at -16 \\ -16 \\ 44 mm (Image Position (Patient) (0020,0032)), 24 mm along the stack from slice 1."},
        {"two slices missing together", repeated({{3, 4.0}, {1, 12.0}, {3, 4.0}}), false, 0, 0,
         "so 2 slices are missing, 4 mm apart from -16 \\ -16 \\ 36 mm"},
        {"a gap where the spacing changes", repeated({{3, 4.0}, {1, 12.0}, {3, 7.0}}), false, 0, 0,
         "is 12 mm from slice 4 ('slice3.dcm'); the series spacing is 4 mm before it and 7 mm after it, so a slice is "
         "missing at -16 \\ -16 \\ 38 mm"},
        {"two double steps are too short for a new spacing", repeated({{3, 4.0}, {2, 8.0}, {3, 4.0}}), false, 0, 0,
         "Slice 5 ('slice4.dcm') is 8 mm from slice 4"},
        {"no run at all: the median step is the spacing",
         {2.0, 4.0, 2.0},
         false,
         0,
         0,
         "Slice 3 ('slice2.dcm') is 4 mm from slice 2 ('slice1.dcm'); the series spacing is 2 mm, so a slice is "
         "missing at -16 \\ -16 \\ 24 mm"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        const DicomSeries s = stepped(c.stepsMm);
        std::vector<std::string> warnings;
        auto layout = layoutFromGeometry(s, warnings);
        if (!c.imports) {
            ASSERT_FALSE(layout.ok());
            EXPECT_NE(layout.error().message.find(c.sentence), std::string::npos) << layout.error().message;
            continue;
        }
        ASSERT_TRUE(layout.ok()) << layout.error().message;
        EXPECT_TRUE(layout->resample);
        EXPECT_NEAR(layout->sliceMm, c.sliceMm, 1e-9);
        EXPECT_EQ(layout->geometry.dimensions.z, c.planes);
        ASSERT_EQ(warnings.size(), 1u);
        EXPECT_NE(warnings[0].find(c.sentence), std::string::npos) << warnings[0];
    }
}

TEST(SliceLayoutTest, PositionsRoundedByTheScannerAreOneEvenSpacing) {
    // GE writes positions to five decimals: steps of 4.00193 mm, give or take.
    const DicomSeries s = stepped({4.00193, 4.00192, 4.00194, 4.00193, 4.00193});
    std::vector<std::string> warnings;
    auto layout = layoutFromGeometry(s, warnings);
    ASSERT_TRUE(layout.ok()) << layout.error().message;
    EXPECT_FALSE(layout->resample);
    EXPECT_TRUE(warnings.empty());
    EXPECT_NEAR(layout->sliceMm, 4.00193, 1e-9);
}

TEST(SliceLayoutTest, ACopyInASeriesWhoseSpacingChangesIsDroppedAndTheChangeStillResampled) {
    DicomSeries s = stepped(repeated({{4, 2.5}, {4, 5.0}}));
    s.frames.push_back(s.frames[6]);
    s.frames.back().file = "copy.dcm";
    std::vector<std::string> warnings;
    auto layout = layoutFromGeometry(s, warnings);
    ASSERT_TRUE(layout.ok()) << layout.error().message;
    EXPECT_EQ(layout->planes.size(), 9u);
    EXPECT_EQ(layout->geometry.dimensions.z, 13);  // 30 mm in 2.5 mm
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_EQ(warnings[0], "'copy.dcm' is a copy of 'slice6.dcm'; the copy was ignored.");
    EXPECT_NE(warnings[1].find("The slice spacing changes"), std::string::npos) << warnings[1];

    s.frames.back().sopInstanceUid = "1.2.3.99";  // another image in the same place
    auto clash = layoutFromGeometry(s, warnings);
    ASSERT_FALSE(clash.ok());
    EXPECT_NE(clash.error().message.find("'slice6.dcm' and 'copy.dcm' are both at 40 mm along the slice normal"),
              std::string::npos)
        << clash.error().message;
}
