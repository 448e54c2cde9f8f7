#include "core/FocusRegion.h"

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

}  // namespace
}  // namespace volfocus
