#include "io/SliceImage.h"

#include <gtest/gtest.h>

namespace volfocus::io {
namespace {

// A 10 x 8 x 6 volume at -1000 HU with one bright voxel at i = 8 (patient
// left), j = 1 (anterior), k = 4 (superior).
Volume markerVolume(glm::dmat4 voxelToLps, glm::dvec3 spacing) {
    VolumeGeometry g;
    g.dimensions = {10, 8, 6};
    g.spacingMm = spacing;
    g.voxelToLps = voxelToLps;
    std::vector<int16_t> voxels(10 * 8 * 6, -1000);
    voxels[8 + 10 * (1 + 8 * 4)] = 1000;
    auto v = Volume::create(g, std::move(voxels));
    EXPECT_TRUE(v.ok()) << v.error().message;
    return std::move(v).value();
}

std::pair<int, int> brightest(const Image& image) {
    int best = -1;
    std::pair<int, int> at{-1, -1};
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (image.row(y)[x] > best) {
                best = image.row(y)[x];
                at = {x, y};
            }
    return at;
}

const WindowRamp kWindow{0.0, 400.0};

TEST(SliceImageTest, AxialShowsPatientLeftOnScreenRightAndAnteriorAtTheTop) {
    const Volume v = markerVolume(makeAxisAlignedGeometry({10, 8, 6}, {1, 1, 2}).voxelToLps, {1, 1, 2});
    const Image axial = renderSlice(v, SliceOrientation::Axial, 4.5 / 6.0, kWindow);
    EXPECT_EQ(axial.width, 10);
    EXPECT_EQ(axial.height, 8);
    EXPECT_EQ(brightest(axial), (std::pair{8, 1}));
    const Image coronal = renderSlice(v, SliceOrientation::Coronal, 1.5 / 8.0, kWindow);
    EXPECT_EQ(coronal.height, 6);
    EXPECT_EQ(brightest(coronal), (std::pair{8, 6 - 1 - 4}));  // superior at the top
    const Image sagittal = renderSlice(v, SliceOrientation::Sagittal, 8.5 / 10.0, kWindow);
    EXPECT_EQ(brightest(sagittal), (std::pair{1, 1}));  // anterior on the left
}

TEST(SliceImageTest, AVolumeStoredRightToLeftIsShownTheSameWay) {
    // i runs to the patient's right and j to anterior: both flipped.
    glm::dmat4 m(1.0);
    m[0] = {-1, 0, 0, 0};
    m[1] = {0, -1, 0, 0};
    m[2] = {0, 0, 2, 0};
    const Volume v = markerVolume(m, {1, 1, 2});
    const Image axial = renderSlice(v, SliceOrientation::Axial, 4.5 / 6.0, kWindow);
    EXPECT_EQ(brightest(axial), (std::pair{10 - 1 - 8, 8 - 1 - 1}));
}

TEST(SliceImageTest, ThumbnailHasSquarePixelsInMillimetres) {
    const Volume v = markerVolume(makeAxisAlignedGeometry({10, 8, 6}, {1, 1, 4}).voxelToLps, {1, 1, 4});
    const Image coronal = renderThumbnail(v, SliceOrientation::Coronal, 0.5, kWindow, 48);
    // 10 mm wide, 24 mm high.
    EXPECT_EQ(coronal.height, 48);
    EXPECT_EQ(coronal.width, 20);
}

}  // namespace
}  // namespace volfocus::io
