#include "core/Volume.h"

#include <gtest/gtest.h>

namespace volfocus {
namespace {

TEST(VolumeTest, HoldsVoxelsXFastestWithTheirRange) {
    std::vector<int16_t> v(2 * 3 * 4);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int16_t>(static_cast<int>(i) * 10 - 100);
    const auto vol = Volume::create(makeAxisAlignedGeometry({2, 3, 4}, {0.5, 0.5, 2.0}), v);
    ASSERT_TRUE(vol.ok()) << vol.error().message;
    EXPECT_EQ(vol->at(1, 0, 0), -90);
    EXPECT_EQ(vol->at(0, 1, 0), -80);
    EXPECT_EQ(vol->at(0, 0, 1), -40);
    EXPECT_EQ(vol->huRange().min, -100);
    EXPECT_EQ(vol->huRange().max, 130);
    EXPECT_EQ(vol->geometry().extentMm(), glm::dvec3(1.0, 1.5, 8.0));
}

TEST(VolumeTest, WrapKeepsTheOwnerAlive) {
    auto storage = std::make_shared<std::vector<int16_t>>(8, int16_t{7});
    std::weak_ptr<std::vector<int16_t>> watch = storage;
    std::span<const int16_t> view(*storage);
    auto vol = Volume::wrap(makeAxisAlignedGeometry({2, 2, 2}, glm::dvec3(1.0)), view, std::move(storage));
    ASSERT_TRUE(vol.ok());
    EXPECT_FALSE(watch.expired());
    const Volume copy = *vol;
    vol = Error{"dropped"};
    EXPECT_FALSE(watch.expired()) << "a copy still uses the voxels";
    EXPECT_EQ(copy.at(1, 1, 1), 7);
}

struct BadGeometry {
    const char* name;
    VolumeGeometry geometry;
    std::size_t voxels;
    const char* message;
};

class VolumeRejectsTest : public ::testing::TestWithParam<BadGeometry> {};

TEST_P(VolumeRejectsTest, WithASentence) {
    const auto vol = Volume::create(GetParam().geometry, std::vector<int16_t>(GetParam().voxels));
    ASSERT_FALSE(vol.ok());
    EXPECT_EQ(vol.error().message, GetParam().message);
}

VolumeGeometry sheared() {
    auto g = makeAxisAlignedGeometry({2, 2, 2}, glm::dvec3(1.0));
    g.voxelToLps[1] = glm::dvec4(1.0, 0.0, 0.0, 0.0);  // y axis parallel to x
    return g;
}

VolumeGeometry spacingDisagrees() {
    auto g = makeAxisAlignedGeometry({2, 2, 2}, glm::dvec3(1.0));
    g.voxelToLps[2][2] = 2.5;
    return g;
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, VolumeRejectsTest,
    ::testing::Values(BadGeometry{"ZeroDimension", makeAxisAlignedGeometry({0, 2, 2}, glm::dvec3(1.0)), 0,
                                  "The volume has 0 voxels along x; it must have 1 to 8192."},
                      BadGeometry{"ZeroSpacing", makeAxisAlignedGeometry({2, 2, 2}, {1, 0, 1}), 8,
                                  "The voxel spacing along y is 0 mm; it must be a positive number."},
                      BadGeometry{"WrongVoxelCount", makeAxisAlignedGeometry({2, 2, 2}, glm::dvec3(1.0)), 7,
                                  "The volume has 7 voxels of data, but its dimensions 2 x 2 x 2 need 8."},
                      BadGeometry{"SingularMatrix", sheared(), 8,
                                  "The voxel-to-patient matrix is singular: its axes are (nearly) parallel."},
                      BadGeometry{
                          "MatrixDisagreesWithSpacing", spacingDisagrees(), 8,
                          "The voxel-to-patient matrix steps 2.5 mm per voxel along z, but the spacing is 1 mm."}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(VolumeTest, SingleVoxelVolumeIsValid) {
    const auto vol = Volume::create(makeAxisAlignedGeometry({1, 1, 1}, {0.45, 0.45, 5.0}), {42});
    ASSERT_TRUE(vol.ok());
    EXPECT_EQ(vol->huRange().min, 42);
}

}  // namespace
}  // namespace volfocus
