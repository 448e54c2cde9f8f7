#include "core/FocusRegion.h"
#include "core/Camera.h"

#include <gtest/gtest.h>

namespace volfocus {
namespace {

TEST(FocusRegionTest, AnisotropicVolumeKeepsTheRegionABoxInMillimetres) {
    // 0.45 x 0.45 x 5 mm voxels: a 10 mm half-size covers very different
    // fractions of each axis.
    const auto g = makeAxisAlignedGeometry({512, 512, 40}, {0.45, 0.45, 5.0});
    const auto f = normalizeFocus({{115.2, 100.0, 100.0}, {10.0, 10.0, 10.0}}, g);
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_NEAR(f->axis[0].centre, 0.5, 1e-12);
    EXPECT_NEAR(f->axis[0].halfSize, 10.0 / (512 * 0.45), 1e-12);
    EXPECT_NEAR(f->axis[2].halfSize, 10.0 / 200.0, 1e-12);
}

TEST(FocusRegionTest, VoxelCentresLandOnTexelCentres) {
    const auto g = makeAxisAlignedGeometry({3, 2, 1}, {0.45, 0.45, 5.0});
    const auto f = normalizeFocus(focusAroundVoxel(g, {2, 0, 0}, 1.0), g);
    ASSERT_TRUE(f.ok());
    EXPECT_NEAR(f->axis[0].centre, 2.5 / 3, 1e-12);
    EXPECT_NEAR(f->axis[1].centre, 0.5 / 2, 1e-12);
    EXPECT_NEAR(f->axis[2].centre, 0.5, 1e-12) << "a single-slice volume has its focus mid-slice";
}

TEST(FocusRegionTest, RejectsACentreOutsideTheVolume) {
    const auto g = makeAxisAlignedGeometry({10, 10, 10}, {1, 1, 2});
    const auto f = normalizeFocus({{5, 5, 21}, {1, 1, 1}}, g);
    ASSERT_FALSE(f.ok());
    EXPECT_EQ(f.error().message, "The focus centre is at 21 mm along z; it must lie inside the volume, 0 to 20 mm.");
    EXPECT_FALSE(normalizeFocus({{5, 5, 5}, {1, -1, 1}}, g).ok());
}

// The volume of phantom-tilt's import: slices sheared by the gantry tilt.
VolumeGeometry tiltedGeometry() {
    VolumeGeometry g;
    g.dimensions = {512, 600, 54};
    g.spacingMm = {0.482421875, 0.482421875, 2.370809116495252};
    g.voxelToLps[0] = {0.482421875, 0.0, 0.0, 0.0};
    g.voxelToLps[1] = {0.0, 0.457492071698695, -0.15307471970038597, 0.0};
    g.voxelToLps[2] = {0.0, 0.7522688331051125, 2.2482943467428083, 0.0};
    g.voxelToLps[3] = {-123.5, -55.90027230948516, 755.81576709053, 1.0};
    return g;
}

TEST(FocusRegionTest, TheCentreInLpsIsWhereTheVoxelOfTheCentreLies) {
    const VolumeGeometry g = tiltedGeometry();
    const FocusRegion focus = focusAroundVoxel(g, {100.0, 250.0, 30.0}, 15.0);
    const glm::dvec3 voxel(g.voxelToLps * glm::dvec4(100.0, 250.0, 30.0, 1.0));
    const glm::dvec3 centre = focusCentreLps(g, focus);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(centre[a], voxel[a], 1e-9) << a;
    // The same point through texture coordinates, where the renderers place the volume.
    const glm::dvec3 texture(textureToLps(g) * glm::dvec4(focus.centreMm / g.extentMm(), 1.0));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(centre[a], texture[a], 1e-9) << a;
    const auto back = focusCentredAt(focus, g, centre);
    ASSERT_TRUE(back.ok()) << back.error().message;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(back->centreMm[a], focus.centreMm[a], 1e-9) << a;
}

}  // namespace
}  // namespace volfocus
